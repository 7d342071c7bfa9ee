# Tools users run: sq-render (the main job).
add_library(sq_app_support STATIC SceneSetup.cxx)
target_include_directories(sq_app_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sq_app_support PUBLIC
  SQ::SegmentQueryVolumeMapper sq_oracle
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersCore VTK::FiltersGeneral
  VTK::IOLegacy VTK::IOXML VTK::IOExodus VTK::IOImage
  VTK::RenderingCore VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2
  VTK::InteractionStyle)

add_executable(sq-render sq-render.cxx)
target_link_libraries(sq-render PRIVATE sq_app_support)
vtk_module_autoinit(TARGETS sq-render sq_app_support MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
install(TARGETS sq-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# What accuracy costs in time: sq-bench (markdown, CSV and plots).
add_executable(sq-bench sq-bench/main.cxx sq-bench/BenchCommon.cxx sq-bench/Accuracy.cxx
  sq-bench/Effects.cxx sq-bench/PaperTableCommand.cxx)
target_link_libraries(sq-bench PRIVATE sq_app_support sq_paper_table VTK::FiltersSources VTK::ChartsCore VTK::ViewsContext2D
  VTK::RenderingContextOpenGL2)
vtk_module_autoinit(TARGETS sq-bench MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle VTK::RenderingContextOpenGL2)
install(TARGETS sq-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Benchmark meshes: the generator (VTK-free) and its command line.
add_library(sq_mesh_generator STATIC MeshGenerator.cxx)
target_include_directories(sq_mesh_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sq_mesh_generator PUBLIC sq_core)
add_executable(sq-generate-mesh sq-generate-mesh.cxx)
target_link_libraries(sq-generate-mesh PRIVATE sq_mesh_generator sq_oracle VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
install(TARGETS sq-generate-mesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The core's benchmark: no VTK, so it runs where only the core's libraries are.
add_library(sq_paper_table STATIC PaperTable.cxx)
target_include_directories(sq_paper_table PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sq_paper_table PUBLIC sq_core)
add_executable(sq-core-bench sq-core-bench.cxx)
target_link_libraries(sq-core-bench PRIVATE sq_paper_table sq_mesh_generator sq_oracle)
install(TARGETS sq-core-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
