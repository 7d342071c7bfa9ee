/**
 * @class vtkSegmentQueryVolumeMapper
 * @brief Volume mapper for unstructured grids with ray-guided segment query.
 *
 * Renders tetrahedral and mixed-cell grids (tetrahedra, hexahedra, voxels, wedges, pyramids;
 * other 3D cells are tessellated into tetrahedra with vtkDataSetTriangleFilter) by ray casting.
 * The grid's unique faces go into a ray-tracing acceleration structure. With segment query
 * (Rajendiran, Sarton, Dischler, "Volume visualization with ray-guided segment query"), a short
 * ray traced from a sample along the view direction finds the closest face, which names the
 * cell holding the sample and the distance at which the ray leaves it: every sample in that
 * cell is taken with one query. Point query (Wald et al. 2019), one query per sample, is
 * available as the baseline.
 *
 * It reads the vtkVolumeProperty's color and scalar-opacity transfer functions and its
 * ScalarOpacityUnitDistance (opacity / unit distance is the attenuation per unit length, as in
 * vtkUnstructuredGridVolumeRayCastMapper), point or cell scalars chosen as for any
 * vtkAbstractVolumeMapper (ScalarMode, SelectScalarArray), opaque geometry in the scene
 * through the depth buffer, the clipping planes (AddClippingPlane, up to 6) and, with the
 * property's Shade, the renderer's lights (up to 8). Property settings it does not honour
 * (gradient opacity, nearest interpolation, a 2D transfer function) are named in a warning.
 * The face structure is rebuilt only when the content of the grid's points or cells changes (a
 * fingerprint of the arrays, not their identity or MTime); new scalars or transfer functions
 * alone do not rebuild it. A build reports ProgressEvent from 0 to 1 (progress text "Segment
 * query: faces and BVH") and stops when AbortExecute is set from an observer: the frame then
 * draws nothing, GetLastErrorMessage says so, and the next render builds again.
 *
 * @sa vtkUnstructuredGridVolumeRayCastMapper vtkUnstructuredGridVolumeZSweepMapper
 * vtkProjectedTetrahedraMapper
 */
#ifndef vtkSegmentQueryVolumeMapper_h
#define vtkSegmentQueryVolumeMapper_h

#include "sqSegmentQueryVolumeMapperModule.h" // for export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class vtkImageData;
class vtkRayCastImageDisplayHelper;
class vtkVolumeProperty;

namespace sq
{
struct RenderStats;
}

