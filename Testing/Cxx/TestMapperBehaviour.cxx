// vtkSegmentQueryVolumeMapper in real VTK pipelines and render windows: traversal methods on
// every bundled mesh, agreement with VTK's own ray cast mapper, what is rebuilt when, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <glm/gtc/type_ptr.hpp>

#include "SceneSetup.h"
#include "VtkTestScenes.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "EmbreeBackend.h"
#ifdef SQ_HAVE_VULKAN
#include "VulkanBackend.h"
#endif
#include "MeshGeometry.h"
#include "Parallel.h"
#include "RenderTypes.h"
#include "TestMeshes.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkColorTransferFunction.h"
#include "vtkCubeSource.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <glm/geometric.hpp>

#include <cmath>
#include <limits>

namespace
{

// Every mesh file of Data/ with 3D cells.
const char* BundledMeshes[] = { "PentaHexa.vtk", "Quadratic_CylinderLinear.vtk",
  "Quadratic_CylinderQuadratic.vtk", "VTKCellTypes.vtk", "a_grid.vtk", "hexa.vtk", "post.vtk",
  "tetraMesh.vtk", "uGridEx.vtk", "ugrid.vtk", "Tetrahedron.vtu", "Wedge.vtu", "bluntfin_tet.vtu",
  "can.vtu", "comb_tet.vtu", "polyhedron2pieces.vtu", "box-noglom.ex2", "disk_out_ref.ex2",
  "biplane_rms_pressure_bs.exo", "mesh_fs8.exo" };

struct CoreScene
{
  std::shared_ptr<const sq::MeshGeometry> geometry;
  std::shared_ptr<sq::ScalarField> field = std::make_shared<sq::ScalarField>();
  sq::EmbreeBackend backend;
  sq::TransferFunction transferFunction;
  sq::RenderRequest request;
};

// Per pixel, the largest difference over RGBA of two renders of one size: its mean, and how
// many pixels exceed `threshold`.
struct ResultDifference
{
  double mean = 0.0;
  std::size_t over = 0;
  double largest = 0.0;
};
ResultDifference compareResults(const sq::RenderResult& a, const sq::RenderResult& b, double threshold)
{
  ResultDifference d;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
  {
    double largest = 0.0;
    for (int k = 0; k < 4; ++k)
      largest = std::max(largest, double(std::abs(a.rgba[i][k] - b.rgba[i][k])));
    d.mean += largest;
    d.over += largest > threshold ? 1 : 0;
    d.largest = std::max(d.largest, largest);
  }
  d.mean /= double(std::max<std::size_t>(1, a.rgba.size()));
  return d;
}

// The cells the hybrid method walks through by their triangles (FaceSet::CellStarShaped).
std::size_t starShapedCells(const sq::MeshGeometry& geometry)
{
  const auto& form = geometry.faces.cellForm;
  return static_cast<std::size_t>(std::count(form.begin(), form.end(), sq::FaceSet::CellStarShaped));
}

// Converts a data file as the mapper does (tessellating cells the cores do not take) and
// frames it with a perspective camera from an oblique direction.
bool loadCoreScene(const std::string& name, CoreScene& scene, int size)
{
  sq::Mesh mesh;
  if (!sqtest::readDataForCore(name, mesh, *scene.field))
    return false;
  scene.geometry = sq::MeshGeometry::build(std::move(mesh));
  scene.backend.setGeometry(scene.geometry);
  scene.backend.setScalars(scene.field);
  const glm::dvec3 lower = scene.geometry->boundsLower, upper = scene.geometry->boundsUpper;
  const double diagonal = glm::length(upper - lower);
  scene.transferFunction = sq::TransferFunction::ramp(scene.field->rangeMin,
    scene.field->rangeMax, glm::vec3(0.23f, 0.30f, 0.75f), glm::vec3(0.71f, 0.02f, 0.15f), 0.0f, 1.0f);
  scene.transferFunction.unitDistance = diagonal / 8.0; // sq-render's default
  scene.backend.setTransferFunction(scene.transferFunction);
  const glm::dvec3 centre = 0.5 * (lower + upper);
  scene.request.camera = sq::Camera::lookAt(centre + diagonal * glm::dvec3(0.9, -1.3, 0.8), centre,
    glm::dvec3(0, 0, 1), 30.0, 0.0, 0.05 * diagonal, 5.0 * diagonal, size, size);
  return true;
}

// Segment and point query take the same samples; a sample can only land in a different cell
// where two cells meet, and there point data is continuous. Differences come from samples on
// coincident faces of unconnected cells (cracks, non-conforming interfaces), which point query
// may count as outside: they are bounded here by 2/255 in the mean and 1% of pixels over 8/255.
TEST(BundledMeshes, SegmentPointAndHybridAgreeAndQueryLessInThatOrder)
{
  for (const char* name : BundledMeshes)
  {
    CoreScene scene;
    ASSERT_TRUE(loadCoreScene(name, scene, 64)) << name;
    // A fine step: 8 samples per mean cell size, where segment query pays off (the paper's
    // Tables 1 and 2 show the gain growing as the step shrinks).
    scene.request.step = scene.geometry->meanCellSize / 8.0;
    scene.request.method = sq::TraversalMethod::Segment;
    const sq::RenderResult segment = scene.backend.render(scene.request);
    scene.request.method = sq::TraversalMethod::Point;
    const sq::RenderResult point = scene.backend.render(scene.request);

    const ResultDifference d = compareResults(segment, point, 8.0 / 255.0);
    const double mean = d.mean;
    EXPECT_LT(mean, 2.0 / 255.0) << name;
    EXPECT_LE(d.over, segment.rgba.size() / 100) << name;
    EXPECT_EQ(segment.stats.lostRays, 0u) << name;
    EXPECT_EQ(segment.stats.nanPixels, 0u) << name;
    EXPECT_EQ(point.stats.nanPixels, 0u) << name;
    EXPECT_EQ(segment.stats.samplesTotal >= point.stats.samplesTotal * 99 / 100, true) << name;
    // With 8 samples per mean cell, one query per cell crossed is about 1/8 of one per sample;
    // 1/3 leaves room for re-entries of non-convex meshes and for cells smaller than the mean.
    const double ratio = double(segment.stats.queriesTotal) / double(point.stats.queriesTotal);
    EXPECT_LT(ratio, 1.0 / 3.0) << name << ": segment " << segment.stats.queriesTotal
                                << " vs point " << point.stats.queriesTotal;
    std::cout << name << ": mean diff " << mean * 255.0 << "/255, query ratio " << ratio << "\n";

    // The hybrid method: segment query's samples in the same cells, so the same image to float
    // rounding of the sample values (1e-4, as Traversal.SegmentPointAndHybridGiveTheSameImage),
    // and fewer queries: a walk replaces a query wherever the exit face leads into a walkable
    // cell and nothing is ambiguous. Where a mesh has star-shaped cells (warped faces), a walk
    // decides by their triangles in double precision what the query decides in float, and
    // where such cells overlap a neighbour (can.vtu's crushed hexahedra) a sample there is
    // given to either: at most 0.1% of the pixels differ by more than 1e-4, none by 8/255.
    scene.request.method = sq::TraversalMethod::Hybrid;
    const sq::RenderResult hybrid = scene.backend.render(scene.request);
    const ResultDifference h = compareResults(segment, hybrid, 1e-4);
    if (starShapedCells(*scene.geometry) == 0)
    {
      EXPECT_EQ(h.over, 0u) << name << ": largest difference " << h.largest;
    }
    else
    {
      EXPECT_LE(h.over, hybrid.rgba.size() / 1000) << name << ": largest difference " << h.largest;
      EXPECT_LT(h.largest, 8.0 / 255.0) << name;
    }
    EXPECT_EQ(hybrid.stats.samplesTotal, segment.stats.samplesTotal) << name;
    EXPECT_EQ(hybrid.stats.lostRays, 0u) << name;
    EXPECT_EQ(hybrid.stats.nanPixels, 0u) << name;
    EXPECT_LE(hybrid.stats.queriesTotal, segment.stats.queriesTotal) << name;
    std::cout << name << ": hybrid queries " << hybrid.stats.queriesTotal << ", walked cells "
              << hybrid.stats.walkedCells << " of " << hybrid.stats.cellsCrossed << " crossed\n";
  }
}

// Exact integration from VTK's default view (down the z axis, as ResetCamera frames a scene):
// there the rays of a mesh with faces parallel to z (disk_out_ref's wall of warped hexahedra)
// run along boundary faces. A query starts a face tolerance before each face; where each
// re-entry was found within a tolerance of the last and the claim of the cell behind it was
// refused (a point within the tolerance of a star-shaped cell, measured along the ray from its
// centroid), the ray crept on by a tolerance per query: disk_out_ref took minutes per frame.
// Each cell crossed costs one query, each stretch of the ray inside the mesh one more to find
// it and one for the tie rule at its entry: allowed are 2 queries per cell crossed and 8 per
// ray (a creeping ray makes thousands).
TEST(BundledMeshes, ExactIntegrationDownTheAxisMakesAQueryPerCellCrossed)
{
  std::vector<std::unique_ptr<sq::Backend>> gpu; // the Vulkan core too, where it runs
#ifdef SQ_HAVE_VULKAN
  try
  {
    gpu.push_back(std::make_unique<sq::VulkanBackend>(sq::VulkanOptions()));
  }
  catch (const std::exception& e)
  {
    FAIL() << "no Vulkan ray-tracing device (lavapipe from mesa-vulkan-drivers >= 23): " << e.what();
  }
#endif
  for (const char* name : BundledMeshes)
  {
    CoreScene scene;
    ASSERT_TRUE(loadCoreScene(name, scene, 64)) << name;
    const glm::dvec3 lower = scene.geometry->boundsLower, upper = scene.geometry->boundsUpper;
    const glm::dvec3 centre = 0.5 * (lower + upper);
    const double diagonal = glm::length(upper - lower);
    scene.request.camera = sq::Camera::lookAt(centre + glm::dvec3(0.0, 0.0, 2.0 * diagonal), centre,
      glm::dvec3(0, 1, 0), 30.0, 0.0, 0.05 * diagonal, 5.0 * diagonal, 40, 40);
    scene.request.integration = sq::Integration::Exact;
    scene.request.step = scene.geometry->meanCellSize / 2.0; // validated, not used by exact integration
    std::vector<sq::Backend*> backends{ &scene.backend };
    for (const std::unique_ptr<sq::Backend>& b : gpu)
    {
      b->setGeometry(scene.geometry);
      b->setScalars(scene.field);
      b->setTransferFunction(scene.transferFunction);
      backends.push_back(b.get());
    }
    for (sq::Backend* backend : backends)
    {
      for (sq::TraversalMethod method : { sq::TraversalMethod::Segment, sq::TraversalMethod::Hybrid })
      {
        scene.request.method = method;
        const sq::RenderResult result = backend->render(scene.request);
        const std::string what =
          std::string(name) + " " + result.stats.backend + " " + sq::traversalMethodName(method);
        EXPECT_LE(double(result.stats.queriesTotal),
          2.0 * double(result.stats.cellsCrossed) + 8.0 * double(result.stats.rays)) << what;
        EXPECT_EQ(result.stats.nanPixels, 0u) << what;
      }
    }
  }
}

#ifdef SQ_HAVE_VULKAN
// The Vulkan core against the Embree core on every bundled mesh, both methods, with the
// validation layer on: same images, same query counts, and no validation message.
// The GPU builds each ray from a float matrix where the CPU uses doubles, so a sample lying
// within float rounding (~1e-7 of the mesh size) of a face or of the mesh boundary can fall on
// the other side: allowed are a mean difference of 0.5/255, 1% of pixels over 8/255 and 0.5%
// more or fewer rays and queries.
TEST(VulkanBackend, MatchesEmbreeOnEveryBundledMesh)
{
  sq::VulkanOptions options;
  options.validation = true;
  std::unique_ptr<sq::VulkanBackend> vulkan;
  try
  {
    vulkan = std::make_unique<sq::VulkanBackend>(options);
  }
  catch (const std::exception& e)
  {
    FAIL() << "no Vulkan ray-tracing device (lavapipe from mesa-vulkan-drivers >= 23): " << e.what();
  }
  std::cout << "Vulkan device: " << vulkan->device().name << " ("
            << sq::vulkanQueryPathName(vulkan->queryPath()) << ")\n";
  int meshesWithStarShapedCells = 0;
  for (const char* name : BundledMeshes)
  {
    CoreScene scene;
    ASSERT_TRUE(loadCoreScene(name, scene, 64)) << name;
    vulkan->setGeometry(scene.geometry);
    vulkan->setScalars(scene.field);
    vulkan->setTransferFunction(scene.transferFunction);
    scene.request.step = scene.geometry->meanCellSize / 2.0;
    for (sq::TraversalMethod method :
      { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
    {
      scene.request.method = method;
      const sq::RenderResult cpu = scene.backend.render(scene.request);
      const sq::RenderResult gpu = vulkan->render(scene.request);
      if (method == sq::TraversalMethod::Hybrid)
      {
        // Walks and queries are decided alike, through convex and star-shaped cells on both
        // (the GPU's float planes and triangle tests against the CPU's doubles may tip an
        // exit's clearness): the same split to 1% of the cells crossed.
        EXPECT_NEAR(double(gpu.stats.walkedCells), double(cpu.stats.walkedCells),
          0.01 * double(cpu.stats.cellsCrossed) + 2) << name;
        if (starShapedCells(*scene.geometry) > 0)
        {
          meshesWithStarShapedCells += 1;
        }
      }
      const ResultDifference d = compareResults(cpu, gpu, 8.0 / 255.0);
      const std::string what = std::string(name) + " " + sq::traversalMethodName(method);
      EXPECT_LT(d.mean, 0.5 / 255.0) << what;
      EXPECT_LE(d.over, cpu.rgba.size() / 100) << what;
      EXPECT_EQ(gpu.stats.backend, "vulkan");
      // Rays grazing the bounding box may count on one side only (float rounding, as above).
      EXPECT_NEAR(double(gpu.stats.rays), double(cpu.stats.rays), 0.005 * double(cpu.stats.rays) + 2) << what;
      EXPECT_NEAR(double(gpu.stats.queriesTotal), double(cpu.stats.queriesTotal),
        0.005 * double(cpu.stats.queriesTotal)) << what;
      EXPECT_EQ(gpu.stats.lostRays, 0u) << what;
      EXPECT_EQ(gpu.stats.nanPixels, 0u) << what;
    }
  }
  // The split above covers the GPU's walk through star-shaped cells only if some mesh has them
  // (can.vtu's and disk_out_ref's curved hexahedra).
  EXPECT_GT(meshesWithStarShapedCells, 0);
  EXPECT_EQ(vulkan->validationMessages(), 0u) << vulkan->lastValidationMessage();
}

// `backend` given the scene's geometry and scalars and a black-to-white opacity ramp.
void setUpWithGreyRamp(sq::Backend& backend, const CoreScene& scene)
{
  backend.setGeometry(scene.geometry);
  backend.setScalars(scene.field);
  backend.setTransferFunction(sq::TransferFunction::ramp(scene.field->rangeMin,
    scene.field->rangeMax, glm::vec3(0.0f), glm::vec3(1.0f), 0.0f, 1.0f));
}

// New scalars or a new transfer function go up alone; the acceleration structure stays.
TEST(VulkanBackend, UploadsOnlyWhatChanged)
{
  CoreScene scene;
  ASSERT_TRUE(loadCoreScene("tetraMesh.vtk", scene, 32));
  sq::VulkanBackend vulkan;
  setUpWithGreyRamp(vulkan, scene);
  scene.request.step = scene.geometry->meanCellSize / 2.0;
  vulkan.render(scene.request);
  EXPECT_EQ(vulkan.accelerationStructureBuilds(), 1);
  const int uploads = vulkan.scalarUploads();
  vulkan.render(scene.request); // nothing changed: nothing goes up
  EXPECT_EQ(vulkan.scalarUploads(), uploads);
  vulkan.setScalars(scene.field); // a time step
  vulkan.render(scene.request);
  EXPECT_EQ(vulkan.scalarUploads(), uploads + 1);
  EXPECT_EQ(vulkan.accelerationStructureBuilds(), 1);
}

// The statistics come from the GPU's per-group sums of the pixel counters (FinishFrame.comp),
// the query-count image from the counters themselves: they agree, for 8-bit and float images
// alike (a 70 x 50 image: the last group holds 172 of its 256 pixels), and the 8-bit image is
// the float one rounded by shared::unorm8.
TEST(VulkanBackend, TheGroupSumsAreThePixelCountersSums)
{
  CoreScene scene;
  ASSERT_TRUE(loadCoreScene("tetraMesh.vtk", scene, 32));
  sq::VulkanBackend vulkan;
  setUpWithGreyRamp(vulkan, scene);
  scene.request.camera.width = 70; // the same view (NDC) at another pixel count
  scene.request.camera.height = 50;
  scene.request.step = scene.geometry->meanCellSize / 2.0;
  scene.request.queryCounts = true;
  const sq::RenderResult floats = vulkan.render(scene.request);
  scene.request.imageFormat = sq::ImageFormat::Unorm8;
  const sq::RenderResult bytes = vulkan.render(scene.request);
  ASSERT_EQ(floats.rgba.size(), 70u * 50u);
  ASSERT_TRUE(floats.rgba8.empty());
  ASSERT_TRUE(bytes.rgba.empty());
  EXPECT_EQ(bytes.rgba8, sq::quantizeImage(floats.rgba));
  for (const sq::RenderResult* result : { &floats, &bytes })
  {
    std::uint64_t sum = 0, most = 0;
    for (const std::uint32_t q : result->queryCounts)
    {
      sum += q;
      most = std::max<std::uint64_t>(most, q);
    }
    EXPECT_GT(sum, 0u);
    EXPECT_EQ(result->stats.queriesTotal, sum);
    EXPECT_EQ(result->stats.queriesPerRayMax, most);
    EXPECT_EQ(result->stats.samplesTotal, floats.stats.samplesTotal);
    EXPECT_EQ(result->stats.rays, floats.stats.rays);
    EXPECT_EQ(result->stats.nanPixels, 0u);
  }
}

// What each backend keeps is reported apart: the face set (host memory, both backends), then
// Embree's BVH beside it in host memory, or the Vulkan buffers and acceleration structure in
// device memory. The face set's own count: each array's size times its element's, and the bits
// of its faces on the convex hull (MeshGeometry::hullFaceBits).
TEST(Backends, ReportHostAndDeviceBytesApart)
{
  CoreScene scene;
  ASSERT_TRUE(loadCoreScene("tetraMesh.vtk", scene, 32));
  const sq::FaceSet& faces = scene.geometry->faces;
  const std::uint64_t faceSetBytes = faces.faces.size() * sizeof(sq::Face) +
    faces.triangles.size() * sizeof(glm::u32vec3) + faces.faceTriangleOffsets.size() * sizeof(std::uint32_t) +
    faces.triangleFace.size() * sizeof(std::uint32_t) + faces.cellFaceOffsets.size() * sizeof(std::uint32_t) +
    faces.cellFaces.size() * sizeof(std::int32_t) + faces.foldedFaceBits.size() * sizeof(std::uint64_t) +
    faces.cellRendered.size() + faces.cellForm.size() +
    scene.geometry->hullFaceBits.size() * sizeof(std::uint64_t);
  scene.request.step = scene.geometry->meanCellSize / 2.0;
  for (sq::BackendKind kind : { sq::BackendKind::Embree, sq::BackendKind::Vulkan })
  {
    std::unique_ptr<sq::Backend> backend = sq::createBackend(kind, "");
    setUpWithGreyRamp(*backend, scene);
    const sq::RenderStats stats = backend->render(scene.request).stats;
    EXPECT_EQ(stats.faceSetBytes, faceSetBytes);
    if (kind == sq::BackendKind::Embree)
    {
      EXPECT_EQ(stats.deviceBytes, 0u);
      EXPECT_GT(stats.accelerationStructureBytes, stats.faceSetBytes); // the BVH on top
    }
    else
    {
      // At least as many bytes as the triangles' indices went to the device (their records
      // are 32 bytes each).
      EXPECT_GE(stats.deviceBytes, faces.triangles.size() * sizeof(glm::u32vec3));
      EXPECT_EQ(stats.accelerationStructureBytes, stats.deviceBytes);
    }
    const std::string json = stats.toJson("ours");
    EXPECT_NE(json.find("\"face_set_bytes\": " + std::to_string(stats.faceSetBytes)), std::string::npos);
    EXPECT_NE(json.find("\"device_bytes\": " + std::to_string(stats.deviceBytes)), std::string::npos);
  }
}

// A device that does not exist: a message naming it and listing what there is.
TEST(VulkanBackend, UnknownDeviceIsAClearError)
{
  sq::VulkanOptions options;
  options.device = "NoSuchGpu";
  try
  {
    sq::VulkanBackend vulkan(options);
    FAIL() << "a device named NoSuchGpu was found";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("NoSuchGpu"), std::string::npos) << e.what();
  }
}

// BACKEND_AUTO on a machine whose only Vulkan device is a CPU (lavapipe) takes Embree and
// says why; on a GPU it takes Vulkan.
TEST(VulkanBackend, AutoTakesVulkanOnlyOnAGpu)
{
  bool gpu = false;
  for (const sq::VulkanDeviceInfo& d : sq::VulkanBackend::listDevices())
    gpu = gpu || (d.usable() && d.isGpu());
  std::string why;
  const std::unique_ptr<sq::Backend> backend = sq::createAutomaticBackend("", why);
  EXPECT_EQ(backend->kind(), gpu ? sq::BackendKind::Vulkan : sq::BackendKind::Embree);
  EXPECT_EQ(why.empty(), gpu) << why;
}
#endif

// The same tetrahedral mesh, camera and transfer function through VTK's
// vtkUnstructuredGridVolumeRayCastMapper. It integrates each cell exactly (partial
// pre-integration); we sample at 1/4 of the mean cell size, whose error bound is
// tau * step per unit opacity (TestAnalyticImages) ~ 0.03 here, and both images are quantized
// to 8 bits (1/255 each). Hence a mean difference under 2/255 and at most 2% of the pixels
// over 12/255 (the silhouette, where VTK's and our ray origins differ by sub-pixel amounts).
TEST(AgainstVtk, MatchesVtkUnstructuredGridVolumeRayCastMapper)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = sqtest::readData("bluntfin_tet.vtu");
  ASSERT_TRUE(grid);
  grid->GetPointData()->SetActiveScalars("Density");
  double range[2];
  grid->GetPointData()->GetArray("Density")->GetRange(range);
  const double unitDistance = 0.5 * sqapp::BoundingBoxCellSize(grid) * 20.0;

  vtkNew<vtkSegmentQueryVolumeMapper> ours;
  ours->SetInputData(grid);
  ours->SetAutomaticSampleDistanceFactor(0.25);
  sqtest::VolumeScene a;
  a.setUp(ours, range, unitDistance, 160, 160, 30.0, 20.0);
  const std::vector<unsigned char> oursPixels = a.renderPixels();
  EXPECT_STREQ(ours->GetLastErrorMessage(), "");

  vtkNew<vtkUnstructuredGridVolumeRayCastMapper> theirs;
  theirs->SetInputData(grid);
  sqtest::VolumeScene b;
  b.setUp(theirs, range, unitDistance, 160, 160, 30.0, 20.0);
  const std::vector<unsigned char> theirPixels = b.renderPixels();

  const sqtest::ImageDifference d = sqtest::compareImages(oursPixels, theirPixels, 12);
  std::cout << "vs vtkUnstructuredGridVolumeRayCastMapper: mean " << d.mean << "/255, max "
            << d.maximum << "/255, over 12/255: " << 100.0 * d.fractionOver << "%\n";
  EXPECT_LT(d.mean, 2.0);
  EXPECT_LT(d.fractionOver, 0.02);
  // Not trivially equal because both are black: the volume covers a good part of the image.
  std::size_t lit = 0;
  for (std::size_t i = 0; i < theirPixels.size(); i += 3)
    lit += (theirPixels[i] + theirPixels[i + 1] + theirPixels[i + 2]) > 30 ? 1 : 0;
  EXPECT_GT(lit, theirPixels.size() / 3 / 5);
}

vtkSmartPointer<vtkUnstructuredGrid> smallGrid()
{
  return sqtest::toVtkGrid(sqtest::mixedCells(2), [](const glm::dvec3& p) { return p.x + p.z; });
}

TEST(Mapper, RebuildsTheFaceStructureOnlyWhenPointsOrCellsChange)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = smallGrid();
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(grid);
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 5.0 };
  scene.setUp(mapper, range, 1.0, 64, 64, 20.0, 10.0);
  const std::vector<unsigned char> first = scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 1);

  // New scalar values (a time step): no rebuild, but a different image.
  vtkDataArray* field = grid->GetPointData()->GetArray("field");
  for (vtkIdType i = 0; i < field->GetNumberOfTuples(); ++i)
    field->SetTuple1(i, 5.0 - field->GetTuple1(i));
  field->Modified();
  const std::vector<unsigned char> second = scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 1);
  EXPECT_GT(sqtest::compareImages(first, second, 0).mean, 0.1);

  // A new transfer function: no rebuild.
  scene.property->GetScalarOpacity()->AddPoint(2.5, 0.9);
  scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 1);

  // Moved points: rebuild.
  double p[3];
  grid->GetPoints()->GetPoint(0, p);
  grid->GetPoints()->SetPoint(0, p[0] - 0.1, p[1], p[2]);
  grid->GetPoints()->Modified();
  scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 2);

  // After releasing graphics resources the mapper builds again on the next render.
  mapper->ReleaseGraphicsResources(scene.window);
  scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 3);
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
}

