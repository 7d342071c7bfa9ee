// Interpolation reproduces linear fields exactly in every cell type (Documentation/ARCHITECTURE.md,
// "Numerics").
#include <gtest/gtest.h>

#include <random>

#include "CellGeometry.h"
#include "CellSampler.h"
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
    // Newton stops at an update under 1e-10; quadratic convergence puts the error far below.
    EXPECT_NEAR(r.pcoords.x, pc.x, 1e-9);
    EXPECT_NEAR(r.pcoords.y, pc.y, 1e-9);
    EXPECT_NEAR(r.pcoords.z, pc.z, 1e-9);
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

} // namespace
