// The Vulkan core's two ways to a GPU's queries (Documentation/ARCHITECTURE.md, "The Vulkan
// core"): ray queries in a compute shader and the ray-tracing pipeline, which is all NVIDIA's
// drivers offer, the pipeline's launch in the image's rows or in 8 x 8 tiles
// (VulkanOptions::tiledLaunch). lavapipe has both paths, so the one the GPUs take is checked in
// every run here too: every pixel traced once, by the same traversal, to the same image.
#include <gtest/gtest.h>

#ifdef SQ_HAVE_VULKAN

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "MeshGeometry.h"
#include "TestMeshes.h"
#include "VulkanBackend.h"

namespace
{

// The field and transfer function every frame here shows: p.x + p.y^2 - p.z at the points, a
// colour and opacity ramp over its range.
std::shared_ptr<sq::ScalarField> testField(const sq::Mesh& mesh)
{
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point,
    sqtest::pointField(mesh, [](const glm::dvec3& p) { return p.x + p.y * p.y - p.z; }));
  return field;
}

sq::TransferFunction testTransferFunction(const sq::ScalarField& field)
{
  return sq::TransferFunction::ramp(field.rangeMin, field.rangeMax, glm::vec3(0.2f, 0.3f, 0.9f),
    glm::vec3(0.9f, 0.5f, 0.1f), 0.05f, 0.8f);
}

sq::RenderResult renderBox(sq::VulkanQueryPath path, bool tiledLaunch, bool tetrahedra, bool fastTraceStructures = false,
  std::uint64_t* validationMessages = nullptr)
{
  sq::VulkanOptions options;
  options.path = path;
  options.tiledLaunch = tiledLaunch;
  options.fastTraceStructures = fastTraceStructures;
  options.validation = validationMessages != nullptr;
  const std::unique_ptr<sq::VulkanBackend> backend = sqtest::vulkanBackend(options);
  // 13 x 11 tiles and a part: a launch of whole tiles with pixels past the image's edges.
  sq::Mesh mesh = tetrahedra ? sqtest::boxOfTetrahedra(6, glm::dvec3(0.0), glm::dvec3(1.0))
                             : sqtest::boxOfHexahedra(6, glm::dvec3(0.0), glm::dvec3(1.0));
  const auto field = testField(mesh);
  const auto geometry = sq::MeshGeometry::build(std::move(mesh));
  backend->setGeometry(geometry);
  backend->setScalars(field);
  backend->setTransferFunction(testTransferFunction(*field));
  sq::RenderRequest request;
  const glm::dvec3 centre = glm::dvec3(0.5) - geometry->mesh.origin;
  request.camera = sq::Camera::lookAt(centre + glm::dvec3(1.9, -1.4, 1.2), centre, glm::dvec3(0, 0, 1), 30.0, 0.0, 0.1,
    10.0, 101, 91);
  request.step = 0.25 * geometry->meanCellSize;
  sq::RenderResult result = backend->render(request);
  result.stats.device = sq::vulkanQueryPathName(backend->queryPath());
  if (validationMessages)
    *validationMessages = backend->validationMessages();
  return result;
}

TEST(VulkanLaunch, TheRayTracingPipelineInRowsOrTilesRendersAsTheRayQueries)
{
  for (bool tetrahedra : { true, false })
  {
    SCOPED_TRACE(tetrahedra ? "tetrahedral layout" : "general layout");
    // A device without ray queries (NVIDIA's drivers): the tiled launch against the rows.
    sq::RenderResult queries;
    try
    {
      queries = renderBox(sq::VulkanQueryPath::RayQuery, false, tetrahedra);
    }
    catch (const std::runtime_error& e)
    {
      std::cout << "no ray-query path here (" << e.what() << "): the pipeline's launches compared\n";
      queries = renderBox(sq::VulkanQueryPath::Pipeline, false, tetrahedra);
    }
    ASSERT_GT(queries.stats.samplesTotal, 0u);
    for (bool tiled : { false, true })
    {
      const sq::RenderResult pipeline = renderBox(sq::VulkanQueryPath::Pipeline, tiled, tetrahedra);
      SCOPED_TRACE(tiled ? "pipeline, tiled launch" : "pipeline, launch in rows");
      EXPECT_EQ(pipeline.stats.device, "pipeline");
      EXPECT_EQ(pipeline.stats.rays, queries.stats.rays);
      EXPECT_EQ(pipeline.stats.samplesTotal, queries.stats.samplesTotal);
      EXPECT_EQ(pipeline.stats.queriesTotal, queries.stats.queriesTotal);
      EXPECT_EQ(pipeline.stats.walkedCells, queries.stats.walkedCells);
      EXPECT_EQ(pipeline.stats.lostRays, 0u);
      // The same traversal over the same structure; two programs, whose float math a compiler
      // may contract otherwise: a few ulps (lavapipe: equal to the bit).
      EXPECT_LE(sqtest::largestDifference(pipeline, queries), 1e-6);
    }
  }
}