// What an observer of the mapper's ProgressEvent sees during builds (VTK's pipeline pass of the
// mapper itself reports 0 and 1 without a progress text; those are left out), and an abort.
struct BuildObserver
{
  vtkSegmentQueryVolumeMapper* Mapper = nullptr;
  std::vector<double> Fractions;
  double AbortAt = 2.0; // sets AbortExecute at the first report at or past it
  void OnProgress(vtkObject*, unsigned long, void* data)
  {
    const char* text = this->Mapper->GetProgressText();
    if (!text)
    {
      return;
    }
    EXPECT_STREQ(text, "Segment query: faces and BVH");
    this->Fractions.push_back(*static_cast<double*>(data));
    if (this->Fractions.back() >= this->AbortAt)
    {
      this->Mapper->SetAbortExecute(1);
    }
  }
};

TEST(Mapper, ReportsTheBuildsProgressAndStopsItOnAbortExecute)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = smallGrid();
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(grid);
  BuildObserver observer;
  observer.Mapper = mapper;
  mapper->AddObserver(vtkCommand::ProgressEvent, &observer, &BuildObserver::OnProgress);
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 5.0 };
  scene.setUp(mapper, range, 1.0, 48, 48, 20.0, 10.0);

  scene.renderPixels();
  ASSERT_GE(observer.Fractions.size(), 5u); // the conversion, the face set's steps, the BVH
  EXPECT_EQ(observer.Fractions.front(), 0.0);
  EXPECT_EQ(observer.Fractions.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(observer.Fractions.begin(), observer.Fractions.end()));
  // No build, no report.
  observer.Fractions.clear();
  scene.renderPixels();
  EXPECT_TRUE(observer.Fractions.empty());

  // Moved points rebuild; the observer aborts halfway: nothing drawn, no build counted.
  double p[3];
  grid->GetPoints()->GetPoint(0, p);
  grid->GetPoints()->SetPoint(0, p[0] - 0.1, p[1], p[2]);
  grid->GetPoints()->Modified();
  observer.AbortAt = 0.5;
  const std::vector<unsigned char> aborted = scene.renderPixels();
  EXPECT_LT(observer.Fractions.back(), 1.0);
  EXPECT_EQ(*std::max_element(aborted.begin(), aborted.end()), 0); // the black background only
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 1);
  EXPECT_NE(std::string(mapper->GetLastErrorMessage()).find("aborted"), std::string::npos);

  // The next render builds again (AbortExecute is cleared at a build's start, as VTK's
  // executives do) and draws what a mapper that never aborted draws.
  observer.AbortAt = 2.0;
  const std::vector<unsigned char> after = scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 2);
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
  EXPECT_GT(*std::max_element(after.begin(), after.end()), 0);
  vtkNew<vtkSegmentQueryVolumeMapper> fresh; // same scene and camera
  fresh->SetInputData(grid);
  scene.volume->SetMapper(fresh);
  EXPECT_EQ(after, scene.renderPixels());
}

