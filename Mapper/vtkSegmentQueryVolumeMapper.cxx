#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkLogger.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "Backend.h"
#include "MeshGeometry.h"
#include "Parallel.h"
#include "RenderTypes.h"
#include "SqShared.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryImageDisplay.h"

#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

vtkStandardNewMacro(vtkSegmentQueryVolumeMapper);

class vtkSegmentQueryVolumeMapper::vtkInternals
{
public:
  std::unique_ptr<sq::Backend> Backend;
  int BackendRequest = -1; // the mapper's Backend setting the core was created for
  std::string BackendDevice;

  // The face structure and what it was built from. The BVH is rebuilt only when the grid
  // object, its points or its cells change (Documentation/ARCHITECTURE.md, "One frame").
  std::shared_ptr<const sq::MeshGeometry> Geometry;
  std::vector<vtkIdType> SourceCells;
  vtkIdType SourceCellCount = 0;
  vtkIdType InputCells = 0; // of the last frame's input grid, before any tessellation
  vtkUnstructuredGrid* GeometryGrid = nullptr; // identity only, never dereferenced
  vtkMTimeType GeometryPointsTime = 0;
  vtkMTimeType GeometryCellsTime = 0;
  // The content it was built from (GeometryFingerprint), so that a new grid object or MTime
  // with the same points and cells (a time series from files) reuses it.
  bool HasGeometryFingerprint = false;
  std::uint64_t GeometryFingerprint = 0;

  // Grids with cells the cores do not take directly are tessellated; redone when the input
  // changes at all, since the tessellation carries the input's arrays.
  vtkSmartPointer<vtkUnstructuredGrid> Tessellated;
  vtkUnstructuredGrid* TessellatedFrom = nullptr;
  vtkMTimeType TessellatedTime = 0;

  // Scalars and what they were converted from.
  std::shared_ptr<sq::ScalarField> Field;
  vtkDataArray* FieldArray = nullptr;
  vtkMTimeType FieldTime = 0;
  int FieldVectorMode = -1;
  int FieldComponent = -1;
  sq::ComponentMix FieldMix = sq::ComponentMix::One; // how the field's components mix (ChooseComponentMix)
  float FieldColorScale = 1.0f; // RGB and opacity: 1/255 for an 8-bit array
  std::uint64_t FieldVersion = 0; // counts the fields converted (a new one may reuse an old one's address)
  bool FieldCellData = false;
  vtkMTimeType FieldGeometryStamp = 0;
  std::string FieldWarning; // about the current scalars, empty when none
  // The multi-component mode the property asks for and the mapper does not honour (empty for
  // one component), said once until it changes; what value the frame drew, for the statistics.
  std::string ComponentsWarning;
  std::string ScalarComponents = "one component";

  // Transfer function and what it was sampled from.
  vtkVolumeProperty* Property = nullptr;
  vtkMTimeType PropertyTime = 0;
  double PropertyRange[2] = { 0.0, 0.0 };
  std::uint64_t PropertyFieldVersion = 0; // multi-component: the field whose component ranges it spans (0: none)
  std::string PropertyWarning; // about the current transfer function, empty when none
  std::string ShadingWarning;  // why Shade is not applied this frame, empty when it is or is off
  std::string LastShadingWarning; // said once until it changes
  bool SaidPositionalLights = false;

  sq::RenderStats Stats;
  std::string LastError;
  std::string LastWarning;
  double LastRenderSeconds = 0.0; // whole Render(), for AutoAdjustSampleDistances
  vtkMTimeType GeometryStamp = 0; // bumped on every geometry rebuild

  vtkSmartPointer<vtkImageData> QueryImage;
  // The last frame's float image (GetLastImage builds its vtkImageData on request).
  std::vector<glm::vec4> LastRgba;
  int LastWidth = 0, LastHeight = 0;
  vtkSmartPointer<vtkImageData> LastImage;
  vtkSegmentQueryImageDisplay Display;
  std::vector<unsigned char> Image;
};

vtkSegmentQueryVolumeMapper::vtkSegmentQueryVolumeMapper()
  : Internals(new vtkInternals)
{
}

vtkSegmentQueryVolumeMapper::~vtkSegmentQueryVolumeMapper()
{
  this->SetVulkanDevice(nullptr);
}

double vtkSegmentQueryVolumeMapper::GetMeanCellSize()
{
  return this->Internals->Geometry ? this->Internals->Geometry->meanCellSize : 0.0;
}

vtkImageData* vtkSegmentQueryVolumeMapper::GetQueryCountImage()
{
  return this->Internals->QueryImage;
}

vtkImageData* vtkSegmentQueryVolumeMapper::GetLastImage()
{
  vtkInternals& in = *this->Internals;
  if (in.LastRgba.empty())
  {
    return nullptr;
  }
  if (!in.LastImage)
  {
    vtkNew<vtkFloatArray> pixels;
    pixels->SetName("RGBA");
    pixels->SetNumberOfComponents(4);
    pixels->SetNumberOfTuples(static_cast<vtkIdType>(in.LastRgba.size()));
    std::copy_n(&in.LastRgba[0].x, 4 * in.LastRgba.size(), pixels->GetPointer(0));
    in.LastImage = vtkSmartPointer<vtkImageData>::New();
    in.LastImage->SetDimensions(in.LastWidth, in.LastHeight, 1);
    in.LastImage->GetPointData()->SetScalars(pixels);
  }
  return in.LastImage;
}

