# The generated hard cases (Testing/HARD_CASES.md) on every backend of the build. VTK-free, so
# the sanitizer build runs them too.
add_library(sq_hard_case_check STATIC HardCaseScenes.cxx HardCaseCheck.cxx)
target_include_directories(sq_hard_case_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sq_hard_case_check PUBLIC sq_test_meshes GTest::gtest)

add_executable(sq_hard_case_tests TestHardCases.cxx)
target_link_libraries(sq_hard_case_tests PRIVATE sq_hard_case_check GTest::gtest_main)
gtest_discover_tests(sq_hard_case_tests TEST_PREFIX "hard." DISCOVERY_TIMEOUT 120)
