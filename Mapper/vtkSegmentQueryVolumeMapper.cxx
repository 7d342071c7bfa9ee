#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkLogger.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "Backend.h"
#include "MeshGeometry.h"
#include "RenderTypes.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryImageDisplay.h"

#include <glm/ext/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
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
  // object, its points or its cells change (DESIGN.md, layer 1).
  std::shared_ptr<const sq::MeshGeometry> Geometry;
  std::vector<vtkIdType> SourceCells;
  vtkIdType SourceCellCount = 0;
  vtkUnstructuredGrid* GeometryGrid = nullptr; // identity only, never dereferenced
  vtkMTimeType GeometryPointsTime = 0;
  vtkMTimeType GeometryCellsTime = 0;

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
  bool FieldCellData = false;
  vtkMTimeType FieldGeometryStamp = 0;
  std::string FieldWarning; // about the current scalars, empty when none

  // Transfer function and what it was sampled from.
  vtkVolumeProperty* Property = nullptr;
  vtkMTimeType PropertyTime = 0;
  double PropertyRange[2] = { 0.0, 0.0 };
  std::string PropertyWarning; // about the current transfer function, empty when none
  std::string ShadingWarning;  // why Shade is not applied this frame, empty when it is or is off
  std::string LastShadingWarning; // said once until it changes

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
  return this->Internals->Stats.toJson("ours");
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

const char* vtkSegmentQueryVolumeMapper::GetLastErrorMessage()
{
  return this->Internals->LastError.c_str();
}

