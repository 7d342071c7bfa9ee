// Multi-component scalars (ComponentMix of TransferFunction.h) on both cores, against closed
// forms: constant components through constant-opacity functions make a Beer-Lambert slab whose
// opacity and colour follow from the mixing rule alone, and varying components give the CPU's
// image on the GPU.
//
// Opacity model: a component's attenuation is tau_j = opacity_j / unitDistance_j. Independent
// components (VTK's unstructured-grid integrators, "clouds of particles"): tau = sum w_j tau_j,
// colour = sum w_j tau_j c_j / tau; a chord of length L has alpha = 1 - exp(-tau L) and
// premultiplied colour = colour * alpha. Dependent: value and opacity take the colour of
// component 0's function at component 0 and the opacity of its function at component 1; RGB and
// opacity the colour of components 0-2 and the opacity of component 3.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "Backend.h"
#include "EmbreeBackend.h"
#include "Macrocells.h"
#include "MeshGeometry.h"
#include "TestMeshes.h"

namespace
{

std::vector<std::unique_ptr<sq::Backend>> backends()
{
  std::vector<std::unique_ptr<sq::Backend>> all;
  all.push_back(sq::createBackend(sq::BackendKind::Embree));
  try
  {
    all.push_back(sq::createBackend(sq::BackendKind::Vulkan));
  }
  catch (const std::runtime_error& e)
  {
    std::cout << "Vulkan not checked: " << e.what() << "\n";
  }
  return all;
}

sq::TransferFunction constantFunction(const glm::vec3& colour, float opacity, double unitDistance)
{
  sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, colour, colour, opacity, opacity, 64);
  tf.unitDistance = unitDistance;
  return tf;
}

// How two images of one size differ over RGBA: the mean and the largest difference, and the
// first image's mean opacity (two empty images agree too).
struct ImageDifference
{
  double mean = 0.0, largest = 0.0, firstOpacity = 0.0;
};

ImageDifference compare(const sq::RenderResult& a, const sq::RenderResult& b)
{
  ImageDifference d;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
  {
    for (int c = 0; c < 4; ++c)
    {
      const double e = std::abs(double(a.rgba[i][c]) - double(b.rgba[i][c]));
      d.mean += e;
      d.largest = std::max(d.largest, e);
    }
    d.firstOpacity += a.rgba[i].a;
  }
  d.mean /= 4.0 * double(a.rgba.size());
  d.firstOpacity /= double(a.rgba.size());
  return d;
}

// The unit box seen obliquely (path lengths vary from pixel to pixel), 48 x 48.
sq::RenderRequest obliqueView(const sq::MeshGeometry& geometry, sq::TraversalMethod method)
{
  sq::RenderRequest request;
  const glm::dvec3 centre = glm::dvec3(0.5) - geometry.mesh.origin;
  request.camera = sq::Camera::lookAt(centre + glm::dvec3(2.0, 1.3, 2.6), centre, glm::dvec3(0, 0, 1), 0.0, 2.2, 0.1,
    10.0, 48, 48);
  request.method = method;
  request.step = 1.0 / 128.0;
  request.earlyTerminationOpacity = 1.0f; // the full attenuation, no early stop
  return request;
}

struct Slab
{
  glm::vec4 tuple;       // every point's (or cell's) components
  int components;
  sq::TransferFunction tf;
  glm::vec3 colour;      // expected, not premultiplied
  double tau;            // expected attenuation per unit length
};