// The face structure is keyed by content: a new grid object, new point and cell arrays, or a
// file series read step by step (vtkXMLUnstructuredGridReader hands out new arrays each time)
// with the same points and cells reuse it; different points rebuild it.
TEST(Mapper, ReusesTheFaceStructureForTheSameContentInNewObjects)
{
  vtkSmartPointer<vtkUnstructuredGrid> first = smallGrid();
  auto copyWithField = [&](double scale) {
    vtkNew<vtkUnstructuredGrid> copy;
    copy->DeepCopy(first); // new vtkPoints, vtkCellArray and type arrays, equal content
    vtkDataArray* field = copy->GetPointData()->GetArray("field");
    for (vtkIdType i = 0; i < field->GetNumberOfTuples(); ++i)
      field->SetTuple1(i, scale * field->GetTuple1(i));
    return vtkSmartPointer<vtkUnstructuredGrid>(copy);
  };
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(first);
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 5.0 };
  scene.setUp(mapper, range, 1.0, 64, 64, 20.0, 10.0);
  const std::vector<unsigned char> firstImage = scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 1);

  vtkSmartPointer<vtkUnstructuredGrid> second = copyWithField(0.5);
  ASSERT_NE(second->GetPoints(), first->GetPoints());
  mapper->SetInputData(second);
  const std::vector<unsigned char> secondImage = scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 1);
  EXPECT_GT(sqtest::compareImages(firstImage, secondImage, 0).mean, 0.1); // the new scalars show

  // A two-step file series through one reader.
  const std::string stem = (std::filesystem::temp_directory_path() /
    ("sq_series_" + std::to_string(::getpid()))).string();
  for (int step = 0; step < 2; ++step)
  {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetInputData(step == 0 ? first : second);
    writer->SetFileName((stem + "_" + std::to_string(step) + ".vtu").c_str());
    ASSERT_EQ(writer->Write(), 1);
  }
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((stem + "_0.vtu").c_str());
  vtkNew<vtkSegmentQueryVolumeMapper> fromFiles;
  fromFiles->SetInputConnection(reader->GetOutputPort());
  fromFiles->SetScalarModeToUsePointFieldData();
  fromFiles->SelectScalarArray("field");
  scene.volume->SetMapper(fromFiles);
  const std::vector<unsigned char> step0 = scene.renderPixels();
  reader->SetFileName((stem + "_1.vtu").c_str());
  const std::vector<unsigned char> step1 = scene.renderPixels();
  EXPECT_EQ(fromFiles->GetGeometryBuildCount(), 1);
  // Each step's image is the one rendered from its grid directly (same scene, same mapper kind).
  EXPECT_LT(sqtest::compareImages(step0, firstImage, 0).mean, 1e-9);
  EXPECT_LT(sqtest::compareImages(step1, secondImage, 0).mean, 1e-9);
  std::remove((stem + "_0.vtu").c_str());
  std::remove((stem + "_1.vtu").c_str());

  // Different points in a new object: rebuilt.
  vtkSmartPointer<vtkUnstructuredGrid> moved = copyWithField(1.0);
  double p[3];
  moved->GetPoints()->GetPoint(0, p);
  moved->GetPoints()->SetPoint(0, p[0] - 0.1, p[1], p[2]);
  mapper->SetInputData(moved);
  scene.volume->SetMapper(mapper);
  scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 2);
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
  EXPECT_STREQ(fromFiles->GetLastErrorMessage(), "");
}

