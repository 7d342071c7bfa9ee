// Adaptive sampling with empty-space skipping (Macrocells.h) and exact per-segment integration
// (PreIntegration.h), on both backends, against answers computed here independently.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "Backend.h"
#include "Macrocells.h"
#include "MeshGeometry.h"
#include "PreIntegration.h"
#include "ReferenceRenderer.h"
#include "SqPreIntegration.h"
#include "TestMeshes.h"

namespace
{

// ---- the pre-integration function and its table ----

// M(a, b) in closed form for b > a (Gaussian integral by completing the square), for a check of
// the quadrature that does not share its method.
double closedFormM(double a, double b)
{
  const double k = b - a;
  const double r = std::sqrt(0.5 * k);
  return std::exp(a * a / (2.0 * k)) * std::sqrt(M_PI / (2.0 * k)) *
    (std::erf(r * (1.0 + a / k)) - std::erf(r * a / k));
}

TEST(PreIntegration, QuadratureMatchesClosedForms)
{
  for (double a : { 0.0, 1e-6, 0.3, 2.0, 9.0 })
  {
    // Constant extinction: M = (1 - exp(-a)) / a.
    const double constant = a > 0.0 ? -std::expm1(-a) / a : 1.0;
    EXPECT_NEAR(sq::preIntegralM(a, a), constant, 1e-12) << a;
    for (double k : { 0.01, 0.5, 3.0, 12.0 })
    {
      if (a * a / (2.0 * k) > 30.0)
        continue; // the closed form's exp(a^2 / 2k) times a difference of erfs loses all digits
      const double expected = closedFormM(a, a + k);
      EXPECT_NEAR(sq::preIntegralM(a, a + k), expected, 1e-9 * expected) << a << " " << k;
    }
  }
  // Opaque pieces: the integral stops where the depth passes 40; M ~ 1 / a for large a.
  EXPECT_NEAR(sq::preIntegralM(1e5, 1e5), 1e-5, 1e-12);
  // Extinction rising from 0 to 1e4: M = sqrt(pi / 2e4) erf(sqrt(5e3)) = sqrt(pi / 2e4).
  EXPECT_NEAR(sq::preIntegralM(0.0, 1e4), std::sqrt(M_PI / 2e4), 1e-12);
}

// The table's bilinear error. Measured with 2e5 uniform pairs per band (256 entries per axis):
// 2.0e-6 for depths up to 0.1, 5.3e-6 up to 1 (where a cell's pieces mostly are), 2.2e-5 up
// to 10, 6.1e-4 up to 100 (one end clear, the other opaque: M ~ sqrt(pi / 2b), whose square
// root at gamma = 1 bilinear interpolation follows worst). The emission error is this times
// |c1 - c0|. Bounds: the measured figures rounded up.
TEST(PreIntegration, TableLookupIsWithinItsInterpolationBound)
{
  const sq::PreIntegrationTable& table = sq::PreIntegrationTable::instance();
  std::mt19937 rng(3);
  const double depths[] = { 1.0, 10.0, 100.0 };
  const double bounds[] = { 1e-5, 5e-5, 1e-3 };
  for (int band = 0; band < 3; ++band)
  {
    std::uniform_real_distribution<double> depth(0.0, depths[band]);
    double largest = 0.0;
    for (int i = 0; i < 50000; ++i)
    {
      const double a = depth(rng), b = depth(rng);
      largest = std::max(largest, std::abs(table.lookup(float(a), float(b)) - sq::preIntegralM(a, b)));
    }
    EXPECT_LT(largest, bounds[band]) << "depths up to " << depths[band];
  }
}

// A thin piece's weights (1 - M, M - T, 1 - T) from their series, against M by quadrature and
// T by expm1 in double, relative to each weight, over depths from 1e-7 to the thin bound 1/16
// at either end. The series' truncation is below 6e-8 there (SqPreIntegration.h); float
// evaluation of ~40 terms adds a few roundings: 2.4e-7 measured, 5e-7 (4 float ulps) allowed.
// The table path, for scale: its 1 - M loses every digit at depth 1e-7 (relative error 1.9).
TEST(PreIntegration, ThinPieceWeightsKeepTheirDigits)
{
  std::vector<float> depths = { 0.0f };
  for (double d = 1e-7; d < SQ_THIN_PIECE_DEPTH; d *= 1.25)
    depths.push_back(float(d));
  depths.push_back(SQ_THIN_PIECE_DEPTH);
  double worst[3] = { 0.0, 0.0, 0.0 };
  for (float a : depths)
    for (float b : depths)
    {
      if (a == 0.0f && b == 0.0f)
        continue;
      const glm::vec3 weights = sq::shared::thinPieceWeights(a, b);
      const double m = sq::preIntegralM(a, b);
      const double oneMinusT = -std::expm1(-0.5 * (double(a) + double(b)));
      const double expected[3] = { 1.0 - m, m - (1.0 - oneMinusT), oneMinusT };
      for (int k = 0; k < 3; ++k)
        worst[k] = std::max(worst[k], std::abs(weights[k] - expected[k]) / expected[k]);
    }
  EXPECT_LT(worst[0], 5e-7) << "1 - M";
  EXPECT_LT(worst[1], 5e-7) << "M - T";
  EXPECT_LT(worst[2], 5e-7) << "1 - T";
}

// ---- the macrocells' strides ----

TEST(Macrocells, StridesFollowTheOpacitySpreadAndEmptyRangesAreSkipped)
{
  sq::MacrocellGrid grid;
  grid.dims = glm::ivec3(6, 1, 1);
  grid.size = glm::dvec3(1.0);
  const float none = std::numeric_limits<float>::infinity();
  // Opacity = scalar on [0, 1] (ramp), so the spread of a range is its width.
  grid.ranges = { { 0.0f, 1.0f }, { 0.2f, 0.7f }, { 0.5f, 0.62f }, { 0.3f, 0.3f },
    { none, -none }, { 0.0f, 0.0f } };
  grid.assignStrides(sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(1), glm::vec3(1), 0.0f, 1.0f, 1001));
  // Widths 1, 0.5 (half -> 2), 0.12 (-> 8: 8 * 0.12 <= 1), 0 (constant opacity 0.3 -> 8), no
  // cell (empty), scalar 0 where the opacity is 0 (empty).
  const std::vector<std::uint8_t> expected = { 1, 2, 8, 8, sq::MacrocellGrid::Empty, sq::MacrocellGrid::Empty };
  EXPECT_EQ(grid.strides, expected);
}