const char* vtkSegmentQueryVolumeMapper::GetLastWarningMessage()
{
  const vtkInternals& in = *this->Internals;
  std::string warning = in.FieldWarning;
  for (const std::string* more : { &in.PropertyWarning, &in.ShadingWarning })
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

void vtkSegmentQueryVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  vtkNew<vtkTimerLog> wholeRender;
  wholeRender->StartTimer();
  in.LastError.clear();
  auto fail = [&](const std::string& message) {
    in.LastError = message;
    vtkErrorMacro(<< message);
  };

  if (!this->GetInput())
  {
    fail("no input: connect a vtkUnstructuredGrid to the mapper");
    return;
  }
  this->GetInputAlgorithm()->Update();
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!input)
  {
    fail(std::string("the input is a ") + this->GetInput()->GetClassName() +
      "; the mapper renders vtkUnstructuredGrid");
    return;
  }
  if (input->GetNumberOfCells() == 0 || !input->GetPoints() || input->GetNumberOfPoints() == 0)
  {
    fail("the input grid is empty (" + std::to_string(input->GetNumberOfPoints()) + " points, " +
      std::to_string(input->GetNumberOfCells()) + " cells)");
    return;
  }

  try
  {
    // 1. The grid the cores see: the input, or its tessellation.
    vtkUnstructuredGrid* grid = input;
    std::string others;
    if (!vtkSegmentQueryConversion::HasOnlyNativeCells(input, &others))
    {
      if (!in.Tessellated || in.TessellatedFrom != input || in.TessellatedTime < input->GetMTime())
      {
        std::string error;
        in.Tessellated = vtkSegmentQueryConversion::Tessellate(input, error);
        if (!in.Tessellated)
        {
          fail("cannot render the grid's cells (" + others + "): " + error);
          return;
        }
        in.TessellatedFrom = input;
        in.TessellatedTime = input->GetMTime();
        vtkWarningMacro(<< "tessellated " << others << " into "
                        << in.Tessellated->GetNumberOfCells() << " tetrahedra");
      }
      grid = in.Tessellated;
    }

    // 2. The face structure, only when the grid's points or cells changed.
    const vtkMTimeType pointsTime = input->GetPoints()->GetMTime();
    const vtkMTimeType cellsTime =
      std::max(input->GetCells() ? input->GetCells()->GetMTime() : 0,
        input->GetCellTypesArray() ? input->GetCellTypesArray()->GetMTime() : 0);
    const std::string device = this->VulkanDevice ? this->VulkanDevice : "";
    if (!in.Backend || in.BackendRequest != this->Backend || in.BackendDevice != device)
    {
      in.Backend.reset();
      in.Geometry.reset();
      in.Field.reset();
      in.Property = nullptr;
      if (this->Backend == BACKEND_AUTO)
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
          this->Backend == BACKEND_VULKAN ? sq::BackendKind::Vulkan : sq::BackendKind::Embree, device);
      }
      in.BackendRequest = this->Backend;
      in.BackendDevice = device;
    }
    if (!in.Geometry || in.GeometryGrid != input || in.GeometryPointsTime != pointsTime ||
      in.GeometryCellsTime != cellsTime)
    {
      vtkSegmentQueryConversion::GridConversion conversion =
        vtkSegmentQueryConversion::ConvertGrid(grid);
      if (!conversion.error.empty())
      {
        in.Geometry.reset();
        fail("cannot render the input grid: " + conversion.error);
        return;
      }
      in.SourceCells = std::move(conversion.sourceCells);
      in.SourceCellCount = conversion.sourceCellCount;
      in.Geometry = sq::MeshGeometry::build(std::move(conversion.mesh));
      in.Backend->setGeometry(in.Geometry);
      in.GeometryGrid = input;
      in.GeometryPointsTime = pointsTime;
      in.GeometryCellsTime = cellsTime;
      ++in.GeometryStamp;
      ++this->GeometryBuildCount;
    }

    // 3. Scalars, only when the array or the way it is read changed.
    int cellFlag = 0;
    vtkDataArray* scalars = vtkAbstractMapper::GetScalars(grid, this->ScalarMode,
      this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
    if (!scalars)
    {
      fail("the input has no scalars to render: select a point or cell array "
           "(SelectScalarArray and ScalarMode)");
      return;
    }
    const bool cellData = cellFlag == 1;
    if (!in.Field || in.FieldArray != scalars || in.FieldTime != scalars->GetMTime() ||
      in.FieldCellData != cellData || in.FieldVectorMode != this->VectorMode ||
      in.FieldComponent != this->VectorComponent || in.FieldGeometryStamp != in.GeometryStamp)
    {
      vtkSegmentQueryConversion::GridConversion cells; // only the cell mapping is needed
      cells.sourceCells = in.SourceCells;
      cells.sourceCellCount = in.SourceCellCount;
      cells.mesh.points.resize(in.Geometry->mesh.pointCount());
      auto field = std::make_shared<sq::ScalarField>();
      std::string error;
      if (!vtkSegmentQueryConversion::ConvertScalars(scalars, cellData, cells, this->VectorMode,
            this->VectorComponent, *field, error))
      {
        in.Field.reset();
        fail("cannot use the scalars: " + error);
        return;
      }
      const std::string arrayName = scalars->GetName() ? scalars->GetName() : "(unnamed)";
      if (!field->values.empty() && field->nonFiniteCount == field->values.size())
      {
        in.Field.reset();
        fail("cannot use the scalars: every value of array '" + arrayName +
          "' is NaN or infinite (" + std::to_string(field->values.size()) + " values)");
        return;
      }
      in.FieldWarning.clear();
      if (field->nonFiniteCount > 0)
      {
        in.FieldWarning = "array '" + arrayName + "' has " +
          std::to_string(field->nonFiniteCount) + " NaN or infinite values of " +
          std::to_string(field->values.size()) + "; they render transparent";
        vtkWarningMacro(<< in.FieldWarning);
      }
      in.Field = field;
      in.FieldArray = scalars;
      in.FieldTime = scalars->GetMTime();
      in.FieldCellData = cellData;
      in.FieldVectorMode = this->VectorMode;
      in.FieldComponent = this->VectorComponent;
      in.FieldGeometryStamp = in.GeometryStamp;
      in.Backend->setScalars(in.Field);
    }

    // 4. Transfer function, over the scalars' range (as VTK's unstructured-grid integrators).
    vtkVolumeProperty* property = vol->GetProperty();
    const double range[2] = { in.Field->rangeMin, in.Field->rangeMax };
    if (in.Property != property || in.PropertyTime != property->GetMTime() ||
      in.PropertyRange[0] != range[0] || in.PropertyRange[1] != range[1])
    {
      const sq::TransferFunction tf =
        vtkSegmentQueryConversion::ConvertTransferFunction(property, range);
      const std::string problem = tf.validate();
      if (!problem.empty())
      {
        fail("cannot use the volume property: " + problem);
        return;
      }
      in.PropertyWarning.clear();
      if (std::all_of(tf.table.begin(), tf.table.end(), [](const glm::vec4& e) { return !(e.a > 0.0f); }))
      {
        in.PropertyWarning = "the scalar opacity is zero over the whole scalar range [" +
          std::to_string(range[0]) + ", " + std::to_string(range[1]) + "]: the volume is invisible";
        vtkWarningMacro(<< in.PropertyWarning);
      }
      in.Backend->setTransferFunction(tf);
      in.Property = property;
      in.PropertyTime = property->GetMTime();
      in.PropertyRange[0] = range[0];
      in.PropertyRange[1] = range[1];
    }

    // 5. Image size: the viewport divided by the image sample distance.
    if (this->AutoAdjustSampleDistances && in.LastRenderSeconds > 0.0)
    {
      const double allocated = vol->GetAllocatedRenderTime();
      if (allocated > 0.0)
      {
        this->ImageSampleDistance = static_cast<float>(
          this->ImageSampleDistance * std::sqrt(in.LastRenderSeconds / allocated));
        this->ImageSampleDistance = std::clamp(
          this->ImageSampleDistance, this->MinimumImageSampleDistance, this->MaximumImageSampleDistance);
      }
    }
    int viewportWidth = 0, viewportHeight = 0, viewportX = 0, viewportY = 0;
    ren->GetTiledSizeAndOrigin(&viewportWidth, &viewportHeight, &viewportX, &viewportY);
    const int width = static_cast<int>(viewportWidth / this->ImageSampleDistance);
    const int height = static_cast<int>(viewportHeight / this->ImageSampleDistance);
    if (width <= 0 || height <= 0)
    {
      fail("the viewport is empty (" + std::to_string(viewportWidth) + "x" +
        std::to_string(viewportHeight) + " pixels)");
      return;
    }

    // 6. Camera: data (local frame) -> world -> normalized device coordinates.
    sq::RenderRequest request;
    vtkCamera* camera = ren->GetActiveCamera();
    const glm::dmat4 worldToNdc = vtkSegmentQueryConversion::ToGlm(
      camera->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1.0, 1.0));
    const glm::dmat4 dataToWorld = vtkSegmentQueryConversion::ToGlm(vol->GetMatrix());
    const glm::dmat4 localToData = glm::translate(glm::dmat4(1.0), in.Geometry->mesh.origin);
    request.camera = sq::Camera::fromLocalToNdc(worldToNdc * dataToWorld * localToData, width, height);
    request.method = this->TraversalMethod == POINT_QUERY ? sq::TraversalMethod::Point
                                                          : sq::TraversalMethod::Segment;
    this->LastSampleDistance = this->SampleDistance > 0.0
      ? this->SampleDistance
      : this->AutomaticSampleDistanceFactor * in.Geometry->meanCellSize;
    request.step = this->LastSampleDistance;
    request.sampling = this->Sampling == ADAPTIVE_SAMPLING ? sq::Sampling::Adaptive : sq::Sampling::Fixed;
    request.integration =
      this->Integration == EXACT_INTEGRATION ? sq::Integration::Exact : sq::Integration::Sampled;
    // Shading: the property's Shade and lighting coefficients (component 0, as VTK's volume
    // mappers). Where it cannot apply, the volume renders unshaded and a warning says why.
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
      }
      if (!in.ShadingWarning.empty() && in.ShadingWarning != in.LastShadingWarning)
        vtkWarningMacro(<< in.ShadingWarning);
    }
    in.LastShadingWarning = in.ShadingWarning;
    request.earlyTerminationOpacity = static_cast<float>(this->EarlyRayTerminationOpacity);
    request.queryCounts = this->GenerateQueryCountImage != 0;
    request.threads = this->NumberOfThreads;

    // 7. Opaque geometry: read the depth buffer only when something was rendered before us.
    if (this->IntermixIntersectingGeometry && ren->GetNumberOfPropsRendered() > 0)
    {
      std::vector<float> depth(static_cast<std::size_t>(viewportWidth) * viewportHeight);
      ren->GetRenderWindow()->GetZbufferData(viewportX, viewportY,
        viewportX + viewportWidth - 1, viewportY + viewportHeight - 1, depth.data());
      request.depthNdc.resize(static_cast<std::size_t>(width) * height);
      for (int y = 0; y < height; ++y)
      {
        const int sy = std::min(viewportHeight - 1, static_cast<int>((y + 0.5) * viewportHeight / height));
        for (int x = 0; x < width; ++x)
        {
          const int sx = std::min(viewportWidth - 1, static_cast<int>((x + 0.5) * viewportWidth / width));
          request.depthNdc[static_cast<std::size_t>(y) * width + x] =
            2.0f * depth[static_cast<std::size_t>(sy) * viewportWidth + sx] - 1.0f;
        }
      }
    }

    // 8. Render, then hand the image to VTK's display helper, as VTK's ray cast mappers do.
    sq::RenderResult result = in.Backend->render(request);
    in.Stats = result.stats;

    in.Image.resize(static_cast<std::size_t>(width) * height * 4);
    for (std::size_t i = 0; i < result.rgba.size(); ++i)
    {
      for (int k = 0; k < 4; ++k)
      {
        in.Image[4 * i + k] =
          static_cast<unsigned char>(std::lround(255.0f * std::clamp(result.rgba[i][k], 0.0f, 1.0f)));
      }
    }
    if (!in.Display.Draw(ren, width, height, in.Image.data()))
    {
      fail("the render window has no OpenGL context to draw the volume into");
      return;
    }
    in.LastRgba = std::move(result.rgba);
    in.LastWidth = width;
    in.LastHeight = height;
    in.LastImage = nullptr;

    if (request.queryCounts)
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
    else
    {
      in.QueryImage = nullptr;
    }
  }
  catch (const std::bad_alloc&)
  {
    fail("out of memory while rendering (image or acceleration structure too large)");
    return;
  }
  catch (const std::exception& e)
  {
    fail(e.what());
    return;
  }
  wholeRender->StopTimer();
  in.LastRenderSeconds = wholeRender->GetElapsedTime();
}

void vtkSegmentQueryVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TraversalMethod: "
     << (this->TraversalMethod == POINT_QUERY ? "point query" : "segment query") << "\n";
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
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "VectorMode: " << this->VectorMode << "\n";
  os << indent << "VectorComponent: " << this->VectorComponent << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "GenerateQueryCountImage: " << this->GenerateQueryCountImage << "\n";
}
