# The generated hard cases (Testing/HARD_CASES.md) on every backend of the build. VTK-free, so
# the sanitizer build runs them too.
add_executable(sq_hard_case_tests HardCaseScenes.cxx TestHardCases.cxx)
target_include_directories(sq_hard_case_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sq_hard_case_tests PRIVATE sq_test_meshes GTest::gtest_main)
gtest_discover_tests(sq_hard_case_tests TEST_PREFIX "hard." DISCOVERY_TIMEOUT 120)