std::string vtkSegmentQueryVolumeMapper::GetLastRenderStatisticsJSON()
{
  std::string json = this->Internals->Stats.toJson("ours");
  // The adapter's own figures beside the core's: the cells of the input grid (before any
  // tessellation), the face-structure builds of this mapper so far, and what value of the
  // scalars was drawn (DescribeScalarComponents).
  const std::size_t end = json.rfind("\n}");
  if (end != std::string::npos)
  {
    json.insert(end, ",\n  \"input_cells\": " + std::to_string(this->Internals->InputCells) +
        ",\n  \"geometry_builds\": " + std::to_string(this->GeometryBuildCount) +
        ",\n  \"scalar_components\": \"" + this->Internals->ScalarComponents + "\"");
  }
  return json;
}

const sq::RenderStats& vtkSegmentQueryVolumeMapper::GetLastRenderStatistics() const
{
  return this->Internals->Stats;
}

double vtkSegmentQueryVolumeMapper::GetLastRenderSeconds() const
{
  return this->Internals->Stats.renderSeconds;
}

double vtkSegmentQueryVolumeMapper::GetLastBuildSeconds() const
{
  return this->Internals->Stats.buildSeconds;
}

double vtkSegmentQueryVolumeMapper::GetLastQueriesPerRay() const
{
  return this->Internals->Stats.queriesPerRayMean;
}

vtkIdType vtkSegmentQueryVolumeMapper::GetLastLostRays() const
{
  return static_cast<vtkIdType>(this->Internals->Stats.lostRays);
}

vtkIdType vtkSegmentQueryVolumeMapper::GetLastNaNPixels() const
{
  return static_cast<vtkIdType>(this->Internals->Stats.nanPixels);
}

int vtkSegmentQueryVolumeMapper::GetEffectiveNumberOfThreads() const
{
  if (this->NumberOfThreads > 0)
  {
    return this->NumberOfThreads;
  }
  const int available = sq::availableThreads();
  int vtkThreads = 0;
  if (std::strcmp(vtkSMPTools::GetBackend(), "Sequential") != 0)
  {
    vtkThreads = vtkSMPTools::GetEstimatedNumberOfThreads();
  }
  else if (const char* variable = std::getenv("VTK_SMP_MAX_THREADS"))
  {
    vtkThreads = std::atoi(variable); // VTK's own parsing of it: not a positive number, not set
  }
  return vtkThreads > 0 ? std::min(vtkThreads, available) : available;
}

bool vtkSegmentQueryVolumeMapper::ApplyDefaultTransferFunction(vtkVolumeProperty* property)
{
  vtkInternals& in = *this->Internals;
  if (!property)
  {
    in.LastError = "ApplyDefaultTransferFunction: no volume property given";
    vtkErrorMacro(<< in.LastError);
    return false;
  }
  if (vtkAlgorithm* producer = this->GetInputAlgorithm())
  {
    producer->Update();
  }
  vtkDataSet* input = vtkDataSet::SafeDownCast(this->GetInputDataObject(0, 0));
  int cellFlag = 0;
  vtkDataArray* scalars = input
    ? vtkAbstractMapper::GetScalars(input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag)
    : nullptr;
  double range[2], mean = 0.0, bounds[6];
  if (!scalars || !vtkSegmentQueryConversion::SummarizeScalars(scalars, this->VectorMode, this->VectorComponent, range, mean))
  {
    in.LastError = std::string("ApplyDefaultTransferFunction: ") +
      (!input ? "the mapper has no input" : !scalars ? "the input has no scalars to render (SelectScalarArray and ScalarMode)"
                                                     : "the scalars have no finite value");
    vtkErrorMacro(<< in.LastError);
    return false;
  }
  input->GetBounds(bounds);
  vtkSegmentQueryConversion::ApplyDefaultTransferFunction(property, range, mean, bounds);
  return true;
}

const char* vtkSegmentQueryVolumeMapper::GetLastErrorMessage()
{
  return this->Internals->LastError.c_str();
}

const char* vtkSegmentQueryVolumeMapper::GetLastWarningMessage()
{
  const vtkInternals& in = *this->Internals;
  std::string warning = in.FieldWarning;
  for (const std::string* more : { &in.ComponentsWarning, &in.PropertyWarning, &in.ShadingWarning })
    if (!more->empty())
      warning += (warning.empty() ? "" : "; ") + *more;
  this->Internals->LastWarning = warning;
  return this->Internals->LastWarning.c_str();
}

void vtkSegmentQueryVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  vtkInternals& in = *this->Internals;
  if (in.Backend)
  {
    in.Backend->release();
  }
  in.Backend.reset();
  in.Geometry.reset();
  in.GeometryGrid = nullptr;
  in.Field.reset();
  in.FieldArray = nullptr;
  in.Property = nullptr;
  in.Image.clear();
  in.Image.shrink_to_fit();
  in.Display.ReleaseGraphicsResources(window);
}

