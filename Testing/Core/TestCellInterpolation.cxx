// Interpolation reproduces linear fields exactly in every cell type (Documentation/ARCHITECTURE.md,
// "Numerics").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "CellGeometry.h"
#include "CellSampler.h"
#include "SqInterpolation.h"
#include "TestMeshes.h"

namespace
{

double linearField(const glm::dvec3& p)
{
  return 0.5 + 2.0 * p.x - 3.0 * p.y + 0.25 * p.z;
}

// A random affine-plus-bilinear distortion of the reference cell keeps it valid (positive
// Jacobian) for amplitudes under ~0.15 of the cell size, and makes hexahedra non-affine.
sq::Mesh distorted(sq::CellShape shape, std::mt19937& rng, double amplitude)
{
  sq::Mesh mesh = sqtest::singleCell(shape);
  std::uniform_real_distribution<double> jitter(-amplitude, amplitude);
  std::vector<glm::dvec3> world;
  for (const glm::dvec3& p : mesh.points)
    world.push_back(p + mesh.origin + glm::dvec3(jitter(rng), jitter(rng), jitter(rng)));
  mesh.setWorldPoints(world);
  return mesh;
}

class Interpolation : public ::testing::TestWithParam<sq::CellShape>
{
};

TEST_P(Interpolation, ReproducesLinearFieldsExactly)
{
  const sq::CellShape shape = GetParam();
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    const sq::Mesh mesh = distorted(shape, rng, 0.12);
    sq::ScalarField field;
    field.setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, linearField));
    sq::CellSampler<sq::ScalarCentering::Point> sampler(mesh, field);
    sampler.prepare(0);
    std::vector<glm::dvec3> v(mesh.points.begin(), mesh.points.end());
    for (int s = 0; s < 50; ++s)
    {
      // A random point of the cell: map random parametric coordinates through the cell.
      glm::dvec3 pc(unit(rng), unit(rng), unit(rng));
      pc = sq::clampToParametricDomain(shape, pc);
      double w[8];
      sq::shapeFunctions(shape, pc, w);
      glm::dvec3 p(0.0);
      for (int k = 0; k < sq::vertexCount(shape); ++k)
        p += w[k] * v[k];
      // float output: relative precision 6e-8 of values of order 1 -> 1e-6 leaves margin for the
      // Newton tolerance (1e-10 parametric) and the float conversion of the field values.
      EXPECT_NEAR(sampler.value(p), linearField(p + mesh.origin), 1e-6)
        << sq::cellShapeName(shape) << " trial " << trial << " sample " << s;
    }
  }
}

TEST_P(Interpolation, NewtonConvergesAndRecoversParametricCoordinates)
{
  const sq::CellShape shape = GetParam();
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(0.05, 0.9);
  const sq::Mesh mesh = distorted(shape, rng, 0.1);
  std::vector<glm::dvec3> v(mesh.points.begin(), mesh.points.end());
  for (int s = 0; s < 100; ++s)
  {
    glm::dvec3 pc = sq::clampToParametricDomain(shape, glm::dvec3(unit(rng), unit(rng), unit(rng)));
    if (shape == sq::CellShape::Pyramid)
      pc.z = std::min(pc.z, 0.9); // the apex (t = 1) is singular: any (r, s) maps to it
    double w[8];
    sq::shapeFunctions(shape, pc, w);
    glm::dvec3 p(0.0);
    for (int k = 0; k < sq::vertexCount(shape); ++k)
      p += w[k] * v[k];
    const sq::ParametricResult r = sq::parametricCoordinates(shape, v.data(), p, sq::parametricCenter(shape));
    EXPECT_TRUE(r.converged);
    // Newton stops where the error its contracting updates leave is under 1e-10 (the last update
    // under 1e-10, or u_k^2 < 1e-10 (u_k-1 - u_k)); 1e-9 leaves room for the contraction's slowing.
    EXPECT_NEAR(r.pcoords.x, pc.x, 1e-9);
    EXPECT_NEAR(r.pcoords.y, pc.y, 1e-9);
    EXPECT_NEAR(r.pcoords.z, pc.z, 1e-9);
  }
}

