find_package(GTest REQUIRED)
include(GoogleTest)

add_library(sq_test_meshes STATIC Common/TestMeshes.cxx)
target_include_directories(sq_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Common)
target_link_libraries(sq_test_meshes PUBLIC sq_core sq_oracle)

add_subdirectory(Core)
add_subdirectory(HardCases)
add_subdirectory(Fuzz)
if(SQ_BUILD_VTK_MODULE)
  add_subdirectory(Cxx)
  add_subdirectory(CLI)
  if(SQ_BUILD_PYTHON)
    add_subdirectory(Python)
  endif()
  # The README's C++ example built as a separate project against an installed copy of this
  # build (find_package(VTK) and find_package(SegmentQueryVolumeMapper)), then run.
  add_test(NAME consumer.find_package
    COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/Consumer
      -DMESH=${PROJECT_SOURCE_DIR}/Data/bluntfin_tet.vtu -DARRAY=Density
      -P ${CMAKE_CURRENT_SOURCE_DIR}/Consumer/BuildAndRun.cmake)
  set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 600)
endif()
