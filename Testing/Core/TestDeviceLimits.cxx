// The Vulkan core past what one device buffer may hold (Documentation/ARCHITECTURE.md, "Device
// limits"): a mesh whose arrays are larger is split into chunks and its triangles into several
// acceleration structures, and renders as it does whole; what cannot be split is refused by
// name. A test-only cap (VulkanOptions::bufferLimitForTesting) puts a small mesh past it.
#include <gtest/gtest.h>

#ifdef SQ_HAVE_VULKAN

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "MeshGeometry.h"
#include "TestMeshes.h"
#include "VulkanBackend.h"

namespace
{

// Bytes: the arrays below need 2 to 12 chunks of it; the largest fixed table, the
// pre-integration table (256 x 256 floats), just fits.
constexpr std::uint64_t Cap = 256 * 1024;

struct Scene
{
  std::shared_ptr<const sq::MeshGeometry> geometry;
  std::shared_ptr<sq::ScalarField> field = std::make_shared<sq::ScalarField>();
  sq::TransferFunction transferFunction;
  sq::RenderRequest request;
};

// A box of 93,750 Kuhn tetrahedra (the tetrahedral layout: 17,576 points, 281,216 bytes as
// vec4; about 190,000 faces of 8 bytes, 93,750 cell records and as many four cell-face entries
// of 16 bytes: 2 to 6 chunks), or of 15,625 hexahedra (the general layout: 97,500 triangle
// records of 32 bytes, 48,750 faces and 15,625 cells of 16 bytes: 3 to 12 chunks): every array
// but the scalars is past the cap, the points too, so each acceleration structure gets its own
// vertices.
Scene boxScene(sq::ScalarCentering centering, bool tetrahedra = true)
{
  Scene scene;
  sq::Mesh mesh = tetrahedra ? sqtest::boxOfTetrahedra(25, glm::dvec3(0.0), glm::dvec3(1.0))
                             : sqtest::boxOfHexahedra(25, glm::dvec3(0.0), glm::dvec3(1.0));
  const auto f = [](const glm::dvec3& p) { return std::sin(4.0 * p.x) + p.y * p.z; };
  scene.field->setValues(centering,
    centering == sq::ScalarCentering::Point ? sqtest::pointField(mesh, f) : sqtest::cellField(mesh, f));
  scene.geometry = sq::MeshGeometry::build(std::move(mesh));
  scene.transferFunction = sq::TransferFunction::ramp(scene.field->rangeMin, scene.field->rangeMax,
    glm::vec3(0.1f, 0.2f, 0.9f), glm::vec3(0.9f, 0.3f, 0.1f), 0.05f, 0.9f);
  scene.transferFunction.unitDistance = 0.5;
  const glm::dvec3 centre(0.5);
  scene.request.camera = sq::Camera::lookAt(centre + glm::dvec3(1.2, -2.1, 1.4), centre, glm::dvec3(0, 0, 1), 30.0,
    0.0, 0.1, 10.0, 48, 48); // 48 x 48 pixels: 36,864 bytes of float colour
  scene.request.step = 0.25 * scene.geometry->meanCellSize;
  return scene;
}

void give(sq::Backend& backend, const Scene& scene)
{
  backend.setGeometry(scene.geometry);
  backend.setScalars(scene.field);
  backend.setTransferFunction(scene.transferFunction);
}

// With the validation layer where it is installed (everywhere the project's install script
// ran; not on a bare GPU host).
std::unique_ptr<sq::VulkanBackend> vulkan(std::uint64_t cap, bool validation)
{
  sq::VulkanOptions options;
  options.validation = validation;
  options.bufferLimitForTesting = cap;
  return sqtest::vulkanBackend(options);
}

// Split and whole: the same samples in the same cells, the same queries, and the same image.
// Three kernels read every array and the structures' hits between them (each kernel is a
// pipeline compiled twice, a second or two each on lavapipe): hybrid sampled (the walk),
// segment query with exact integration (the exit face's values) on point data, point query on
// cell data.
TEST(VulkanDeviceLimits, AMeshPastTheLimitIsSplitAndRendersAsWhole)
{
  const std::unique_ptr<sq::VulkanBackend> whole = vulkan(0, false), split = vulkan(Cap, true);
  struct Kernel
  {
    sq::ScalarCentering centering;
    sq::TraversalMethod method;
    sq::Integration integration;
  };
  const Kernel kernels[] = {
    { sq::ScalarCentering::Point, sq::TraversalMethod::Hybrid, sq::Integration::Sampled },
    { sq::ScalarCentering::Point, sq::TraversalMethod::Segment, sq::Integration::Exact },
    { sq::ScalarCentering::Cell, sq::TraversalMethod::Point, sq::Integration::Sampled },
  };
  for (bool tetrahedra : { true, false })
  for (const Kernel& kernel : kernels)
  {
    Scene scene = boxScene(kernel.centering, tetrahedra);
    give(*whole, scene);
    give(*split, scene);
    const sq::VulkanMeshLayout wholeLayout = whole->meshLayout(), splitLayout = split->meshLayout();
    EXPECT_EQ(wholeLayout.chunkBytes, 0u);
    EXPECT_EQ(wholeLayout.mostChunks, 1u);
    EXPECT_EQ(wholeLayout.accelerationStructures, 1u);
    EXPECT_EQ(splitLayout.bufferLimit, Cap);
    EXPECT_EQ(splitLayout.chunkBytes, Cap);
    EXPECT_GT(splitLayout.mostChunks, tetrahedra ? 4u : 10u);
    EXPECT_GT(splitLayout.accelerationStructures, 10u);
    scene.request.method = kernel.method;
    scene.request.integration = kernel.integration;
    const sq::RenderResult a = whole->render(scene.request), b = split->render(scene.request);
    const std::string what = std::string(sq::traversalMethodName(kernel.method)) +
      (kernel.integration == sq::Integration::Exact ? " exact" : " sampled") +
      (tetrahedra ? ", tetrahedral layout" : ", general layout");
    EXPECT_EQ(a.stats.deviceLayout, tetrahedra ? "tetrahedral" : "general") << what;
    // The arrays and nothing more (SqShared.h, SqTetrahedralLayout.h): the tetrahedral layout
    // a point, a face record of 8 bytes, a cell record and four cell-face entries; the general
    // one the triangle records, the face and cell records, the connectivity and the cell faces.
    const sq::FaceSet& fs = scene.geometry->faces;
    const std::uint64_t points = scene.geometry->mesh.pointCount(), cells = scene.geometry->mesh.cellCount();
    // The tetrahedral layout's two empty arrays are each a buffer of 16 bytes (Context::createBuffer's least).
    EXPECT_EQ(a.stats.deviceMeshBytes, tetrahedra
        ? 16 * points + 8 * fs.faces.size() + 32 * cells + 2 * 16
        : 16 * points + 32 * fs.triangles.size() + 16 * fs.faces.size() + 16 * cells +
          4 * scene.geometry->mesh.connectivity.size() + 4 * fs.cellFaces.size()) << what;
    EXPECT_EQ(b.stats.deviceMeshBytes, a.stats.deviceMeshBytes) << what;
    EXPECT_GT(a.stats.samplesTotal, 0u) << what;
    EXPECT_EQ(b.stats.samplesTotal, a.stats.samplesTotal) << what;
    EXPECT_EQ(b.stats.queriesTotal, a.stats.queriesTotal) << what;
    EXPECT_EQ(b.stats.cellsCrossed, a.stats.cellsCrossed) << what;
    EXPECT_EQ(b.stats.walkedCells, a.stats.walkedCells) << what;
    EXPECT_EQ(b.stats.lostRays, 0u) << what;
    // The structures hold the same float triangles: each query's answer, and so every
    // sample, is the same as from one structure. The colours equal to a few float ulps: the
    // chunked accessors make another program, whose float math a GPU's compiler may contract
    // otherwise (lavapipe: equal to the bit; an NVIDIA H200: 6e-8 for exact integration).
    EXPECT_LE(sqtest::largestDifference(a, b), 1e-6) << what;
  }
  EXPECT_EQ(split->validationMessages(), 0u) << split->lastValidationMessage();
}

// An array that would need more chunks than the shaders address is refused before anything
// goes to the device, naming the mesh, the array and the limit; the backend goes on.
TEST(VulkanDeviceLimits, AMeshThatCannotBeSplitIsRefusedByName)
{
  const std::unique_ptr<sq::VulkanBackend> backend = vulkan(16 * 1024, false); // face records: ~93 chunks
  const Scene scene = boxScene(sq::ScalarCentering::Point);
  try
  {
    backend->setGeometry(scene.geometry);
    FAIL() << "a mesh needing more than SQ_MAX_CHUNKS chunks was taken";
  }
  catch (const std::runtime_error& e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find("93750 cells"), std::string::npos) << message;
    EXPECT_NE(message.find("face records"), std::string::npos) << message;
    EXPECT_NE(message.find("16384"), std::string::npos) << message;
  }
  Scene small = boxScene(sq::ScalarCentering::Point);
  small.geometry = sq::MeshGeometry::build(sqtest::boxOfTetrahedra(2, glm::dvec3(0.0), glm::dvec3(1.0)));
  small.field->setValues(sq::ScalarCentering::Point,
    std::vector<float>(small.geometry->mesh.pointCount(), 1.0f));
  small.request.camera.width = small.request.camera.height = 16;
  give(*backend, small);
  EXPECT_GT(backend->render(small.request).stats.samplesTotal, 0u);
}

// An image whose colour buffer is past the limit: an error naming the image's size, and the
// next frame of a size that fits renders.
TEST(VulkanDeviceLimits, AnImagePastTheLimitIsRefusedByName)
{
  const std::unique_ptr<sq::VulkanBackend> backend = vulkan(Cap, false);
  Scene scene = boxScene(sq::ScalarCentering::Point);
  give(*backend, scene);
  scene.request.camera.width = scene.request.camera.height = 160; // 409,600 bytes of float colour
  try
  {
    backend->render(scene.request);
    FAIL() << "an image past the buffer limit was rendered";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("160 x 160 pixels"), std::string::npos) << e.what();
  }
  scene.request.camera.width = scene.request.camera.height = 48;
  EXPECT_GT(backend->render(scene.request).stats.samplesTotal, 0u);
}

} // namespace

#endif
