# The VTK module: vtkSegmentQueryVolumeMapper (public) and the conversion from VTK data into the
# core's types (vtkSegmentQueryConversion). The numerical work is in core/.
# vtkSegmentQueryConversion takes and returns the core's types (GLM): not for wrapping (the
# plugin build wraps the module for ParaView's client-server layer; the VTK build wraps nothing).
if(SQ_BUILD_PARAVIEW_PLUGIN)
  set(sq_class_kinds CLASSES vtkSegmentQueryVolumeMapper NOWRAP_CLASSES vtkSegmentQueryConversion)
else()
  set(sq_class_kinds CLASSES vtkSegmentQueryVolumeMapper vtkSegmentQueryConversion)
endif()
vtk_module_add_module(SQ::SegmentQueryVolumeMapper
  ${sq_class_kinds}
  PRIVATE_CLASSES vtkSegmentQueryImageDisplay)
vtk_module_link(SQ::SegmentQueryVolumeMapper PUBLIC sq_core)
