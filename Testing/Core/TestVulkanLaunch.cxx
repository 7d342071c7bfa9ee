// The Vulkan core's two ways to a GPU's queries (Documentation/ARCHITECTURE.md, "The Vulkan
// core"): ray queries in a compute shader and the ray-tracing pipeline, which is all NVIDIA's
// drivers offer, the pipeline's launch in the image's rows or in 8 x 8 tiles
// (VulkanOptions::tiledLaunch). lavapipe has both paths, so the one the GPUs take is checked in
// every run here too: every pixel traced once, by the same traversal, to the same image.
#include <gtest/gtest.h>

#ifdef SQ_HAVE_VULKAN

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
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point,
    sqtest::pointField(mesh, [](const glm::dvec3& p) { return p.x + p.y * p.y - p.z; }));
  const auto geometry = sq::MeshGeometry::build(std::move(mesh));
  backend->setGeometry(geometry);
  backend->setScalars(field);
  backend->setTransferFunction(sq::TransferFunction::ramp(field->rangeMin, field->rangeMax, glm::vec3(0.2f, 0.3f, 0.9f),
    glm::vec3(0.9f, 0.5f, 0.1f), 0.05f, 0.8f));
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

} // namespace

#endif // SQ_HAVE_VULKAN