class SQSEGMENTQUERYVOLUMEMAPPER_EXPORT vtkSegmentQueryVolumeMapper
  : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkSegmentQueryVolumeMapper* New();
  vtkTypeMacro(vtkSegmentQueryVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum TraversalMethods
  {
    SEGMENT_QUERY = 0, ///< the paper's method
    POINT_QUERY = 1, ///< one query per sample, the baseline
    /// segment query where needed, else a walk from cell to cell through the exit faces
    /// (RenderTypes.h, TraversalMethod::Hybrid). The default: segment query's image (the same
    /// samples in the same cells) with fewer queries, faster on every mesh measured
    /// (Bench/RESULTS.md, "The hybrid method").
    HYBRID = 2,
  };

  ///@{
  /// How the cell holding each sample is found.
  vtkSetClampMacro(TraversalMethod, int, SEGMENT_QUERY, HYBRID);
  vtkGetMacro(TraversalMethod, int);
  void SetTraversalMethodToSegmentQuery() { this->SetTraversalMethod(SEGMENT_QUERY); }
  void SetTraversalMethodToPointQuery() { this->SetTraversalMethod(POINT_QUERY); }
  void SetTraversalMethodToHybrid() { this->SetTraversalMethod(HYBRID); }
  ///@}

  enum Backends
  {
    BACKEND_AUTO = 0, ///< Vulkan on a GPU with ray tracing, else Embree (the choice is logged)
    BACKEND_EMBREE = 1, ///< Embree on the CPU
    BACKEND_VULKAN = 2, ///< Vulkan ray tracing: a GPU, or Mesa's lavapipe on the CPU
  };

  ///@{
  /// Which ray-tracing core renders. BACKEND_VULKAN without a usable Vulkan device is an
  /// error (nothing is drawn, GetLastErrorMessage says why); BACKEND_AUTO falls back to Embree.
  vtkSetClampMacro(Backend, int, BACKEND_AUTO, BACKEND_VULKAN);
  vtkGetMacro(Backend, int);
  void SetBackendToAuto() { this->SetBackend(BACKEND_AUTO); }
  void SetBackendToEmbree() { this->SetBackend(BACKEND_EMBREE); }
  void SetBackendToVulkan() { this->SetBackend(BACKEND_VULKAN); }
  ///@}

  ///@{
  /// The Vulkan device: its index or part of its name; empty (default): $SQ_VULKAN_DEVICE,
  /// else the first GPU with ray tracing, else lavapipe.
  vtkSetStringMacro(VulkanDevice);
  vtkGetStringMacro(VulkanDevice);
  ///@}

  ///@{
  /// Distance between samples along a ray, in the grid's units. 0 (the default) derives it
  /// from the grid: AutomaticSampleDistanceFactor times the mean cell size (the cube root of
  /// the grid's volume per cell).
  vtkSetClampMacro(SampleDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SampleDistance, double);
  vtkSetClampMacro(AutomaticSampleDistanceFactor, double, 1e-4, 1e4);
  vtkGetMacro(AutomaticSampleDistanceFactor, double);
  ///@}

  enum SamplingModes
  {
    FIXED_SAMPLING = 0, ///< a sample every sample distance (default)
    ADAPTIVE_SAMPLING = 1, ///< macrocells: 1, 2, 4 or 8 sample distances, empty space skipped
  };

  ///@{
  /// Adaptive sampling and empty-space skipping (Morrical et al., IEEE VIS 2019): the sample
  /// distance becomes the minimum step; a coarse grid of macrocells over the grid gives each
  /// region 1, 2, 4 or 8 times it (finer where the transfer function's opacity varies more over
  /// the region's scalar range) and skips regions where every value is transparent. Macrocells
  /// are rebuilt when the scalars or the transfer function change, never the ray-tracing
  /// structure.
  vtkSetClampMacro(Sampling, int, FIXED_SAMPLING, ADAPTIVE_SAMPLING);
  vtkGetMacro(Sampling, int);
  void SetSamplingToFixed() { this->SetSampling(FIXED_SAMPLING); }
  void SetSamplingToAdaptive() { this->SetSampling(ADAPTIVE_SAMPLING); }
  ///@}

  enum IntegrationModes
  {
    SAMPLED_INTEGRATION = 0, ///< point samples composited front to back (default)
    EXACT_INTEGRATION = 1, ///< each cell's whole segment in closed form (segment query only)
  };

  ///@{
  /// Exact integration: segment query tells where the ray enters and leaves each cell, and the
  /// segment is integrated in closed form through the piecewise linear transfer function
  /// (partial pre-integration, Moreland and Angel 2004), exactly where the scalar is linear
  /// along it (tetrahedra with point data, any cell with cell data), in pieces bounded to 1e-3
  /// of the scalar range elsewhere. No sample distance is used. With point query or adaptive
  /// sampling it is an error (GetLastErrorMessage says so).
  vtkSetClampMacro(Integration, int, SAMPLED_INTEGRATION, EXACT_INTEGRATION);
  vtkGetMacro(Integration, int);
  void SetIntegrationToSampled() { this->SetIntegration(SAMPLED_INTEGRATION); }
  void SetIntegrationToExact() { this->SetIntegration(EXACT_INTEGRATION); }
  ///@}

  /// The sample distance of the last render (SampleDistance, or the automatic one).
  vtkGetMacro(LastSampleDistance, double);

  /// Mean cell size of the current grid (0 before the first render): the cube root of the
  /// rendered cells' total volume divided by their number.
  double GetMeanCellSize();

  ///@{
  /// Pixels of the viewport per ray in x and y (as in vtkUnstructuredGridVolumeRayCastMapper).
  /// With AutoAdjustSampleDistances on, it adapts between the minimum and maximum to meet the
  /// volume's allocated render time (interactive renders).
  vtkSetClampMacro(ImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(ImageSampleDistance, float);
  vtkSetClampMacro(MinimumImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(MinimumImageSampleDistance, float);
  vtkSetClampMacro(MaximumImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(MaximumImageSampleDistance, float);
  vtkSetClampMacro(AutoAdjustSampleDistances, vtkTypeBool, 0, 1);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  ///@}

  ///@{
  /// Let opaque geometry in the scene hide the volume behind it (on by default). The depth
  /// buffer is read only when the renderer has rendered other props before the volume.
  vtkSetClampMacro(IntermixIntersectingGeometry, vtkTypeBool, 0, 1);
  vtkGetMacro(IntermixIntersectingGeometry, vtkTypeBool);
  vtkBooleanMacro(IntermixIntersectingGeometry, vtkTypeBool);
  ///@}

  ///@{
  /// Shift each pixel's samples along its ray by its own fraction of the sample distance (on by
  /// default), so that the samples of neighbouring rays do not lie on the same distances and show
  /// no bands (vtkGPUVolumeRayCastMapper's UseJittering). The pattern is fixed, the same every
  /// frame: images stay reproducible. Exact integration takes no samples and ignores it.
  vtkSetClampMacro(UseJittering, vtkTypeBool, 0, 1);
  vtkGetMacro(UseJittering, vtkTypeBool);
  vtkBooleanMacro(UseJittering, vtkTypeBool);
  ///@}

  ///@{
  /// A ray stops once its opacity reaches this (0.99, as VTK's ray cast mapper).
  vtkSetClampMacro(EarlyRayTerminationOpacity, double, 0.01, 1.0);
  vtkGetMacro(EarlyRayTerminationOpacity, double);
  ///@}

  enum VectorModes
  {
    MAGNITUDE = 0, ///< multi-component arrays by their magnitude (ParaView's default)
    COMPONENT = 1, ///< one component, VectorComponent
  };

  ///@{
  /// How a multi-component scalar array becomes one value (vtkSmartVolumeMapper's names).
  vtkSetClampMacro(VectorMode, int, MAGNITUDE, COMPONENT);
  vtkGetMacro(VectorMode, int);
  vtkSetClampMacro(VectorComponent, int, 0, 3);
  vtkGetMacro(VectorComponent, int);
  ///@}

  /// Gives `property` the default look for this mapper's input and the scalars it is set to
  /// render (updating the input first): matplotlib's Inferno over their range, opacity rising
  /// linearly from 0 to 1 over it, and a unit distance at which a ray across the input's box
  /// through values of the mean's opacity gathers an optical depth of 4 (README, "The default
  /// look"). What sq-render and the examples show; ParaView keeps its own colour and opacity maps.
  /// False, with an error naming the problem, where there is no input or no such scalars.
  bool ApplyDefaultTransferFunction(vtkVolumeProperty* property);

  ///@{
  /// Worker threads of the CPU core; 0 (the default) follows VTK's setting
  /// (GetEffectiveNumberOfThreads).
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  /// The CPU core's thread count for the next frame: NumberOfThreads where set; else VTK's own
  /// (vtkSMPTools::GetEstimatedNumberOfThreads, which vtkSMPTools::Initialize and the
  /// VTK_SMP_MAX_THREADS environment variable set) where VTK's SMP backend runs threads; under
  /// its Sequential backend, which gives every VTK loop one thread and no count to follow,
  /// VTK_SMP_MAX_THREADS where set, else every thread the process may run on. VTK's count is
  /// capped at the threads the process may run on (its CPU affinity: taskset, a batch system's
  /// cpuset), so that a frame's tiles never oversubscribe the cores.
  int GetEffectiveNumberOfThreads() const;

  ///@{
  /// Also produce an image of the number of queries made by each pixel's ray, colored blue (0)
  /// to red (the frame's maximum), as in the paper's Figure 3.
  vtkSetMacro(GenerateQueryCountImage, vtkTypeBool);
  vtkGetMacro(GenerateQueryCountImage, vtkTypeBool);
  vtkBooleanMacro(GenerateQueryCountImage, vtkTypeBool);
  ///@}

  /// The last query-count image (RGB, unsigned char, one pixel per ray), or nullptr.
  vtkImageData* GetQueryCountImage();

  ///@{
  /// Keep each frame's image as floats for GetLastImage (off by default: a frame then computes
  /// and, on a GPU, sends back only the 8 bits per channel the window shows).
  vtkSetMacro(GenerateFloatImage, vtkTypeBool);
  vtkGetMacro(GenerateFloatImage, vtkTypeBool);
  vtkBooleanMacro(GenerateFloatImage, vtkTypeBool);
  ///@}

  /// The last computed image before it is drawn: premultiplied RGBA as floats ("RGBA", one pixel
  /// per ray, bottom row first); nullptr before the first frame and unless GenerateFloatImage
  /// was on for the last frame. The window holds the same image to 8 bits.
  vtkImageData* GetLastImage();

  /// The last frame's statistics as JSON (keys of sq-render's stats file); zeros after a frame
  /// that drew nothing (an error or an aborted build).
  std::string GetLastRenderStatisticsJSON();

  /// The last frame's statistics (core type, see RenderTypes.h).
  const sq::RenderStats& GetLastRenderStatistics() const;

  ///@{
  /// Figures of the last frame, one by one.
  double GetLastRenderSeconds() const;
  double GetLastBuildSeconds() const;
  double GetLastQueriesPerRay() const;
  vtkIdType GetLastLostRays() const;
  vtkIdType GetLastNaNPixels() const;
  ///@}

  /// Number of times the face structure was built (tests use it to check that scalar or
  /// transfer-function changes do not rebuild it).
  vtkGetMacro(GeometryBuildCount, int);

  /// The last error message, empty when the last render succeeded.
  const char* GetLastErrorMessage();
  /// What the last render warned about (also sent to vtkWarningMacro when first found): NaN or
  /// infinite scalars (rendered transparent), a scalar opacity that is zero over the whole
  /// range (nothing visible). Empty when there was nothing to say.
  const char* GetLastWarningMessage();

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkSegmentQueryVolumeMapper();
  ~vtkSegmentQueryVolumeMapper() override;

  int TraversalMethod = HYBRID;
  int Sampling = FIXED_SAMPLING;
  int Integration = SAMPLED_INTEGRATION;
  int Backend = BACKEND_AUTO;
  double SampleDistance = 0.0;
  double AutomaticSampleDistanceFactor = 0.5;
  double LastSampleDistance = 0.0;
  float ImageSampleDistance = 1.0f;
  float MinimumImageSampleDistance = 1.0f;
  float MaximumImageSampleDistance = 10.0f;
  vtkTypeBool AutoAdjustSampleDistances = 0;
  vtkTypeBool IntermixIntersectingGeometry = 1;
  vtkTypeBool UseJittering = 1;
  double EarlyRayTerminationOpacity = 0.99;
  int VectorMode = MAGNITUDE;
  int VectorComponent = 0;
  int NumberOfThreads = 0;
  char* VulkanDevice = nullptr;
  vtkTypeBool GenerateQueryCountImage = 0;
  vtkTypeBool GenerateFloatImage = 0;
  int GeometryBuildCount = 0;

private:
  vtkSegmentQueryVolumeMapper(const vtkSegmentQueryVolumeMapper&) = delete;
  void operator=(const vtkSegmentQueryVolumeMapper&) = delete;

  class vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
  class vtkFrame; // Render()'s steps
  friend class vtkFrame;
};

#endif
