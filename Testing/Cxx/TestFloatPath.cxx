// What stays mirrored between the cores, kept honest (Documentation/ARCHITECTURE.md, "Where the
// CPU and the GPU mirror each other"): per pixel, the traversal's float path on the CPU
// (FloatPath.h: the shared headers in float over the GPU's own records, with Embree's query)
// and the Vulkan core on lavapipe make the same queries, take the same samples and walk into
// the same cells, on the bundled meshes and the hard cases, by every method, sampled and exact.
#include <gtest/gtest.h>

#ifdef SQ_HAVE_VULKAN

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>

#include "FloatPath.h"
#include "HardCaseScenes.h"
#include "VtkTestScenes.h"
#include "VulkanBackend.h"

namespace
{

struct Scene
{
  std::string name;
  std::shared_ptr<const sq::MeshGeometry> geometry;
  std::shared_ptr<sq::ScalarField> field;
  sq::Camera camera;
  double step = 0.0;
};

Scene bundled(const std::string& file)
{
  Scene scene;
  scene.name = file;
  sq::Mesh mesh;
  scene.field = std::make_shared<sq::ScalarField>();
  EXPECT_TRUE(sqtest::readDataForCore(file, mesh, *scene.field));
  scene.geometry = sq::MeshGeometry::build(std::move(mesh));
  scene.camera = sqtest::orbitCamera(scene.geometry->mesh, glm::dvec3(0.9, -1.3, 0.8), 48).build();
  scene.step = 0.5 * scene.geometry->meanCellSize; // sq-render's default
  return scene;
}

Scene hardCase(const std::string& name)
{
  const sqtest::HardCase c = sqtest::makeHardCase(name);
  Scene scene;
  scene.name = name;
  scene.geometry = sq::MeshGeometry::build(sq::Mesh(c.mesh));
  scene.field = std::make_shared<sq::ScalarField>(c.field);
  scene.camera = c.camera.build();
  scene.step = c.step;
  return scene;
}

// Per pixel, the float path's counts against lavapipe's, by every method, sampled and exact. What
// can part them is the query: Embree's and lavapipe's ray-triangle tests round a hit's distance
// apart in its last bits and answer a ray exactly through an edge each its own way. Sampled
// frames take their samples at fixed distances, so a query's rounding rarely moves one: measured
// at most 1 pixel of 2,304 (can.vtu, Wedge.vtu, hexa.vtk); allowed 0.2%. Exact integration starts
// each query from the last one's hit distance plus two face tolerances, where a rounding can move
// a query across a face: measured at most 1.4% of the pixels (can.vtu's curved cells), each by one
// or two queries and segments; allowed 2%, by at most 2 of each count. A drift in what the GPU
// mirrors (its accessors, its rays) moves counts in most pixels.
void compare(const Scene& scene, sq::EmbreeBackend& embree, sq::VulkanBackend& vulkan)
{
  embree.setGeometry(scene.geometry);
  vulkan.setGeometry(scene.geometry);
  vulkan.setScalars(scene.field);
  // Transparent throughout: no ray stops early, and the counts are the traversal's alone.
  vulkan.setTransferFunction(sq::TransferFunction::ramp(scene.field->rangeMin, scene.field->rangeMax,
    glm::vec3(1.0f), glm::vec3(1.0f), 0.0f, 0.0f));
  for (sq::TraversalMethod method :
    { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
  {
    for (sq::Integration integration : { sq::Integration::Sampled, sq::Integration::Exact })
    {
      if (integration == sq::Integration::Exact && method == sq::TraversalMethod::Point)
        continue;
      sq::RenderRequest request;
      request.camera = scene.camera;
      request.step = scene.step;
      request.method = method;
      request.integration = integration;
      request.queryCounts = true;
      const sq::RenderResult gpu = vulkan.render(request);
      const sqtest::PixelCounters cpu = sqtest::traceFloatPath(embree, *scene.geometry, request);
      std::size_t differ = 0;
      std::int64_t farthest = 0;
      std::uint64_t samples = 0;
      for (std::size_t i = 0; i < cpu.queries.size(); ++i)
      {
        const std::int64_t apart = std::max({ std::llabs(std::int64_t(cpu.queries[i]) - gpu.queryCounts[i]),
          std::llabs(std::int64_t(cpu.samples[i]) - gpu.sampleCounts[i]),
          std::llabs(std::int64_t(cpu.walked[i]) - gpu.walkedCounts[i]) });
        differ += apart > 0 ? 1 : 0;
        farthest = std::max(farthest, apart);
        samples += cpu.samples[i];
      }
      const std::string what = scene.name + " " + sq::traversalMethodName(method) +
        (integration == sq::Integration::Exact ? " exact" : "");
      const double allowed = integration == sq::Integration::Exact ? 0.02 : 0.002;
      EXPECT_GT(samples, 0u) << what;
      EXPECT_LE(double(differ), allowed * double(cpu.queries.size())) << what;
      EXPECT_LE(farthest, 2) << what;
      std::cout << "| " << what << " | " << differ << " of " << cpu.queries.size() << " pixels differ | by "
                << farthest << " at the most |\n";
    }
  }
}

TEST(FloatPath, CountsAsLavapipeOnTheBundledMeshesAndTheHardCases)
{
  sq::EmbreeBackend embree;
  sq::VulkanBackend vulkan;
  for (const char* file : { "tetraMesh.vtk", "hexa.vtk", "post.vtk", "can.vtu", "Wedge.vtu", "PentaHexa.vtk" })
    compare(bundled(file), embree, vulkan);
  // Not the cases whose rays run exactly through vertices and along edges by construction
  // (HARD_CASES.md): there the two queries answer the ties each their own way in most pixels
  // (the GPU's samples on the aligned boxes' faces fall the other side of the CPU's, before the
  // traversal was written once too), which is those cases' ambiguity, checked against the
  // reference by the hard-case suite.
  for (const std::string& name : sqtest::hardCaseNames())
  {
    if (name.rfind("aligned_", 0) != 0 && name != "diagonal_through_vertices")
      compare(hardCase(name), embree, vulkan);
  }
}

} // namespace

#endif
