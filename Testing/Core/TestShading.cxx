// Gradient shading (Shading in RenderTypes.h) on both backends: off changes nothing; on, a
// linear field lit by the headlight follows the closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "Backend.h"
#include "MeshGeometry.h"
#include "TestMeshes.h"

namespace
{


// One backend per kind for the whole program: a Vulkan device and its pipelines take seconds
// to make on lavapipe. Released before main returns (a Vulkan device destroyed during static
// destruction crashed NVIDIA's driver, HardCaseCheck.cxx).
std::unique_ptr<sq::Backend> sharedBackends[2];

class ReleaseSharedBackends : public ::testing::Environment
{
public:
  void TearDown() override
  {
    for (auto& b : sharedBackends)
      b.reset();
  }
};
const ::testing::Environment* const releaseSharedBackends =
  ::testing::AddGlobalTestEnvironment(new ReleaseSharedBackends);

sq::Backend& backendOf(sq::BackendKind kind)
{
  std::unique_ptr<sq::Backend>& b = sharedBackends[kind == sq::BackendKind::Embree ? 0 : 1];
  if (!b)
    b = sq::createBackend(kind);
  return *b;
}

struct ShadingScene
{
  sq::Backend* backend = nullptr;
  std::shared_ptr<const sq::MeshGeometry> geometry;
  sq::RenderRequest request;

  // The unit box, field z (gradient (0, 0, 1)), looked at orthographically along a direction
  // `degrees` away from straight down.
  ShadingScene(sq::BackendKind kind, bool tetrahedra, double degrees, sq::ScalarCentering centering)
  {
    backend = &backendOf(kind);
    sq::Mesh mesh = tetrahedra ? sqtest::boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1))
                               : sqtest::boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1));
    auto field = std::make_shared<sq::ScalarField>();
    std::vector<float> values = sqtest::pointField(mesh, [](const glm::dvec3& p) { return p.z; });
    if (centering == sq::ScalarCentering::Cell)
      values.assign(mesh.cellCount(), 0.5f);
    field->setValues(centering, values);
    geometry = sq::MeshGeometry::build(std::move(mesh));
    backend->setGeometry(geometry);
    backend->setScalars(field);
    sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(0.9f, 0.5f, 0.1f),
      glm::vec3(0.2f, 0.6f, 0.8f), 0.2f, 0.8f);
    tf.unitDistance = 0.6;
    backend->setTransferFunction(tf);
    const double angle = degrees * M_PI / 180.0;
    const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
    const glm::dvec3 towardEye(std::sin(angle), 0.0, std::cos(angle));
    request.camera = sq::Camera::lookAt(centre + 3.0 * towardEye, centre, glm::dvec3(0, 1, 0), 0.0, 1.6, 0.5, 10.0, 24, 24);
    request.step = geometry->meanCellSize / 4.0;
    request.earlyTerminationOpacity = 1.0f;
  }

  /// Turns shading on with these coefficients; returns the request's shading.
  sq::Shading& shadeWith(float ambient, float diffuse, float specular, float specularPower)
  {
    sq::Shading& shading = request.shading;
    shading.enabled = true;
    shading.ambient = ambient;
    shading.diffuse = diffuse;
    shading.specular = specular;
    shading.specularPower = specularPower;
    return shading;
  }
};

TEST(Shading, OffLeavesTheImageUnchanged)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
  {
    ShadingScene scene(kind, false, 30.0, sq::ScalarCentering::Point);
    const sq::RenderResult plain = scene.backend->render(scene.request);
    scene.request.shading.ambient = 0.9f; // coefficients set, shading still off
    scene.request.shading.specular = 0.9f;
    const sq::RenderResult off = scene.backend->render(scene.request);
    ASSERT_EQ(plain.rgba.size(), off.rgba.size());
    for (std::size_t i = 0; i < plain.rgba.size(); ++i)
      ASSERT_EQ(plain.rgba[i], off.rgba[i]) << sq::backendKindName(kind) << " pixel " << i;
    EXPECT_FALSE(off.stats.shaded);
  }
}

