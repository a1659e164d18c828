# libFuzzer harnesses (docs/reliability.md "Fuzzing"; scripts/fuzz.sh runs them). One source per target; with
# RDS_FUZZ (clang) each links libFuzzer, in the ordinary test build each links replay_main.cpp instead and
# CTest replays the seed corpus and every past finding (regressions/<harness>/) through it.
set(rds_fuzz_harnesses model program spec wire)
set(rds_fuzz_libs_model rds_session)
set(rds_fuzz_libs_program rds_rcs)
set(rds_fuzz_libs_spec rds_jobs)
set(rds_fuzz_libs_wire rds_server_core)
set(rds_fuzz_extra_wire wire_records.cpp)

foreach(h ${rds_fuzz_harnesses})
  if(RDS_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp ${rds_fuzz_extra_${h}})
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${h} fuzz_${h}.cpp ${rds_fuzz_extra_${h}} replay_main.cpp)
  endif()
  target_link_libraries(fuzz_${h} PRIVATE ${rds_fuzz_libs_${h}} rds_build_paths)
  set_target_properties(fuzz_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()

if(NOT RDS_FUZZ)
  set(src ${PROJECT_SOURCE_DIR})
  set(reg ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
  add_test(NAME Fuzz.ModelSeedsAndRegressions
           COMMAND fuzz_model ${src}/models ${reg}/model)
  add_test(NAME Fuzz.ProgramSeedsAndRegressions
           COMMAND fuzz_program ${src}/models/programs ${src}/tests/fuzz/corpus/program ${reg}/program)
  add_test(NAME Fuzz.SpecSeedsAndRegressions
           COMMAND fuzz_spec ${CMAKE_CURRENT_SOURCE_DIR}/corpus/spec ${reg}/spec)
  # The wire seeds are written by the harness itself (they are CDR of this build's types), then replayed.
  set(wire_seeds ${CMAKE_CURRENT_BINARY_DIR}/wire_seeds)
  add_test(NAME Fuzz.WireSeedsAndRegressions
           COMMAND sh -c "RDS_FUZZ_WRITE_SEEDS=${wire_seeds} $<TARGET_FILE:fuzz_wire> && $<TARGET_FILE:fuzz_wire> ${wire_seeds} ${reg}/wire")
  set_tests_properties(Fuzz.WireSeedsAndRegressions PROPERTIES ENVIRONMENT "RDS_FUZZ_DOMAIN=231" TIMEOUT 300)
endif()