TEST(Macrocells, RangesCoverTheCellsAndTheCacheRebuildsOnlyWhatChanged)
{
  auto geometry = sq::MeshGeometry::build(sqtest::boxOfTetrahedra(8, glm::dvec3(0), glm::dvec3(1)));
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point,
    sqtest::pointField(geometry->mesh, [](const glm::dvec3& p) { return p.x; }));
  const sq::MacrocellGrid grid = sq::MacrocellGrid::build(*geometry, *field);
  // Every macrocell's range holds the field x over the macrocell's own extent and, as the
  // macrocells (1/4 of the box) are whole multiples of the cells (1/8), nothing more: cells that
  // only touch a macrocell lend it nothing.
  ASSERT_EQ(grid.dims, glm::ivec3(4));
  for (int x = 0; x < grid.dims.x; ++x)
  {
    const glm::vec2 r = grid.ranges[grid.index({ x, 1, 2 })];
    EXPECT_NEAR(r.x, x * 0.25, 1e-6);
    EXPECT_NEAR(r.y, (x + 1) * 0.25, 1e-6);
  }
  sq::MacrocellCache cache;
  const sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(1), glm::vec3(1), 0.0f, 1.0f);
  cache.update(*geometry, *field, tf);
  cache.transferFunctionChanged();
  cache.update(*geometry, *field, tf);
  EXPECT_EQ(cache.rangeBuilds(), 1);
  EXPECT_EQ(cache.strideBuilds(), 2);
  cache.geometryOrScalarsChanged();
  cache.update(*geometry, *field, tf);
  EXPECT_EQ(cache.rangeBuilds(), 2);
  EXPECT_EQ(cache.strideBuilds(), 3);
}

