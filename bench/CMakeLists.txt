# Google Benchmark suite (RDS_BUILD_BENCH, off by default): rds beside MuJoCo 2.2 on the same arm, in the same binary
# run. Build and run in Release with scripts/bench.sh; figures in docs/PERFORMANCE.md.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "bench/: CMAKE_BUILD_TYPE is '${CMAKE_BUILD_TYPE}', benchmark figures need Release")
endif()

# Debian's mujoco::mujoco wants OpenGL (find_dependency) and /usr/include/libqhull_r/: scripts/install-deps.sh
# installs libgl-dev, libopengl-dev, libglx-dev and libqhull-dev for it.
add_library(rds_bench_common STATIC mujoco_arm.cpp)
target_link_libraries(rds_bench_common PUBLIC rds_session mujoco::mujoco benchmark::benchmark rds_build_paths)

foreach(layer kinematics dynamics ode control rcs session)
  add_executable(bench_${layer} bench_${layer}.cpp)
  target_link_libraries(bench_${layer} PRIVATE rds_bench_common)
endforeach()

# The ISO 9283 runner's default grid beside the same programs run bare (bench_jobs.cpp).
add_executable(bench_jobs bench_jobs.cpp)
target_link_libraries(bench_jobs PRIVATE rds_jobs benchmark::benchmark rds_build_paths)

# Not a Google Benchmark: the ODE-vs-reference accuracy table of docs/dynamics.md (bench/ode_accuracy.cpp).
add_executable(ode_accuracy ode_accuracy.cpp)
target_link_libraries(ode_accuracy PRIVATE rds_dynamics rds_build_paths)

# rds-server over DDS (bench_server.cpp): GET_NEXT_STEP round trip beside Cyclone's ddsperf, hosting capacity
# in real time, setup cost. It runs rds-server and /usr/bin/ddsperf (cyclonedds-tools) as child processes.
add_executable(bench_server bench_server.cpp bench_hosting.cpp server_rig.cpp)
target_link_libraries(bench_server PRIVATE rds_client rds_session benchmark::benchmark rds_build_paths)
target_compile_definitions(bench_server PRIVATE RDS_SERVER="$<TARGET_FILE:rds-server>")
add_dependencies(bench_server rds-server)

# The job queue (bench_queue.cpp): the default ISO 9283 grid through rds-server's job workers beside
# `rds iso9283 --jobs 2` in one process, and the store's claim/result/finish rate.
add_executable(bench_queue bench_queue.cpp)
target_link_libraries(bench_queue PRIVATE rds_client rds_jobs benchmark::benchmark rds_build_paths)
target_compile_definitions(bench_queue PRIVATE RDS_SERVER="$<TARGET_FILE:rds-server>" RDS_CLI="$<TARGET_FILE:rds>")
add_dependencies(bench_queue rds-server rds)

# Not a Google Benchmark and not in CI: rds-server soaked for --seconds (default 1800) by streams opened and
# closed; its RSS, descriptors and threads must stay flat (bench/soak.cpp, docs/reliability.md "Soak").
add_executable(rds_soak soak.cpp server_rig.cpp)
target_link_libraries(rds_soak PRIVATE rds_client rds_session benchmark::benchmark rds_build_paths)
target_compile_definitions(rds_soak PRIVATE RDS_SERVER="$<TARGET_FILE:rds-server>")
add_dependencies(rds_soak rds-server)
