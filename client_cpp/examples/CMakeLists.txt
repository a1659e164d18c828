# A program of your own against an installed RDS (cmake --install): find_package(rds) gives rds::client.
#   cmake -S client_cpp/examples -B build/examples -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build build/examples
cmake_minimum_required(VERSION 3.16)
project(rds_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(rds REQUIRED)
add_executable(olp_loop olp_loop.cpp)
target_link_libraries(olp_loop PRIVATE rds::client)