// The conversion reads the cell array in its own storage, 32- or 64-bit ids (VTK picks either:
// readers of Int32 files, vtkCellArray::Use32BitStorage): both give the same core mesh.
TEST(Conversion, ReadsCellArraysOf32And64BitIdsAlike)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = smallGrid();
  vtkCellArray* cells = grid->GetCells();
  vtkNew<vtkCellArray> narrow, wide;
  narrow->Use32BitStorage();
  wide->Use64BitStorage();
  for (vtkCellArray* copy : { narrow.Get(), wide.Get() })
  {
    vtkIdType size;
    const vtkIdType* ids;
    for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
    {
      cells->GetCellAtId(c, size, ids);
      copy->InsertNextCell(size, ids);
    }
  }
  ASSERT_FALSE(narrow->IsStorage64Bit());
  ASSERT_TRUE(wide->IsStorage64Bit());
  vtkNew<vtkUnstructuredGrid> narrowGrid, wideGrid;
  narrowGrid->ShallowCopy(grid);
  wideGrid->ShallowCopy(grid);
  narrowGrid->SetCells(grid->GetCellTypesArray(), narrow);
  wideGrid->SetCells(grid->GetCellTypesArray(), wide);
  const auto a = vtkSegmentQueryConversion::ConvertGrid(narrowGrid);
  const auto b = vtkSegmentQueryConversion::ConvertGrid(wideGrid);
  ASSERT_EQ(a.error, "");
  ASSERT_EQ(b.error, "");
  EXPECT_EQ(a.mesh.cellCount(), static_cast<std::size_t>(grid->GetNumberOfCells()));
  EXPECT_EQ(a.mesh.connectivity, b.mesh.connectivity);
  EXPECT_EQ(a.mesh.cellOffsets, b.mesh.cellOffsets);
  EXPECT_EQ(a.mesh.cellShapes, b.mesh.cellShapes);
  EXPECT_EQ(a.sourceCells, b.sourceCells);
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) // the grid's own ids, in order
  {
    vtkIdType size;
    const vtkIdType* ids;
    cells->GetCellAtId(c, size, ids);
    for (vtkIdType k = 0; k < size; ++k)
      EXPECT_EQ(a.mesh.cellVertices(c)[k], ids[k]);
  }
}

TEST(Mapper, ImageSampleDistanceRendersFewerRays)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(smallGrid());
  mapper->GenerateQueryCountImageOn();
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 5.0 };
  scene.setUp(mapper, range, 1.0, 80, 60, 0.0, 0.0);
  scene.renderPixels();
  ASSERT_TRUE(mapper->GetQueryCountImage());
  EXPECT_EQ(mapper->GetQueryCountImage()->GetDimensions()[0], 80);
  mapper->SetImageSampleDistance(2.0f);
  scene.renderPixels();
  EXPECT_EQ(mapper->GetQueryCountImage()->GetDimensions()[0], 40);
  EXPECT_EQ(mapper->GetQueryCountImage()->GetDimensions()[1], 30);
  EXPECT_EQ(mapper->GetLastRenderStatistics().width, 40);
}

// The CPU core's threads follow VTK's setting (vtkSMPTools, as VTK's and ParaView's own filters
// do) unless the mapper sets its own: vtkSMPTools::Initialize(1) gives a frame of one thread,
// a larger VTK count is capped at the threads the process may run on, the mapper's
// NumberOfThreads wins over both; under VTK's Sequential backend (one thread for every VTK loop,
// ParaView's Debian build) VTK_SMP_MAX_THREADS is followed where set, else every thread.
TEST(Mapper, TheThreadCountFollowsVtksSetting)
{
  const int available = sq::availableThreads();
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(smallGrid());
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 5.0 };
  scene.setUp(mapper, range, 1.0, 40, 30, 0.0, 0.0);
  const std::string backend = vtkSMPTools::GetBackend();
  ASSERT_NE(backend, "Sequential"); // the VTK this project builds against threads its loops

  vtkSMPTools::Initialize(available + 7);
  EXPECT_EQ(mapper->GetEffectiveNumberOfThreads(), available);
  mapper->SetNumberOfThreads(3);
  EXPECT_EQ(mapper->GetEffectiveNumberOfThreads(), 3);
  scene.renderPixels();
  EXPECT_EQ(mapper->GetLastRenderStatistics().threads, 3);
  mapper->SetNumberOfThreads(0);

  vtkSMPTools::Initialize(1);
  EXPECT_EQ(mapper->GetEffectiveNumberOfThreads(), 1);
  scene.renderPixels();
  EXPECT_EQ(mapper->GetLastRenderStatistics().threads, 1);

  ASSERT_TRUE(vtkSMPTools::SetBackend("Sequential"));
  ::setenv("VTK_SMP_MAX_THREADS", "1", 1);
  EXPECT_EQ(mapper->GetEffectiveNumberOfThreads(), 1);
  ::setenv("VTK_SMP_MAX_THREADS", "not a number", 1);
  EXPECT_EQ(mapper->GetEffectiveNumberOfThreads(), available);
  ::unsetenv("VTK_SMP_MAX_THREADS");
  EXPECT_EQ(mapper->GetEffectiveNumberOfThreads(), available);
  vtkSMPTools::SetBackend(backend.c_str());
  vtkSMPTools::Initialize(available);
}

