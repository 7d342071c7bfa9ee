// Images with known answers (pbrt-v4's habit: analytic scenes checked over every method).
//
// Opacity model (TransferFunction.h): attenuation tau = opacity / unitDistance, a sample of
// step D has alpha = 1 - exp(-tau D), colors are composited front to back, premultiplied.
#include <gtest/gtest.h>

#include <cmath>

#include "EmbreeBackend.h"
#include "MeshGeometry.h"
#include "TestMeshes.h"

namespace
{

struct Case
{
  const char* name;
  sq::Mesh (*mesh)();
  sq::TraversalMethod method;
};

sq::Mesh unitBoxHexahedra() { return sqtest::boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1)); }
sq::Mesh unitBoxTetrahedra() { return sqtest::boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1)); }

class AnalyticImage : public ::testing::TestWithParam<Case>
{
};


// A constant-density block: every pixel's opacity is 1 - exp(-tau L), L the exact path length.
TEST_P(AnalyticImage, ConstantDensityBlockGivesBeerLambertOpacity)
{
  const Case c = GetParam();
  sq::Mesh mesh = c.mesh();
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, std::vector<float>(mesh.pointCount(), 1.0f));
  const glm::dvec3 origin = mesh.origin;
  auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  backend.setScalars(field);
  const double tau = 1.5;
  sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(1), glm::vec3(1), 0.75f, 0.75f);
  tf.unitDistance = 0.75 / tau;
  backend.setTransferFunction(tf);

  sq::RenderRequest request;
  // An oblique orthographic view, so that path lengths vary from pixel to pixel.
  const glm::dvec3 centre = glm::dvec3(0.5) - origin;
  request.camera = sq::Camera::lookAt(centre + glm::dvec3(2.0, 1.3, 2.6), centre, glm::dvec3(0, 0, 1),
    0.0, 2.2, 0.1, 10.0, 64, 64);
  request.method = c.method;
  request.step = 1.0 / 128.0;
  request.earlyTerminationOpacity = 1.0f; // compare the full attenuation, no early stop
  const sq::RenderResult result = backend.render(request);

  // With samples at multiples of the step, a chord of length L holds floor(L/D) or ceil(L/D)
  // samples: the sampled path length is within one step D of L, so the opacity is within
  // |d/dL (1 - exp(-tau L))| * D <= tau * D. Float compositing adds < 1e-5.
  const double tolerance = tau * request.step + 1e-5;
  const glm::dvec3 lower = -origin, upper = glm::dvec3(1.0) - origin;
  int covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
    {
      const sq::Ray ray = request.camera.pixelRay(x, y);
      const double expected = 1.0 - std::exp(-tau * sqtest::chord(ray, lower, upper));
      const glm::vec4 pixel = result.rgba[y * 64 + x];
      ASSERT_NEAR(pixel.a, expected, tolerance) << c.name << " pixel " << x << "," << y;
      ASSERT_NEAR(pixel.r, pixel.a, 1e-6); // white emission, premultiplied
      covered += expected > 0.0 ? 1 : 0;
    }
  EXPECT_GT(covered, 64 * 64 / 4);
  EXPECT_EQ(result.stats.lostRays, 0u);
  EXPECT_EQ(result.stats.nanPixels, 0u);
}

// A linear field along the view with a linear gray ramp and constant attenuation:
// C = integral_0^1 c(s) tau exp(-tau s) ds with c(s) = 1 - s, i.e. C = 1 - (1 - exp(-tau)) / tau.
TEST_P(AnalyticImage, LinearFieldMatchesTheExactEmissionAbsorptionIntegral)
{
  const Case c = GetParam();
  sq::Mesh mesh = c.mesh();
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, [](const glm::dvec3& p) { return p.z; }));
  const glm::dvec3 origin = mesh.origin;
  auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  backend.setScalars(field);
  const double tau = 2.0;
  sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(0), glm::vec3(1), 0.5f, 0.5f);
  tf.unitDistance = 0.5 / tau;
  backend.setTransferFunction(tf);

  // Looking down -z; the near plane sits 10.5 steps above the box, so samples (at whole steps
  // from the near plane) fall at the midpoints of the box's 64 step intervals.
  const double step = 1.0 / 64.0;
  const double nearPlane = 10.5 * step;
  const glm::dvec3 eye = glm::dvec3(0.5, 0.5, 2.0) - origin;
  sq::RenderRequest request;
  request.camera = sq::Camera::lookAt(eye, eye - glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), 0.0, 0.8,
    1.0 - nearPlane, 10.0, 16, 16); // the eye is 1 above the box's top face z = 1
  request.method = c.method;
  request.step = step;
  request.earlyTerminationOpacity = 1.0f;
  const sq::RenderResult result = backend.render(request);

  const double exact = 1.0 - (1.0 - std::exp(-tau)) / tau;
  // Each step's exponential weight is exact; only c is taken at the interval's midpoint instead
  // of being averaged against exp(-tau s) over it. Per interval that costs
  // |c'| tau^2 D^3 / 12 exp(-tau s), summed over the unit path at most tau^2 D^2 / 12.
  // Float compositing of 64 samples adds < 1e-5.
  const double tolerance = tau * tau * step * step / 12.0 + 1e-5;
  for (const glm::vec4& pixel : result.rgba)
  {
    ASSERT_NEAR(pixel.r, exact, tolerance) << c.name;
    ASSERT_NEAR(pixel.a, 1.0 - std::exp(-tau), 1e-5) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(BoxesAndMethods, AnalyticImage,
  ::testing::Values(Case{ "hexahedra_segment", unitBoxHexahedra, sq::TraversalMethod::Segment },
    Case{ "hexahedra_point", unitBoxHexahedra, sq::TraversalMethod::Point },
    Case{ "tetrahedra_segment", unitBoxTetrahedra, sq::TraversalMethod::Segment },
    Case{ "tetrahedra_point", unitBoxTetrahedra, sq::TraversalMethod::Point }),
  [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

} // namespace