// Renders the slab on every backend, method, centring and cell shape and checks every pixel
// against the closed form. Samples at multiples of the step see a chord of length L as floor or
// ceil(L / D) samples, so alpha is within tau * D of 1 - exp(-tau L) (TestAnalyticImages); the
// colour's rounding in float adds < 1e-5.
void checkSlab(const Slab& slab, const char* what, const std::vector<sq::TraversalMethod>& methods, bool hexahedra)
{
  for (const auto& backend : backends())
    for (bool tetrahedra : { true, false })
      if (tetrahedra || hexahedra)
      for (sq::ScalarCentering centering : { sq::ScalarCentering::Point, sq::ScalarCentering::Cell })
      {
        sq::Mesh mesh = tetrahedra ? sqtest::boxOfTetrahedra(3, glm::dvec3(0), glm::dvec3(1))
                                   : sqtest::boxOfHexahedra(3, glm::dvec3(0), glm::dvec3(1));
        const std::size_t n = centering == sq::ScalarCentering::Point ? mesh.pointCount() : mesh.cellCount();
        auto field = std::make_shared<sq::ScalarField>();
        field->setComponents(centering, std::vector<glm::vec4>(n, slab.tuple), slab.components,
          SQ_MIX_PRIMARY(static_cast<int>(slab.tf.mix)));
        const glm::dvec3 origin = mesh.origin;
        auto geometry = sq::MeshGeometry::build(std::move(mesh));
        backend->setGeometry(geometry);
        backend->setScalars(field);
        backend->setTransferFunction(slab.tf);
        for (sq::TraversalMethod method : methods)
          for (sq::Integration integration : { sq::Integration::Sampled, sq::Integration::Exact })
        {
          if (integration == sq::Integration::Exact && method != sq::TraversalMethod::Hybrid)
            continue; // exact integration walks segments; the mix is the same for both methods that do
          sq::RenderRequest request = obliqueView(*geometry, method);
          request.integration = integration;
          const sq::RenderResult result = backend->render(request);
          SCOPED_TRACE(std::string(what) + ", " + sq::backendKindName(backend->kind()) + ", " +
            (tetrahedra ? "tetrahedra" : "hexahedra") + ", " +
            (centering == sq::ScalarCentering::Point ? "point data" : "cell data") + ", method " +
            std::to_string(static_cast<int>(method)) + (integration == sq::Integration::Exact ? ", exact" : ", sampled"));
          // Exact integration of constant components is Beer-Lambert itself: float rounding of
          // the pieces' products, a few 1e-6 over the cells a ray crosses.
          const double tolerance =
            integration == sq::Integration::Exact ? 1e-4 : slab.tau * request.step + 1e-5;
          const glm::dvec3 lower = -origin, upper = glm::dvec3(1.0) - origin;
          int covered = 0;
          for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 48; ++x)
            {
              const double expected = 1.0 - std::exp(-slab.tau * sqtest::chord(request.camera.pixelRay(x, y), lower, upper));
              const glm::vec4 pixel = result.rgba[y * 48 + x];
              ASSERT_NEAR(pixel.a, expected, tolerance) << "pixel " << x << "," << y;
              for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(pixel[c], slab.colour[c] * pixel.a, 2e-5) << "pixel " << x << "," << y << " channel " << c;
              covered += expected > 0.01 ? 1 : 0;
            }
          EXPECT_GT(covered, 48 * 48 / 4);
          EXPECT_EQ(result.stats.nanPixels, 0u);
        }
      }
}

TEST(MultiComponent, IndependentComponentsAddTheirAttenuationsAndMixTheirColours)
{
  // Three components: red of opacity 0.6 over unit distance 0.5, blue of opacity 0.9 over 0.75
  // at weight 0.5, and a third at weight 0 (it must not count).
  Slab slab;
  slab.tuple = glm::vec4(0.3f, 0.8f, 0.5f, 0.0f);
  slab.components = 3;
  slab.tf = constantFunction(glm::vec3(1, 0, 0), 0.6f, 0.5);
  slab.tf.mix = sq::ComponentMix::Independent;
  slab.tf.components = { constantFunction(glm::vec3(1, 0, 0), 0.6f, 0.5), constantFunction(glm::vec3(0, 0, 1), 0.9f, 0.75),
    constantFunction(glm::vec3(0, 1, 0), 1.0f, 0.1) };
  slab.tf.weights = glm::vec4(1.0f, 0.5f, 0.0f, 1.0f);
  const double tau0 = 0.6 / 0.5, tau1 = 0.5 * 0.9 / 0.75;
  slab.tau = tau0 + tau1;
  slab.colour = glm::vec3(tau0 / slab.tau, 0.0, tau1 / slab.tau);
  checkSlab(slab, "independent", { sq::TraversalMethod::Segment, sq::TraversalMethod::Point, sq::TraversalMethod::Hybrid },
    true);
}

