// The checks every hard case goes through (HardCaseCheck.h).
#include "HardCaseCheck.h"

#include <gtest/gtest.h>

#include <cstring>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include <glm/geometric.hpp>

#include "MeshGeometry.h"
#include "ReferenceRenderer.h"

namespace sqtest
{

std::vector<sq::BackendKind> backendsOfThisBuild()
{
  std::vector<sq::BackendKind> kinds{ sq::BackendKind::Embree };
  if (sq::vulkanBuiltIn())
    kinds.push_back(sq::BackendKind::Vulkan);
  return kinds;
}

namespace
{

// One backend of each kind for the whole run: creating a Vulkan device is the slow part.
std::map<sq::BackendKind, std::unique_ptr<sq::Backend>>& backends()
{
  static std::map<sq::BackendKind, std::unique_ptr<sq::Backend>> all;
  return all;
}

// Released when the tests end, not by static destruction at exit: the NVIDIA driver crashed
// when the Vulkan device outlived main.
class ReleaseBackends : public ::testing::Environment
{
public:
  void TearDown() override { backends().clear(); }
};
const ::testing::Environment* const releaseBackends =
  ::testing::AddGlobalTestEnvironment(new ReleaseBackends);

sq::Backend& backendOf(sq::BackendKind kind)
{
  std::unique_ptr<sq::Backend>& backend = backends()[kind];
  if (!backend)
    backend = sq::createBackend(kind);
  return *backend;
}

// A ramp with colour and opacity changing over the whole range, and sq-render's default unit
// distance (an eighth of the diagonal), so every sample shows in the image.
sq::TransferFunction caseTransferFunction(const sq::Mesh& mesh, const sq::ScalarField& field)
{
  sq::TransferFunction tf = sq::TransferFunction::ramp(field.rangeMin, field.rangeMax,
    glm::vec3(0.1f, 0.2f, 0.9f), glm::vec3(0.9f, 0.3f, 0.1f), 0.1f, 1.0f);
  tf.unitDistance = mesh.diagonal() / 8.0;
  return tf;
}

// A backend set up with one mesh, its scalars and the case's transfer function.
void prepare(sq::Backend& backend, const sq::Mesh& mesh, const sq::ScalarField& field)
{
  backend.setGeometry(sq::MeshGeometry::build(sq::Mesh(mesh)));
  backend.setScalars(std::make_shared<sq::ScalarField>(field));
  backend.setTransferFunction(caseTransferFunction(mesh, field));
}

sq::RenderRequest requestFor(const sqtest::CameraSpec& camera, double step, sq::TraversalMethod method,
  const glm::dvec3& shift = glm::dvec3(0.0))
{
  sq::RenderRequest request;
  request.camera = camera.build(shift);
  request.step = step;
  request.method = method;
  // No early termination: where a ray stops is a threshold decision that float and double
  // may take one sample apart; the hard cases are about where samples land.
  request.earlyTerminationOpacity = 1.0f;
  return request;
}

bool sameBits(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)) == 0;
}

// The reference image of a case (camera moved by `shift`), computed once and shared by both
// backends and methods.
const sq::ReferenceImage& referenceOf(const sqtest::HardCase& c, const glm::dvec3& shift)
{
  static std::map<std::string, sq::ReferenceImage> cache;
  const std::string key = c.name + (shift == glm::dvec3(0.0) ? "" : " jittered");
  auto it = cache.find(key);
  if (it == cache.end())
  {
    it = cache.emplace(key, sq::renderReference(c.mesh, c.field, caseTransferFunction(c.mesh, c.field),
      requestFor(c.camera, c.step, sq::TraversalMethod::Segment, shift))).first;
  }
  return it->second;
}

// The pixels that exceed the tolerance, for the failure message (at most five).
std::string worstPixels(const std::vector<glm::vec4>& image, const sq::ReferenceImage& reference,
  double tolerance)
{
  std::ostringstream out;
  int shown = 0;
  for (std::size_t i = 0; i < image.size() && shown < 5; ++i)
  {
    double largest = 0.0;
    for (int k = 0; k < 4; ++k)
      largest = std::max(largest, std::abs(double(image[i][k]) - reference.rgba[i][k]));
    if (largest > tolerance + reference.ambiguity[i])
    {
      out << "\n  pixel (" << i % reference.width << ", " << i / reference.width << "): alpha "
          << image[i].a << ", reference " << reference.rgba[i].a << ", ambiguity "
          << reference.ambiguity[i];
      ++shown;
    }
  }
  return out.str();
}

} // namespace