// An opaque box in front of part of the volume: where it is in front, the pixel is exactly
// the box's (the volume behind it is cut by the depth buffer); elsewhere the volume shows.
TEST(Mapper, OpaqueGeometryHidesTheVolumeBehindIt)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(smallGrid());
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 5.0 };
  scene.setUp(mapper, range, 0.5, 96, 96, 0.0, 0.0);
  // The camera looks down -z at the slab [0,3]x[0,1]x[0,2]; the box covers x in [0, 1.2]
  // above the volume (z in [2.5, 3]).
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(-0.5, 1.2, -0.5, 1.5, 2.5, 3.0);
  vtkNew<vtkPolyDataMapper> cubeMapper;
  cubeMapper->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkActor> box;
  box->SetMapper(cubeMapper);
  box->GetProperty()->SetColor(0.0, 1.0, 0.0);
  box->GetProperty()->LightingOff();
  scene.renderer->AddActor(box);
  scene.renderer->ResetCamera();
  scene.renderer->ResetCameraClippingRange();
  const std::vector<unsigned char> withBox = scene.renderPixels();
  box->VisibilityOff();
  const std::vector<unsigned char> withoutBox = scene.renderPixels();
  std::size_t hidden = 0, beside = 0, changedBeside = 0;
  for (std::size_t i = 0; i < withBox.size(); i += 3)
  {
    const bool green = withBox[i] == 0 && withBox[i + 1] == 255 && withBox[i + 2] == 0;
    const bool volumeThere = withoutBox[i] + withoutBox[i + 1] + withoutBox[i + 2] > 20;
    if (green)
    {
      hidden += volumeThere ? 1 : 0;
      continue;
    }
    beside += volumeThere ? 1 : 0;
    // Beside the box the volume is composited exactly as without it (8-bit rounding: 1/255).
    for (int k = 0; k < 3; ++k)
      changedBeside += std::abs(int(withBox[i + k]) - int(withoutBox[i + k])) > 1 ? 1 : 0;
  }
  EXPECT_GT(hidden, 200u); // the box shows unblended where the volume lies behind it
  EXPECT_GT(beside, 200u); // and the volume shows beside it,
  EXPECT_EQ(changedBeside, 0u); // unchanged
  EXPECT_EQ(mapper->GetLastRenderStatistics().nanPixels, 0u);
}

// Bad input: a clear message naming the problem, no crash, nothing drawn.
TEST(Mapper, BadInputGivesAClearError)
{
  struct Case
  {
    const char* what;
    vtkSmartPointer<vtkUnstructuredGrid> grid;
    const char* expected;
  };
  std::vector<Case> cases;

  cases.push_back({ "empty grid", vtkSmartPointer<vtkUnstructuredGrid>::New(), "empty" });

  auto flat = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(0, 1, 0);
  flat->SetPoints(pts);
  vtkIdType tri[3] = { 0, 1, 2 };
  flat->InsertNextCell(VTK_TRIANGLE, 3, tri);
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(3);
  s->FillValue(1.0f);
  flat->GetPointData()->SetScalars(s);
  cases.push_back({ "no 3D cells", flat, "no 3D cells" });

  auto noScalars = smallGrid();
  noScalars->GetPointData()->Initialize();
  noScalars->GetCellData()->Initialize();
  cases.push_back({ "no scalars", noScalars, "no scalars" });

  auto badIds = smallGrid();
  vtkIdType outOfRange[4] = { 0, 1, 2, 100000 };
  badIds->InsertNextCell(VTK_TETRA, 4, outOfRange);
  cases.push_back({ "connectivity out of range", badIds, "refers to point 100000" });

  auto nanPoint = smallGrid();
  nanPoint->GetPoints()->SetPoint(3, std::numeric_limits<double>::quiet_NaN(), 0, 0);
  cases.push_back({ "NaN coordinate", nanPoint, "non-finite" });

  auto infPoint = smallGrid();
  infPoint->GetPoints()->SetPoint(5, 0, std::numeric_limits<double>::infinity(), 0);
  cases.push_back({ "infinite coordinate", infPoint, "non-finite" });

  auto shortScalars = smallGrid();
  shortScalars->GetPointData()->GetArray("field")->SetNumberOfTuples(3);
  cases.push_back({ "wrong-length scalars", shortScalars, "has 3 values, the grid needs" });

  auto nanScalars = smallGrid();
  nanScalars->GetPointData()->GetArray("field")->Fill(std::numeric_limits<double>::quiet_NaN());
  cases.push_back({ "NaN scalars", nanScalars, "is NaN or infinite" });

  // One window for all cases (each case gets a new mapper): creating X windows in quick
  // succession under Xvfb is what VTK 9.1's window code occasionally aborts on.
  sqtest::VolumeScene scene;
  for (const Case& c : cases)
  {
    vtkNew<vtkSegmentQueryVolumeMapper> mapper;
    mapper->SetInputData(c.grid);
    if (&c == &cases.front())
    {
      const double range[2] = { 0.0, 1.0 };
      scene.setUp(mapper, range, 1.0, 32, 32, 0.0, 0.0);
    }
    scene.volume->SetMapper(mapper);
    const std::vector<unsigned char> pixels = scene.renderPixels();
    const std::string message = mapper->GetLastErrorMessage();
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.what << ": '" << message << "'";
    for (unsigned char v : pixels)
      ASSERT_EQ(v, 0) << c.what << ": something was drawn";
  }
}

// Valid but degenerate input renders what it means, with a warning where nothing useful shows:
// some NaN scalars (transparent), zero opacity everywhere (invisible), full opacity everywhere
// and a constant field (one colour).
TEST(Mapper, DegenerateFieldsAndTransferFunctionsRenderWhatTheyMean)
{
  const double range[2] = { 0.0, 3.0 };
  auto grid = smallGrid();
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(grid);
  sqtest::VolumeScene scene;
  scene.setUp(mapper, range, 1.0, 48, 48, 30.0, 20.0);
  auto drawn = [](const std::vector<unsigned char>& pixels) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < pixels.size(); i += 3)
      n += (pixels[i] | pixels[i + 1] | pixels[i + 2]) != 0;
    return n;
  };
  const std::size_t normal = drawn(scene.renderPixels());
  ASSERT_GT(normal, 200u);
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");

  // A third of the values NaN: a warning that counts them, fewer pixels lit, no NaN pixel.
  vtkDataArray* field = grid->GetPointData()->GetArray("field");
  for (vtkIdType i = 0; i < field->GetNumberOfTuples(); i += 3)
    field->SetComponent(i, 0, std::numeric_limits<double>::quiet_NaN());
  field->Modified();
  const std::size_t withNaN = drawn(scene.renderPixels());
  EXPECT_NE(std::string(mapper->GetLastWarningMessage()).find("NaN or infinite values"), std::string::npos)
    << mapper->GetLastWarningMessage();
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
  EXPECT_EQ(mapper->GetLastNaNPixels(), 0);
  EXPECT_GT(withNaN, 0u);

  // Zero opacity everywhere: a warning, nothing drawn.
  auto fresh = smallGrid();
  mapper->SetInputData(fresh);
  vtkNew<vtkPiecewiseFunction> transparent;
  transparent->AddPoint(range[0], 0.0);
  transparent->AddPoint(range[1], 0.0);
  scene.property->SetScalarOpacity(transparent);
  EXPECT_EQ(drawn(scene.renderPixels()), 0u);
  EXPECT_NE(std::string(mapper->GetLastWarningMessage()).find("invisible"), std::string::npos)
    << mapper->GetLastWarningMessage();

  // Opacity 1 everywhere: the first samples hide the rest; the same pixels as before are lit.
  vtkNew<vtkPiecewiseFunction> opaque;
  opaque->AddPoint(range[0], 1.0);
  opaque->AddPoint(range[1], 1.0);
  scene.property->SetScalarOpacity(opaque);
  const std::size_t opaqueDrawn = drawn(scene.renderPixels());
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");
  EXPECT_EQ(mapper->GetLastNaNPixels(), 0);
  EXPECT_GE(opaqueDrawn, normal);

  // A constant field (zero scalar range): every lit pixel is the transfer function's colour
  // at that value times the pixel's opacity, so the channel ratios are those of that colour.
  vtkDataArray* constant = fresh->GetPointData()->GetArray("field");
  constant->Fill(0.6);
  constant->Modified();
  scene.property->SetScalarOpacity(sqapp::DefaultProperty(range, 1.0, 1.0)->GetScalarOpacity());
  const std::vector<unsigned char> pixels = scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
  EXPECT_EQ(mapper->GetLastNaNPixels(), 0);
  double rgb[3];
  scene.property->GetRGBTransferFunction()->GetColor(0.6, rgb);
  std::size_t lit = 0;
  for (std::size_t i = 0; i < pixels.size(); i += 3)
  {
    const int brightest = std::max({ pixels[i], pixels[i + 1], pixels[i + 2] });
    if (brightest < 64)
      continue; // 8-bit rounding dominates the ratios of dark pixels
    ++lit;
    const double scale = brightest / std::max({ rgb[0], rgb[1], rgb[2] });
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(pixels[i + k], scale * rgb[k], 2.0) << "pixel " << i / 3; // 8-bit rounding, twice
  }
  EXPECT_GT(lit, 50u);
}

} // namespace

