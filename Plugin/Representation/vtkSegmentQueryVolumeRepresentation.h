// ParaView's "Segment Query Volume" representation: ParaView's unstructured-grid volume
// representation (color map, opacity editor, parallel redistribution and ordered compositing
// all as in its "Volume" representation) with vtkSegmentQueryVolumeMapper as the only mapper,
// and the mapper's options as properties (Plugin/SegmentQueryVolume.xml).
#ifndef vtkSegmentQueryVolumeRepresentation_h
#define vtkSegmentQueryVolumeRepresentation_h

#include "sqSegmentQueryRepresentationModule.h" // for the export macro
#include "vtkUnstructuredGridVolumeRepresentation.h"

class vtkSegmentQueryVolumeMapper;

class SQSEGMENTQUERYREPRESENTATION_EXPORT vtkSegmentQueryVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkSegmentQueryVolumeRepresentation* New();
  vtkTypeMacro(vtkSegmentQueryVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The mapper is always ours, whatever "SelectMapper" the shared Volume properties carry.
  void SetActiveVolumeMapper(const char* name) override;

  ///@{
  /// Forwarded to vtkSegmentQueryVolumeMapper (see its header for what each does).
  void SetTraversalMethod(int method);
  void SetBackend(int backend);
  void SetVulkanDevice(const char* device);
  void SetSampleDistance(double distance);
  void SetAutomaticSampleDistanceFactor(double factor);
  void SetSampling(int sampling);
  void SetIntegration(int integration);
  void SetEarlyRayTerminationOpacity(double opacity);
  void SetGenerateQueryCountImage(int on);
  void SetNumberOfThreads(int threads);
  ///@}

  /// The mapper (for scripts that want its statistics).
  vtkSegmentQueryVolumeMapper* GetSegmentQueryMapper();

protected:
  vtkSegmentQueryVolumeRepresentation();
  ~vtkSegmentQueryVolumeRepresentation() override;

private:
  vtkSegmentQueryVolumeRepresentation(const vtkSegmentQueryVolumeRepresentation&) = delete;
  void operator=(const vtkSegmentQueryVolumeRepresentation&) = delete;

  vtkSegmentQueryVolumeMapper* Mapper;
};

#endif
