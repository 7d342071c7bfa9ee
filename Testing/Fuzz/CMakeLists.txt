# The mesh-ingest fuzz target (FuzzCoreMesh.cxx). Built two ways: with libFuzzer when
# SQ_BUILD_FUZZERS is on (clang, Scripts/fuzz.sh), and everywhere as a plain program that replays
# files, so the inputs that once crashed (regressions/) run in every build, sanitized or not.
add_executable(sq_fuzz_seeds FuzzSeeds.cxx)
target_link_libraries(sq_fuzz_seeds PRIVATE sq_test_meshes)

add_executable(sq_replay_core_mesh FuzzCoreMesh.cxx ReplayMain.cxx)
target_link_libraries(sq_replay_core_mesh PRIVATE sq_oracle)
file(GLOB sq_fuzz_regressions CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/regressions/*")
set(sq_fuzz_seed_dir "${CMAKE_CURRENT_BINARY_DIR}/seeds")
add_test(NAME fuzz.seeds COMMAND sq_fuzz_seeds "${sq_fuzz_seed_dir}")
add_test(NAME fuzz.replay_seeds_and_regressions
  COMMAND sq_replay_core_mesh "${sq_fuzz_seed_dir}" ${sq_fuzz_regressions})
set_tests_properties(fuzz.seeds PROPERTIES FIXTURES_SETUP sq_fuzz_seeds)
set_tests_properties(fuzz.replay_seeds_and_regressions PROPERTIES FIXTURES_REQUIRED sq_fuzz_seeds)

if(SQ_BUILD_FUZZERS)
  add_executable(sq_fuzz_core_mesh FuzzCoreMesh.cxx)
  target_link_libraries(sq_fuzz_core_mesh PRIVATE sq_oracle)
  target_link_options(sq_fuzz_core_mesh PRIVATE -fsanitize=fuzzer)
endif()
