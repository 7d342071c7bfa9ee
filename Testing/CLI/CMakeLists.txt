# sq-render as users run it: every bundled mesh renders with zero lost rays and zero NaN pixels;
# unreadable input ends with a message and exit code 2.
set(sq_cli_out "${CMAKE_CURRENT_BINARY_DIR}/output")
file(MAKE_DIRECTORY "${sq_cli_out}")
set(sq_cli_script "${CMAKE_CURRENT_SOURCE_DIR}/RunSqRender.cmake")

file(GLOB sq_bundled_meshes RELATIVE "${PROJECT_SOURCE_DIR}/Data"
  "${PROJECT_SOURCE_DIR}/Data/*.vtu" "${PROJECT_SOURCE_DIR}/Data/*.vtk"
  "${PROJECT_SOURCE_DIR}/Data/*.ex2" "${PROJECT_SOURCE_DIR}/Data/*.exo")
foreach(mesh IN LISTS sq_bundled_meshes)
  foreach(method segment point)
    add_test(NAME cli.render.${method}.${mesh}
      COMMAND ${CMAKE_COMMAND} -D SQ_RENDER=$<TARGET_FILE:sq-render>
        -D INPUT=${PROJECT_SOURCE_DIR}/Data/${mesh} -D OUTPUT_DIR=${sq_cli_out}/${method}
        -D EXPECT_EXIT=0 "-D EXTRA_ARGS=--method ${method}" -P ${sq_cli_script})
  endforeach()
endforeach()
file(MAKE_DIRECTORY "${sq_cli_out}/segment" "${sq_cli_out}/point")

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
