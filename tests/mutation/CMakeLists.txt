# Seeded mutation sweep of the shipped models and programs through the real `rds` binary (docs: the header of
# mutation_test.cpp), and the tool that writes the same variants as a fuzzing corpus.
find_package(Threads REQUIRED)

add_library(rds_json_mutator STATIC json_mutator.cpp)
target_include_directories(rds_json_mutator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rds_json_mutator PUBLIC nlohmann_json::nlohmann_json)

# rds_test (tests/CMakeLists.txt): the build's paths (fixtures/build_paths.hpp), gtest_discover_tests with TIMEOUT 300 per TEST.
rds_test(rds_mutation_tests SOURCES mutation_test.cpp LIBS rds_json_mutator Threads::Threads)
add_dependencies(rds_mutation_tests rds)

# Not run by CI: rds_mutation_corpus --out DIR --count N [--seed S]
add_executable(rds_mutation_corpus make_corpus.cpp)
target_link_libraries(rds_mutation_corpus PRIVATE rds_json_mutator rds_build_paths)
