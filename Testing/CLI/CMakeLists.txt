# sq-render as users run it: every bundled mesh renders with zero lost rays and zero NaN pixels;
# unreadable input ends with a message and exit code 2.
set(sq_cli_out "${CMAKE_CURRENT_BINARY_DIR}/output")
file(MAKE_DIRECTORY "${sq_cli_out}")
set(sq_cli_script "${CMAKE_CURRENT_SOURCE_DIR}/RunSqRender.cmake")

file(GLOB sq_bundled_meshes RELATIVE "${PROJECT_SOURCE_DIR}/Data"
  "${PROJECT_SOURCE_DIR}/Data/*.vtu" "${PROJECT_SOURCE_DIR}/Data/*.vtk"
  "${PROJECT_SOURCE_DIR}/Data/*.ex2" "${PROJECT_SOURCE_DIR}/Data/*.exo")
set(sq_cli_backends embree)
if(SQ_ENABLE_VULKAN)
  list(APPEND sq_cli_backends vulkan)
endif()
foreach(backend IN LISTS sq_cli_backends)
  foreach(method hybrid segment point)
    file(MAKE_DIRECTORY "${sq_cli_out}/${backend}_${method}")
    foreach(mesh IN LISTS sq_bundled_meshes)
      add_test(NAME cli.render.${backend}.${method}.${mesh}
        COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
          -D INPUT=${PROJECT_SOURCE_DIR}/Data/${mesh} -D OUTPUT_DIR=${sq_cli_out}/${backend}_${method}
          -D EXPECT_EXIT=0 -D EXPECT_BACKEND=${backend}
          "-D EXTRA_ARGS=--method ${method} --backend ${backend}" -P ${sq_cli_script})
    endforeach()
  endforeach()
endforeach()

if(SQ_ENABLE_VULKAN)
  # No Vulkan driver at all (the loader is pointed at a driver file that does not exist):
  # --backend vulkan is an error that says so, --backend auto falls back to Embree.
  add_test(NAME cli.vulkan.no_driver_is_an_error
    COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
      -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out} -D EXPECT_EXIT=2
      "-D EXTRA_ARGS=--backend vulkan" -D EXPECT_MESSAGE=Vulkan -P ${sq_cli_script})
  add_test(NAME cli.vulkan.no_driver_auto_falls_back
    COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
      -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out} -D EXPECT_EXIT=0
      -D EXPECT_BACKEND=embree "-D EXTRA_ARGS=--backend auto" -P ${sq_cli_script})
  set_tests_properties(cli.vulkan.no_driver_is_an_error cli.vulkan.no_driver_auto_falls_back
    PROPERTIES ENVIRONMENT "VK_DRIVER_FILES=${CMAKE_CURRENT_BINARY_DIR}/no_such_icd.json;VK_ICD_FILENAMES=${CMAKE_CURRENT_BINARY_DIR}/no_such_icd.json")
endif()

# sq_add_render_test(NAME INPUT EXIT [MESSAGE text] [ARGS "more arguments"] [TRUNCATE bytes]
#   [BACKEND name] [STAT key=value] [OUTPUT_DIR dir]): RunSqRender.cmake with these.
function(sq_add_render_test name input exit)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "MESSAGE;ARGS;TRUNCATE;BACKEND;STAT;OUTPUT_DIR" "")
  if(NOT DEFINED arg_OUTPUT_DIR)
    set(arg_OUTPUT_DIR ${sq_cli_out})
  endif()
  file(MAKE_DIRECTORY "${arg_OUTPUT_DIR}")
  set(defines -D SQ_RENDER=$<TARGET_FILE:sq-render> -D INPUT=${input} -D OUTPUT_DIR=${arg_OUTPUT_DIR}
    -D EXPECT_EXIT=${exit})
  if(DEFINED arg_MESSAGE)
    list(APPEND defines -D EXPECT_MESSAGE=${arg_MESSAGE})
  endif()
  if(DEFINED arg_ARGS)
    list(APPEND defines "-D EXTRA_ARGS=${arg_ARGS}")
  endif()
  if(DEFINED arg_TRUNCATE)
    list(APPEND defines -D TRUNCATE_TO=${arg_TRUNCATE})
  endif()
  if(DEFINED arg_BACKEND)
    list(APPEND defines -D EXPECT_BACKEND=${arg_BACKEND})
  endif()
  if(DEFINED arg_STAT)
    list(APPEND defines -D EXPECT_STAT=${arg_STAT})
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defines} -P ${sq_cli_script})
endfunction()