TEST(MultiComponent, DependentValueAndOpacityTakeColourFromOneAndOpacityFromTheOther)
{
  // Component 0 = 0.25 through a red-to-green ramp, component 1 = 0.6 through an opacity ramp
  // 0 -> 1: colour (0.75, 0.25, 0), opacity 0.6, over unit distance 0.5.
  Slab slab;
  slab.tuple = glm::vec4(0.25f, 0.6f, 0.0f, 0.0f);
  slab.components = 2;
  sq::TransferFunction colours = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), 0.0f, 1.0f, 1025);
  colours.unitDistance = 0.5;
  slab.tf = colours;
  slab.tf.mix = sq::ComponentMix::ValueOpacity;
  slab.tf.components = { colours, colours };
  slab.colour = glm::vec3(0.75f, 0.25f, 0.0f);
  slab.tau = 0.6 / 0.5;
  // The mix is the methods' and the shapes' common part: the hybrid method on tetrahedra.
  checkSlab(slab, "value and opacity", { sq::TraversalMethod::Hybrid }, false);
}

TEST(MultiComponent, DependentRgbaTakesItsColourAsIsAndItsOpacityThroughTheFunction)
{
  // 8-bit RGBA (200, 100, 50, 153): colour scale 1/255, opacity 153 through the identity over
  // [0, 255] (the mapper's reading of vtkVolumeProperty's default function), unit distance 0.4.
  Slab slab;
  slab.tuple = glm::vec4(200.0f, 100.0f, 50.0f, 153.0f);
  slab.components = 4;
  sq::TransferFunction opacity = sq::TransferFunction::ramp(0.0, 255.0, glm::vec3(0), glm::vec3(0), 0.0f, 1.0f, 256);
  opacity.unitDistance = 0.4;
  const sq::TransferFunction unused = constantFunction(glm::vec3(0), 0.0f, 0.4);
  slab.tf = opacity;
  slab.tf.mix = sq::ComponentMix::RgbOpacity;
  slab.tf.components = { unused, unused, unused, opacity };
  slab.tf.colorScale = 1.0f / 255.0f;
  slab.colour = glm::vec3(200.0f, 100.0f, 50.0f) / 255.0f;
  slab.tau = 0.6 / 0.4;
  checkSlab(slab, "RGBA", { sq::TraversalMethod::Hybrid }, false);
}

