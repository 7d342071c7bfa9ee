# The VTK module: vtkSegmentQueryVolumeMapper (public) and the conversion from VTK data into the
# core's types (vtkSegmentQueryConversion). The numerical work is in core/.
set(classes
  vtkSegmentQueryVolumeMapper
  vtkSegmentQueryConversion)

vtk_module_add_module(SQ::SegmentQueryVolumeMapper
  CLASSES ${classes}
  PRIVATE_CLASSES vtkSegmentQueryImageDisplay)
vtk_module_link(SQ::SegmentQueryVolumeMapper PUBLIC sq_core)
