include(GoogleTest)

# The programs the tests run, their paths compiled into this one file (fixtures/build_paths.hpp).
add_library(rds_test_programs STATIC fixtures/test_programs.cpp)
target_link_libraries(rds_test_programs PUBLIC rds_build_paths)
target_compile_definitions(rds_test_programs PRIVATE RDS_CLI="$<TARGET_FILE:rds>"
                                                     RDS_SERVER="$<TARGET_FILE:rds-server>"
                                                     RDS_TEST_CLIENT="$<TARGET_FILE:rds_test_client>"
                                                     RDS_SECURE_PROBE="$<TARGET_FILE:rds_secure_probe>")
if(RDS_FASTDDS)
  target_compile_definitions(rds_test_programs PRIVATE RDS_FASTDDS="$<TARGET_FILE:rds-fastdds>")
else()
  target_compile_definitions(rds_test_programs PRIVATE RDS_FASTDDS="")
endif()

# One test binary per layer (fewer links under the sanitizers); every TEST is its own CTest entry.
function(rds_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} rds_test_programs GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

rds_test(rds_core_tests SOURCES core/pose_test.cpp LIBS rds_core)
rds_test(rds_model_tests SOURCES model/load_model_test.cpp models/kr16_model_test.cpp
         LIBS rds_kinematics nlohmann_json::nlohmann_json)
rds_test(rds_kinematics_tests
         SOURCES kinematics/forward_kinematics_test.cpp kinematics/jacobian_test.cpp
                 kinematics/inverse_kinematics_test.cpp kinematics/numeric_ik_test.cpp
         LIBS rds_kinematics)
rds_test(rds_dynamics_tests
         SOURCES dynamics/rnea_test.cpp dynamics/crba_aba_test.cpp dynamics/energy_test.cpp
                 dynamics/ode_dynamics_test.cpp dynamics/ode_trajectory_test.cpp
         LIBS rds_dynamics)
rds_test(rds_cli_tests SOURCES cli/cli_test.cpp LIBS rds_core nlohmann_json::nlohmann_json)
add_dependencies(rds_cli_tests rds)
find_package(ZLIB REQUIRED)  # the report's screenshot (PNG) is read back
rds_test(rds_iso_cli_tests SOURCES cli/iso9283_cli_test.cpp LIBS ZLIB::ZLIB nlohmann_json::nlohmann_json)
add_dependencies(rds_iso_cli_tests rds)
rds_test(rds_control_tests SOURCES control/design_test.cpp control/cascade_test.cpp control/closed_loop_test.cpp
         LIBS rds_control)
rds_test(rds_rcs_tests SOURCES rcs/profile_test.cpp rcs/profile_between_test.cpp rcs/ptp_test.cpp rcs/lin_test.cpp
                 rcs/planned_motion_test.cpp rcs/flyby_test.cpp rcs/program_json_test.cpp
                 rcs/fine_interpolation_test.cpp rcs/lookahead_test.cpp rcs/lookahead_chain_test.cpp
                 rcs/lookahead_random_test.cpp rcs/lookahead_ptp_test.cpp
         LIBS rds_rcs nlohmann_json::nlohmann_json)
rds_test(rds_session_tests SOURCES session/session_test.cpp session/session_services_test.cpp session/session_findings_test.cpp
         session/program_runner_test.cpp LIBS rds_session)
rds_test(rds_robustness_tests SOURCES robustness/hostile_input_test.cpp LIBS rds_session nlohmann_json::nlohmann_json)
rds_test(rds_jobs_tests SOURCES jobs/iso_metrics_test.cpp jobs/iso_geometry_test.cpp jobs/iso_run_test.cpp
         jobs/job_store_test.cpp jobs/job_runner_test.cpp LIBS rds_jobs SQLite::SQLite3)
add_subdirectory(mutation)
add_subdirectory(fuzz)
add_executable(rds_test_client server/test_client_main.cpp)
target_link_libraries(rds_test_client PRIVATE rds_client)
rds_test(rds_server_tests SOURCES server/server_session_test.cpp server/server_services_test.cpp
         server/server_robustness_test.cpp server/server_load_test.cpp server/server_faults_test.cpp
         LIBS rds_client nlohmann_json::nlohmann_json)
add_dependencies(rds_server_tests rds-server rds_test_client)
add_executable(rds_secure_probe server/secure_probe_main.cpp)
target_link_libraries(rds_secure_probe PRIVATE rds_client)
rds_test(rds_server_security_tests SOURCES server/server_security_test.cpp LIBS rds_client)
add_dependencies(rds_server_security_tests rds-server rds rds_secure_probe)
rds_test(rds_server_parts_tests SOURCES server/server_parts_test.cpp LIBS rds_server_core)
rds_test(rds_server_jobs_tests SOURCES server/server_jobs_test.cpp LIBS rds_client rds_jobs SQLite::SQLite3
         nlohmann_json::nlohmann_json)
add_dependencies(rds_server_jobs_tests rds-server)
if(RDS_FASTDDS)
  rds_test(rds_server_fastdds_tests SOURCES server/server_fastdds_test.cpp LIBS rds_client nlohmann_json::nlohmann_json)
  add_dependencies(rds_server_fastdds_tests rds-server rds rds-fastdds)
endif()

# The install tree: find_package(rds) from a fresh prefix builds and runs client_cpp/examples/olp_loop.
if(RDS_SANITIZE)
  set(rds_example_flags "-fsanitize=address,undefined")
endif()
add_test(NAME Install.PackageBuildsAndRunsTheOlpLoop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 "${rds_example_flags}")
set_tests_properties(Install.PackageBuildsAndRunsTheOlpLoop PROPERTIES TIMEOUT 300)
