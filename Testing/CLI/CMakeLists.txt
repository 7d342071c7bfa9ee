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
  foreach(method segment point)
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

add_test(NAME cli.error.missing_file
  COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
    -D INPUT=${sq_cli_out}/no_such_mesh.vtu -D OUTPUT_DIR=${sq_cli_out} -D EXPECT_EXIT=2
    -D EXPECT_MESSAGE=no_such_mesh.vtu -P ${sq_cli_script})
foreach(mesh bluntfin_tet.vtu hexa.vtk)
  add_test(NAME cli.error.truncated_${mesh}
    COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
      -D INPUT=${PROJECT_SOURCE_DIR}/Data/${mesh} -D OUTPUT_DIR=${sq_cli_out} -D TRUNCATE_TO=3000
      -D EXPECT_EXIT=2 -D EXPECT_MESSAGE=truncated_${mesh} -P ${sq_cli_script})
endforeach()
add_test(NAME cli.error.unknown_array
  COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/hexa.vtk -D OUTPUT_DIR=${sq_cli_out} -D EXPECT_EXIT=2
    "-D EXTRA_ARGS=--array NoSuchArray" -D EXPECT_MESSAGE=NoSuchArray -P ${sq_cli_script})
# Bad command lines: exit code 1 and a message naming the problem.
add_test(NAME cli.error.zero_opacity
  COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out} -D EXPECT_EXIT=1
    "-D EXTRA_ARGS=--opacity 0" -D EXPECT_MESSAGE=transparent -P ${sq_cli_script})
add_test(NAME cli.error.huge_image
  COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out} -D EXPECT_EXIT=1
    "-D EXTRA_ARGS=--size 100000x100000" -D EXPECT_MESSAGE=16384 -P ${sq_cli_script})
add_test(NAME cli.error.empty_image
  COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out} -D EXPECT_EXIT=1
    "-D EXTRA_ARGS=--size 0x64" -D EXPECT_MESSAGE=--size -P ${sq_cli_script})

# sq-bench accuracy end to end on a small mesh (RunSqBench.cmake says what is checked).
add_test(NAME cli.bench.accuracy
  COMMAND ${CMAKE_COMMAND} -D SQ_BENCH=$<TARGET_FILE:sq-bench>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/tetraMesh.vtk -D OUTPUT_DIR=${sq_cli_out}/bench
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunSqBench.cmake)
add_test(NAME cli.bench.effects
  COMMAND ${CMAKE_COMMAND} -D SQ_BENCH=$<TARGET_FILE:sq-bench>
    -D INPUT=${PROJECT_SOURCE_DIR}/Data/Tetrahedron.vtu -D OUTPUT_DIR=${sq_cli_out}/bench_effects
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunSqBenchEffects.cmake)
