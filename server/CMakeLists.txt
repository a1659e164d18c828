# rds-server: the session host over DDS (docs/server.md).
add_library(rds_server_core server.cpp senders.cpp session_host.cpp job_host.cpp dispatch.cpp worker_pool.cpp server_config.cpp)
target_link_libraries(rds_server_core PUBLIC rds_wire rds_jobs rds_model spdlog::spdlog PRIVATE nlohmann_json::nlohmann_json)

add_executable(rds-server main.cpp)
target_link_libraries(rds-server PRIVATE rds_server_core CLI11::CLI11)
target_compile_definitions(rds-server PRIVATE RDS_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
set_target_properties(rds-server PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
