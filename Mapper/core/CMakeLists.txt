# sq_core: the VTK-free numerical core (plain C++17 + GLM): mesh, faces, cells, transfer
# function, camera, traversal and the backends. The VTK module and the tools link it.
add_library(sq_core STATIC
  Backend.cxx
  Camera.cxx
  CellGeometry.cxx
  FaceSet.cxx
  Mesh.cxx
  MeshGeometry.cxx
  RenderTypes.cxx
  TransferFunction.cxx
  EmbreeBackend.cxx
)
add_library(SQ::core ALIAS sq_core)
set_target_properties(sq_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(sq_core PUBLIC cxx_std_17)
target_include_directories(sq_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/SegmentQueryVolumeMapper/core>)
target_link_libraries(sq_core PUBLIC glm::glm embree Threads::Threads)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(sq_core PRIVATE -Wall -Wextra)
endif()

# Installed with the VTK module, so that C++ users can read RenderStats and drive the core.
install(TARGETS sq_core EXPORT SegmentQueryVolumeMapper ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB sq_core_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${sq_core_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/SegmentQueryVolumeMapper/core)