// ---- rendering, both backends ----

std::unique_ptr<sq::Backend> makeBackend(sq::BackendKind kind)
{
  try
  {
    return sq::createBackend(kind);
  }
  catch (const std::exception& e)
  {
    ADD_FAILURE() << sq::backendKindName(kind) << ": " << e.what();
    return nullptr;
  }
}


// A field x over the unit box whose transfer function is transparent up to x = 0.5 and of
// constant extinction beyond: the transparent half is skipped, the macrocells holding the
// switch-on are sampled at the minimum step, the rest at the largest stride; the opacity is
// still Beer-Lambert over the visible half's chord.
TEST(AdaptiveSampling, SkipsEmptySpaceAndKeepsBeerLambertOpacity)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
    for (bool tetrahedra : { true, false })
      for (sq::TraversalMethod method : { sq::TraversalMethod::Segment, sq::TraversalMethod::Point })
      {
        SCOPED_TRACE(std::string(sq::backendKindName(kind)) + (tetrahedra ? " tetrahedra " : " hexahedra ") +
          sq::traversalMethodName(method));
        auto backend = makeBackend(kind);
        if (!backend)
          return;
        // Macrocells of 4 mean cell sizes: 1/4 of the box for these hexahedra, 1/8 for the
        // tetrahedra (six to a cube).
        sq::Mesh mesh = tetrahedra ? sqtest::boxOfTetrahedra(16, glm::dvec3(0), glm::dvec3(1))
                                   : sqtest::boxOfHexahedra(16, glm::dvec3(0), glm::dvec3(1));
        const glm::dvec3 origin = mesh.origin;
        auto field = std::make_shared<sq::ScalarField>();
        field->setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, [](const glm::dvec3& p) { return p.x; }));
        auto geometry = sq::MeshGeometry::build(std::move(mesh));
        backend->setGeometry(geometry);
        backend->setScalars(field);
        const double tau = 1.5;
        sq::TransferFunction tf;
        tf.rangeMin = 0.0;
        tf.rangeMax = 1.0;
        for (int i = 0; i < 1025; ++i) // entry 512 is x = 0.5, the last transparent one
          tf.table.push_back(glm::vec4(1.0f, 1.0f, 1.0f, i > 512 ? 0.75f : 0.0f));
        tf.unitDistance = 0.75 / tau;
        backend->setTransferFunction(tf);

        sq::RenderRequest request;
        const glm::dvec3 centre = glm::dvec3(0.5) - origin;
        request.camera = sq::Camera::lookAt(centre + glm::dvec3(2.0, 1.3, 2.6), centre, glm::dvec3(0, 0, 1),
          0.0, 2.2, 0.1, 10.0, 48, 48);
        request.method = method;
        request.step = 1.0 / 256.0;
        request.earlyTerminationOpacity = 1.0f;
        const sq::RenderResult fixed = backend->render(request);
        request.sampling = sq::Sampling::Adaptive;
        const sq::RenderResult adaptive = backend->render(request);

        // Weights add up to the sampled path: within one largest stride (8 steps) at each end of
        // the visible chord, plus one table entry (1/1024 of x) where the opacity switches on,
        // so |alpha - exact| <= tau * (2 * 8 * step + 1/1024 * sqrt(3)). Float: 1e-5.
        const double tolerance = tau * (16.0 * request.step + std::sqrt(3.0) / 1024.0) + 1e-5;
        const glm::dvec3 lower = glm::dvec3(0.5, 0.0, 0.0) - origin, upper = glm::dvec3(1.0) - origin;
        double worst = 0.0;
        for (int y = 0; y < 48; ++y)
          for (int x = 0; x < 48; ++x)
          {
            const double expected = 1.0 - std::exp(-tau * sqtest::chord(request.camera.pixelRay(x, y), lower, upper));
            worst = std::max(worst, std::abs(adaptive.rgba[y * 48 + x].a - expected));
          }
        EXPECT_LT(worst, tolerance);
        EXPECT_EQ(adaptive.stats.nanPixels, 0u);
        EXPECT_EQ(adaptive.stats.lostRays, 0u);
        // Half the box is skipped; of the rest, the macrocells at x in [0.5, 0.75] (hexahedra) or
        // [0.5, 0.625] (tetrahedra) at stride 1 and the others at stride 8: 0.28 or 0.17 of the
        // samples; 1/3 leaves room for strides cut at macrocell exits.
        EXPECT_LT(adaptive.stats.samplesTotal * 3, fixed.stats.samplesTotal);
        EXPECT_EQ(adaptive.stats.sampling, "adaptive");
      }
}

