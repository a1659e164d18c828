cmake_minimum_required(VERSION 3.25)
project(rds VERSION 0.1.0 LANGUAGES C CXX)

# RDS — Realistic Dynamic Simulation of robots. Layers (see docs/architecture in README):
# sim/core → sim/model → sim/kinematics → sim/dynamics → ... → client_cpp.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the layers go into the shared librds_client too
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RDS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RDS_BUILD_BENCH "Build the Google Benchmark suite (bench/, needs MuJoCo)" OFF)
option(RDS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RDS_TSAN "Build with ThreadSanitizer (scripts/test.sh --tsan)" OFF)
# libFuzzer harnesses (tests/fuzz, scripts/fuzz.sh): needs clang (Debian clang-14 + libclang-rt-14-dev); every
# library is built with the fuzzer's coverage and ASan + UBSan, the harnesses link libFuzzer's main.
option(RDS_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)
# rds-fastdds, the client on eProsima Fast DDS (client_cpp/fastdds), and its interop test against rds-server.
option(RDS_FASTDDS "Build the Fast DDS client (needs libfastrtps-dev and fastddsgen)" ON)

# The compiler cache keys on paths relative to the source tree: every clone shares what one of them built (CI's
# clean clone what a developer built before), but for the few files compiled with absolute paths
# (tests/fixtures/build_paths.hpp). A debugger finds the sources relative to the build directory.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(rds_ccache ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=true
                 ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${rds_ccache})
  set(CMAKE_C_COMPILER_LAUNCHER ${rds_ccache})
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Werror=return-type)
if(RDS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RDS_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(RDS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RDS_FUZZ needs clang: CC=clang-14 CXX=clang++-14 (scripts/fuzz.sh)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian 12 package (scripts/install-deps.sh), found the CMake way.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode>=0.16)
find_package(SQLite3 REQUIRED)
find_package(spdlog REQUIRED)
# Cyclone DDS: the C API (CycloneDDS::ddsc) and idlc (cyclonedds-tools) for the wire types in idl/.
find_package(CycloneDDS REQUIRED)

add_subdirectory(sim)
add_subdirectory(idl)
add_subdirectory(server)
add_subdirectory(jobs)
add_subdirectory(client_cpp)

# Install: the rds and rds-server commands, the models, and the client package (find_package(rds), rds::client
# with the headers under include/rds); client_cpp/examples builds against it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS rds rds-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(RDS_FASTDDS)
  install(TARGETS rds-fastdds RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(TARGETS rds_client_shared EXPORT rdsTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY sim/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rds/sim FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rds/idl FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/idl/rds.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rds/idl)
install(FILES client_cpp/client/client.hpp client_cpp/client/job_queue.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rds/client_cpp/client)
install(FILES jobs/job_store.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rds/jobs)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rds/models)
install(EXPORT rdsTargets NAMESPACE rds:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rds)
configure_package_config_file(cmake/rdsConfig.cmake.in ${PROJECT_BINARY_DIR}/rdsConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rds)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rdsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rdsConfig.cmake ${PROJECT_BINARY_DIR}/rdsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rds)

# The source tree's path for the tests, harnesses and benchmarks, compiled into this one file (build_paths.hpp).
if(RDS_BUILD_TESTS OR RDS_FUZZ OR RDS_BUILD_BENCH)
  add_library(rds_build_paths STATIC tests/fixtures/build_paths.cpp)
  target_include_directories(rds_build_paths PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(rds_build_paths PRIVATE RDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(RDS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(RDS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(RDS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  find_package(mujoco REQUIRED)
  add_subdirectory(bench)
endif()
