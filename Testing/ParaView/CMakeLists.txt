# The ParaView plugin as users load it (Testing/ParaView/RenderWithPlugin.py): pvbatch, pvpython,
# two MPI ranks of pvbatch (ParaView's redistribution and ordered compositing for volumes), and
# a pvserver with a pvpython client over loopback; each image against one baseline.
if(SQ_PARAVIEW_SDK)
  # ParaView's Python from the private prefix (Scripts/paraview-sdk.sh): its pvpython finds its
  # own modules; the installed pvbatch and pvserver are told where they are.
  find_program(SQ_PVPYTHON pvpython PATHS "${SQ_PARAVIEW_SDK}/usr/bin" NO_DEFAULT_PATH REQUIRED)
  set(sq_pv_environment "PYTHONPATH=${SQ_PARAVIEW_SDK}/usr/lib/python3/dist-packages")
else()
  find_program(SQ_PVPYTHON pvpython REQUIRED)
  set(sq_pv_environment "")
endif()
foreach(sq_program_package "PVBATCH=pvbatch=paraview" "PVSERVER=pvserver=paraview"
                           "MPIEXEC=mpiexec=mpi-default-bin")
  string(REPLACE "=" ";" sq_triple "${sq_program_package}")
  list(GET sq_triple 0 sq_variable)
  list(GET sq_triple 1 sq_program)
  list(GET sq_triple 2 sq_package)
  find_program(SQ_${sq_variable} ${sq_program})
  if(NOT SQ_${sq_variable})
    message(FATAL_ERROR "The ParaView tests need ${sq_program}: install the Debian package "
      "${sq_package} (Scripts/paraview-plugin.sh installs it)")
  endif()
endforeach()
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
# --timeout: a rank that waits forever (a collective another rank never joins) ends the job
# with OpenMPI's report of each rank's state instead of ctest's five minutes; one run takes
# about 10 s here.
add_test(NAME paraview.mpi_2_ranks
  COMMAND ${SQ_MPIEXEC} --timeout 120 --report-state-on-timeout -n 2
    ${SQ_PVBATCH} ${sq_render_script} ${sq_plugin_file} ${sq_pv_mesh} Density
    ${sq_pv_out}/mpi.png ${sq_pv_compare} --expect-ranks 2)
add_test(NAME paraview.client_server
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/RunClientServer.sh ${SQ_PVSERVER} ${SQ_PVPYTHON}
    ${sq_render_script} ${sq_plugin_file} ${sq_pv_mesh} Density ${sq_pv_out}/client_server.png
    ${sq_pv_compare})

# Native cells and one geometry for a time series (Testing/ParaView/TimeSeriesWithPlugin.py):
# a hexahedral and a hexahedra-and-wedges series written by the test, in each way ParaView runs.
set(sq_series_script "${CMAKE_CURRENT_SOURCE_DIR}/TimeSeriesWithPlugin.py")
add_test(NAME paraview.series_hex.pvbatch
  COMMAND ${SQ_PVBATCH} ${sq_series_script} ${sq_plugin_file} hex ${sq_pv_out}/series_hex_pvbatch)
add_test(NAME paraview.series_mixed.pvbatch
  COMMAND ${SQ_PVBATCH} ${sq_series_script} ${sq_plugin_file} mixed ${sq_pv_out}/series_mixed_pvbatch)
add_test(NAME paraview.series_hex.pvpython
  COMMAND ${SQ_PVPYTHON} ${sq_series_script} ${sq_plugin_file} hex ${sq_pv_out}/series_hex_pvpython)
add_test(NAME paraview.series_mixed.mpi_2_ranks
  COMMAND ${SQ_MPIEXEC} --timeout 120 --report-state-on-timeout -n 2
    ${SQ_PVBATCH} ${sq_series_script} ${sq_plugin_file} mixed ${sq_pv_out}/series_mixed_mpi --expect-ranks 2)
add_test(NAME paraview.series_hex.client_server
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/RunClientServer.sh ${SQ_PVSERVER} ${SQ_PVPYTHON}
    ${sq_series_script} ${sq_plugin_file} hex ${sq_pv_out}/series_hex_client_server)

# The build's progress in ParaView's progress handler and an abort (BuildProgressWithPlugin.py).
set(sq_progress_script "${CMAKE_CURRENT_SOURCE_DIR}/BuildProgressWithPlugin.py")
add_test(NAME paraview.build_progress.pvbatch
  COMMAND ${SQ_PVBATCH} ${sq_progress_script} ${sq_plugin_file})
add_test(NAME paraview.build_progress.client_server
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/RunClientServer.sh ${SQ_PVSERVER} ${SQ_PVPYTHON}
    ${sq_progress_script} ${sq_plugin_file})

# ParaView's modes for multi-component arrays reach the mapper (MultiComponentWithPlugin.py).
add_test(NAME paraview.multi_component.pvbatch
  COMMAND ${SQ_PVBATCH} ${CMAKE_CURRENT_SOURCE_DIR}/MultiComponentWithPlugin.py ${sq_plugin_file} ${sq_pv_mesh}
    ${sq_pv_out}/multi_component)

# The CPU core's thread count follows VTK's setting under ParaView (ThreadsWithPlugin.py).
add_test(NAME paraview.threads.pvbatch
  COMMAND ${SQ_PVBATCH} ${CMAKE_CURRENT_SOURCE_DIR}/ThreadsWithPlugin.py ${sq_plugin_file})

set(sq_pv_tests paraview.threads.pvbatch paraview.multi_component.pvbatch paraview.build_progress.pvbatch paraview.build_progress.client_server paraview.pvbatch paraview.pvpython paraview.mpi_2_ranks paraview.client_server
  paraview.series_hex.pvbatch paraview.series_mixed.pvbatch paraview.series_hex.pvpython
  paraview.series_mixed.mpi_2_ranks paraview.series_hex.client_server)
set_tests_properties(${sq_pv_tests} PROPERTIES TIMEOUT 300 ENVIRONMENT "${sq_pv_environment}")
# OpenMPI refuses to start as root unless told; CI runs as root.
foreach(sq_mpi_test paraview.mpi_2_ranks paraview.series_mixed.mpi_2_ranks)
  set_property(TEST ${sq_mpi_test} APPEND PROPERTY ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()