// Newton's iteration reads the cell's map in monomials (shared::cellMapCoefficients): the
// expansion must be the shape functions' map itself, at any point (a polynomial identity, so
// inside and outside the parametric domain), for strongly warped cells whose every coefficient
// is non-zero.
TEST_P(Interpolation, MapInMonomialsIsTheShapeFunctionsMap)
{
  const sq::CellShape shape = GetParam();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> anywhere(-0.5, 1.5);
  for (int trial = 0; trial < 10; ++trial)
  {
    const sq::Mesh mesh = distorted(shape, rng, 0.3);
    std::vector<glm::dvec3> v(mesh.points.begin(), mesh.points.end());
    glm::dvec3 c[8];
    sq::shared::cellMapCoefficients(static_cast<int>(shape), v.data(), c);
    for (int s = 0; s < 50; ++s)
    {
      const glm::dvec3 pc(anywhere(rng), anywhere(rng), anywhere(rng));
      double w[8];
      sq::shapeFunctions(shape, pc, w);
      glm::dvec3 expected(0.0);
      for (int k = 0; k < sq::vertexCount(shape); ++k)
        expected += w[k] * v[k];
      const double r = pc.x, t = pc.z, u = pc.y;
      const double monomials[8] = { 1.0, r, u, t, r * u, r * t, u * t, r * u * t };
      glm::dvec3 x(0.0);
      for (int k = 0; k < 8; ++k)
        x += monomials[k] * c[k];
      // Both are sums of a few products of numbers of order 1 in double: rounding near 1e-15;
      // a wrong coefficient is off by the distortion (order 0.1).
      EXPECT_NEAR(glm::length(x - expected), 0.0, 1e-12)
        << sq::cellShapeName(shape) << " trial " << trial << " point " << s;
    }
  }
}

TEST_P(Interpolation, PointsOutsideGiveBoundedValues)
{
  const sq::CellShape shape = GetParam();
  const sq::Mesh mesh = sqtest::singleCell(shape);
  sq::ScalarField field;
  field.setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, linearField));
  sq::CellSampler<sq::ScalarCentering::Point> sampler(mesh, field);
  sampler.prepare(0);
  const float lo = *std::min_element(field.values.begin(), field.values.end());
  const float hi = *std::max_element(field.values.begin(), field.values.end());
  for (const glm::dvec3& p : { glm::dvec3(5, 5, 5), glm::dvec3(-3, 0.2, 0.1), glm::dvec3(0.5, 0.5, -1e3) })
  {
    const float value = sampler.value(p);
    EXPECT_TRUE(std::isfinite(value));
    EXPECT_GE(value, lo);
    EXPECT_LE(value, hi);
  }
}

INSTANTIATE_TEST_SUITE_P(AllShapes, Interpolation,
  ::testing::Values(sq::CellShape::Tetrahedron, sq::CellShape::Hexahedron, sq::CellShape::Wedge,
    sq::CellShape::Pyramid),
  [](const ::testing::TestParamInfo<sq::CellShape>& info) { return std::string(sq::cellShapeName(info.param)); });