namespace
{

// The window shows the mapper's computed image pixel for pixel: over a black background, each
// pixel's RGB is the float image's premultiplied RGB rounded to 8 bits (one rounding into the
// texture: at most half a step, 1/255 allowed for the framebuffer's own). VTK's display helper
// resampled by (W - 1) / W and was off by up to 0.25 at edges.
TEST(Mapper, TheWindowShowsTheComputedImagePixelForPixel)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(smallGrid());
  mapper->GenerateFloatImageOn();
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 5.0 };
  scene.setUp(mapper, range, 0.5, 97, 61, 20.0, 10.0);
  const std::vector<unsigned char> pixels = scene.renderPixels();
  vtkImageData* image = mapper->GetLastImage();
  ASSERT_TRUE(image);
  ASSERT_EQ(image->GetDimensions()[0], 97);
  ASSERT_EQ(image->GetDimensions()[1], 61);
  vtkDataArray* rgba = image->GetPointData()->GetScalars();
  int worst = 0, lit = 0;
  for (vtkIdType i = 0; i < 97 * 61; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int expected = static_cast<int>(std::lround(255.0 * std::clamp(rgba->GetComponent(i, k), 0.0, 1.0)));
      worst = std::max(worst, std::abs(expected - int(pixels[3 * i + k])));
    }
    lit += rgba->GetComponent(i, 3) > 0.05 ? 1 : 0;
  }
  EXPECT_LE(worst, 1);
  EXPECT_GT(lit, 500); // the volume covers a good part of the image
}

// Without GenerateFloatImage a frame keeps no float image (GetLastImage is nullptr) and the
// backend hands back 8 bits per channel (on a GPU a quarter of the bytes): the window shows
// the same pixels as with it, exactly on both backends (one rounding, shared::unorm8, on the
// host or in FinishFrame.comp), and the statistics are the same.
TEST(Mapper, TheFloatImageIsKeptOnlyWhenAskedForAndTheWindowIsTheSame)
{
  for (int backend : { vtkSegmentQueryVolumeMapper::BACKEND_EMBREE, vtkSegmentQueryVolumeMapper::BACKEND_VULKAN })
  {
    SCOPED_TRACE(backend == vtkSegmentQueryVolumeMapper::BACKEND_EMBREE ? "embree" : "vulkan");
    vtkNew<vtkSegmentQueryVolumeMapper> mapper;
    mapper->SetBackend(backend);
    mapper->SetInputData(smallGrid());
    sqtest::VolumeScene scene;
    const double range[2] = { 0.0, 5.0 };
    scene.setUp(mapper, range, 0.5, 97, 61, 20.0, 10.0);
    const std::vector<unsigned char> eightBits = scene.renderPixels();
    ASSERT_STREQ(mapper->GetLastErrorMessage(), "");
    EXPECT_EQ(mapper->GetLastImage(), nullptr);
    const sq::RenderStats stats = mapper->GetLastRenderStatistics();
    mapper->GenerateFloatImageOn();
    const std::vector<unsigned char> fromFloats = scene.renderPixels();
    ASSERT_NE(mapper->GetLastImage(), nullptr);
    EXPECT_EQ(eightBits, fromFloats);
    const sq::RenderStats again = mapper->GetLastRenderStatistics();
    EXPECT_EQ(stats.rays, again.rays);
    EXPECT_EQ(stats.queriesTotal, again.queriesTotal);
    EXPECT_EQ(stats.samplesTotal, again.samplesTotal);
    EXPECT_GT(stats.rays, 1000u); // the volume covers a good part of the 97 x 61 image
  }
}

// Adaptive sampling and exact integration through the mapper: the options reach the core
// (statistics say so), a new transfer function renews the macrocells and not the face structure,
// and exact integration with point query is refused with a message.
TEST(Mapper, AdaptiveSamplingAndExactIntegrationOptions)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  // x^3 over the unit box: the opacity ramp's spread differs from macrocell to macrocell.
  mapper->SetInputData(sqtest::toVtkGrid(sqtest::boxOfTetrahedra(12, glm::dvec3(0), glm::dvec3(1)),
    [](const glm::dvec3& p) { return p.x * p.x * p.x; }));
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 1.0 };
  scene.setUp(mapper, range, 0.3, 64, 64, 20.0, 10.0);
  const std::vector<unsigned char> fixed = scene.renderPixels();
  const std::uint64_t fixedSamples = mapper->GetLastRenderStatistics().samplesTotal;

  mapper->SetSamplingToAdaptive();
  const std::vector<unsigned char> adaptive = scene.renderPixels();
  EXPECT_EQ(mapper->GetLastRenderStatistics().sampling, "adaptive");
  EXPECT_LT(mapper->GetLastRenderStatistics().samplesTotal, fixedSamples);
  // The default ramp starts transparent: some space is skipped, the rest coarsened where the
  // opacity varies less; the image stays close to the fixed one (within a few 8-bit steps on
  // average; the sampling error of strides up to 8 steps).
  EXPECT_LT(sqtest::compareImages(fixed, adaptive, 0).mean, 3.0);
  scene.property->GetScalarOpacity()->AddPoint(0.5, 0.9);
  const std::vector<unsigned char> newTransfer = scene.renderPixels();
  EXPECT_EQ(mapper->GetGeometryBuildCount(), 1);
  EXPECT_GT(sqtest::compareImages(adaptive, newTransfer, 0).mean, 0.1);

  mapper->SetSamplingToFixed();
  mapper->SetIntegrationToExact();
  scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
  EXPECT_EQ(mapper->GetLastRenderStatistics().integration, "exact");

  mapper->SetTraversalMethodToPointQuery();
  scene.renderPixels();
  EXPECT_NE(std::string(mapper->GetLastErrorMessage()).find("needs segment query"), std::string::npos);
  mapper->SetIntegrationToSampled();
  scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
}

// The default look for the mapper's input: Inferno's ends at the range's ends, the opacity
// ramp from 0 to 1 over it, and the unit distance at which a ray across the box through values
// of the mean's opacity gathers an optical depth of 4: for x over the unit box (range [0, 1],
// mean 1/2 by symmetry of the grid's points) (1/2) * 1 / 4 = 1/8. Without input or scalars,
// false and an error that says which.
TEST(Mapper, TheDefaultTransferFunctionFollowsTheInputsRangeMeanAndSize)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  vtkNew<vtkVolumeProperty> property;
  EXPECT_FALSE(mapper->ApplyDefaultTransferFunction(property));
  EXPECT_NE(std::string(mapper->GetLastErrorMessage()).find("no input"), std::string::npos);

  mapper->SetInputData(sqtest::toVtkGrid(sqtest::boxOfTetrahedra(8, glm::dvec3(0), glm::dvec3(1)),
    [](const glm::dvec3& p) { return p.x; }));
  ASSERT_TRUE(mapper->ApplyDefaultTransferFunction(property));
  double rgb[3];
  property->GetRGBTransferFunction()->GetColor(0.0, rgb);
  EXPECT_NEAR(rgb[0], 0.001462, 1e-6); // Inferno's first colour (matplotlib's table)
  EXPECT_NEAR(rgb[2], 0.013866, 1e-6);
  property->GetRGBTransferFunction()->GetColor(1.0, rgb);
  EXPECT_NEAR(rgb[0], 0.988362, 1e-6); // and its last
  EXPECT_NEAR(rgb[2], 0.644924, 1e-6);
  EXPECT_DOUBLE_EQ(property->GetScalarOpacity()->GetValue(0.0), 0.0);
  EXPECT_DOUBLE_EQ(property->GetScalarOpacity()->GetValue(1.0), 1.0);
  EXPECT_NEAR(property->GetScalarOpacity()->GetValue(0.25), 0.25, 1e-12);
  EXPECT_NEAR(property->GetScalarOpacityUnitDistance(), 0.125, 1e-9);
  EXPECT_EQ(property->GetShade(), 0);

  mapper->SelectScalarArray("no such array");
  mapper->SetScalarModeToUsePointFieldData();
  EXPECT_FALSE(mapper->ApplyDefaultTransferFunction(property));
  EXPECT_NE(std::string(mapper->GetLastErrorMessage()).find("no scalars"), std::string::npos);
}