// Components that vary inside cells, on a mixed-shape mesh: the GPU's float sampler against the
// CPU's double one, the same mixing rule. The images agree to float rounding of the sampler and
// the table lookups: 2e-3 at a pixel where a sample sits on a sharp step of a function (the
// opacity functions here are ramps, so far less in the mean).
TEST(MultiComponent, TheGpuGivesTheCpuImage)
{
  std::vector<std::unique_ptr<sq::Backend>> all = backends();
  if (all.size() < 2)
    GTEST_SKIP() << "no Vulkan device";
  for (sq::ScalarCentering centering : { sq::ScalarCentering::Point, sq::ScalarCentering::Cell })
    for (sq::ComponentMix mix : { sq::ComponentMix::Independent, sq::ComponentMix::RgbOpacity })
      for (int mode = 0; mode < 3; ++mode) // fixed, adaptive, exact
      {
        const sq::Sampling sampling = mode == 1 ? sq::Sampling::Adaptive : sq::Sampling::Fixed;
        sq::Mesh mesh = sqtest::mixedCells(3);
        std::vector<glm::vec4> tuples;
        const bool point = centering == sq::ScalarCentering::Point;
        const std::size_t n = point ? mesh.pointCount() : mesh.cellCount();
        for (std::size_t i = 0; i < n; ++i)
        {
          const glm::dvec3 p = point ? mesh.points[i] + mesh.origin : glm::dvec3(0.1 * double(i % 7), 0.3, 0.05 * double(i % 5));
          tuples.emplace_back(float(p.x), float(p.y * p.y), float(p.z), float(0.5 + 0.5 * std::sin(3.0 * p.x)));
        }
        auto field = std::make_shared<sq::ScalarField>();
        const int components = mix == sq::ComponentMix::Independent ? 3 : 4;
        field->setComponents(centering, tuples, components, SQ_MIX_PRIMARY(static_cast<int>(mix)));
        sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 2.0, glm::vec3(0.9f, 0.2f, 0.1f), glm::vec3(0.1f, 0.8f, 0.3f),
          0.0f, 0.8f);
        tf.mix = mix;
        for (int j = 0; j < components; ++j)
        {
          tf.components.push_back(sq::TransferFunction::ramp(0.0, 1.0 + j, glm::vec3(0.2f * j, 0.5f, 1.0f - 0.3f * j),
            glm::vec3(1.0f, 0.1f * j, 0.2f), 0.1f * j, 0.9f - 0.2f * j));
        }
        tf.weights = glm::vec4(1.0f, 0.7f, 0.4f, 1.0f);
        auto geometry = sq::MeshGeometry::build(std::move(mesh));
        std::vector<sq::RenderResult> images;
        for (const auto& backend : all)
        {
          backend->setGeometry(geometry);
          backend->setScalars(field);
          backend->setTransferFunction(tf);
          sq::RenderRequest request;
          const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
          request.camera = sq::Camera::lookAt(centre + glm::dvec3(3.1, -2.4, 1.7), centre, glm::dvec3(0, 0, 1), 30.0, 0.0,
            0.1, 20.0, 40, 36);
          request.step = 0.2 * geometry->meanCellSize;
          request.sampling = sampling;
          request.integration = mode == 2 ? sq::Integration::Exact : sq::Integration::Sampled;
          images.push_back(backend->render(request));
        }
        SCOPED_TRACE(std::string(point ? "point" : "cell") + " data, mix " + std::to_string(static_cast<int>(mix)) +
          (mode == 2 ? ", exact" : (mode == 1 ? ", adaptive" : ", fixed")));
        const ImageDifference d = compare(images[0], images[1]);
        EXPECT_LT(d.mean, 1e-4);
        EXPECT_LT(d.largest, 2e-3);
        EXPECT_GT(d.firstOpacity, 0.05); // not two empty images
        // The same traversal: the same queries but where float and double decide a tie
        // otherwise (measured: under 1% sampled, 1.3% with exact integration, whose queries start a
        // nudge past each exit face, on these meshes).
        EXPECT_NEAR(double(images[1].stats.queriesTotal), double(images[0].stats.queriesTotal),
          0.02 * double(images[0].stats.queriesTotal));
      }
}