// Render() in named steps. Each step that can fail says why (Fail) and returns false; the
// mapper then draws nothing this frame. The geometry, field and transfer function steps redo
// their work only when what they were made from changed (Documentation/ARCHITECTURE.md,
// "One frame").
class vtkSegmentQueryVolumeMapper::vtkFrame
{
public:
  vtkFrame(vtkSegmentQueryVolumeMapper& mapper, vtkRenderer* renderer, vtkVolume* volume)
    : Mapper(mapper)
    , In(*mapper.Internals)
    , Renderer(renderer)
    , Volume(volume)
  {
  }

  vtkUnstructuredGrid* Input();
  bool Geometry(vtkUnstructuredGrid* input);
  bool BuildGeometry();
  bool Field();
  bool TransferFunction();
  bool Request();
  bool Present();
  /// Says why the frame draws nothing: GetLastErrorMessage() and a VTK error.
  void Fail(const std::string& message)
  {
    this->In.LastError = message;
    vtkErrorWithObjectMacro(&this->Mapper, << message);
  }

private:
  vtkUnstructuredGrid* NativeGrid(vtkUnstructuredGrid* input);
  void EnsureBackend();
  bool ImageSize();
  glm::dmat4 LocalToWorld() const;
  void Camera();
  bool ClippingPlanes();
  void Shading(vtkVolumeProperty* property);
  std::vector<sq::Light> SceneLights();
  void OpaqueDepth();

  vtkSegmentQueryVolumeMapper& Mapper;
  vtkInternals& In;
  vtkRenderer* Renderer;
  vtkVolume* Volume;
  vtkUnstructuredGrid* Grid = nullptr; // what the cores see: the input or its tessellation
  sq::RenderRequest Frame;
  int Width = 0, Height = 0; // the image: the viewport over the image sample distance
  int ViewportWidth = 0, ViewportHeight = 0, ViewportX = 0, ViewportY = 0;
};

void vtkSegmentQueryVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkNew<vtkTimerLog> wholeRender;
  wholeRender->StartTimer();
  this->Internals->LastError.clear();
  this->Internals->Stats = sq::RenderStats(); // a frame that draws nothing reports nothing
  vtkFrame frame(*this, ren, vol);
  try
  {
    vtkUnstructuredGrid* input = frame.Input();
    if (!input || !frame.Geometry(input) || !frame.Field() || !frame.TransferFunction() ||
      !frame.Request() || !frame.Present())
    {
      return;
    }
  }
  catch (const std::bad_alloc&)
  {
    frame.Fail("out of memory while rendering (image or acceleration structure too large)");
    return;
  }
  catch (const std::exception& e)
  {
    frame.Fail(e.what());
    return;
  }
  wholeRender->StopTimer();
  this->Internals->LastRenderSeconds = wholeRender->GetElapsedTime();
}

// The input, brought up to date: a non-empty vtkUnstructuredGrid, or null with the reason.
vtkUnstructuredGrid* vtkSegmentQueryVolumeMapper::vtkFrame::Input()
{
  vtkSegmentQueryVolumeMapper& m = this->Mapper;
  if (!m.GetInput())
  {
    this->Fail("no input: connect a vtkUnstructuredGrid to the mapper");
    return nullptr;
  }
  m.GetInputAlgorithm()->Update();
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::SafeDownCast(m.GetInput());
  if (!input)
  {
    this->Fail(std::string("the input is a ") + m.GetInput()->GetClassName() +
      "; the mapper renders vtkUnstructuredGrid");
    return nullptr;
  }
  if (input->GetNumberOfCells() == 0 || !input->GetPoints() || input->GetNumberOfPoints() == 0)
  {
    this->Fail("the input grid is empty (" + std::to_string(input->GetNumberOfPoints()) +
      " points, " + std::to_string(input->GetNumberOfCells()) + " cells)");
    return nullptr;
  }
  this->In.InputCells = input->GetNumberOfCells();
  return input;
}

// The grid the cores see: the input, or its tessellation where it has cells the cores do not
// take directly (redone when the input changes at all: the tessellation carries its arrays).
vtkUnstructuredGrid* vtkSegmentQueryVolumeMapper::vtkFrame::NativeGrid(vtkUnstructuredGrid* input)
{
  vtkInternals& in = this->In;
  std::string others;
  if (vtkSegmentQueryConversion::HasOnlyNativeCells(input, &others))
  {
    return input;
  }
  if (!in.Tessellated || in.TessellatedFrom != input || in.TessellatedTime < input->GetMTime())
  {
    std::string error;
    in.Tessellated = vtkSegmentQueryConversion::Tessellate(input, error);
    if (!in.Tessellated)
    {
      this->Fail("cannot render the grid's cells (" + others + "): " + error);
      return nullptr;
    }
    in.TessellatedFrom = input;
    in.TessellatedTime = input->GetMTime();
    vtkWarningWithObjectMacro(&this->Mapper, << "tessellated " << others << " into "
                                           << in.Tessellated->GetNumberOfCells() << " tetrahedra");
  }
  return in.Tessellated;
}