// A parallelepiped's map is affine: its parametric point comes in closed form
// (shared::affineCellInverse, no Newton), to rounding (1e-12 allowed, in double). One
// corner moved by 1e-6 of the cell twists the map beyond the 1e-9 the sampler allows, and a
// flat cell has no inverse: both go to Newton.
TEST(Interpolation, AParallelepipedIsInvertedInClosedForm)
{
  const glm::dvec3 x0(0.3, -1.2, 2.0), a(1.0, 0.2, -0.1), b(-0.3, 0.8, 0.25), c(0.1, -0.2, 1.3);
  glm::dvec3 v[8];
  const glm::dvec3 corners[8] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
    { 1, 1, 1 }, { 0, 1, 1 } };
  for (int i = 0; i < 8; ++i)
    v[i] = x0 + corners[i].x * a + corners[i].y * b + corners[i].z * c;
  glm::dvec3 rows[3];
  ASSERT_TRUE(sq::shared::affineCellInverse(SQ_SHAPE_HEXAHEDRON, v, 1e-9, rows));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int s = 0; s < 50; ++s)
  {
    const glm::dvec3 pc(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 r = x0 + pc.x * a + pc.y * b + pc.z * c - v[0];
    EXPECT_NEAR(glm::dot(rows[0], r), pc.x, 1e-12);
    EXPECT_NEAR(glm::dot(rows[1], r), pc.y, 1e-12);
    EXPECT_NEAR(glm::dot(rows[2], r), pc.z, 1e-12);
  }
  // Through the sampler, a field that is not linear (trilinear in r, s, t): its value at p is
  // the interpolant at p's parametric point (float output: 1e-6).
  sq::Mesh mesh = sqtest::singleCell(sq::CellShape::Hexahedron);
  mesh.setWorldPoints(std::vector<glm::dvec3>(v, v + 8));
  sq::ScalarField field;
  const std::vector<float> values = { 0.1f, 0.9f, 0.3f, 0.7f, 0.2f, 1.0f, 0.05f, 0.6f };
  field.setValues(sq::ScalarCentering::Point, values);
  sq::CellSampler<sq::ScalarCentering::Point> sampler(mesh, field);
  sampler.prepare(0);
  for (int s = 0; s < 20; ++s)
  {
    const glm::dvec3 pc(unit(rng), unit(rng), unit(rng));
    double w[8];
    sq::shapeFunctions(sq::CellShape::Hexahedron, pc, w);
    double expected = 0.0;
    for (int i = 0; i < 8; ++i)
      expected += w[i] * values[i];
    EXPECT_NEAR(sampler.value(x0 + pc.x * a + pc.y * b + pc.z * c - mesh.origin), expected, 1e-6);
  }
  glm::dvec3 twisted[8];
  std::copy(v, v + 8, twisted);
  twisted[6] += 1e-6 * glm::length(v[6] - v[0]) * glm::normalize(c);
  EXPECT_FALSE(sq::shared::affineCellInverse(SQ_SHAPE_HEXAHEDRON, twisted, 1e-9, rows));
  glm::dvec3 flat[8];
  for (int i = 0; i < 8; ++i)
    flat[i] = x0 + corners[i].x * a + corners[i].y * b + corners[i].z * (a + b);
  EXPECT_FALSE(sq::shared::affineCellInverse(SQ_SHAPE_HEXAHEDRON, flat, 1e-9, rows));
  // No pyramid is: its map has no affine form.
  EXPECT_FALSE(sq::shared::affineCellInverse(SQ_SHAPE_PYRAMID, v, 1e-9, rows));
}

// A wedge whose top is its base translated (a straight extrusion) is affine the same way; one
// whose top is its base scaled (a boundary layer that thickens) is not.
TEST(Interpolation, AStraightPrismIsInvertedInClosedForm)
{
  const glm::dvec3 x0(-0.4, 0.7, 1.1), a(0.9, 0.1, 0.05), b(0.2, 1.1, -0.1), c(0.05, 0.15, 0.6);
  const glm::dvec3 v[8] = { x0, x0 + a, x0 + b, x0 + c, x0 + c + a, x0 + c + b, glm::dvec3(0), glm::dvec3(0) };
  glm::dvec3 rows[3];
  ASSERT_TRUE(sq::shared::affineCellInverse(SQ_SHAPE_WEDGE, v, 1e-9, rows));
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int s = 0; s < 50; ++s)
  {
    const glm::dvec3 pc = sq::clampToParametricDomain(sq::CellShape::Wedge, glm::dvec3(unit(rng), unit(rng), unit(rng)));
    const glm::dvec3 r = pc.x * a + pc.y * b + pc.z * c;
    EXPECT_NEAR(glm::dot(rows[0], r), pc.x, 1e-12);
    EXPECT_NEAR(glm::dot(rows[1], r), pc.y, 1e-12);
    EXPECT_NEAR(glm::dot(rows[2], r), pc.z, 1e-12);
  }
  const glm::dvec3 grown[8] = { x0, x0 + a, x0 + b, x0 + c, x0 + c + 1.1 * a, x0 + c + 1.1 * b, glm::dvec3(0), glm::dvec3(0) };
  EXPECT_FALSE(sq::shared::affineCellInverse(SQ_SHAPE_WEDGE, grown, 1e-9, rows));
}