// Exact integration of varying components against sampling at 1/200 of a cell, which converges
// to it: the sampled image's error is tau * step per unit opacity (TestAnalyticImages), under
// 2e-3 here; exact integration takes the mixed colour of independent components linear between
// the knots' cuts (VTK's rule), which differs from the pointwise mix by the colour's curvature
// over a piece, and hexahedra are cut where a component strays 1e-3 of the range from linear.
// Measured: 3.6e-3 at the worst pixel, 1.4e-4 in the mean (independent components; dependent
// ones 9e-4 and 6e-5). Hence 6e-3 and 3e-4.
TEST(MultiComponent, ExactIntegrationIsTheLimitOfSampling)
{
  for (sq::ComponentMix mix : { sq::ComponentMix::Independent, sq::ComponentMix::ValueOpacity, sq::ComponentMix::RgbOpacity })
  {
    sq::Mesh mesh = sqtest::mixedCells(3);
    std::vector<glm::vec4> tuples;
    for (const glm::dvec3& q : mesh.points)
    {
      const glm::dvec3 p = q + mesh.origin;
      tuples.emplace_back(float(0.3 * p.x), float(0.2 + 0.1 * p.y * p.y), float(0.25 * p.z), float(0.5 + 0.4 * std::sin(2.0 * p.x)));
    }
    const int components = mix == sq::ComponentMix::ValueOpacity ? 2 : (mix == sq::ComponentMix::RgbOpacity ? 4 : 3);
    for (glm::vec4& t : tuples)
      for (int k = components; k < 4; ++k)
        t[k] = 0.0f;
    auto field = std::make_shared<sq::ScalarField>();
    field->setComponents(sq::ScalarCentering::Point, tuples, components, SQ_MIX_PRIMARY(static_cast<int>(mix)));
    sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(0.9f, 0.2f, 0.1f), glm::vec3(0.1f, 0.8f, 0.3f), 0.0f, 0.8f);
    tf.mix = mix;
    for (int j = 0; j < components; ++j)
    {
      sq::TransferFunction f = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(0.2f * j, 0.5f, 1.0f - 0.3f * j),
        glm::vec3(1.0f, 0.1f * j, 0.2f), 0.1f + 0.1f * j, 0.9f - 0.2f * j, 257);
      // A knot inside the range: the opacity bends at a third of it.
      for (std::size_t i = 0; i < f.table.size(); ++i)
        f.table[i].a = i < 86 ? 0.6f * float(i) / 86.0f : 0.6f + 0.3f * float(i - 86) / 171.0f;
      f.unitDistance = 0.7;
      tf.components.push_back(f);
    }
    tf.weights = glm::vec4(1.0f, 0.6f, 0.8f, 1.0f);
    auto geometry = sq::MeshGeometry::build(std::move(mesh));
    sq::EmbreeBackend backend;
    backend.setGeometry(geometry);
    backend.setScalars(field);
    backend.setTransferFunction(tf);
    sq::RenderRequest request;
    const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
    request.camera = sq::Camera::lookAt(centre + glm::dvec3(3.1, -2.4, 1.7), centre, glm::dvec3(0, 0, 1), 30.0, 0.0, 0.1,
      20.0, 40, 36);
    request.earlyTerminationOpacity = 1.0f;
    request.step = geometry->meanCellSize / 200.0;
    const sq::RenderResult sampled = backend.render(request);
    request.integration = sq::Integration::Exact;
    const sq::RenderResult exact = backend.render(request);
    SCOPED_TRACE("mix " + std::to_string(static_cast<int>(mix)));
    const ImageDifference d = compare(exact, sampled);
    std::cout << "mix " << static_cast<int>(mix) << ": exact against sampling at 1/200 cell: mean " << d.mean
              << ", largest " << d.largest << "\n";
    EXPECT_LT(d.mean, 3e-4);
    EXPECT_LT(d.largest, 6e-3);
    EXPECT_GT(d.firstOpacity, 0.05);
  }
}

