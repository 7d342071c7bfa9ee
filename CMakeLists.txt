cmake_minimum_required(VERSION 3.16)
project(SegmentQueryVolumeMapper VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Ray-guided segment query volume mapper for unstructured grids (VTK, ParaView)")

option(SQ_ENABLE_EMBREE "Build the Embree (CPU) core" ON)
option(SQ_ENABLE_VULKAN "Build the Vulkan ray-query core (needs libvulkan-dev, glslang-tools and spirv-tools)" ON)
option(SQ_BUILD_PARAVIEW_PLUGIN "Build the ParaView plugin" OFF)
option(SQ_BUILD_TESTING "Build the tests" ON)
option(SQ_BUILD_VTK_MODULE "Build the VTK module, sq-render and the VTK-level tests (OFF: the VTK-free core, its tests and sq-core-bench only)" ON)
# A diagnostic build for a driver whose queries lose rays: each Vulkan frame prints its first
# lost rays on stderr with their queries traced again (Traversal.glsl, recordLostRay); a lost
# ray's pixel holds that record instead of its colour, so image comparisons fail where rays are lost.
option(SQ_OPTIMIZE_SPIRV "Vulkan: run spirv-opt -O on the shaders (OFF: glslang's SPIR-V as compiled, to tell a driver's fault from the optimizer's)" ON)
option(SQ_PHASE_CLOCKS "Vulkan: time each pixel's queries against its whole traversal with shader clocks (diagnostic build; needs VK_KHR_shader_clock)" OFF)
option(SQ_LOST_RAY_REPORT "Vulkan: report each frame's first lost rays on stderr (diagnostic build)" OFF)
option(SQ_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(SQ_BUILD_PYTHON "Wrap the VTK module for Python (Debian's python3-vtk9)" ON)
set(SQ_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (a separate build tree)")

if(NOT SQ_ENABLE_EMBREE)
  message(FATAL_ERROR "SQ_ENABLE_EMBREE=OFF: the Embree core is the only core so far; enable it.")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Link-time optimization of Release builds with GCC: the traversal's hot loop (EmbreeBackend.cxx)
# then takes the cell sampler's value and most of its setup inline, which GCC's inliner left
# as calls within the one translation unit (post.vtk's hybrid frame, Bench/RESULTS.md, "The
# core linked whole"). Sanitizer and fuzzing builds (RelWithDebInfo) are left as they are.
option(SQ_LINK_TIME_OPTIMIZATION "Link-time optimization of Release builds (GCC)" ON)
if(SQ_LINK_TIME_OPTIMIZATION AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT sq_ipo_supported OUTPUT sq_ipo_output LANGUAGES C CXX)
  if(sq_ipo_supported)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
  else()
    message(STATUS "Link-time optimization not supported here: ${sq_ipo_output}")
  endif()
endif()

if(SQ_SANITIZE)
  # -fno-sanitize-recover: undefined behaviour fails the test instead of printing and going on.
  add_compile_options(-fsanitize=${SQ_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SQ_SANITIZE})
endif()
if(SQ_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SQ_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Coverage instrumentation for everything; the fuzz targets link libFuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

# Debian's VTK and ParaView Python modules are built for Debian's own interpreter; a python3 from
# pyenv or a virtual environment earlier on the PATH cannot import them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(embree 3.13 REQUIRED)
# TBB: the thread pool of the core's parallel loops, the one Embree itself runs on (Mapper/core/Parallel.h).
find_package(TBB REQUIRED)
if(SQ_ENABLE_VULKAN)
  find_package(Vulkan REQUIRED)
  find_program(SQ_GLSLANG_VALIDATOR glslangValidator REQUIRED)
  find_program(SQ_SPIRV_OPT spirv-opt REQUIRED) # spirv-tools: the shaders' SPIR-V optimized
endif()
if(SQ_BUILD_PARAVIEW_PLUGIN)
  # The ParaView plugin: a build of its own (ParaView brings its own VTK). The VTK-free core,
  # then the plugin with the mapper's module built against ParaView's VTK, then its tests.
  # SQ_PARAVIEW_SDK: the private prefix of Scripts/paraview-sdk.sh (paraview-dev and
  # python3-paraview unpacked beside Debian's VTK 9.1); empty: ParaView as installed.
  set(SQ_PARAVIEW_SDK "" CACHE PATH "Private ParaView prefix made by Scripts/paraview-sdk.sh")
  if(SQ_PARAVIEW_SDK AND NOT ParaView_DIR)
    set(ParaView_DIR "${SQ_PARAVIEW_SDK}/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11")
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development) # ParaView's VTK::Python needs it
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingViews)
  set(BUILD_SHARED_LIBS ON)
  add_subdirectory(Mapper/core)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS sq_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS ${sq_plugins}
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-5.11/plugins")
  if(SQ_BUILD_TESTING)
    enable_testing()
    add_subdirectory(Testing/ParaView)
  endif()
  return()
endif()
if(SQ_BUILD_VTK_MODULE)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel CommonSystem FiltersCore FiltersGeneral FiltersExtraction
    FiltersSources ImagingSources
    IOLegacy IOXML IOExodus IOImage RenderingCore RenderingVolume RenderingVolumeOpenGL2
    RenderingOpenGL2 InteractionStyle TestingRendering ChartsCore ViewsContext2D RenderingContextOpenGL2)
endif()

# The VTK-free core, then what judges it (the reference renderers and the core-mesh file, not
# shipped), then the VTK module around the core.
add_subdirectory(Mapper/core)
add_subdirectory(Testing/Oracle)

if(NOT SQ_BUILD_VTK_MODULE)
  # The core alone: its tests, the hard cases, the fuzz targets and sq-core-bench.
  add_executable(sq-core-bench Apps/sq-core-bench.cxx Apps/PaperTable.cxx Apps/MeshGenerator.cxx)
  target_include_directories(sq-core-bench PRIVATE Apps)
  target_link_libraries(sq-core-bench PRIVATE sq_oracle)
  if(SQ_BUILD_TESTING)
    enable_testing()
    add_subdirectory(Testing)
  endif()
  return()
endif()

set(BUILD_SHARED_LIBS ON)
vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Mapper/vtk.module"
  REQUEST_MODULES SQ::SegmentQueryVolumeMapper
  PROVIDES_MODULES sq_modules
  ENABLE_TESTS OFF)
