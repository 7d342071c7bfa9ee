# The ParaView plugin (paraview.plugin here; built with -DSQ_BUILD_PARAVIEW_PLUGIN=ON against
# ParaView's own VTK): the mapper's VTK module built a second time, the representation module
# and the server-manager XML that adds "Segment Query Volume" to unstructured grids.
paraview_add_plugin(SegmentQueryVolume
  VERSION "${PROJECT_VERSION}"
  MODULES SQ::SegmentQueryVolumeMapper SQ::SegmentQueryRepresentation
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Mapper/vtk.module" "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML SegmentQueryVolume.xml
  # The properties panel is made from the XML; no compiled Qt help (it would need Qt5 Help).
  XML_DOCUMENTATION OFF)
