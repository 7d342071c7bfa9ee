// ParaView's "Segment Query Volume" representation: ParaView's unstructured-grid volume
// representation (color map, opacity editor, parallel redistribution and ordered compositing
// all as in its "Volume" representation) with vtkSegmentQueryVolumeMapper as the only mapper,
// and the mapper's options as properties (Plugin/SegmentQueryVolume.xml).
//
// Unlike ParaView's Volume representation it hands the mapper the grid's own cells: blocks
// are selected and merged and ghost cells removed as there, but nothing is tetrahedralized
// (the mapper renders hexahedra, wedges and pyramids natively and tessellates only the cells
// it does not take). The mapper builds its face structure when it first renders a grid (in
// MPI, after ParaView has redistributed the pieces): the build's progress is reported as this
// representation's, the algorithm ParaView's progress handler listens to, so the progress bar
// shows "Segment query: faces and BVH" during the render that builds.
#ifndef vtkSegmentQueryVolumeRepresentation_h
#define vtkSegmentQueryVolumeRepresentation_h

#include "sqSegmentQueryRepresentationModule.h" // for the export macro
#include "vtkNew.h"                             // for vtkNew
#include "vtkSmartPointer.h"                    // for vtkSmartPointer
#include "vtkUnstructuredGridVolumeRepresentation.h"

#include <string> // for the statistics

class vtkDataObject;
class vtkExtractBlockUsingDataAssembly;
class vtkSegmentQueryVolumeMapper;
class vtkUnstructuredGrid;

class SQSEGMENTQUERYREPRESENTATION_EXPORT vtkSegmentQueryVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkSegmentQueryVolumeRepresentation* New();
  vtkTypeMacro(vtkSegmentQueryVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The mapper is always ours, whatever "SelectMapper" the shared Volume properties carry.
  void SetActiveVolumeMapper(const char* name) override;

  int ProcessViewRequest(vtkInformationRequestKey* requestType, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  ///@{
  /// Which blocks of a composite dataset are rendered (as in the Volume representation).
  void SetActiveAssembly(const char* name);
  void AddBlockSelector(const char* selector);
  void RemoveAllBlockSelectors();
  ///@}

  ///@{
  /// Forwarded to vtkSegmentQueryVolumeMapper (see its header for what each does). Render
  /// settings: they change the next frame, never the data (no pipeline update).
  void SetTraversalMethod(int method);
  void SetBackend(int backend);
  void SetVulkanDevice(const char* device);
  void SetSampleDistance(double distance);
  void SetAutomaticSampleDistanceFactor(double factor);
  void SetSampling(int sampling);
  void SetIntegration(int integration);
  void SetUseJittering(int on);
  void SetEarlyRayTerminationOpacity(double opacity);
  void SetGenerateQueryCountImage(int on);
  void SetNumberOfThreads(int threads);
  ///@}

  /// The last frame's statistics as JSON (vtkSegmentQueryVolumeMapper::
  /// GetLastRenderStatisticsJSON, with "geometry_builds" and "input_cells"; zeros before the
  /// first frame): the information-only property SegmentQueryStatistics, which
  /// vtkSMSegmentQueryVolumeRepresentationProxy fetches from the render server's root (rank 0's
  /// figures in MPI; in client-server the server's, which renders).
  const char* GetSegmentQueryStatistics();

  /// The mapper (for scripts that want its statistics).
  vtkSegmentQueryVolumeMapper* GetSegmentQueryMapper();

protected:
  vtkSegmentQueryVolumeRepresentation();
  ~vtkSegmentQueryVolumeRepresentation() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void UpdateMapperParameters() override;

private:
  vtkSegmentQueryVolumeRepresentation(const vtkSegmentQueryVolumeRepresentation&) = delete;
  void operator=(const vtkSegmentQueryVolumeRepresentation&) = delete;

  /// The grid the mapper renders: one dataset (selected blocks merged), ghost cells removed.
  vtkSmartPointer<vtkUnstructuredGrid> PrepareGrid(vtkDataObject* input);
  /// The mapper's build progress reported as this representation's, and this
  /// representation's AbortExecute passed on to the build.
  void ForwardBuildProgress(vtkObject* mapper, unsigned long event, void* fraction);

  vtkSegmentQueryVolumeMapper* Mapper;
  vtkNew<vtkExtractBlockUsingDataAssembly> BlockExtractor;
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  std::string Statistics;
};

#endif
