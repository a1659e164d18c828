# librds_client: the C++ API over DDS (client/client.hpp).
add_library(rds_client client/client.cpp client/remote_session.cpp)
target_link_libraries(rds_client PUBLIC rds_wire)

add_executable(rds cli/main.cpp cli/cli_util.cpp cli/commands_kinematics.cpp cli/commands_dynamics.cpp
                   cli/commands_swing.cpp cli/commands_design.cpp cli/commands_plan.cpp
                   cli/svg_plot.cpp cli/sim_report.cpp cli/commands_simulate.cpp cli/commands_remote.cpp)
target_link_libraries(rds PRIVATE rds_client CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(rds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