set(sq_tet_mesh ${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk)
sq_add_render_test(cli.error.missing_file ${sq_cli_out}/no_such_mesh.vtu 2 MESSAGE no_such_mesh.vtu)
foreach(mesh bluntfin_tet.vtu hexa.vtk)
  sq_add_render_test(cli.error.truncated_${mesh} ${PROJECT_SOURCE_DIR}/Data/${mesh} 2
    TRUNCATE 3000 MESSAGE truncated_${mesh})
endforeach()
sq_add_render_test(cli.error.unknown_array ${PROJECT_SOURCE_DIR}/Data/hexa.vtk 2
  ARGS "--array NoSuchArray" MESSAGE NoSuchArray)
# Bad command lines: exit code 1 and a message naming the problem.
sq_add_render_test(cli.error.zero_opacity ${sq_tet_mesh} 1 ARGS "--opacity 0" MESSAGE transparent)
sq_add_render_test(cli.error.huge_image ${sq_tet_mesh} 1 ARGS "--size 100000x100000" MESSAGE 16384)
sq_add_render_test(cli.error.empty_image ${sq_tet_mesh} 1 ARGS "--size 0x64" MESSAGE --size)
sq_add_render_test(cli.error.exact_with_point_query ${sq_tet_mesh} 1
  ARGS "--integration exact --method point" MESSAGE "needs --method segment")
sq_add_render_test(cli.error.min_step_with_step ${sq_tet_mesh} 1
  ARGS "--min-step 0.25 --step 0.1" MESSAGE "exclude each other")
sq_add_render_test(cli.error.unknown_integration ${sq_tet_mesh} 1
  ARGS "--integration analytic" MESSAGE "sampled or exact")
# Adaptive sampling and exact integration from the command line, both backends: zero lost rays
# and NaN pixels, the stats name the mode.
foreach(backend IN LISTS sq_cli_backends)
  sq_add_render_test(cli.render.${backend}.adaptive.bluntfin_tet.vtu ${PROJECT_SOURCE_DIR}/Data/bluntfin_tet.vtu 0
    ARGS "--min-step 0.25 --backend ${backend}" BACKEND ${backend} STAT sampling=adaptive
    OUTPUT_DIR ${sq_cli_out}/${backend}_adaptive)
  sq_add_render_test(cli.render.${backend}.exact.can.vtu ${PROJECT_SOURCE_DIR}/Data/can.vtu 0
    ARGS "--integration exact --backend ${backend}" BACKEND ${backend} STAT integration=exact
    OUTPUT_DIR ${sq_cli_out}/${backend}_exact)
endforeach()

# sq-bench accuracy end to end on a small mesh (RunSqBench.cmake says what is checked).
add_test(NAME cli.bench.accuracy
  COMMAND ${CMAKE_COMMAND} -D SQ_BENCH=$<TARGET_FILE:sq-bench>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out}/bench
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunSqBench.cmake)
add_test(NAME cli.bench.effects
  COMMAND ${CMAKE_COMMAND} -D SQ_BENCH=$<TARGET_FILE:sq-bench>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/Tetrahedron.vtu -D OUTPUT_DIR=${sq_cli_out}/bench_effects
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunSqBenchEffects.cmake)
add_test(NAME cli.bench.paper_table
  COMMAND ${CMAKE_COMMAND} -D SQ_BENCH=$<TARGET_FILE:sq-bench>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out}/bench_paper_table
    "-D BACKENDS=${sq_cli_backends}" -P ${CMAKE_CURRENT_SOURCE_DIR}/RunSqBenchPaperTable.cmake)

# sq-core-bench --scale: the build's memory per cell within its documented budget
# (RunSqCoreBenchScale.cmake says what is checked).
add_test(NAME cli.core_bench.scale
  COMMAND ${CMAKE_COMMAND} -D SQ_CORE_BENCH=$<TARGET_FILE:sq-core-bench>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunSqCoreBenchScale.cmake)

# sq-core-bench names a bad --image value (exit 1 with the value quoted).
add_test(NAME cli.core_bench.bad_image_format
  COMMAND $<TARGET_FILE:sq-core-bench> generate:tet:1000 --image rgb16)
set_tests_properties(cli.core_bench.bad_image_format PROPERTIES
  PASS_REGULAR_EXPRESSION "--image takes unorm8 or float, got 'rgb16'")