// The acceleration structures built with the driver's low-memory hint (the default) and for
// fast tracing alone (VulkanOptions::fastTraceStructures): both builds valid to the Khronos
// validation layer (the hints' combinations are restricted: fast trace and fast build exclude
// each other), and both answer every query alike: the hints change how a driver lays out its
// structure, never which triangle is closest. lavapipe ignores the hint (its structures are the
// same size); on NVIDIA they differ by a tenth (Bench/VULKAN_GPU.md).
TEST(VulkanStructures, LowMemoryAndFastTraceBuildsAnswerEveryQueryAlike)
{
  // One layout: both build their structures through the same hints (Scene::buildStructure).
  const bool tetrahedra = true;
  std::uint64_t messages[2] = { 0, 0 };
  sq::RenderResult results[2];
  for (int fastTrace = 0; fastTrace < 2; ++fastTrace)
    results[fastTrace] = renderBox(sq::VulkanQueryPath::Auto, false, tetrahedra, fastTrace == 1, &messages[fastTrace]);
  EXPECT_EQ(messages[0], 0u) << "low-memory build";
  EXPECT_EQ(messages[1], 0u) << "fast-trace build";
  ASSERT_GT(results[0].stats.samplesTotal, 0u);
  EXPECT_EQ(results[1].stats.queriesTotal, results[0].stats.queriesTotal);
  EXPECT_EQ(results[1].stats.samplesTotal, results[0].stats.samplesTotal);
  EXPECT_EQ(results[1].stats.walkedCells, results[0].stats.walkedCells);
  EXPECT_EQ(results[1].stats.lostRays, 0u);
  // The same kernel over the same triangles: equal to the bit.
  EXPECT_EQ(sqtest::largestDifference(results[0], results[1]), 0.0);
}

// A backend on the ray-tracing pipeline path with the split walk's given rounds of queries (0:
// off, one traversal kernel).
std::unique_ptr<sq::VulkanBackend> splitBackend(int splitRounds)
{
  sq::VulkanOptions options;
  options.path = sq::VulkanQueryPath::Pipeline;
  options.splitWalk = splitRounds > 0;
  options.splitRounds = std::max(1, splitRounds);
  options.splitGeneralLayout = true; // hexahedra and mixed cells too
  return sqtest::vulkanBackend(options);
}