TEST(Interpolation, ATriangleValueAlongARayIsTheLinearFieldWhereTheRayCrosses)
{
  // Random triangles and rays that cross their planes, far from the ray's origin (the camera),
  // the corners taken relative to the origin (the worst point of the ray: the weights' rounding
  // grows with the distance over the triangle's size, 1e3 here) and relative to the crossing.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    const glm::dvec3 centre(1000.0 + unit(rng), 200.0 * unit(rng), 300.0 * unit(rng));
    const glm::dvec3 a = centre + glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 b = centre + glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 c = centre + glm::dvec3(unit(rng), unit(rng), unit(rng));
    // A point of the plane, inside the triangle or up to one triangle beyond its edges.
    const double u = 1.5 * unit(rng), v = 1.5 * unit(rng);
    const glm::dvec3 target = a + u * (b - a) + v * (c - a);
    const glm::dvec3 origin(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 direction = glm::normalize(target - origin);
    const glm::dvec3 normal = glm::cross(b - a, c - a);
    if (std::abs(glm::dot(normal, direction)) < 1e-3 * glm::length(normal))
    {
      continue; // nearly in the plane: the crossing itself is ill-conditioned
    }
    const double fa = linearField(a), fb = linearField(b), fc = linearField(c);
    const double fromOrigin =
      sq::shared::triangleValueAlongRay(a - origin, b - origin, c - origin, direction, fa, fb, fc);
    const double fromCrossing =
      sq::shared::triangleValueAlongRay(a - target, b - target, c - target, direction, fa, fb, fc);
    // The field is of order 1e3 and its slope 3.6: relative rounding of the weights near 1e-16
    // times the distance over the size (1e3 from the origin, 1 from the crossing) and the
    // crossing's conditioning (1e3 at worst): 1e-9 of the value; a wrong weight is off by the
    // field's change across the triangle (order 1).
    const double expected = linearField(target);
    EXPECT_NEAR(fromOrigin, expected, 1e-9 * std::abs(expected)) << "trial " << trial;
    EXPECT_NEAR(fromCrossing, expected, 1e-12 * std::abs(expected)) << "trial " << trial;
  }
}

TEST(Interpolation, CellDataIsConstantPerCell)
{
  const sq::Mesh mesh = sqtest::boxOfHexahedra(2, glm::dvec3(0), glm::dvec3(1));
  sq::ScalarField field;
  field.setValues(sq::ScalarCentering::Cell, sqtest::cellField(mesh, linearField));
  sq::CellSampler<sq::ScalarCentering::Cell> sampler(mesh, field);
  for (std::int32_t c = 0; c < 8; ++c)
  {
    sampler.prepare(c);
    EXPECT_EQ(sampler.value(glm::dvec3(0.1)), field.values[c]);
    EXPECT_EQ(sampler.value(glm::dvec3(-0.3)), field.values[c]);
  }
}

// The sampler's setup waits for the first value() in a cell (CellSampler::prepare); a gradient
// asked before any value must still be the new cell's, not the one sampled last. A field of no
// symmetry of the grid makes every tetrahedron's gradient different; the expected one is the
// same formula's on that cell's own vertices, so equality is to the last bit.
TEST(Interpolation, AGradientAskedBeforeAnyValueIsTheNewCells)
{
  const sq::Mesh mesh = sqtest::boxOfTetrahedra(2, glm::dvec3(0), glm::dvec3(1));
  sq::ScalarField field;
  const auto noSymmetry = [](const glm::dvec3& p) {
    return std::sin(3.0 * p.x + 1.7 * p.y) + std::cos(2.3 * p.z - p.x);
  };
  field.setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, noSymmetry));
  const auto gradientOf = [&](std::int32_t cell) {
    glm::dvec3 v[8];
    double f[8];
    const std::int32_t* ids = mesh.cellVertices(cell);
    for (int i = 0; i < 4; ++i)
    {
      v[i] = mesh.points[ids[i]];
      f[i] = field.values[ids[i]];
    }
    return sq::shared::tetrahedronGradient(v, f);
  };
  sq::CellSampler<sq::ScalarCentering::Point> sampler(mesh, field);
  for (std::int32_t cell = 1; cell < static_cast<std::int32_t>(mesh.cellCount()); ++cell)
  {
    const std::int32_t before = cell - 1;
    // Else the test tells nothing.
    ASSERT_NE(gradientOf(before), gradientOf(cell)) << "cell " << cell;
    sampler.prepare(before);
    sampler.value(mesh.points[mesh.cellVertices(before)[0]]);
    sampler.prepare(cell);
    EXPECT_EQ(sampler.gradient(), gradientOf(cell)) << "cell " << cell;
  }
}