// Where every macrocell has the largest spread (a linear field through a linear opacity ramp
// over a box whose macrocells all span the same range), adaptive sampling is fixed sampling at
// the minimum step: the same samples, opacity from the optical depth instead of the opacity
// table (1e-5 apart).
TEST(AdaptiveSampling, EqualsFixedSamplingWhereEveryMacrocellNeedsTheMinimumStep)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
  {
    SCOPED_TRACE(sq::backendKindName(kind));
    auto backend = makeBackend(kind);
    if (!backend)
      return;
    // 16 cells across, macrocells of 4 mean cell sizes: 4 macrocells along x, each spanning a
    // quarter of the field's range.
    sq::Mesh mesh = sqtest::boxOfHexahedra(16, glm::dvec3(0), glm::dvec3(1));
    auto field = std::make_shared<sq::ScalarField>();
    field->setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, [](const glm::dvec3& p) { return p.x; }));
    auto geometry = sq::MeshGeometry::build(std::move(mesh));
    backend->setGeometry(geometry);
    backend->setScalars(field);
    sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(0.1f, 0.2f, 0.9f),
      glm::vec3(0.9f, 0.4f, 0.1f), 0.0f, 1.0f, 1025);
    tf.unitDistance = 0.5;
    backend->setTransferFunction(tf);
    sq::RenderRequest request;
    const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
    request.camera = sq::Camera::lookAt(centre + glm::dvec3(1.9, -2.3, 1.1), centre, glm::dvec3(0, 0, 1),
      30.0, 0.0, 0.1, 10.0, 40, 40);
    request.step = geometry->meanCellSize / 4.0;
    const sq::RenderResult fixed = backend->render(request);
    request.sampling = sq::Sampling::Adaptive;
    const sq::RenderResult adaptive = backend->render(request);
    ASSERT_EQ(fixed.stats.samplesTotal, adaptive.stats.samplesTotal);
    double worst = 0.0;
    for (std::size_t i = 0; i < fixed.rgba.size(); ++i)
      for (int k = 0; k < 4; ++k)
        worst = std::max(worst, double(std::abs(fixed.rgba[i][k] - adaptive.rgba[i][k])));
    EXPECT_LT(worst, 1e-5);
  }
}

// ---- exact integration ----

// The emission-absorption integral along a ray of length L through the table `tf` with the
// scalar s(u) = s0 + (s1 - s0) u / L, by composite Simpson over 20000 intervals in double, the
// table interpolated here (independent of PreIntegration's pieces and its M table).
glm::dvec4 quadrature(const sq::TransferFunction& tf, double s0, double s1, double length)
{
  auto at = [&](double u) {
    const double s = s0 + (s1 - s0) * u / length;
    const int last = static_cast<int>(tf.table.size()) - 1;
    const double x = std::clamp((s - tf.rangeMin) / (tf.rangeMax - tf.rangeMin) * last, 0.0, double(last));
    const int i = std::min(static_cast<int>(x), last - 1);
    const glm::dvec4 e = glm::dvec4(tf.table[i]) + (x - i) * (glm::dvec4(tf.table[i + 1]) - glm::dvec4(tf.table[i]));
    return glm::dvec4(glm::dvec3(e), e.a / tf.unitDistance);
  };
  const int n = 20000;
  const double h = length / n;
  // Optical depth by Simpson on each interval's halves, emission by Simpson over the whole.
  glm::dvec3 emission(0.0);
  double depth = 0.0;
  auto integrand = [&](double u, double depthHere) {
    const glm::dvec4 v = at(u);
    return glm::dvec3(v) * v.w * std::exp(-depthHere);
  };
  glm::dvec3 previous = integrand(0.0, 0.0);
  for (int i = 0; i < n; ++i)
  {
    const double u0 = i * h, um = u0 + 0.5 * h, u1 = u0 + h;
    const double depthMid = depth + h / 24.0 * (5.0 * at(u0).w + 8.0 * at(um).w - at(u1).w);
    const double depthEnd = depth + h / 6.0 * (at(u0).w + 4.0 * at(um).w + at(u1).w);
    const glm::dvec3 mid = integrand(um, depthMid), end = integrand(u1, depthEnd);
    emission += h / 6.0 * (previous + 4.0 * mid + end);
    previous = end;
    depth = depthEnd;
  }
  return glm::dvec4(emission, 1.0 - std::exp(-depth));
}

