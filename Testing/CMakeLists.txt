find_package(GTest REQUIRED)
include(GoogleTest)

add_library(sq_test_meshes STATIC Common/TestMeshes.cxx)
target_include_directories(sq_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Common)
target_link_libraries(sq_test_meshes PUBLIC sq_core)

add_subdirectory(Core)
add_subdirectory(HardCases)
add_subdirectory(Fuzz)
if(SQ_BUILD_VTK_MODULE)
  add_subdirectory(Cxx)
  add_subdirectory(CLI)
endif()