void checkHardCase(const HardCase& c, sq::BackendKind kind)
{
  const std::string& name = c.name;
  sq::Backend* backend = nullptr;
  try
  {
    backend = &backendOf(kind);
  }
  catch (const std::exception& e)
  {
    FAIL() << "no " << sq::backendKindName(kind) << " backend: " << e.what();
  }
  // The camera jitter: 1e-6 of the scene's size in a seeded random direction.
  std::mt19937 rng(static_cast<unsigned>(std::hash<std::string>()(name)));
  std::normal_distribution<double> normal;
  const glm::dvec3 shift =
    1e-6 * c.mesh.diagonal() * glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
  const sq::ReferenceImage& reference = referenceOf(c, glm::dvec3(0.0));
  const sq::ReferenceImage& jitteredReference = referenceOf(c, shift);
  ASSERT_GT(reference.samples, 0u) << "the camera sees nothing of the mesh";

  for (const sq::TraversalMethod method :
    { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid })
  {
    SCOPED_TRACE(std::string(sq::traversalMethodName(method)) + " query");
    std::vector<glm::vec4> cleanImage;
    if (c.clean)
    {
      prepare(*backend, *c.clean, *c.cleanField);
      cleanImage = backend->render(requestFor(c.cleanCamera, c.cleanStep, method)).rgba;
    }
    prepare(*backend, c.mesh, c.field);
    const sq::RenderRequest request = requestFor(c.camera, c.step, method);
    const sq::RenderResult first = backend->render(request);
    const sq::RenderResult second = backend->render(request);
    const sq::RenderResult jittered = backend->render(requestFor(c.camera, c.step, method, shift));

    const sq::RgbaDifference toReference =
      sq::compareToReference(first.rgba, reference, c.referenceTolerance);
    // The moved camera's image against the moved reference: a sample that a 1e-6 move puts
    // into another cell, or off the mesh, shows as a speckle here. (The images themselves may
    // change by one sample where a ray lies in a boundary face or a sample on one: the
    // reference changes alike.)
    const sq::RgbaDifference jitteredToReference =
      sq::compareToReference(jittered.rgba, jitteredReference, c.referenceTolerance);
    const sq::RgbaDifference change = sq::compareRgba(first.rgba, jittered.rgba, 0.0);

    EXPECT_EQ(toReference.nonFinite + jitteredToReference.nonFinite, 0u);
    EXPECT_EQ(first.stats.nanPixels, 0u);
    // A lost ray is recovered by the walk (the image matches the reference) and counted.
    EXPECT_LE(first.stats.lostRays, c.lostRaysAllowed);
    EXPECT_LE(jittered.stats.lostRays, c.lostRaysAllowed);
    EXPECT_LE(toReference.pixelsOver, c.referencePixelsAllowed)
      << "largest difference to the reference " << toReference.maxAbs << " (tolerance "
      << c.referenceTolerance << ")" << worstPixels(first.rgba, reference, c.referenceTolerance);
    EXPECT_LE(jitteredToReference.pixelsOver, c.referencePixelsAllowed)
      << "moved by 1e-6: largest difference to the moved reference " << jitteredToReference.maxAbs;
    EXPECT_TRUE(sameBits(first.rgba, second.rgba)) << "two renders of one frame differ";
    double toClean = 0.0;
    if (c.clean)
    {
      const sq::RgbaDifference d = sq::compareRgba(first.rgba, cleanImage, c.cleanTolerance);
      toClean = d.maxAbs;
      EXPECT_LE(d.maxAbs, c.cleanTolerance) << "differs from the same scene without the defect";
    }
    // One row per case, backend and method for HARD_CASES.md and the closing notes.
    std::cout << std::setprecision(2) << "| " << name << " | " << sq::backendKindName(kind) << " | "
              << sq::traversalMethodName(method) << " | " << toReference.maxBeyondAmbiguity << " | "
              << toReference.maxAbs << " | " << reference.ambiguousSamples << " | "
              << (c.clean ? (std::ostringstream() << std::setprecision(2) << toClean).str() : std::string("-")) << " | "
              << jitteredToReference.maxBeyondAmbiguity << " | " << change.maxAbs << " | "
              << first.stats.lostRays << " | " << first.stats.queriesPerRayMean << " |\n";
  }
}

} // namespace sqtest