// Looking straight down z through the unit box with the scalar linear in z: every pixel sees
// the same integral, through a transfer function with many knots (colour and opacity vary
// non-linearly), rising and falling along the ray.
TEST(ExactIntegration, MatchesQuadratureOfTheTransferFunctionAlongLinearSegments)
{
  sq::TransferFunction tf;
  tf.rangeMin = 0.0;
  tf.rangeMax = 1.0;
  tf.unitDistance = 0.4;
  for (int i = 0; i < 256; ++i)
  {
    const float s = i / 255.0f;
    tf.table.push_back(glm::vec4(s * s, std::sin(3.0f * s) * 0.5f + 0.5f, 1.0f - s, 0.2f + 0.8f * s * s));
  }
  for (sq::BackendKind kind : sqtest::backendsHere())
    for (bool tetrahedra : { true, false })
      for (bool rising : { true, false })
      {
        SCOPED_TRACE(std::string(sq::backendKindName(kind)) + (tetrahedra ? " tetrahedra" : " hexahedra") +
          (rising ? " rising" : " falling"));
        auto backend = makeBackend(kind);
        if (!backend)
          return;
        sq::Mesh mesh = tetrahedra ? sqtest::boxOfTetrahedra(5, glm::dvec3(0), glm::dvec3(1))
                                   : sqtest::boxOfHexahedra(5, glm::dvec3(0), glm::dvec3(1));
        const glm::dvec3 origin = mesh.origin;
        auto field = std::make_shared<sq::ScalarField>();
        // The ray goes down: the scalar rises along it when it is 1 - z.
        field->setValues(sq::ScalarCentering::Point,
          sqtest::pointField(mesh, [&](const glm::dvec3& p) { return rising ? 1.0 - p.z : p.z; }));
        auto geometry = sq::MeshGeometry::build(std::move(mesh));
        backend->setGeometry(geometry);
        backend->setScalars(field);
        backend->setTransferFunction(tf);
        const glm::dvec3 eye = glm::dvec3(0.5, 0.5, 2.0) - origin;
        sq::RenderRequest request;
        request.camera = sq::Camera::lookAt(eye, eye - glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), 0.0, 0.8,
          0.5, 10.0, 12, 12);
        request.earlyTerminationOpacity = 1.0f;
        request.step = 0.1; // not used by exact integration
        request.integration = sq::Integration::Exact;
        const sq::RenderResult exact = backend->render(request);
        request.integration = sq::Integration::Sampled;
        request.step = 1.0 / 32.0;
        const sq::RenderResult sampled = backend->render(request);

        const glm::dvec4 expected = rising ? quadrature(tf, 0.0, 1.0, 1.0) : quadrature(tf, 1.0, 0.0, 1.0);
        // Every piece here is thin (optical depth at most 2.5 / 255): its weights come from the
        // series, below float rounding (PreIntegration.ThinPieceWeightsKeepTheirDigits), and
        // what is left is float compositing of ~260 pieces: 2.4e-6 measured, 1e-5 allowed.
        double worstExact = 0.0, worstSampled = 0.0;
        for (std::size_t i = 0; i < exact.rgba.size(); ++i)
          for (int k = 0; k < 4; ++k)
          {
            worstExact = std::max(worstExact, std::abs(exact.rgba[i][k] - expected[k]));
            worstSampled = std::max(worstSampled, std::abs(sampled.rgba[i][k] - expected[k]));
          }
        EXPECT_LT(worstExact, 1e-5);
        // The double-precision exact reference agrees with the quadrature to the quadrature's
        // precision: Simpson's rule meets the transfer function's 255 kinks between its nodes,
        // each costing ~h^2 of the slope change (h = 5e-5): 1e-8 measured, 1e-7 allowed.
        if (kind == sq::BackendKind::Embree)
        {
          const sq::ReferenceImage reference = sq::renderExactReference(geometry->mesh, *field, tf, request);
          for (const glm::dvec4& pixel : reference.rgba)
            for (int k = 0; k < 4; ++k)
              ASSERT_NEAR(pixel[k], expected[k], 1e-7);
        }
        // The point of it: exact beats 32 samples through the box by a wide margin.
        EXPECT_LT(worstExact * 10.0, worstSampled);
        EXPECT_EQ(exact.stats.integration, "exact");
        EXPECT_EQ(exact.stats.nanPixels, 0u);
        EXPECT_EQ(exact.stats.lostRays, 0u);
        // One query per cell crossed (5 cells down for hexahedra; tetrahedra: more).
        EXPECT_GE(exact.stats.queriesPerRayMean, 5.0);
      }
}

