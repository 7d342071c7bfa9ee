# The ParaView plugin as users load it (Testing/ParaView/RenderWithPlugin.py): pvbatch, pvpython,
# two MPI ranks of pvbatch (ParaView's redistribution and ordered compositing for volumes), and
# a pvserver with a pvpython client over loopback; each image against one baseline.
find_program(SQ_PVBATCH pvbatch REQUIRED)
find_program(SQ_PVPYTHON pvpython REQUIRED)
find_program(SQ_PVSERVER pvserver REQUIRED)
find_program(SQ_MPIEXEC mpiexec REQUIRED)
set(sq_plugin_file "$<TARGET_FILE:SegmentQueryVolume>")
set(sq_render_script "${CMAKE_CURRENT_SOURCE_DIR}/RenderWithPlugin.py")
set(sq_pv_out "${CMAKE_CURRENT_BINARY_DIR}/output")
file(MAKE_DIRECTORY "${sq_pv_out}")
set(sq_pv_mesh "${PROJECT_SOURCE_DIR}/Data/bluntfin_tet.vtu")
# The baseline is pvbatch's own image, checked by eye. Tolerance 2 (8-bit units, mean): two
# ranks composite two partial images of the volume, which rounds each pixel a second time
# (measured: mean 0.12, 0.13% of pixels beyond 4 against one process).
set(sq_pv_compare --baseline "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/ParaViewSegmentQueryVolume.png" --tolerance 2)

add_test(NAME paraview.pvbatch
  COMMAND ${SQ_PVBATCH} ${sq_render_script} ${sq_plugin_file} ${sq_pv_mesh} Density
    ${sq_pv_out}/pvbatch.png ${sq_pv_compare})
add_test(NAME paraview.pvpython
  COMMAND ${SQ_PVPYTHON} ${sq_render_script} ${sq_plugin_file} ${sq_pv_mesh} Density
    ${sq_pv_out}/pvpython.png ${sq_pv_compare})
add_test(NAME paraview.mpi_2_ranks
  COMMAND ${SQ_MPIEXEC} -n 2 ${SQ_PVBATCH} ${sq_render_script} ${sq_plugin_file} ${sq_pv_mesh} Density
    ${sq_pv_out}/mpi.png ${sq_pv_compare} --expect-ranks 2)
# OpenMPI refuses to start as root unless told; CI runs as root.
set_tests_properties(paraview.mpi_2_ranks PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
add_test(NAME paraview.client_server
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/RunClientServer.sh ${SQ_PVSERVER} ${SQ_PVPYTHON}
    ${sq_render_script} ${sq_plugin_file} ${sq_pv_mesh} Density ${sq_pv_out}/client_server.png
    ${sq_pv_compare})
set_tests_properties(paraview.pvbatch paraview.pvpython paraview.mpi_2_ranks paraview.client_server
  PROPERTIES TIMEOUT 300)
