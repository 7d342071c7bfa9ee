# Tests of vtkSegmentQueryVolumeMapper in real VTK pipelines and render windows.
add_library(sq_vtk_test_scenes STATIC VtkTestScenes.cxx RegressionScene.cxx)
target_include_directories(sq_vtk_test_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sq_vtk_test_scenes PUBLIC sq_app_support sq_test_meshes GTest::gtest
  VTK::TestingRendering VTK::FiltersSources VTK::ImagingSources)
target_compile_definitions(sq_vtk_test_scenes PUBLIC SQ_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")

# GoogleTest: behaviour of the mapper (methods agree, VTK agreement, rebuilds, errors).
add_executable(sq_mapper_tests TestMapperBehaviour.cxx TestMultiComponentAgainstVtk.cxx)
target_link_libraries(sq_mapper_tests PRIVATE sq_vtk_test_scenes sq_oracle GTest::gtest_main)
vtk_module_autoinit(TARGETS sq_mapper_tests sq_vtk_test_scenes MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
# A frame that hangs is a failure, not a stalled run (the longest of these tests takes under a
# minute here).
gtest_discover_tests(sq_mapper_tests TEST_PREFIX "mapper." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# VTK-style regression-image tests: one function per image, one driver (create_test_sourcelist),
# each compared with Testing/Data/Baseline/<Test>.png by vtkRegressionTestImage. A failing or
# new test writes its image to ${SQ_TEST_OUTPUT_DIR}; copy it into the baseline folder after
# checking it by eye.
set(sq_image_tests
  TestTetMeshImage.cxx
  TestHexMeshImage.cxx
  TestMixedMeshImage.cxx
  TestCellDataImage.cxx
  TestNonConvexMeshImage.cxx
  TestIntermixedGeometryImage.cxx
  TestShadedImage.cxx)
create_test_sourcelist(sq_image_driver_sources sq_image_tests_driver.cxx ${sq_image_tests})
add_executable(sq_image_tests ${sq_image_driver_sources})
target_link_libraries(sq_image_tests PRIVATE sq_vtk_test_scenes)
vtk_module_autoinit(TARGETS sq_image_tests MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
set(SQ_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${SQ_TEST_OUTPUT_DIR}")
set(sq_image_backends embree)
if(SQ_ENABLE_VULKAN)
  list(APPEND sq_image_backends vulkan)
endif()
foreach(source IN LISTS sq_image_tests)
  get_filename_component(name ${source} NAME_WE)
  foreach(backend IN LISTS sq_image_backends)
    file(MAKE_DIRECTORY "${SQ_TEST_OUTPUT_DIR}/${backend}")
    add_test(NAME image.${backend}.${name}
      COMMAND sq_image_tests ${name}
        -V "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/${name}.png"
        -T "${SQ_TEST_OUTPUT_DIR}/${backend}")
    set_tests_properties(image.${backend}.${name} PROPERTIES ENVIRONMENT "SQ_TEST_BACKEND=${backend}")
  endforeach()
endforeach()

# Hard cases of the bundled meshes (Testing/HARD_CASES.md), both backends.
# Also the float path of the shared traversal against lavapipe, per pixel (FloatPath.h).
add_executable(sq_hard_case_data_tests TestHardCaseData.cxx TestFloatPath.cxx FloatPath.cxx)
target_link_libraries(sq_hard_case_data_tests PRIVATE sq_vtk_test_scenes sq_hard_case_check GTest::gtest_main)
vtk_module_autoinit(TARGETS sq_hard_case_data_tests MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
gtest_discover_tests(sq_hard_case_data_tests TEST_PREFIX "hard." DISCOVERY_TIMEOUT 60)

# The benchmark mesh generator (Apps/MeshGenerator.h).
add_executable(sq_generator_tests TestMeshGenerator.cxx)
target_link_libraries(sq_generator_tests PRIVATE sq_mesh_generator GTest::gtest_main)
gtest_discover_tests(sq_generator_tests TEST_PREFIX "generator." DISCOVERY_TIMEOUT 60)