// With the headlight, every sample of the field z seen at angle theta from its gradient has
// |n.v| = cos(theta), so its colour c becomes c (a + d cos) + s cos^p, affine in c: the shaded
// image is (a + d cos) times the unshaded premultiplied colour plus s cos^p times its alpha, to
// float rounding (1e-5 over a few hundred samples). The hexahedra take the gradient through
// the trilinear map's Jacobian, the tetrahedra their constant gradient.
TEST(Shading, HeadlightOnALinearFieldMatchesTheClosedForm)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
    for (bool tetrahedra : { true, false })
      for (double degrees : { 0.0, 50.0 })
      {
        SCOPED_TRACE(std::string(sq::backendKindName(kind)) + (tetrahedra ? " tetrahedra " : " hexahedra ") +
          std::to_string(degrees));
        ShadingScene scene(kind, tetrahedra, degrees, sq::ScalarCentering::Point);
        const sq::RenderResult plain = scene.backend->render(scene.request);
        const sq::Shading& shading = scene.shadeWith(0.2f, 0.5f, 0.3f, 4.0f);
        const sq::RenderResult shaded = scene.backend->render(scene.request);
        EXPECT_TRUE(shaded.stats.shaded);
        const double facing = std::cos(degrees * M_PI / 180.0);
        const double scale = shading.ambient + shading.diffuse * facing;
        const double highlight = shading.specular * std::pow(facing, shading.specularPower);
        int covered = 0;
        for (std::size_t i = 0; i < plain.rgba.size(); ++i)
        {
          const glm::vec4 p = plain.rgba[i], s = shaded.rgba[i];
          ASSERT_NEAR(s.a, p.a, 1e-6);
          for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(s[k], scale * p[k] + highlight * p.a, 1e-5) << "pixel " << i << " channel " << k;
          covered += p.a > 0.1f ? 1 : 0;
        }
        EXPECT_GT(covered, 100);
      }
}

// Two directional lights (not headlights) on the field z, whose unit gradient is n = (0, 0, 1)
// everywhere: light i shines from L_i with diffuse colour D_i and specular colour S_i, and with
// V the direction to the viewer and H_i the half vector of L_i and V, a sample of colour c
// becomes a c + sum_i (d |n.L_i| D_i c + s |n.H_i|^p S_i): per channel k affine in c, so the
// shaded image is (a + d sum_i |n.L_i| D_ik) times the unshaded premultiplied colour plus
// s sum_i |n.H_i|^p S_ik times its alpha (coefficients chosen so that nothing clamps; float
// rounding, 1e-5, as above).
TEST(Shading, TwoDirectionalLightsOnALinearFieldMatchTheClosedForm)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
    for (bool tetrahedra : { true, false })
    {
      SCOPED_TRACE(std::string(sq::backendKindName(kind)) + (tetrahedra ? " tetrahedra" : " hexahedra"));
      const double degrees = 30.0;
      ShadingScene scene(kind, tetrahedra, degrees, sq::ScalarCentering::Point);
      const sq::RenderResult plain = scene.backend->render(scene.request);
      sq::Shading& shading = scene.shadeWith(0.2f, 0.4f, 0.2f, 6.0f);
      sq::Light key, fill;
      key.headlight = fill.headlight = false;
      key.direction = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
      key.diffuse = glm::vec3(1.0f, 0.2f, 0.2f);
      key.specular = glm::vec3(0.5f);
      fill.direction = glm::normalize(glm::vec3(0.0f, 0.6f, 0.8f));
      fill.diffuse = glm::vec3(0.1f, 0.3f, 1.0f);
      fill.specular = glm::vec3(0.2f, 0.2f, 0.0f);
      shading.lights = { key, fill };
      const sq::RenderResult shaded = scene.backend->render(scene.request);
      const double angle = degrees * M_PI / 180.0;
      const glm::dvec3 n(0, 0, 1), toViewer(std::sin(angle), 0.0, std::cos(angle));
      glm::dvec3 scale(shading.ambient), highlight(0.0);
      for (const sq::Light& light : shading.lights)
      {
        const glm::dvec3 l(light.direction), h = glm::normalize(l + toViewer);
        scale += double(shading.diffuse) * std::abs(glm::dot(n, l)) * glm::dvec3(light.diffuse);
        highlight += double(shading.specular) * std::pow(std::abs(glm::dot(n, h)), double(shading.specularPower)) *
          glm::dvec3(light.specular);
      }
      int covered = 0;
      for (std::size_t i = 0; i < plain.rgba.size(); ++i)
      {
        const glm::vec4 p = plain.rgba[i], s = shaded.rgba[i];
        ASSERT_NEAR(s.a, p.a, 1e-6);
        for (int k = 0; k < 3; ++k)
          ASSERT_NEAR(s[k], scale[k] * p[k] + highlight[k] * p.a, 1e-5) << "pixel " << i << " channel " << k;
        covered += p.a > 0.1f ? 1 : 0;
      }
      EXPECT_GT(covered, 100);
    }
}

TEST(Shading, IsRefusedWithCellDataAndWithExactIntegration)
{
  ShadingScene scene(sq::BackendKind::Embree, true, 0.0, sq::ScalarCentering::Cell);
  scene.request.shading.enabled = true;
  try
  {
    scene.backend->render(scene.request);
    ADD_FAILURE() << "shading with cell data was not refused";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("point data"), std::string::npos) << e.what();
  }
  scene.request.integration = sq::Integration::Exact;
  EXPECT_NE(scene.request.validate().find("sampled integration"), std::string::npos);
}

} // namespace
