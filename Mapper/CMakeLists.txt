# The VTK module: vtkSegmentQueryVolumeMapper (public) and the conversion from VTK data into the
# core's types (vtkSegmentQueryConversion). The numerical work is in core/.
# vtkSegmentQueryConversion takes and returns the core's types (GLM): not wrapped, neither for
# Python nor for ParaView's client-server layer (VTK's wrapping parser would also spend minutes
# in GLM's headers).
vtk_module_add_module(SQ::SegmentQueryVolumeMapper
  CLASSES vtkSegmentQueryVolumeMapper
  NOWRAP_CLASSES vtkSegmentQueryConversion
  PRIVATE_CLASSES vtkSegmentQueryImageDisplay)
vtk_module_link(SQ::SegmentQueryVolumeMapper PUBLIC sq_core)