// The backend the Backend setting and Vulkan device ask for; a new one forgets every upload.
void vtkSegmentQueryVolumeMapper::vtkFrame::EnsureBackend()
{
  vtkSegmentQueryVolumeMapper& m = this->Mapper;
  vtkInternals& in = this->In;
  const std::string device = m.VulkanDevice ? m.VulkanDevice : "";
  if (in.Backend && in.BackendRequest == m.Backend && in.BackendDevice == device)
  {
    return;
  }
  in.Backend.reset();
  in.Geometry.reset();
  in.Field.reset();
  in.Property = nullptr;
  if (m.Backend == BACKEND_AUTO)
  {
    std::string why;
    in.Backend = sq::createAutomaticBackend(device, why);
    if (!why.empty())
    {
      vtkLog(INFO, "vtkSegmentQueryVolumeMapper: rendering with Embree on the CPU (" << why << ")");
    }
  }
  else
  {
    in.Backend = sq::createBackend(
      m.Backend == BACKEND_VULKAN ? sq::BackendKind::Vulkan : sq::BackendKind::Embree, device);
  }
  in.BackendRequest = m.Backend;
  in.BackendDevice = device;
}

// Step "geometry": the face structure and acceleration structure, rebuilt only when the
// grid object, its points or its cells changed.
bool vtkSegmentQueryVolumeMapper::vtkFrame::Geometry(vtkUnstructuredGrid* input)
{
  vtkInternals& in = this->In;
  this->Grid = this->NativeGrid(input);
  if (!this->Grid)
  {
    return false;
  }
  const vtkMTimeType pointsTime = input->GetPoints()->GetMTime();
  const vtkMTimeType cellsTime =
    std::max(input->GetCells() ? input->GetCells()->GetMTime() : 0,
      input->GetCellTypesArray() ? input->GetCellTypesArray()->GetMTime() : 0);
  this->EnsureBackend();
  if (in.Geometry && in.GeometryGrid == input && in.GeometryPointsTime == pointsTime &&
    in.GeometryCellsTime == cellsTime)
  {
    return true;
  }
  // A new object or MTime: the same content is still the same geometry (a reader handing out
  // new arrays per time step, a filter that re-executed). Costs one pass over the arrays.
  std::uint64_t fingerprint = 0;
  const bool hashable = vtkSegmentQueryConversion::GeometryFingerprint(input, fingerprint);
  if (in.Geometry && hashable && in.HasGeometryFingerprint && fingerprint == in.GeometryFingerprint)
  {
    in.GeometryGrid = input;
    in.GeometryPointsTime = pointsTime;
    in.GeometryCellsTime = cellsTime;
    return true;
  }
  if (!this->BuildGeometry())
  {
    return false;
  }
  in.GeometryGrid = input;
  in.GeometryPointsTime = pointsTime;
  in.GeometryCellsTime = cellsTime;
  in.HasGeometryFingerprint = hashable;
  in.GeometryFingerprint = fingerprint;
  ++in.GeometryStamp;
  ++this->Mapper.GeometryBuildCount;
  return true;
}

// The build itself, reported as VTK algorithms do (vtkDemandDrivenPipeline::ExecuteDataStart and
// ExecuteDataEnd): AbortExecute cleared, ProgressEvent from 0 to 1, AbortExecute honoured
// between reports; an aborted build keeps nothing and draws nothing.
bool vtkSegmentQueryVolumeMapper::vtkFrame::BuildGeometry()
{
  vtkSegmentQueryVolumeMapper& m = this->Mapper;
  vtkInternals& in = this->In;
  in.Geometry.reset();
  m.SetAbortExecute(0);
  struct ProgressTextWhileBuilding // named in ParaView's progress bar, cleared however we leave
  {
    vtkAlgorithm& Algorithm;
    ~ProgressTextWhileBuilding() { this->Algorithm.SetProgressText(nullptr); }
  } text{ m };
  m.SetProgressText("Segment query: faces and BVH");
  auto reached = std::make_shared<double>(0.0);
  const sq::BuildProgress progress([&m, reached](double fraction) {
    *reached = std::max(*reached, fraction); // the steps' estimates never go back
    m.UpdateProgress(*reached);
    return m.GetAbortExecute() == 0;
  });
  try
  {
    // Shares of the build's time measured with `sq-render --progress` on generated 1M-cell
    // meshes, Embree: conversion 7%, face set 72% (tetrahedra) and 63% (mixed), BVH the rest.
    constexpr double ConversionEnd = 0.07, FaceSetEnd = 0.75;
    progress.report(0.0);
    vtkSegmentQueryConversion::GridConversion conversion =
      vtkSegmentQueryConversion::ConvertGrid(this->Grid);
    if (!conversion.error.empty())
    {
      this->Fail("cannot render the input grid: " + conversion.error);
      return false;
    }
    progress.report(ConversionEnd);
    in.SourceCells = std::move(conversion.sourceCells);
    in.SourceCellCount = conversion.sourceCellCount;
    auto geometry = sq::MeshGeometry::build(
      std::move(conversion.mesh), progress.part(ConversionEnd, FaceSetEnd));
    in.Backend->setGeometry(geometry, progress.part(FaceSetEnd, 1.0));
    in.Geometry = std::move(geometry);
  }
  catch (const sq::BuildAborted& aborted)
  {
    in.LastError = aborted.what();
    vtkLog(INFO, "vtkSegmentQueryVolumeMapper: " << aborted.what() << " (AbortExecute); nothing drawn");
    return false;
  }
  return true;
}