// What does not fit is refused before a frame, naming the problem.
TEST(MultiComponent, ComponentsThatDoNotFitAreRefusedByName)
{
  sq::Mesh mesh = sqtest::boxOfTetrahedra(2, glm::dvec3(0), glm::dvec3(1));
  const std::size_t points = mesh.pointCount();
  const auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  auto field = std::make_shared<sq::ScalarField>();
  field->setComponents(sq::ScalarCentering::Point, std::vector<glm::vec4>(points, glm::vec4(0.5f)), 3, 0);
  backend.setScalars(field);
  const sq::TransferFunction f = constantFunction(glm::vec3(1), 0.5f, 1.0);
  sq::TransferFunction tf = f;
  tf.mix = sq::ComponentMix::Independent;
  tf.components = { f, f };
  backend.setTransferFunction(tf);
  sq::RenderRequest request = obliqueView(*geometry, sq::TraversalMethod::Hybrid);
  auto problem = [&]() -> std::string {
    try
    {
      backend.render(request);
    }
    catch (const std::invalid_argument& e)
    {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(problem().find("the transfer function mixes 2 components, the scalars have 3"), std::string::npos) << problem();
  tf.components = { f, f, f };
  tf.weights = glm::vec4(1.0f, -1.0f, 1.0f, 1.0f);
  backend.setTransferFunction(tf);
  EXPECT_NE(problem().find("the component weights (1, -1, 1, 1) must be finite and not negative"), std::string::npos)
    << problem();
  tf.weights = glm::vec4(1.0f);
  tf.mix = sq::ComponentMix::RgbOpacity;
  backend.setTransferFunction(tf);
  EXPECT_NE(problem().find("has 3 component functions (independent: 2 to 4, value and opacity: 2, RGB and opacity: 4)"),
    std::string::npos) << problem();
  tf.mix = sq::ComponentMix::Independent;
  backend.setTransferFunction(tf);
  EXPECT_EQ(problem(), "");
}

// Shading of independent components: each component's colour lit by its own gradient, then
// mixed. Two components with different gradients (x + y^2 / 2 and z - x / 3): with the second's
// weight 0 the image is the first's alone, shaded as one component is; and the two swapped (the
// fields and their functions) give the same image, which lighting both by one component's
// gradient does not (checked: with samplerGradient for both, this test fails). The one-component kernel stores each step's opacity, the mix its optical depth (float
// 1 - exp on the GPU): 1e-4.
TEST(MultiComponent, ShadedIndependentComponentsAreEachLitByTheirOwnGradient)
{
  for (const auto& backend : backends())
  {
    SCOPED_TRACE(sq::backendKindName(backend->kind()));
    sq::Mesh mesh = sqtest::boxOfTetrahedra(6, glm::dvec3(0), glm::dvec3(1));
    std::vector<glm::vec4> tuples, swapped;
    std::vector<float> first;
    for (const glm::dvec3& q : mesh.points)
    {
      const glm::dvec3 p = q + mesh.origin;
      const float f = float(p.x + 0.5 * p.y * p.y), g = float(p.z - p.x / 3.0 + 0.4);
      tuples.emplace_back(f, g, 0.0f, 0.0f);
      swapped.emplace_back(g, f, 0.0f, 0.0f);
      first.push_back(f);
    }
    const sq::TransferFunction fFunction =
      sq::TransferFunction::ramp(0.0, 1.5, glm::vec3(0.9f, 0.3f, 0.1f), glm::vec3(0.2f, 0.9f, 0.4f), 0.1f, 0.7f);
    const sq::TransferFunction gFunction =
      sq::TransferFunction::ramp(0.0, 1.4, glm::vec3(0.1f, 0.4f, 0.9f), glm::vec3(0.8f, 0.8f, 0.2f), 0.6f, 0.2f);
    const auto geometry = sq::MeshGeometry::build(std::move(mesh));
    sq::RenderRequest request = obliqueView(*geometry, sq::TraversalMethod::Hybrid);
    request.shading.enabled = true;
    request.step = 1.0 / 64.0;
    auto render = [&](std::vector<glm::vec4> components, const sq::TransferFunction& a, const sq::TransferFunction& b,
                    glm::vec4 weights) {
      auto field = std::make_shared<sq::ScalarField>();
      field->setComponents(sq::ScalarCentering::Point, std::move(components), 2, 0);
      sq::TransferFunction tf = a;
      tf.mix = sq::ComponentMix::Independent;
      tf.components = { a, b };
      tf.components[0].rangeMin = tf.components[1].rangeMin = 0.0; // the same tables over any range
      tf.weights = weights;
      backend->setGeometry(geometry);
      backend->setScalars(field);
      backend->setTransferFunction(tf);
      return backend->render(request);
    };
    auto one = std::make_shared<sq::ScalarField>();
    one->setValues(sq::ScalarCentering::Point, first);
    backend->setGeometry(geometry);
    backend->setScalars(one);
    backend->setTransferFunction(fFunction);
    const sq::RenderResult alone = backend->render(request);
    const sq::RenderResult firstOnly = render(tuples, fFunction, gFunction, glm::vec4(1.0f, 0.0f, 1.0f, 1.0f));
    EXPECT_LT(compare(alone, firstOnly).largest, 1e-4);
    const sq::RenderResult both = render(tuples, fFunction, gFunction, glm::vec4(1.0f));
    const sq::RenderResult bothSwapped = render(swapped, gFunction, fFunction, glm::vec4(1.0f));
    EXPECT_LT(compare(both, bothSwapped).largest, 1e-4);
    EXPECT_GT(compare(both, alone).mean, 0.01); // the second component shows
  }
}

// Adaptive sampling's empty-space skipping with several components: a macrocell is skipped
// only where every component the mix reads opacity from is transparent over the macrocell's
// range of that component. Component 0 = x is opaque above 0.75, component 1 = y above 0.75:
// the corner x, y < 0.75 is empty, the rest is not.
TEST(MultiComponent, AdaptiveSamplingSkipsOnlyWhereEveryComponentIsTransparent)
{
  sq::Mesh mesh = sqtest::boxOfTetrahedra(16, glm::dvec3(0), glm::dvec3(1));
  std::vector<glm::vec4> tuples;
  for (const glm::dvec3& q : mesh.points)
  {
    const glm::dvec3 p = q + mesh.origin;
    tuples.emplace_back(float(p.x), float(p.y), 0.0f, 0.0f);
  }
  auto field = std::make_shared<sq::ScalarField>();
  field->setComponents(sq::ScalarCentering::Point, tuples, 2, 0);
  sq::TransferFunction step = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(1.0f), glm::vec3(1.0f), 0.0f, 0.0f, 101);
  for (int i = 76; i <= 100; ++i)
    step.table[i].a = 0.8f; // opaque above 0.75
  sq::TransferFunction tf = step;
  tf.mix = sq::ComponentMix::Independent;
  tf.components = { step, step };
  const auto geometry = sq::MeshGeometry::build(std::move(mesh));
  sq::MacrocellGrid grid = sq::MacrocellGrid::build(*geometry, *field);
  grid.assignStrides(tf);
  std::size_t empty = 0;
  for (int z = 0; z < grid.dims.z; ++z)
    for (int y = 0; y < grid.dims.y; ++y)
      for (int x = 0; x < grid.dims.x; ++x)
      {
        const glm::vec2 cx = grid.componentRanges[grid.index({ x, y, z }) * 4 + 0];
        const glm::vec2 cy = grid.componentRanges[grid.index({ x, y, z }) * 4 + 1];
        const bool visible = cx.y > 0.75f || cy.y > 0.75f;
        const std::uint8_t stride = grid.strides[grid.index({ x, y, z })];
        EXPECT_EQ(stride == sq::MacrocellGrid::Empty, !visible) << "macrocell " << x << "," << y << "," << z;
        empty += stride == sq::MacrocellGrid::Empty ? 1 : 0;
      }
  EXPECT_GT(empty, grid.strides.size() / 4); // the corner is about half of the box

  // One component's weight 0: only component 1 can make a macrocell visible.
  tf.weights = glm::vec4(0.0f, 1.0f, 1.0f, 1.0f);
  grid.assignStrides(tf);
  for (std::size_t m = 0; m < grid.strides.size(); ++m)
    EXPECT_EQ(grid.strides[m] == sq::MacrocellGrid::Empty, !(grid.componentRanges[m * 4 + 1].y > 0.75f)) << m;
}

} // namespace
