# The Python wrapping as VTK users use it: Debian's python3-vtk9 and our package `segmentquery`
# from the build tree; the example script compares our mapper with VTK's ray cast mapper.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# What the test imports besides our package, checked here so that a missing one is named.
foreach(sq_module_package "vtkmodules=python3-vtk9" "numpy=python3-numpy")
  string(REPLACE "=" ";" sq_pair "${sq_module_package}")
  list(GET sq_pair 0 sq_module)
  list(GET sq_pair 1 sq_package)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${sq_module}"
    RESULT_VARIABLE sq_import_failed OUTPUT_QUIET ERROR_QUIET)
  if(sq_import_failed)
    message(FATAL_ERROR "${Python3_EXECUTABLE} cannot import ${sq_module}: install the Debian "
      "package ${sq_package} (Scripts/install-dependencies.sh installs it), or configure with "
      "-DSQ_BUILD_PYTHON=OFF")
  endif()
endforeach()
add_test(NAME python.compare_with_vtk
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_with_vtk.py
    ${PROJECT_SOURCE_DIR}/Data/bluntfin_tet.vtu Density)
set_tests_properties(python.compare_with_vtk PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