// Step "field": the scalars, converted only when the array or the way it is read changed.
bool vtkSegmentQueryVolumeMapper::vtkFrame::Field()
{
  vtkSegmentQueryVolumeMapper& m = this->Mapper;
  vtkInternals& in = this->In;
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    this->Grid, m.ScalarMode, m.ArrayAccessMode, m.ArrayId, m.ArrayName, cellFlag);
  if (!scalars)
  {
    this->Fail("the input has no scalars to render: select a point or cell array "
               "(SelectScalarArray and ScalarMode)");
    return false;
  }
  const bool cellData = cellFlag == 1;
  // Checked every frame: the property's IndependentComponents may change without the scalars.
  const std::string arrayName = scalars->GetName() ? scalars->GetName() : "(unnamed)";
  const int components = scalars->GetNumberOfComponents();
  vtkVolumeProperty* property = this->Volume->GetProperty();
  const sq::ComponentMix mix = vtkSegmentQueryConversion::ChooseComponentMix(components, m.VectorMode, property);
  in.ScalarComponents =
    vtkSegmentQueryConversion::DescribeComponentMix(mix, components, m.VectorMode, m.VectorComponent);
  const std::string componentsWarning = vtkSegmentQueryConversion::UnhonouredComponents(
    arrayName, components, m.VectorMode, m.VectorComponent, property);
  if (componentsWarning != in.ComponentsWarning && !componentsWarning.empty())
  {
    vtkWarningWithObjectMacro(&m, << componentsWarning);
  }
  in.ComponentsWarning = componentsWarning;
  if (in.Field && in.FieldArray == scalars && in.FieldTime == scalars->GetMTime() &&
    in.FieldCellData == cellData && in.FieldVectorMode == m.VectorMode &&
    in.FieldComponent == m.VectorComponent && in.FieldGeometryStamp == in.GeometryStamp && in.FieldMix == mix)
  {
    return true;
  }
  const vtkSegmentQueryConversion::ScalarLayout cells{ &in.SourceCells, in.SourceCellCount,
    in.Geometry->mesh.pointCount() };
  auto field = std::make_shared<sq::ScalarField>();
  std::string error;
  const bool converted = mix == sq::ComponentMix::One
    ? vtkSegmentQueryConversion::ConvertScalars(scalars, cellData, cells, m.VectorMode, m.VectorComponent, *field, error)
    : vtkSegmentQueryConversion::ConvertComponents(scalars, cellData, cells, mix, *field, error);
  if (!converted)
  {
    in.Field.reset();
    this->Fail("cannot use the scalars: " + error);
    return false;
  }
  if (!field->values.empty() && field->nonFiniteCount == field->values.size())
  {
    in.Field.reset();
    this->Fail("cannot use the scalars: every value of array '" + arrayName +
      "' is NaN or infinite (" + std::to_string(field->values.size()) + " values)");
    return false;
  }
  in.FieldWarning.clear();
  if (field->nonFiniteCount > 0)
  {
    in.FieldWarning = "array '" + arrayName + "' has " + std::to_string(field->nonFiniteCount) +
      " NaN or infinite values of " + std::to_string(field->values.size()) +
      "; they render transparent";
    vtkWarningWithObjectMacro(&m, << in.FieldWarning);
  }
  in.Field = field;
  in.FieldArray = scalars;
  in.FieldTime = scalars->GetMTime();
  in.FieldCellData = cellData;
  in.FieldVectorMode = m.VectorMode;
  in.FieldComponent = m.VectorComponent;
  in.FieldMix = mix;
  ++in.FieldVersion;
  // 8-bit colours are 0 to 255, as VTK's colour mapping reads them without a lookup table.
  in.FieldColorScale = scalars->GetDataType() == VTK_UNSIGNED_CHAR ? 1.0f / 255.0f : 1.0f;
  in.FieldGeometryStamp = in.GeometryStamp;
  in.Backend->setScalars(in.Field);
  return true;
}