// UseJittering: on by default for sampled integration, the statistics say whether a frame was
// jittered, the image is the same every frame, and turning it off changes the image (the
// samples move) but not how many there are to within a sample per ray; exact integration
// ignores it.
TEST(Mapper, JitteringIsOnForSampledIntegrationAndTheSameEveryFrame)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(sqtest::toVtkGrid(sqtest::boxOfTetrahedra(8, glm::dvec3(0), glm::dvec3(1)),
    [](const glm::dvec3& p) { return p.x + p.y * p.z; }));
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 2.0 };
  scene.setUp(mapper, range, 0.3, 48, 48, 20.0, 10.0);
  EXPECT_TRUE(mapper->GetUseJittering());
  const std::vector<unsigned char> jittered = scene.renderPixels();
  const sq::RenderStats on = mapper->GetLastRenderStatistics();
  EXPECT_TRUE(on.jittered);
  EXPECT_NE(mapper->GetLastRenderStatisticsJSON().find("\"jittered\": true"), std::string::npos);
  EXPECT_EQ(sqtest::compareImages(jittered, scene.renderPixels(), 0).maximum, 0);

  mapper->UseJitteringOff();
  const std::vector<unsigned char> aligned = scene.renderPixels();
  const sq::RenderStats off = mapper->GetLastRenderStatistics();
  EXPECT_FALSE(off.jittered);
  EXPECT_GT(sqtest::compareImages(jittered, aligned, 0).mean, 0.0);
  const double rays = double(on.width) * on.height;
  EXPECT_NEAR(double(on.samplesTotal), double(off.samplesTotal), rays);

  mapper->UseJitteringOn();
  mapper->SetIntegrationToExact();
  scene.renderPixels();
  EXPECT_FALSE(mapper->GetLastRenderStatistics().jittered);
}

// vtkVolumeProperty's Shade through the mapper: point data is lit (the image changes, the
// statistics say so); cell data renders unshaded with a warning saying why.
TEST(Mapper, ShadeLightsPointDataAndWarnsForCellData)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(sqtest::toVtkGrid(sqtest::boxOfHexahedra(6, glm::dvec3(0), glm::dvec3(1)),
    [](const glm::dvec3& p) { return p.x * p.x + p.z; }));
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 2.0 };
  scene.setUp(mapper, range, 0.5, 64, 64, 20.0, 10.0);
  const std::vector<unsigned char> plain = scene.renderPixels();
  EXPECT_FALSE(mapper->GetLastRenderStatistics().shaded);
  scene.property->ShadeOn();
  const std::vector<unsigned char> shaded = scene.renderPixels();
  EXPECT_TRUE(mapper->GetLastRenderStatistics().shaded);
  EXPECT_GT(sqtest::compareImages(plain, shaded, 0).mean, 1.0);
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");

  mapper->SetScalarModeToUseCellFieldData();
  mapper->SelectScalarArray("cellField");
  scene.renderPixels();
  EXPECT_FALSE(mapper->GetLastRenderStatistics().shaded);
  EXPECT_NE(std::string(mapper->GetLastWarningMessage()).find("cell data has no gradient"), std::string::npos)
    << mapper->GetLastWarningMessage();
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
}

} // namespace

namespace
{

// Every vtkVolumeProperty setting the mapper does not honour is named in one warning, and the
// image is the one without it (the setting is ignored, not half applied); a property that
// sets none of them gives no warning.
TEST(Mapper, NamesTheVolumePropertySettingsItDoesNotHonour)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(sqtest::toVtkGrid(sqtest::boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1)),
    [](const glm::dvec3& p) { return p.x + p.y; }));
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 2.0 };
  scene.setUp(mapper, range, 0.5, 48, 48, 20.0, 10.0);
  const std::vector<unsigned char> plain = scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");

  // A default gradient opacity (1 everywhere) is honoured by definition: no warning.
  scene.property->GetGradientOpacity();
  scene.property->Modified();
  scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");

  vtkNew<vtkPiecewiseFunction> gradient;
  gradient->AddPoint(0.0, 0.0);
  gradient->AddPoint(1.0, 1.0);
  scene.property->SetGradientOpacity(gradient);
  scene.property->SetInterpolationTypeToNearest();
  const std::vector<unsigned char> ignored = scene.renderPixels();
  const std::string warning = mapper->GetLastWarningMessage();
  EXPECT_NE(warning.find("gradient opacity"), std::string::npos) << warning;
  EXPECT_NE(warning.find("nearest interpolation"), std::string::npos) << warning;
  EXPECT_EQ(sqtest::compareImages(plain, ignored, 0).maximum, 0);

  scene.property->DisableGradientOpacityOn();
  scene.property->SetInterpolationTypeToLinear();
  scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");
}

} // namespace

namespace
{

// AddClippingPlane on both backends against the analytic answer: a unit cube of constant
// extinction tau seen head-on through a parallel projection; every ray crosses depth 1, so exact
// integration gives opacity 1 - exp(-tau) on the kept side of the plane (x >= 0.5: the side the
// normal points to, as in VTK) and 0 on the other. The volume is also moved (vtkVolume
// SetPosition) with the plane moved along, which checks the plane's way into the mesh's frame.
// Tolerance 1e-4 of opacity: float rounding of exp and of the compositing (~1e-7 each); pixels
// within two pixels of the plane's or the cube's edge are not judged (a pixel there straddles
// the edge).
TEST(Mapper, ClippingPlanesCutTheVolumeAsTheAnalyticHalfSpace)
{
  const double tau = 0.5;
  for (int backend : { vtkSegmentQueryVolumeMapper::BACKEND_EMBREE, vtkSegmentQueryVolumeMapper::BACKEND_VULKAN })
  {
    for (double shift : { 0.0, 10.0 })
    {
      SCOPED_TRACE(std::string(backend == vtkSegmentQueryVolumeMapper::BACKEND_EMBREE ? "embree" : "vulkan") +
        ", volume moved by " + std::to_string(shift));
      vtkNew<vtkSegmentQueryVolumeMapper> mapper;
      mapper->SetBackend(backend);
      mapper->SetIntegrationToExact();
      mapper->GenerateFloatImageOn();
      mapper->SetInputData(sqtest::toVtkGrid(
        sqtest::boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1)), [](const glm::dvec3&) { return 1.0; }));
      sqtest::VolumeScene scene;
      const double range[2] = { 0.0, 2.0 };
      scene.setUp(mapper, range, 1.0, 64, 64, 0.0, 0.0);
      vtkNew<vtkPiecewiseFunction> opacity;
      opacity->AddPoint(0.0, tau);
      opacity->AddPoint(2.0, tau);
      scene.property->SetScalarOpacity(opacity);
      scene.volume->SetPosition(shift, 0.0, 0.0);
      vtkCamera* camera = scene.renderer->GetActiveCamera();
      camera->ParallelProjectionOn();
      scene.renderer->ResetCamera();
      vtkNew<vtkPlane> plane;
      plane->SetOrigin(shift + 0.5, 0.0, 0.0);
      plane->SetNormal(1.0, 0.0, 0.0);
      mapper->AddClippingPlane(plane);
      scene.renderPixels();
      ASSERT_STREQ(mapper->GetLastErrorMessage(), "");
      vtkImageData* image = mapper->GetLastImage();
      ASSERT_NE(image, nullptr);
      int dims[3];
      image->GetDimensions(dims);
      vtkDataArray* rgba = image->GetPointData()->GetScalars();
      const double margin = 2.0 / dims[0]; // two pixels, in the cube's units (the cube fills about half the view)
      int kept = 0, clipped = 0;
      for (int y = 0; y < dims[1]; ++y)
      {
        for (int x = 0; x < dims[0]; ++x)
        {
          double world[4];
          scene.renderer->SetDisplayPoint(x + 0.5, y + 0.5, 0.5);
          scene.renderer->DisplayToWorld();
          scene.renderer->GetWorldPoint(world);
          const double u = world[0] / world[3] - shift, v = world[1] / world[3];
          const double alpha = rgba->GetComponent(y * dims[0] + x, 3);
          const bool insideCube = u > 2 * margin && u < 1 - 2 * margin && v > 2 * margin && v < 1 - 2 * margin;
          if (insideCube && u > 0.5 + 2 * margin)
          {
            EXPECT_NEAR(alpha, 1.0 - std::exp(-tau), 1e-4) << "pixel " << x << ", " << y;
            ++kept;
          }
          else if (u < 0.5 - 2 * margin || !(u > -2 * margin && u < 1 + 2 * margin && v > -2 * margin && v < 1 + 2 * margin))
          {
            EXPECT_LT(alpha, 1e-6) << "pixel " << x << ", " << y;
            ++clipped;
          }
        }
      }
      EXPECT_GT(kept, 100);
      EXPECT_GT(clipped, 100);
    }
  }
}

} // namespace