// Cell data: piecewise constant along the ray, so each cell's segment is Beer-Lambert with its
// own colour; the exact answer composites five slabs.
TEST(ExactIntegration, CellDataSlabsCompositeExactly)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
  {
    SCOPED_TRACE(sq::backendKindName(kind));
    auto backend = makeBackend(kind);
    if (!backend)
      return;
    sq::Mesh mesh = sqtest::boxOfHexahedra(5, glm::dvec3(0), glm::dvec3(1));
    const glm::dvec3 origin = mesh.origin;
    std::vector<float> values(mesh.cellCount());
    for (std::size_t c = 0; c < mesh.cellCount(); ++c)
    {
      glm::dvec3 centre(0.0);
      for (int k = 0; k < 8; ++k)
        centre += mesh.points[mesh.cellVertices(c)[k]] / 8.0;
      values[c] = static_cast<float>(std::floor((centre.z + origin.z) * 5.0) / 4.0); // 0, .25, ..., 1 by layer
    }
    auto field = std::make_shared<sq::ScalarField>();
    field->setValues(sq::ScalarCentering::Cell, values);
    auto geometry = sq::MeshGeometry::build(std::move(mesh));
    backend->setGeometry(geometry);
    backend->setScalars(field);
    sq::TransferFunction tf = sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(1, 0, 0), glm::vec3(0, 0, 1), 0.1f, 0.9f, 5);
    tf.unitDistance = 0.3;
    backend->setTransferFunction(tf);
    const glm::dvec3 eye = glm::dvec3(0.5, 0.5, 2.0) - origin;
    sq::RenderRequest request;
    request.camera = sq::Camera::lookAt(eye, eye - glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), 0.0, 0.8, 0.5, 10.0, 8, 8);
    request.earlyTerminationOpacity = 1.0f;
    request.step = 0.1;
    request.integration = sq::Integration::Exact;
    const sq::RenderResult exact = backend->render(request);
    glm::dvec4 expected(0.0);
    for (int layer = 4; layer >= 0; --layer) // from the top (z = 1) down
    {
      const glm::dvec4 e(tf.table[layer]);
      const double alpha = 1.0 - std::exp(-e.a / tf.unitDistance * 0.2);
      expected += (1.0 - expected.a) * glm::dvec4(glm::dvec3(e) * alpha, alpha);
    }
    for (const glm::vec4& pixel : exact.rgba)
      for (int k = 0; k < 4; ++k)
        ASSERT_NEAR(pixel[k], expected[k], 1e-5); // constant pieces: M is not used; float only
  }
}