// Step "transfer function": the volume property over the scalars' range (as VTK's
// unstructured-grid integrators), sampled only when the property or the range changed.
bool vtkSegmentQueryVolumeMapper::vtkFrame::TransferFunction()
{
  vtkInternals& in = this->In;
  vtkVolumeProperty* property = this->Volume->GetProperty();
  const double range[2] = { in.Field->rangeMin, in.Field->rangeMax };
  const bool multi = in.FieldMix != sq::ComponentMix::One;
  if (in.Property == property && in.PropertyTime == property->GetMTime() &&
    in.PropertyRange[0] == range[0] && in.PropertyRange[1] == range[1] &&
    in.PropertyFieldVersion == (multi ? in.FieldVersion : 0))
  {
    return true;
  }
  const sq::TransferFunction tf = multi
    ? vtkSegmentQueryConversion::ConvertComponentTransferFunction(property, in.FieldMix, *in.Field, in.FieldColorScale)
    : vtkSegmentQueryConversion::ConvertTransferFunction(property, range);
  const std::string problem = tf.validate();
  if (!problem.empty())
  {
    this->Fail("cannot use the volume property: " + problem);
    return false;
  }
  // Said once per change of the property (this step runs only then).
  in.PropertyWarning = vtkSegmentQueryConversion::UnhonouredSettings(property);
  if (!multi && std::all_of(tf.table.begin(), tf.table.end(), [](const glm::vec4& e) { return !(e.a > 0.0f); }))
  {
    in.PropertyWarning += std::string(in.PropertyWarning.empty() ? "" : "; ") +
      "the scalar opacity is zero over the whole scalar range [" + std::to_string(range[0]) +
      ", " + std::to_string(range[1]) + "]: the volume is invisible";
  }
  if (!in.PropertyWarning.empty())
  {
    vtkWarningWithObjectMacro(&this->Mapper, << in.PropertyWarning);
  }
  in.Backend->setTransferFunction(tf);
  in.Property = property;
  in.PropertyTime = property->GetMTime();
  in.PropertyRange[0] = range[0];
  in.PropertyRange[1] = range[1];
  in.PropertyFieldVersion = multi ? in.FieldVersion : 0;
  return true;
}

// The image size: the viewport divided by the image sample distance (adjusted to the
// allocated render time when AutoAdjustSampleDistances is on).
bool vtkSegmentQueryVolumeMapper::vtkFrame::ImageSize()
{
  vtkSegmentQueryVolumeMapper& m = this->Mapper;
  if (m.AutoAdjustSampleDistances && this->In.LastRenderSeconds > 0.0)
  {
    const double allocated = this->Volume->GetAllocatedRenderTime();
    if (allocated > 0.0)
    {
      m.ImageSampleDistance =
        static_cast<float>(m.ImageSampleDistance * std::sqrt(this->In.LastRenderSeconds / allocated));
      m.ImageSampleDistance =
        std::clamp(m.ImageSampleDistance, m.MinimumImageSampleDistance, m.MaximumImageSampleDistance);
    }
  }
  this->Renderer->GetTiledSizeAndOrigin(
    &this->ViewportWidth, &this->ViewportHeight, &this->ViewportX, &this->ViewportY);
  this->Width = static_cast<int>(this->ViewportWidth / m.ImageSampleDistance);
  this->Height = static_cast<int>(this->ViewportHeight / m.ImageSampleDistance);
  if (this->Width <= 0 || this->Height <= 0)
  {
    this->Fail("the viewport is empty (" + std::to_string(this->ViewportWidth) + "x" +
      std::to_string(this->ViewportHeight) + " pixels)");
    return false;
  }
  return true;
}

// The camera: data (local frame) -> world -> normalized device coordinates.
// The mesh's local frame (points relative to its origin) -> data -> world (the volume's matrix):
// the camera, the clipping planes and the lights go through it.
glm::dmat4 vtkSegmentQueryVolumeMapper::vtkFrame::LocalToWorld() const
{
  return vtkSegmentQueryConversion::ToGlm(this->Volume->GetMatrix()) *
    glm::translate(glm::dmat4(1.0), this->In.Geometry->mesh.origin);
}

void vtkSegmentQueryVolumeMapper::vtkFrame::Camera()
{
  vtkCamera* camera = this->Renderer->GetActiveCamera();
  const glm::dmat4 worldToNdc = vtkSegmentQueryConversion::ToGlm(
    camera->GetCompositeProjectionTransformMatrix(this->Renderer->GetTiledAspectRatio(), -1.0, 1.0));
  this->Frame.camera = sq::Camera::fromLocalToNdc(worldToNdc * this->LocalToWorld(), this->Width, this->Height);
}

// vtkAbstractMapper's clipping planes (world coordinates; the side the normal points to is
// kept) in the mesh's local frame: x_world = A x_local + b gives the local plane
// (A^T n) . x_local + n . (b - o) >= 0 for the plane through o with normal n.
bool vtkSegmentQueryVolumeMapper::vtkFrame::ClippingPlanes()
{
  std::vector<glm::dvec4>& planes = this->Frame.clipPlanes;
  planes.clear();
  vtkPlaneCollection* collection = this->Mapper.GetClippingPlanes();
  const int count = collection ? collection->GetNumberOfItems() : 0;
  if (count > SQ_MAX_CLIP_PLANES)
  {
    this->Fail(std::to_string(count) + " clipping planes are set; the mapper clips with at most " +
      std::to_string(SQ_MAX_CLIP_PLANES));
    return false;
  }
  const glm::dmat4 localToWorld = this->LocalToWorld();
  const glm::dmat3 linear(localToWorld);
  const glm::dvec3 shift(localToWorld[3]);
  for (int i = 0; i < count; ++i)
  {
    vtkPlane* plane = collection->GetItem(i);
    glm::dvec3 normal, origin;
    plane->GetNormal(&normal.x);
    plane->GetOrigin(&origin.x);
    planes.emplace_back(glm::transpose(linear) * normal, glm::dot(normal, shift - origin));
  }
  return true;
}

