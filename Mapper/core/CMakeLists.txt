# sq_core: the VTK-free numerical core (plain C++17 + GLM): mesh, faces, cells, transfer
# function, camera, traversal and the backends. The VTK module and the tools link it.
add_library(sq_core STATIC
  Backend.cxx
  Camera.cxx
  CellGeometry.cxx
  DeviceMesh.cxx
  FaceSet.cxx
  HullFaces.cxx
  Macrocells.cxx
  Mesh.cxx
  MeshGeometry.cxx
  PreIntegration.cxx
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
target_link_libraries(sq_core PUBLIC glm::glm embree TBB::tbb Threads::Threads)
# The headers shared with the shaders (Shaders/Sq*.h: the boundary's structs, the math and the
# traversal written once, and their language bridge SqLanguage.h): public, since the core's
# headers include them (RayTraversal.h, MeshGeometry.h); installed beside the core's headers.
file(GLOB sq_shared_headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/Shaders/Sq*.h")
target_include_directories(sq_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/Shaders>)

if(SQ_ENABLE_VULKAN)
  # The shaders of Shaders/ compiled to SPIR-V, optimized, and embedded as uint32_t arrays
  # (CMake/EmbedSpirv.cmake writes a C header), so the library needs no shader files at run time.
  # spirv-opt -O inlines, replaces the traversal's structs (SegmentState, RayOutcome, CellExit)
  # by their members and forwards their stores before the driver sees the code. NVIDIA's
  # ray-tracing pipeline compiler left that undone: with the traversal in shared headers (state
  # in structs passed inout instead of globals) its hybrid walk ran at 0.29x the speed of the
  # globals' version, and 1.37x with -O (NVIDIA H200, generated 10M tetrahedra, 1024x1024,
  # step 0.5: 12.0, 3.4 and 16.5 fps; inlining alone: 3.3; Bench/VULKAN_GPU.md).
  set(sq_shader_dir "${PROJECT_SOURCE_DIR}/Shaders")
  set(sq_shader_out "${CMAKE_CURRENT_BINARY_DIR}/shaders")
  file(MAKE_DIRECTORY "${sq_shader_out}")
  file(GLOB sq_shader_includes CONFIGURE_DEPENDS "${sq_shader_dir}/*.glsl" "${sq_shader_dir}/*.h")
  set(sq_shader_headers)
  set(sq_shader_defines)
  if(SQ_LOST_RAY_REPORT)
    list(APPEND sq_shader_defines -DSQ_LOST_RAY_REPORT=1)
    target_compile_definitions(sq_core PRIVATE SQ_LOST_RAY_REPORT=1)
  endif()
  if(SQ_PHASE_CLOCKS)
    list(APPEND sq_shader_defines -DSQ_PHASE_CLOCKS=1)
    target_compile_definitions(sq_core PRIVATE SQ_PHASE_CLOCKS=1)
  endif()
  if(SQ_OPTIMIZE_SPIRV)
    set(sq_spirv_optimize "${SQ_SPIRV_OPT}" -O --target-env=vulkan1.2)
  else()
    set(sq_spirv_optimize "${SQ_SPIRV_OPT}" --target-env=vulkan1.2) # no passes: a validated copy
  endif()
  foreach(shader TraverseRayQuery.comp TraversePipeline.rgen TraversePipeline.rahit
      TraversePipeline.rchit TraversePipeline.rmiss TraverseSplitWalk.comp TraverseSplitQuery.rgen TraverseSplitFinish.rgen
      FinishFrame.comp)
    string(REPLACE "." "_" symbol "${shader}")
    set(header "${sq_shader_out}/${shader}.h")
    set(compiled "${sq_shader_out}/${shader}.spv")
    set(optimized "${sq_shader_out}/${shader}.opt.spv")
    add_custom_command(OUTPUT "${header}"
      COMMAND "${SQ_GLSLANG_VALIDATOR}" -V --target-env vulkan1.2 -I${sq_shader_dir} ${sq_shader_defines}
        -o "${compiled}" "${sq_shader_dir}/${shader}"
      COMMAND ${sq_spirv_optimize} "${compiled}" -o "${optimized}"
      COMMAND "${CMAKE_COMMAND}" -DINPUT=${optimized} -DOUTPUT=${header} -DSYMBOL=${symbol}
        -P "${PROJECT_SOURCE_DIR}/CMake/EmbedSpirv.cmake"
      DEPENDS "${sq_shader_dir}/${shader}" ${sq_shader_includes} "${PROJECT_SOURCE_DIR}/CMake/EmbedSpirv.cmake"
      COMMENT "Compiling ${shader} to SPIR-V (optimized)"
      VERBATIM)
    list(APPEND sq_shader_headers "${header}")
  endforeach()
  set(sq_vulkan_sources VulkanBackend.cxx vulkan/VulkanContext.cxx vulkan/VulkanPipelines.cxx
    vulkan/VulkanScene.cxx vulkan/VulkanFrame.cxx)
  target_sources(sq_core PRIVATE ${sq_vulkan_sources} ${sq_shader_headers})
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # The Vulkan idiom `VkXxxCreateInfo info{ VK_STRUCTURE_TYPE_XXX }` names the sType and lets
    # the language zero the other members; -Wextra would warn about each of them.
    set_source_files_properties(${sq_vulkan_sources} PROPERTIES COMPILE_OPTIONS -Wno-missing-field-initializers)
  endif()
  target_include_directories(sq_core PRIVATE "${sq_shader_out}" "${sq_shader_dir}" "${CMAKE_CURRENT_SOURCE_DIR}/vulkan")
  target_compile_definitions(sq_core PUBLIC SQ_HAVE_VULKAN)
  target_link_libraries(sq_core PUBLIC Vulkan::Vulkan)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(sq_core PRIVATE -Wall -Wextra)
endif()

# Installed with the VTK module, so that C++ users can read RenderStats and drive the core.
install(TARGETS sq_core EXPORT SegmentQueryVolumeMapper ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB sq_core_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${sq_core_headers} ${sq_shared_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/SegmentQueryVolumeMapper/core)
file(GLOB sq_traversal_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/traversal/*.h)
install(FILES ${sq_traversal_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/SegmentQueryVolumeMapper/core/traversal)
