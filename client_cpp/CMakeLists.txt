# librds_client: the C++ API over DDS (client/client.hpp), static for the programs built here ...
add_library(rds_client client/client.cpp client/remote_session.cpp client/job_queue.cpp)
target_link_libraries(rds_client PUBLIC rds_wire)
# ... and shared for the install (rds::client): the same sources with the layers below them inside, so a user's
# program needs only Eigen's and Cyclone's headers beside it.
add_library(rds_client_shared SHARED client/client.cpp client/remote_session.cpp client/job_queue.cpp)
set_target_properties(rds_client_shared PROPERTIES OUTPUT_NAME rds_client EXPORT_NAME client
                                                   VERSION ${PROJECT_VERSION} SOVERSION 0)
target_link_libraries(rds_client_shared PRIVATE rds_wire PUBLIC Eigen3::Eigen CycloneDDS::ddsc)
target_include_directories(rds_client_shared INTERFACE $<INSTALL_INTERFACE:include/rds>)

# The command lines' shared parts (flags, JSON output, files written whole): rds and rds-fastdds.
add_library(rds_cli_util cli/cli_util.cpp)
target_link_libraries(rds_cli_util PUBLIC rds_session rds_security_file CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(rds cli/main.cpp cli/commands_kinematics.cpp cli/commands_dynamics.cpp
                   cli/commands_swing.cpp cli/commands_design.cpp cli/commands_plan.cpp
                   cli/svg_plot.cpp cli/sim_report.cpp cli/commands_simulate.cpp cli/commands_remote.cpp
                   cli/commands_iso9283.cpp cli/commands_job.cpp)
target_link_libraries(rds PRIVATE rds_client rds_jobs rds_cli_util)
set_target_properties(rds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(RDS_FASTDDS)
  add_subdirectory(fastdds)
endif()