# Debian's VTK 9.1 refuses absolute destinations here: name them relative
# (Documentation/ARCHITECTURE.md, "Facts found by building against Debian 12's packages").
vtk_module_build(
  MODULES ${sq_modules}
  ENABLE_WRAPPING ${SQ_BUILD_PYTHON}
  INSTALL_EXPORT SegmentQueryVolumeMapper
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/SegmentQueryVolumeMapper"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/SegmentQueryVolumeMapper"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  VERSION "${PROJECT_VERSION}"
  SOVERSION "0")

if(SQ_BUILD_PYTHON)
  # `from segmentquery import vtkSegmentQueryVolumeMapper` with Debian's python3-vtk9: the package
  # lands in build/lib/python3/dist-packages (installed to the same place under the prefix).
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  set(sq_python_destination "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
  vtk_module_wrap_python(
    MODULES ${sq_modules}
    TARGET SQ::SegmentQueryPython
    PYTHON_PACKAGE segmentquery
    MODULE_DESTINATION "${sq_python_destination}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    INSTALL_EXPORT SegmentQueryVolumeMapper
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/SegmentQueryVolumeMapper"
    BUILD_STATIC OFF)
  # The package's __init__: the wrapped classes at the top level, VTK's Python loaded first.
  file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/${sq_python_destination}/segmentquery/__init__.py"
    CONTENT "import vtkmodules.vtkRenderingVolume  # noqa: F401 (the mapper's base classes)\nfrom .sqSegmentQueryVolumeMapper import *  # noqa: F401,F403\n")
  install(FILES "${CMAKE_BINARY_DIR}/${sq_python_destination}/segmentquery/__init__.py"
    DESTINATION "${sq_python_destination}/segmentquery")
endif()

add_subdirectory(Apps)

if(SQ_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif()

# An exported package: find_package(SegmentQueryVolumeMapper) gives SQ::SegmentQueryVolumeMapper.
include(CMakePackageConfigHelpers)
set(sq_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/SegmentQueryVolumeMapper")
configure_package_config_file(
  "${CMAKE_CURRENT_SOURCE_DIR}/CMake/SegmentQueryVolumeMapperConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/SegmentQueryVolumeMapperConfig.cmake"
  INSTALL_DESTINATION "${sq_cmake_dir}")
write_basic_package_version_file(
  "${CMAKE_CURRENT_BINARY_DIR}/SegmentQueryVolumeMapperConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/SegmentQueryVolumeMapperConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/SegmentQueryVolumeMapperConfigVersion.cmake"
  DESTINATION "${sq_cmake_dir}")
install(EXPORT SegmentQueryVolumeMapper NAMESPACE SQ::
  FILE SegmentQueryVolumeMapperTargets.cmake DESTINATION "${sq_cmake_dir}")
