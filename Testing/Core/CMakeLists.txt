# Unit tests of the VTK-free core (GoogleTest).
add_executable(sq_core_tests
  TestAdaptiveAndExact.cxx
  TestAnalyticImages.cxx
  TestBadInput.cxx
  TestBuildProgress.cxx
  TestCellInterpolation.cxx
  TestDeviceLimits.cxx
  TestDeviceMesh.cxx
  TestFaceSet.cxx
  TestJittering.cxx
  TestMultiComponent.cxx
  TestShading.cxx
  TestTraversal.cxx
  TestVulkanLaunch.cxx)
target_link_libraries(sq_core_tests PRIVATE sq_core sq_test_meshes GTest::gtest_main)
gtest_discover_tests(sq_core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