// The split walk (Shaders/Traversal.glsl): a compute kernel walks each ray until it needs a
// query, a ray-tracing kernel answers the queries in rounds, the traversal kernel finishes the
// rest. Each ray resumes at the query it stopped for, so the frame is the one traversal kernel's:
// the same queries, samples and walked cells, the same image. On a convex box of tetrahedra
// (two queries a ray: its entry, and past its exit whether it enters again), on the U shape of
// hexahedra (rays that leave the mesh and enter it again: more queries than rounds, so the
// finisher takes over) with adaptive sampling, jittering and shading, and on mixed cells cut by
// a clipping plane; one round of queries and three.
TEST(VulkanSplitWalk, RendersAsTheOneTraversalKernel)
{
  struct Case
  {
    const char* name;
    sq::Mesh mesh;
    int variant; // 0 fixed steps, 1 adaptive sampling jittered and shaded, 2 a clipping plane
  };
  const int rounds[3] = { 0, 1, 3 }; // 0: the one traversal kernel, the reference
  std::unique_ptr<sq::VulkanBackend> backends[3];
  for (int b = 0; b < 3; ++b)
    backends[b] = splitBackend(rounds[b]);
  Case cases[] = { { "box of tetrahedra, fixed steps", sqtest::boxOfTetrahedra(6, glm::dvec3(0.0), glm::dvec3(1.0)), 0 },
    { "U shape of hexahedra, adaptive, jittered, shaded", sqtest::uShape(4), 1 },
    { "mixed cells, a clipping plane", sqtest::mixedCells(4), 2 } };
  for (Case& c : cases)
  {
    SCOPED_TRACE(c.name);
    const auto field = testField(c.mesh);
    const auto geometry = sq::MeshGeometry::build(std::move(c.mesh));
    for (const auto& backend : backends)
    {
      backend->setGeometry(geometry);
      backend->setScalars(field);
      backend->setTransferFunction(testTransferFunction(*field));
    }
    const glm::dvec3 lower = geometry->boundsLower, upper = geometry->boundsUpper, centre = 0.5 * (lower + upper);
    const double size = glm::length(upper - lower);
    const int variant = c.variant;
    sq::RenderRequest request;
    request.method = sq::TraversalMethod::Hybrid;
    request.camera = sq::Camera::lookAt(centre + size * glm::dvec3(0.9, -0.7, 0.6), centre, glm::dvec3(0, 0, 1), 35.0,
      0.0, 0.01 * size, 10.0 * size, 67, 59);
    request.step = 0.25 * geometry->meanCellSize;
    request.queryCounts = true;
    if (variant == 1)
    {
      request.sampling = sq::Sampling::Adaptive;
      request.jitter = true;
      request.shading.enabled = true;
    }
    if (variant == 2)
    {
      const glm::dvec3 normal = glm::normalize(glm::dvec3(1.0, 0.3, 0.2)); // through the centre
      request.clipPlanes.push_back(glm::dvec4(normal, -glm::dot(normal, centre)));
    }
    const sq::RenderResult whole = backends[0]->render(request);
    ASSERT_EQ(whole.stats.deviceSplitRounds, 0);
    ASSERT_GT(whole.stats.samplesTotal, 0u);
    for (int b = 1; b < 3; ++b)
    {
      SCOPED_TRACE(std::to_string(rounds[b]) + " rounds of queries");
      const sq::RenderResult split = backends[b]->render(request);
      EXPECT_EQ(split.stats.deviceSplitRounds, rounds[b]);
      EXPECT_EQ(split.stats.lostRays, whole.stats.lostRays);
      // lavapipe compiles both kernels with one compiler to the same float operations: the same
      // counts, pixel for pixel. A GPU's driver compiles a compute and a ray-tracing stage
      // apart and may contract their float math otherwise, so that a ray at a face's tolerance
      // locates or walks differently: within 0.5% (an NVIDIA H100: 3011 queries against 3006,
      // 41951 samples against 41958).
      const double slack = backends[b]->device().isGpu() ? 0.005 : 0.0;
      const auto near = [slack](std::uint64_t a, std::uint64_t e) {
        return std::abs(static_cast<double>(a) - static_cast<double>(e)) <= slack * static_cast<double>(e);
      };
      EXPECT_PRED2(near, split.stats.queriesTotal, whole.stats.queriesTotal);
      EXPECT_PRED2(near, split.stats.samplesTotal, whole.stats.samplesTotal);
      EXPECT_PRED2(near, split.stats.walkedCells, whole.stats.walkedCells);
      EXPECT_PRED2(near, split.stats.tieRuleQueries, whole.stats.tieRuleQueries);
      ASSERT_EQ(split.queryCounts.size(), whole.queryCounts.size());
      std::size_t differing = 0;
      for (std::size_t i = 0; i < whole.queryCounts.size(); ++i)
        differing += split.queryCounts[i] != whole.queryCounts[i] || split.sampleCounts[i] != whole.sampleCounts[i];
      EXPECT_LE(static_cast<double>(differing), slack * static_cast<double>(whole.queryCounts.size()));
      // The same traversal in two programs (a compute and a ray-tracing kernel), whose float
      // math a compiler may contract otherwise, and a resumed hexahedron's Newton iteration
      // started from the cell's centre instead of the last sample's point (its tolerance,
      // 1e-5 of the cell, moves a sample's value by about that): 1e-4 of a colour.
      EXPECT_LE(sqtest::largestDifference(split, whole), 1e-4);
    }
  }
}

// By default the split walk takes only meshes in the tetrahedral layout: on a GPU it lost on
// mixed cells (VulkanOptions::splitGeneralLayout). The same frame of a box of tetrahedra splits,
// of mixed cells not.
TEST(VulkanSplitWalk, TakesTetrahedralMeshesByDefault)
{
  sq::VulkanOptions options;
  options.path = sq::VulkanQueryPath::Pipeline;
  const std::unique_ptr<sq::VulkanBackend> backend = sqtest::vulkanBackend(options);
  for (const bool tetrahedra : { true, false })
  {
    sq::Mesh mesh = tetrahedra ? sqtest::boxOfTetrahedra(3, glm::dvec3(0.0), glm::dvec3(1.0)) : sqtest::mixedCells(2);
    const auto field = testField(mesh);
    const auto geometry = sq::MeshGeometry::build(std::move(mesh));
    backend->setGeometry(geometry);
    backend->setScalars(field);
    backend->setTransferFunction(testTransferFunction(*field));
    const glm::dvec3 lower = geometry->boundsLower, upper = geometry->boundsUpper;
    sq::RenderRequest request;
    request.method = sq::TraversalMethod::Hybrid;
    request.camera = sq::Camera::lookAt(upper + (upper - lower), 0.5 * (lower + upper), glm::dvec3(0, 0, 1), 35.0,
      0.0, 0.01, 100.0, 16, 16);
    request.step = 0.25 * geometry->meanCellSize;
    const sq::RenderResult result = backend->render(request);
    EXPECT_GT(result.stats.samplesTotal, 0u) << (tetrahedra ? "tetrahedra" : "mixed cells");
    EXPECT_EQ(result.stats.deviceSplitRounds, tetrahedra ? options.splitRounds : 0)
      << (tetrahedra ? "tetrahedra" : "mixed cells");
  }
}

} // namespace

#endif // SQ_HAVE_VULKAN
