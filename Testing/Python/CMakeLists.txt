# The Python wrapping as VTK users use it: Debian's python3-vtk9 and our package `segmentquery`
# from the build tree; the example script compares our mapper with VTK's ray cast mapper.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME python.compare_with_vtk
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_with_vtk.py
    ${PROJECT_SOURCE_DIR}/Data/bluntfin_tet.vtu Density)
set_tests_properties(python.compare_with_vtk PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