// Small meshes keep their cells set up between frames (CellSampler::useCellsSetUpAhead,
// EmbreeBackend): a sampler reading the tetrahedra's interpolants and the hexahedra's and wedges'
// affine maps must answer as one that sets each cell up where a ray enters it, to the last bit
// (the same arithmetic, done earlier): values, clamping and gradients, on a mesh of every shape
// with zero-volume cells (infinite gradients, no affine inverse) and a NaN vertex value (its
// cells' samples NaN), and on the same mesh with its inner points moved (hexahedra that are not
// affine, set up by the sampler itself).
TEST(Interpolation, CellsSetUpAheadAnswerAsSetUpPerCell)
{
  const sq::Mesh mixed = sqtest::withZeroVolumeCells(sqtest::mixedCells(3), 7);
  int kept[2] = { 0, 0 }, notAffine = 0;
  for (const sq::Mesh& mesh : { mixed, sqtest::jitterPoints(mixed, 1.0 / 3.0, 0.2, 3) })
  {
    sq::ScalarField field;
    std::vector<float> values = sqtest::pointField(mesh, [](const glm::dvec3& p) {
      return std::sin(3.0 * p.x + 1.7 * p.y) + std::cos(2.3 * p.z - p.x);
    });
    values[5] = std::numeric_limits<float>::quiet_NaN();
    field.setValues(sq::ScalarCentering::Point, values);
    std::vector<sq::LinearTetrahedron> tetrahedra(mesh.cellCount());
    std::vector<sq::AffineCell> affineCells(mesh.cellCount());
    for (std::size_t c = 0; c < mesh.cellCount(); ++c)
    {
      const sq::CellShape shape = mesh.cellShapes[c];
      if (shape == sq::CellShape::Tetrahedron)
      {
        tetrahedra[c] = sq::linearTetrahedron(mesh, field.values.data(), c);
        ++kept[0];
      }
      else if (shape == sq::CellShape::Hexahedron || shape == sq::CellShape::Wedge)
      {
        affineCells[c] = sq::affineCell(mesh, field.values.data(), c);
        kept[1] += affineCells[c].affine ? 1 : 0;
        notAffine += affineCells[c].affine ? 0 : 1;
      }
    }
    sq::CellSampler<sq::ScalarCentering::Point> perCell(mesh, field), setUpAhead(mesh, field);
    setUpAhead.useCellsSetUpAhead(tetrahedra.data(), affineCells.data());
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> weight(0.0, 1.0);
    const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    for (std::int32_t cell = 0; cell < static_cast<std::int32_t>(mesh.cellCount()); ++cell)
    {
      perCell.prepare(cell);
      setUpAhead.prepare(cell);
      // Weighted means of the vertices, some weights negative: points in the cell and a little
      // beyond (the clamping).
      const std::int32_t* ids = mesh.cellVertices(std::size_t(cell));
      for (int s = 0; s < 8; ++s)
      {
        glm::dvec3 p(0.0);
        double total = 0.0;
        for (int i = 0; i < sq::vertexCount(mesh.cellShapes[std::size_t(cell)]); ++i)
        {
          const double w = weight(rng) - 0.1;
          p += w * mesh.points[ids[i]];
          total += w;
        }
        p /= total;
        const float a = perCell.value(p), b = setUpAhead.value(p);
        EXPECT_TRUE(same(a, b)) << "cell " << cell << ": " << a << " and " << b;
        const glm::dvec3 ga = perCell.gradient(), gb = setUpAhead.gradient();
        for (int k = 0; k < 3; ++k)
        {
          EXPECT_TRUE(same(ga[k], gb[k])) << "cell " << cell << ": " << ga[k] << " and " << gb[k];
        }
      }
    }
  }
  // Else the test tells little: tetrahedra and affine cells kept, and cells that are not affine.
  EXPECT_GT(kept[0], 10);
  EXPECT_GT(kept[1], 10);
  EXPECT_GT(notAffine, 10);
}

} // namespace