// Exact integration of `values` (point data) on `mesh`, seen obliquely (segments of every length,
// through edges and vertices), by segment query and by the hybrid method, against the
// double-precision exact reference: the largest difference below `tolerance`, no NaN, no lost
// ray, and the hybrid method walking.
void expectExactMatchesTheReference(sq::BackendKind kind, sq::Mesh mesh, const std::vector<float>& values, double tolerance)
{
  auto backend = makeBackend(kind);
  ASSERT_TRUE(backend);
  auto field = std::make_shared<sq::ScalarField>();
  field->setValues(sq::ScalarCentering::Point, values);
  auto geometry = sq::MeshGeometry::build(std::move(mesh));
  backend->setGeometry(geometry);
  backend->setScalars(field);
  sq::TransferFunction tf = sq::TransferFunction::ramp(field->rangeMin, field->rangeMax,
    glm::vec3(0.1f, 0.2f, 0.9f), glm::vec3(0.9f, 0.3f, 0.1f), 0.05f, 0.9f);
  tf.unitDistance = 0.5;
  backend->setTransferFunction(tf);
  sq::RenderRequest request;
  const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
  const double radius = 0.5 * glm::length(geometry->boundsUpper - geometry->boundsLower);
  request.camera = sq::Camera::lookAt(centre + radius * glm::dvec3(1.2, -2.1, 1.4), centre,
    glm::dvec3(0, 0, 1), 30.0, 0.0, 0.1 * radius, 10.0 * radius, 40, 40);
  request.step = 0.1;
  request.earlyTerminationOpacity = 1.0f;
  request.integration = sq::Integration::Exact;
  const sq::ReferenceImage reference = sq::renderExactReference(geometry->mesh, *field, tf, request);
  for (const sq::TraversalMethod method : { sq::TraversalMethod::Segment, sq::TraversalMethod::Hybrid })
  {
    SCOPED_TRACE(sq::traversalMethodName(method));
    request.method = method;
    const sq::RenderResult exact = backend->render(request);
    const sq::RgbaDifference d = sq::compareRgba(exact.rgba, reference.rgba, 0.0);
    EXPECT_LT(d.maxAbs, tolerance);
    EXPECT_EQ(d.nonFinite, 0u);
    EXPECT_EQ(exact.stats.lostRays, 0u);
    if (method == sq::TraversalMethod::Hybrid)
    {
      EXPECT_GT(exact.stats.walkedCells, 0u);
    }
  }
}

double smoothField(const glm::dvec3& p)
{
  return std::sin(2.0 * p.x) + p.y * p.z;
}

// On meshes of every shape, the fast exact integration against the double-precision reference.
// Tolerances: tetrahedra, float compositing and the M table's error (5.3e-6 times the colour
// change) on the few pieces deeper than 1/16, the rest taking the series: 3.1e-6 (Embree) and
// 4.0e-6 (lavapipe) measured, 2e-5 allowed; mixed cells add the difference between our
// curved-cell pieces (scalar within 1e-3 of the range of piecewise linear) and the
// reference's 32 pieces: the opacity of 1e-3 of the range over a ray, 2e-3 (5.8e-4 measured).
TEST(ExactIntegration, MatchesTheExactReferenceOnMixedAndTetrahedralMeshes)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
    for (bool mixed : { false, true })
    {
      SCOPED_TRACE(std::string(sq::backendKindName(kind)) + (mixed ? " mixed" : " tetrahedra"));
      sq::Mesh mesh = mixed ? sqtest::mixedCells(3) : sqtest::boxOfTetrahedra(6, glm::dvec3(0), glm::dvec3(1));
      const std::vector<float> values = sqtest::pointField(mesh, smoothField);
      expectExactMatchesTheReference(kind, std::move(mesh), values, mixed ? 2e-3 : 2e-5);
    }
}