// Shading: the property's Shade and lighting coefficients (component 0, as VTK's volume
// mappers). Where it cannot apply, the volume renders unshaded and a warning says why, once.
void vtkSegmentQueryVolumeMapper::vtkFrame::Shading(vtkVolumeProperty* property)
{
  vtkInternals& in = this->In;
  sq::RenderRequest& request = this->Frame;
  in.ShadingWarning.clear();
  if (property->GetShade())
  {
    if (in.Field->centering == sq::ScalarCentering::Cell)
      in.ShadingWarning = "Shade is on, but cell data has no gradient inside a cell: rendered unshaded";
    else if (request.integration == sq::Integration::Exact)
      in.ShadingWarning = "Shade is on, but exact integration composites whole segments: rendered unshaded";
    else
    {
      request.shading.enabled = true;
      request.shading.ambient = static_cast<float>(property->GetAmbient());
      request.shading.diffuse = static_cast<float>(property->GetDiffuse());
      request.shading.specular = static_cast<float>(property->GetSpecular());
      request.shading.specularPower = static_cast<float>(property->GetSpecularPower());
      request.shading.lights = this->SceneLights();
    }
    if (!in.ShadingWarning.empty() && in.ShadingWarning != in.LastShadingWarning)
      vtkWarningWithObjectMacro(&this->Mapper, << in.ShadingWarning);
  }
  in.LastShadingWarning = in.ShadingWarning;
}

// The renderer's lights that are on, as VTK's volume mappers take them: a headlight follows
// each ray back to the viewer; a camera or scene light shines from its (transformed) position
// towards its focal point, mapped into the mesh's local frame (directions by the inverse of
// the volume matrix's linear part). Colours are times the intensity. A positional light is
// taken as a directional one along the same line (said once). None on: ambient light only.
std::vector<sq::Light> vtkSegmentQueryVolumeMapper::vtkFrame::SceneLights()
{
  std::vector<sq::Light> lights;
  bool positional = false;
  const glm::dmat3 worldToLocal = glm::inverse(glm::dmat3(this->LocalToWorld()));
  vtkLightCollection* collection = this->Renderer->GetLights();
  vtkCollectionSimpleIterator it;
  collection->InitTraversal(it);
  while (vtkLight* light = collection->GetNextLight(it))
  {
    if (!light->GetSwitch() || light->GetIntensity() <= 0.0 || lights.size() == SQ_MAX_LIGHTS)
      continue;
    sq::Light l;
    const double intensity = light->GetIntensity();
    l.diffuse = glm::vec3(glm::make_vec3(light->GetDiffuseColor()) * intensity);
    l.specular = glm::vec3(glm::make_vec3(light->GetSpecularColor()) * intensity);
    l.headlight = light->LightTypeIsHeadlight() != 0;
    if (!l.headlight)
    {
      glm::dvec3 position, focal;
      light->GetTransformedPosition(&position.x);
      light->GetTransformedFocalPoint(&focal.x);
      const glm::dvec3 toLight = worldToLocal * (position - focal);
      if (!(glm::length(toLight) > 0.0))
        continue; // no direction: VTK's shading skips it too
      l.direction = glm::vec3(glm::normalize(toLight));
      positional = positional || light->GetPositional();
    }
    lights.push_back(l);
  }
  if (lights.empty())
  {
    sq::Light dark; // ambient light only
    dark.diffuse = dark.specular = glm::vec3(0.0f);
    lights.push_back(dark);
  }
  if (positional && !this->In.SaidPositionalLights)
  {
    vtkWarningWithObjectMacro(&this->Mapper, << "positional lights are shaded as directional lights "
                                                "from their position towards their focal point");
  }
  this->In.SaidPositionalLights = this->In.SaidPositionalLights || positional;
  return lights;
}

// Opaque geometry: the depth buffer, read only when something was rendered before the volume.
void vtkSegmentQueryVolumeMapper::vtkFrame::OpaqueDepth()
{
  if (!this->Mapper.IntermixIntersectingGeometry || this->Renderer->GetNumberOfPropsRendered() == 0)
  {
    return;
  }
  const int vw = this->ViewportWidth, vh = this->ViewportHeight;
  std::vector<float> depth(static_cast<std::size_t>(vw) * vh);
  this->Renderer->GetRenderWindow()->GetZbufferData(
    this->ViewportX, this->ViewportY, this->ViewportX + vw - 1, this->ViewportY + vh - 1, depth.data());
  std::vector<float>& ndc = this->Frame.depthNdc;
  ndc.resize(static_cast<std::size_t>(this->Width) * this->Height);
  for (int y = 0; y < this->Height; ++y)
  {
    const int sy = std::min(vh - 1, static_cast<int>((y + 0.5) * vh / this->Height));
    for (int x = 0; x < this->Width; ++x)
    {
      const int sx = std::min(vw - 1, static_cast<int>((x + 0.5) * vw / this->Width));
      ndc[static_cast<std::size_t>(y) * this->Width + x] =
        2.0f * depth[static_cast<std::size_t>(sy) * vw + sx] - 1.0f;
    }
  }
}