namespace
{

// The renderer's lights shade the volume (not one fixed headlight): two scene lights on the
// field z of a unit cube (unit gradient n = (0, 0, 1)), a parallel projection (V, the direction
// to the viewer, the same for every ray). Per channel k the shaded float image is
// (a + d sum_i |n.L_i| D_ik) times the unshaded one plus s sum_i |n.H_i|^p S_ik times its alpha
// (Testing/Core/TestShading.cxx derives it; D, S the lights' colours times their intensities);
// tolerance 1e-5, float rounding over the samples. A switched-off light adds nothing.
TEST(Mapper, SceneLightsShadeTheVolumeAsTheClosedForm)
{
  for (int backend : { vtkSegmentQueryVolumeMapper::BACKEND_EMBREE, vtkSegmentQueryVolumeMapper::BACKEND_VULKAN })
  {
    SCOPED_TRACE(backend == vtkSegmentQueryVolumeMapper::BACKEND_EMBREE ? "embree" : "vulkan");
    vtkNew<vtkSegmentQueryVolumeMapper> mapper;
    mapper->GenerateFloatImageOn();
    mapper->SetBackend(backend);
    mapper->SetInputData(sqtest::toVtkGrid(
      sqtest::boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1)), [](const glm::dvec3& p) { return p.z; }));
    sqtest::VolumeScene scene;
    const double range[2] = { 0.0, 1.0 };
    scene.setUp(mapper, range, 0.5, 48, 48, 0.0, 30.0);
    vtkCamera* camera = scene.renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    scene.renderer->ResetCamera();
    scene.renderer->AutomaticLightCreationOff();
    scene.renderer->RemoveAllLights();
    const double directions[2][3] = { { 1.0, 0.0, 1.0 }, { 0.0, 0.6, 0.8 } };
    const double colors[2][3] = { { 1.0, 0.3, 0.2 }, { 0.2, 0.4, 1.0 } };
    const double intensities[2] = { 0.8, 0.5 };
    for (int i = 0; i < 3; ++i)
    {
      vtkNew<vtkLight> light;
      light->SetLightTypeToSceneLight();
      light->SetFocalPoint(0.0, 0.0, 0.0);
      light->SetPosition(directions[i % 2]);
      light->SetColor(colors[i % 2][0], colors[i % 2][1], colors[i % 2][2]);
      light->SetIntensity(intensities[i % 2]);
      light->SetSwitch(i < 2); // the third is off
      scene.renderer->AddLight(light);
    }
    auto floatImage = [&]() {
      scene.renderPixels();
      vtkDataArray* rgba = mapper->GetLastImage()->GetPointData()->GetScalars();
      std::vector<glm::vec4> image(rgba->GetNumberOfTuples());
      for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
        for (int k = 0; k < 4; ++k)
          image[i][k] = static_cast<float>(rgba->GetComponent(i, k));
      return image;
    };
    const std::vector<glm::vec4> plain = floatImage();
    scene.property->ShadeOn();
    scene.property->SetAmbient(0.2);
    scene.property->SetDiffuse(0.4);
    scene.property->SetSpecular(0.2);
    scene.property->SetSpecularPower(6.0);
    const std::vector<glm::vec4> shaded = floatImage();
    ASSERT_STREQ(mapper->GetLastErrorMessage(), "");
    ASSERT_TRUE(mapper->GetLastRenderStatistics().shaded);
    const glm::dvec3 n(0, 0, 1), toViewer = -glm::normalize(glm::make_vec3(camera->GetDirectionOfProjection()));
    glm::dvec3 scale(0.2), highlight(0.0);
    for (int i = 0; i < 2; ++i)
    {
      const glm::dvec3 l = glm::normalize(glm::make_vec3(directions[i])), h = glm::normalize(l + toViewer);
      const glm::dvec3 color = glm::make_vec3(colors[i]) * intensities[i];
      scale += 0.4 * std::abs(glm::dot(n, l)) * color;
      highlight += 0.2 * std::pow(std::abs(glm::dot(n, h)), 6.0) * color;
    }
    ASSERT_EQ(plain.size(), shaded.size());
    int covered = 0;
    for (std::size_t i = 0; i < plain.size(); ++i)
    {
      ASSERT_NEAR(shaded[i].a, plain[i].a, 1e-6);
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(shaded[i][k], scale[k] * plain[i][k] + highlight[k] * plain[i].a, 1e-5)
          << "pixel " << i << " channel " << k;
      covered += plain[i].a > 0.1f ? 1 : 0;
    }
    EXPECT_GT(covered, 100);
  }
}

} // namespace

namespace
{

// A multi-component array is drawn as one value (its magnitude, or the component VectorMode
// COMPONENT names) through component 0's functions, and the mapper says so where the property
// asks for more: the warning names the array and the mode it does not honour (independent
// components with a function of their own, or dependent ones); the statistics say what value
// was drawn.
// Which multi-component mode is drawn (ChooseComponentMix), named in the statistics, and the
// warning for what is not honoured: nothing for the modes VTK defines, a warning naming the
// array where the mapper draws otherwise than the property asks.
TEST(Mapper, DrawsTheMultiComponentModeThePropertyAsksForAndNamesWhatItDoesNotHonour)
{
  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  vtkSmartPointer<vtkUnstructuredGrid> grid = sqtest::toVtkGrid(
    sqtest::boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1)), [](const glm::dvec3& p) { return p.x; });
  vtkNew<vtkFloatArray> pair; // (x, 1 - x): the scene of VTK's ExerciseUnstructuredGridRayCastMapper
  pair->SetName("pair");
  pair->SetNumberOfComponents(2);
  vtkNew<vtkFloatArray> triple; // three components: no dependent mode has three
  triple->SetName("triple");
  triple->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    const double x = grid->GetPoint(i)[0];
    pair->InsertNextTuple2(x, 1.0 - x);
    triple->InsertNextTuple3(x, 1.0 - x, 0.5);
  }
  grid->GetPointData()->AddArray(pair);
  grid->GetPointData()->AddArray(triple);
  mapper->SetInputData(grid);
  sqtest::VolumeScene scene;
  const double range[2] = { 0.0, 1.0 };
  scene.setUp(mapper, range, 0.5, 32, 32, 20.0, 10.0);
  auto drawn = [&](const char* words) {
    return mapper->GetLastRenderStatisticsJSON().find(std::string("\"scalar_components\": \"") + words + "\"") !=
      std::string::npos;
  };
  scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");
  EXPECT_TRUE(drawn("one component"));

  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray("pair");
  const std::vector<unsigned char> magnitude = scene.renderPixels();
  // By its magnitude through the one function, as ParaView renders a vector array: nothing the
  // property asks for is left out.
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");
  EXPECT_TRUE(drawn("the magnitude of 2 components"));

  // A function for component 1 (VTK's test does so): independent components, drawn.
  vtkNew<vtkPiecewiseFunction> secondOpacity;
  secondOpacity->AddPoint(0.0, 0.0);
  secondOpacity->AddPoint(1.0, 0.5);
  scene.property->SetScalarOpacity(1, secondOpacity);
  const std::vector<unsigned char> independent = scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");
  EXPECT_TRUE(drawn("2 independent components, a function each"));
  EXPECT_GT(sqtest::compareImages(magnitude, independent, 0).mean, 0.5);

  // VectorMode COMPONENT asks for one component: drawn, and the unused functions named.
  mapper->SetVectorMode(vtkSegmentQueryVolumeMapper::COMPONENT);
  mapper->SetVectorComponent(1);
  scene.renderPixels();
  std::string warning = mapper->GetLastWarningMessage();
  EXPECT_NE(warning.find("array 'pair' has 2 components and is drawn as component 1 of 2 components"),
    std::string::npos) << warning;
  EXPECT_NE(warning.find("the functions and weights of its other components are not used"), std::string::npos) << warning;
  EXPECT_TRUE(drawn("component 1 of 2 components"));

  // Exact integration of independent components: integrated, nothing to say, and the image
  // that of sampling (the scene's step is a quarter of a cell: within 4/255 in the mean).
  mapper->SetVectorMode(vtkSegmentQueryVolumeMapper::MAGNITUDE);
  mapper->SetIntegrationToExact();
  const std::vector<unsigned char> exact = scene.renderPixels();
  EXPECT_STREQ(mapper->GetLastWarningMessage(), "");
  EXPECT_TRUE(drawn("2 independent components, a function each"));
  EXPECT_NE(mapper->GetLastRenderStatisticsJSON().find("\"integration\": \"exact\""), std::string::npos)
    << mapper->GetLastRenderStatisticsJSON();
  EXPECT_LT(sqtest::compareImages(exact, independent, 0).mean, 4.0);
  mapper->SetIntegrationToSampled();

  // Dependent components: two are value and opacity, drawn; three are no mode of VTK's.
  scene.property->IndependentComponentsOff();
  scene.renderPixels();
  EXPECT_TRUE(drawn("2 dependent components: value and opacity"));
  mapper->SelectScalarArray("triple");
  scene.renderPixels();
  warning = mapper->GetLastWarningMessage();
  EXPECT_NE(warning.find("array 'triple' has 3 components and is drawn as the magnitude of 3 components"),
    std::string::npos) << warning;
  EXPECT_NE(warning.find("dependent components (IndependentComponentsOff) need two components"), std::string::npos)
    << warning;
  EXPECT_STREQ(mapper->GetLastErrorMessage(), "");
}

} // namespace
