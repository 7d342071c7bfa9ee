# The README's C++ example as a user builds it: its own project, find_package(VTK) and
# find_package(SegmentQueryVolumeMapper) from an installed copy of this project. Built and run
# by the test consumer.find_package (Testing/Consumer/BuildAndRun.cmake).
cmake_minimum_required(VERSION 3.16)
project(SegmentQueryConsumer LANGUAGES C CXX)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore IOXML RenderingCore RenderingOpenGL2
  RenderingVolume RenderingVolumeOpenGL2)
find_package(SegmentQueryVolumeMapper REQUIRED)
add_executable(myapp myapp.cxx)
target_link_libraries(myapp PRIVATE SQ::SegmentQueryVolumeMapper VTK::IOXML VTK::RenderingCore
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
vtk_module_autoinit(TARGETS myapp MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