// Step "request": what this frame asks of the backend.
bool vtkSegmentQueryVolumeMapper::vtkFrame::Request()
{
  vtkSegmentQueryVolumeMapper& m = this->Mapper;
  sq::RenderRequest& request = this->Frame;
  if (!this->ImageSize())
  {
    return false;
  }
  this->Camera();
  if (!this->ClippingPlanes())
  {
    return false;
  }
  request.method = m.TraversalMethod == POINT_QUERY ? sq::TraversalMethod::Point
    : m.TraversalMethod == HYBRID                    ? sq::TraversalMethod::Hybrid
                                                     : sq::TraversalMethod::Segment;
  m.LastSampleDistance = m.SampleDistance > 0.0
    ? m.SampleDistance
    : m.AutomaticSampleDistanceFactor * this->In.Geometry->meanCellSize;
  request.step = m.LastSampleDistance;
  request.sampling = m.Sampling == ADAPTIVE_SAMPLING ? sq::Sampling::Adaptive : sq::Sampling::Fixed;
  request.integration =
    m.Integration == EXACT_INTEGRATION ? sq::Integration::Exact : sq::Integration::Sampled;
  this->Shading(this->Volume->GetProperty());
  request.jitter = m.UseJittering != 0; // the cores take it for sampled integration only
  request.earlyTerminationOpacity = static_cast<float>(m.EarlyRayTerminationOpacity);
  request.queryCounts = m.GenerateQueryCountImage != 0;
  request.imageFormat = m.GenerateFloatImage ? sq::ImageFormat::Float : sq::ImageFormat::Unorm8;
  request.threads = m.GetEffectiveNumberOfThreads();
  this->OpaqueDepth();
  return true;
}

// Step "present": render, hand the 8-bit image to the display helper (pixel for pixel), keep
// the float image (where asked for) and the query-count image for the getters.
bool vtkSegmentQueryVolumeMapper::vtkFrame::Present()
{
  vtkInternals& in = this->In;
  const int width = this->Width, height = this->Height;
  sq::RenderResult result = in.Backend->render(this->Frame);
  in.Stats = result.stats;
  in.Image = result.rgba8.empty() ? sq::quantizeImage(result.rgba) : std::move(result.rgba8);
  if (!in.Display.Draw(this->Renderer, width, height, in.Image.data()))
  {
    this->Fail("the render window has no OpenGL context to draw the volume into");
    return false;
  }
  in.LastRgba = std::move(result.rgba);
  in.LastWidth = width;
  in.LastHeight = height;
  in.LastImage = nullptr;
  in.QueryImage = nullptr;
  if (this->Frame.queryCounts)
  {
    const std::vector<std::uint8_t> rgb = sq::colorQueryCounts(result.queryCounts);
    vtkNew<vtkUnsignedCharArray> pixels;
    pixels->SetName("QueryCount");
    pixels->SetNumberOfComponents(3);
    pixels->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
    std::copy(rgb.begin(), rgb.end(), pixels->GetPointer(0));
    in.QueryImage = vtkSmartPointer<vtkImageData>::New();
    in.QueryImage->SetDimensions(width, height, 1);
    in.QueryImage->GetPointData()->SetScalars(pixels);
  }
  return true;
}

void vtkSegmentQueryVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TraversalMethod: "
     << (this->TraversalMethod == POINT_QUERY ? "point query"
            : this->TraversalMethod == HYBRID ? "hybrid"
                                              : "segment query")
     << "\n";
  os << indent << "Sampling: " << (this->Sampling == ADAPTIVE_SAMPLING ? "adaptive" : "fixed") << "\n";
  os << indent << "Integration: " << (this->Integration == EXACT_INTEGRATION ? "exact" : "sampled")
     << "\n";
  os << indent << "Backend: "
     << (this->Backend == BACKEND_EMBREE ? "embree" : this->Backend == BACKEND_VULKAN ? "vulkan" : "auto")
     << "\n";
  os << indent << "VulkanDevice: " << (this->VulkanDevice ? this->VulkanDevice : "(default)") << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "AutomaticSampleDistanceFactor: " << this->AutomaticSampleDistanceFactor << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "IntermixIntersectingGeometry: " << this->IntermixIntersectingGeometry << "\n";
  os << indent << "UseJittering: " << this->UseJittering << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "VectorMode: " << this->VectorMode << "\n";
  os << indent << "VectorComponent: " << this->VectorComponent << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "GenerateQueryCountImage: " << this->GenerateQueryCountImage << "\n";
  os << indent << "GenerateFloatImage: " << this->GenerateFloatImage << "\n";
}
