// The benchmark mesh generator (Apps/MeshGenerator.h): the size asked for, valid cells, the
// refinement where it says, and a field both traversal methods render alike.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "CellGeometry.h"
#include "EmbreeBackend.h"
#include "MeshGenerator.h"
#include "MeshGeometry.h"

namespace
{

TEST(MeshGenerator, SizeValidityAndRefinement)
{
  for (const sqapp::GeneratedCells kind : { sqapp::GeneratedCells::Tetrahedra, sqapp::GeneratedCells::Mixed })
  {
    SCOPED_TRACE(sqapp::generatedCellsName(kind));
    sqapp::GeneratedMeshRequest request;
    request.cells = 100000;
    request.kind = kind;
    const sqapp::GeneratedMesh generated = sqapp::generateMesh(request);
    // The lattice is a whole number of cubes per axis: within 15% of the count asked for.
    EXPECT_NEAR(double(generated.mesh.cellCount()), 1e5, 1.5e4);
    const auto geometry = sq::MeshGeometry::build(sq::Mesh(generated.mesh));
    EXPECT_EQ(geometry->faces.statistics.degenerateCellsDropped, 0u);
    EXPECT_EQ(geometry->faces.statistics.invertedCellsReoriented, 0u);
    EXPECT_EQ(generated.field.nonFiniteCount, 0u);
    EXPECT_GT(generated.field.rangeMax - generated.field.rangeMin, 1.5); // the jump across the shock

    // Across the shock cells are ten times thinner radially than far from it: compare the
    // radial extent of cells whose centre lies on the shock with those near the box's faces.
    // The shock's physical radius is where the field is midway (1 + tanh = 1): found from the
    // points, not from the generator's formula.
    double shockRadius = 0.0;
    double closest = 1e9;
    for (std::size_t i = 0; i < generated.mesh.pointCount(); ++i)
    {
      const glm::dvec3 p = generated.mesh.points[i] + generated.mesh.origin - 0.5;
      const double jetFree = std::abs(p.y) + std::abs(p.z) > 0.3 ? 1.0 : 0.0; // away from the jet
      const double distance = std::abs(generated.field.values[i] - 1.0);
      if (jetFree > 0.0 && distance < closest)
      {
        closest = distance;
        shockRadius = glm::length(p);
      }
    }
    double nearExtent = 0.0, farExtent = 0.0;
    int nearCount = 0, farCount = 0;
    for (std::size_t c = 0; c < generated.mesh.cellCount(); ++c)
    {
      const std::int32_t* ids = generated.mesh.cellVertices(c);
      const int n = sq::vertexCount(generated.mesh.cellShapes[c]);
      double lo = 1e9, hi = 0.0, centre = 0.0;
      for (int k = 0; k < n; ++k)
      {
        const double r = glm::length(generated.mesh.points[ids[k]] + generated.mesh.origin - 0.5);
        lo = std::min(lo, r);
        hi = std::max(hi, r);
        centre += r / n;
      }
      if (std::abs(centre - shockRadius) < 0.005)
      {
        nearExtent += hi - lo;
        ++nearCount;
      }
      else if (centre > 0.42 && centre < 0.46)
      {
        farExtent += hi - lo;
        ++farCount;
      }
    }
    ASSERT_GT(nearCount, 0);
    ASSERT_GT(farCount, 0);
    // 10x by the grading; the cells' orientation to the radius spreads it: below 1/5.
    EXPECT_LT((nearExtent / nearCount) / (farExtent / farCount), 0.2) << "shock at r = " << shockRadius;
  }
}

TEST(MeshGenerator, BothMethodsRenderItAlike)
{
  sqapp::GeneratedMeshRequest request;
  request.cells = 20000;
  request.kind = sqapp::GeneratedCells::Mixed;
  const sqapp::GeneratedMesh generated = sqapp::generateMesh(request);
  const auto geometry = sq::MeshGeometry::build(sq::Mesh(generated.mesh));
  sq::EmbreeBackend backend;
  backend.setGeometry(geometry);
  backend.setScalars(std::make_shared<sq::ScalarField>(generated.field));
  sq::TransferFunction tf = sq::TransferFunction::ramp(generated.field.rangeMin, generated.field.rangeMax,
    glm::vec3(0.2f, 0.3f, 0.8f), glm::vec3(0.8f, 0.1f, 0.1f), 0.0f, 1.0f);
  tf.unitDistance = generated.mesh.diagonal() / 8.0;
  backend.setTransferFunction(tf);
  sq::RenderRequest r;
  r.camera = sq::Camera::lookAt(glm::dvec3(1.2, -2.0, 1.1), glm::dvec3(0.0), glm::dvec3(0, 0, 1), 30, 0, 0.1, 10, 32, 32);
  r.step = 0.5 * geometry->meanCellSize;
  r.method = sq::TraversalMethod::Segment;
  const sq::RenderResult segment = backend.render(r);
  r.method = sq::TraversalMethod::Point;
  const sq::RenderResult point = backend.render(r);
  double largest = 0.0;
  for (std::size_t i = 0; i < segment.rgba.size(); ++i)
    for (int k = 0; k < 4; ++k)
      largest = std::max(largest, double(std::abs(segment.rgba[i][k] - point.rgba[i][k])));
  // The wedges' and tetrahedra's triangles meet the hexahedra's quads non-conformingly
  // (coincident faces): samples there may go to either cell, where the point field is
  // continuous up to the interpolation of the two shapes. 1e-3 is 10x what was measured.
  EXPECT_LT(largest, 1e-3);
  EXPECT_EQ(segment.stats.lostRays, 0u);
  EXPECT_EQ(segment.stats.nanPixels + point.stats.nanPixels, 0u);
  EXPECT_GT(segment.stats.samplesTotal, 1000u);
  EXPECT_LT(segment.stats.queriesTotal, point.stats.queriesTotal);
}

} // namespace