// Exact integration's first query starts just before the box of the rendered cells
// (firstExactDistance), where no cell can hold it: its entry face is the answer, and the tie
// rule, which decides between an entry face and an exit face at one distance, is not asked
// (shared::outsideBox, both backends). Before, every ray asked it once. On a box of tetrahedra
// seen from outside, the hybrid method then asks it nowhere: it walks into the cell behind the
// entry face and on from there. (Segment query still asks it where the first query's entry face
// lies just beyond the face tolerance, rounding, and the next query starts on that face, inside
// the box.)
TEST(ExactIntegration, AQueryFromOutsideTheBoxAsksNoTieRule)
{
  for (sq::BackendKind kind : sqtest::backendsHere())
  {
    SCOPED_TRACE(sq::backendKindName(kind));
    auto backend = makeBackend(kind);
    ASSERT_TRUE(backend);
    sq::Mesh mesh = sqtest::boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1));
    auto field = std::make_shared<sq::ScalarField>();
    field->setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, smoothField));
    auto geometry = sq::MeshGeometry::build(std::move(mesh));
    backend->setGeometry(geometry);
    backend->setScalars(field);
    backend->setTransferFunction(sq::TransferFunction::ramp(field->rangeMin, field->rangeMax,
      glm::vec3(0.1f, 0.2f, 0.9f), glm::vec3(0.9f, 0.3f, 0.1f), 0.05f, 0.9f));
    sq::RenderRequest request;
    const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
    request.camera = sq::Camera::lookAt(centre + glm::dvec3(1.3, -2.2, 1.5), centre, glm::dvec3(0, 0, 1), 30.0,
      0.0, 0.1, 10.0, 24, 24);
    request.step = 0.1; // checked, unused by exact integration
    request.integration = sq::Integration::Exact;
    request.method = sq::TraversalMethod::Hybrid;
    const sq::RenderResult result = backend->render(request);
    EXPECT_GT(result.stats.rays, 0u);
    EXPECT_EQ(result.stats.tieRuleQueries, 0u);
    EXPECT_EQ(result.stats.lostRays, 0u);
  }
}

// Along a walk each segment starts from the last one's end value (the face is shared). Across a
// crack it must not: the upper half of a box of tetrahedra has its own copies of its points,
// which hold the field plus 0.5, so the scalar jumps there. Carried across, each ray's first
// upper segment would start 0.5 off (2.1e-2 from the reference, measured). The tolerance is the
// tetrahedra's of the test above (3.1e-6 and 4.0e-6 measured here too).
TEST(ExactIntegration, AValueJumpAcrossACrackIsNotCarriedOver)
{
  const sq::Mesh box = sqtest::boxOfTetrahedra(6, glm::dvec3(0), glm::dvec3(1));
  const std::size_t shared = box.points.size();
  const std::vector<float> centroidHeight = sqtest::cellField(box, [](const glm::dvec3& p) { return p.z; });
  sq::Mesh mesh = sqtest::detachCells(box, [&](std::size_t c) { return centroidHeight[c] > 0.5f; });
  ASSERT_GT(mesh.points.size(), shared);
  std::vector<float> values = sqtest::pointField(mesh, smoothField);
  for (std::size_t i = shared; i < values.size(); ++i)
    values[i] += 0.5f;
  for (sq::BackendKind kind : sqtest::backendsHere())
  {
    SCOPED_TRACE(sq::backendKindName(kind));
    expectExactMatchesTheReference(kind, mesh, values, 2e-5);
  }
}

TEST(ExactIntegration, IsRefusedWherePointQueryOrAdaptiveSamplingIsAsked)
{
  sq::RenderRequest request;
  request.camera.width = request.camera.height = 4;
  request.step = 0.1;
  request.integration = sq::Integration::Exact;
  request.method = sq::TraversalMethod::Point;
  EXPECT_NE(request.validate().find("needs segment query"), std::string::npos);
  request.method = sq::TraversalMethod::Hybrid;
  EXPECT_EQ(request.validate(), "");
  request.method = sq::TraversalMethod::Segment;
  request.sampling = sq::Sampling::Adaptive;
  EXPECT_NE(request.validate().find("adaptive"), std::string::npos);
  request.sampling = sq::Sampling::Fixed;
  EXPECT_EQ(request.validate(), "");
}

} // namespace
