// Jittering (RenderRequest::jitter): each pixel's samples shifted by its own fraction of the
// step. Without it, every ray's samples lie at the same distances from the near plane, and a
// thin feature crossed between two of them shows as rings that line up across pixels (banding);
// with it, the error is the same size per pixel but no longer lines up, so it is grain that a
// low-pass filter averages away. Measured against the exact reference (renderExactReference).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "Backend.h"
#include "MeshGeometry.h"
#include "ReferenceRenderer.h"
#include "TestMeshes.h"

namespace
{

// A shell: the distance from the centre of a box of 8^3 x 6 tetrahedra, seen through a
// transfer function whose opacity is a narrow peak at radius 0.3 (1/e half-width 0.01), in
// perspective, with a step of 1/24: about one sample per ray in the shell's wall, so where
// the samples fall decides what a pixel shows.
struct ShellScene
{
  std::shared_ptr<const sq::MeshGeometry> geometry;
  std::shared_ptr<sq::ScalarField> field = std::make_shared<sq::ScalarField>();
  sq::TransferFunction tf;
  sq::RenderRequest request;

  ShellScene()
  {
    sq::Mesh mesh = sqtest::boxOfTetrahedra(8, glm::dvec3(0.0), glm::dvec3(1.0));
    field->setValues(sq::ScalarCentering::Point,
      sqtest::pointField(mesh, [](const glm::dvec3& p) { return glm::length(p - glm::dvec3(0.5)); }));
    geometry = sq::MeshGeometry::build(std::move(mesh));
    tf = sq::TransferFunction::ramp(field->rangeMin, field->rangeMax, glm::vec3(1.0f, 0.6f, 0.2f),
      glm::vec3(0.2f, 0.6f, 1.0f), 0.0f, 0.0f, 1024);
    for (std::size_t i = 0; i < tf.table.size(); ++i)
    {
      const double value = tf.rangeMin + (tf.rangeMax - tf.rangeMin) * double(i) / double(tf.table.size() - 1);
      tf.table[i].a = static_cast<float>(std::exp(-std::pow((value - 0.3) / 0.01, 2.0)));
    }
    tf.unitDistance = 0.1;
    const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
    request.camera = sq::Camera::lookAt(centre + glm::dvec3(0.25, -1.1, 0.4), centre, glm::dvec3(0, 0, 1), 40.0,
      0.0, 0.05, 10.0, 96, 96);
    request.step = 1.0 / 24.0;
    request.earlyTerminationOpacity = 1.0f;
  }

  std::unique_ptr<sq::Backend> backend(sq::BackendKind kind) const
  {
    std::unique_ptr<sq::Backend> b = sq::createBackend(kind);
    b->setGeometry(geometry);
    b->setScalars(field);
    b->setTransferFunction(tf);
    return b;
  }
};

struct Errors
{
  double rmse = 0.0;
  double lowPass = 0.0; // lowPassRmse over 7 x 7 pixels
};

Errors errorsOf(const sq::RenderResult& image, const sq::ReferenceImage& reference)
{
  const std::vector<double> error = sq::rgbaError(image.rgba, reference.rgba);
  Errors e;
  e.rmse = sq::lowPassRmse(error, reference.width, reference.height, 4, 0);
  e.lowPass = sq::lowPassRmse(error, reference.width, reference.height, 4, 3);
  return e;
}

class Jittering : public ::testing::TestWithParam<sq::BackendKind>
{
};

// Banding: the low-passed error against the exact reference drops with jittering on, by every
// method, while the per-pixel error stays of the same size. Measured (Embree and lavapipe alike,
// to 1e-7): low-passed 0.0202 -> 0.0036 (0.18 times), per pixel 0.0397 -> 0.0402. Allowed: under
// half the low-passed error, the per-pixel error within 1.25 times; without jittering the scene
// must band (low-passed error over 0.01), else the test could not fail.
TEST_P(Jittering, SpreadsBandsIntoGrainThatALowPassRemoves)
{
  const ShellScene scene;
  std::unique_ptr<sq::Backend> backend = scene.backend(GetParam());
  const sq::ReferenceImage reference =
    sq::renderExactReference(scene.geometry->mesh, *scene.field, scene.tf, scene.request);
  for (const sq::TraversalMethod method :
    { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
  {
    SCOPED_TRACE(sq::traversalMethodName(method));
    sq::RenderRequest request = scene.request;
    request.method = method;
    const sq::RenderResult aligned = backend->render(request);
    request.jitter = true;
    const sq::RenderResult jittered = backend->render(request);
    EXPECT_FALSE(aligned.stats.jittered);
    EXPECT_TRUE(jittered.stats.jittered);
    EXPECT_EQ(jittered.stats.nanPixels, 0u);
    EXPECT_EQ(jittered.stats.lostRays, 0u);
    const Errors before = errorsOf(aligned, reference), after = errorsOf(jittered, reference);
    std::cout << sq::backendKindName(GetParam()) << ", " << sq::traversalMethodName(method)
              << ": RMSE " << before.rmse << " -> " << after.rmse << ", low-passed " << before.lowPass << " -> "
              << after.lowPass << "\n";
    EXPECT_GT(before.lowPass, 0.01);
    EXPECT_LT(after.lowPass, 0.5 * before.lowPass);
    EXPECT_LT(after.rmse, 1.25 * before.rmse);
    // The pattern is fixed: the same frame again is the same to the bit.
    EXPECT_EQ(sqtest::largestDifference(jittered, backend->render(request)), 0.0);
  }
}

// Exact integration takes no samples: jittering changes nothing there and says so.
TEST_P(Jittering, LeavesExactIntegrationAlone)
{
  const ShellScene scene;
  std::unique_ptr<sq::Backend> backend = scene.backend(GetParam());
  sq::RenderRequest request = scene.request;
  request.integration = sq::Integration::Exact;
  const sq::RenderResult plain = backend->render(request);
  request.jitter = true;
  const sq::RenderResult asked = backend->render(request);
  EXPECT_FALSE(asked.stats.jittered);
  EXPECT_EQ(sqtest::largestDifference(plain, asked), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Backends, Jittering, ::testing::ValuesIn(sqtest::backendsHere()),
  [](const ::testing::TestParamInfo<sq::BackendKind>& info) { return std::string(sq::backendKindName(info.param)); });

} // namespace
