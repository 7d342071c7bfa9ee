// Unique faces, their cells and the quad triangulation (Documentation/ARCHITECTURE.md, "The face
// set's orientation").
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <tbb/global_control.h>

#include "CellGeometry.h"
#include "FaceSet.h"
#include "TestMeshes.h"

namespace
{


TEST(FaceSet, OneTetrahedronHasFourBoundaryFaces)
{
  const sq::FaceSet faces = sq::FaceSet::build(sqtest::singleCell(sq::CellShape::Tetrahedron));
  EXPECT_EQ(faces.faces.size(), 4u);
  EXPECT_EQ(faces.triangles.size(), 4u);
  EXPECT_EQ(faces.statistics.boundaryFaces, 4u);
  EXPECT_EQ(faces.statistics.interiorFaces, 0u);
}

TEST(FaceSet, TwoTetrahedraSharingAFaceHaveSevenFaces)
{
  const sq::FaceSet faces = sq::FaceSet::build(sqtest::twoTetrahedra());
  EXPECT_EQ(faces.faces.size(), 7u);
  EXPECT_EQ(faces.statistics.interiorFaces, 1u);
  for (const sq::Face& f : faces.faces)
  {
    if (f.outerCell >= 0)
    {
      EXPECT_NE(f.innerCell, f.outerCell);
    }
  }
}

TEST(FaceSet, OneHexahedronHasSixQuadsAndTwelveTriangles)
{
  const sq::FaceSet faces = sq::FaceSet::build(sqtest::singleCell(sq::CellShape::Hexahedron));
  EXPECT_EQ(faces.faces.size(), 6u);
  EXPECT_EQ(faces.triangles.size(), 12u);
  for (const sq::Face& f : faces.faces)
  {
    EXPECT_EQ(f.vertexCount, 4);
    EXPECT_EQ(f.triangleCount, 2);
  }
}

TEST(FaceSet, WedgeAndPyramidFaceCounts)
{
  const sq::FaceSet wedge = sq::FaceSet::build(sqtest::singleCell(sq::CellShape::Wedge));
  EXPECT_EQ(wedge.faces.size(), 5u);
  EXPECT_EQ(wedge.triangles.size(), 8u); // 2 triangles + 3 quads
  const sq::FaceSet pyramid = sq::FaceSet::build(sqtest::singleCell(sq::CellShape::Pyramid));
  EXPECT_EQ(pyramid.faces.size(), 5u);
  EXPECT_EQ(pyramid.triangles.size(), 6u); // 4 triangles + 1 quad
}

// Every triangle's normal must point out of its face's inner cell: compare with the direction
// from the inner cell's centroid to the triangle.
TEST(FaceSet, NormalsPointOutOfTheInnerCell)
{
  for (const sq::Mesh& mesh : { sqtest::mixedCells(2), sqtest::boxOfTetrahedra(3, glm::dvec3(0), glm::dvec3(1)) })
  {
    const sq::FaceSet faces = sq::FaceSet::build(mesh);
    EXPECT_EQ(faces.statistics.degenerateCellsDropped, 0u);
    EXPECT_EQ(faces.statistics.invertedCellsReoriented, 0u);
    EXPECT_EQ(faces.statistics.nonManifoldFaces, 0u);
    for (std::size_t t = 0; t < faces.triangles.size(); ++t)
    {
      const sq::Face& face = faces.faces[faces.faceOfTriangle(static_cast<std::uint32_t>(t))];
      const std::int32_t* ids = mesh.cellVertices(face.innerCell);
      glm::dvec3 centroid(0.0);
      const int n = sq::vertexCount(mesh.cellShapes[face.innerCell]);
      for (int k = 0; k < n; ++k)
        centroid += mesh.points[ids[k]];
      centroid /= double(n);
      const glm::dvec3 triangleCentre =
        (mesh.points[faces.triangles[t].x] + mesh.points[faces.triangles[t].y] + mesh.points[faces.triangles[t].z]) / 3.0;
      EXPECT_GT(glm::dot(sq::triangleNormal(mesh, faces.triangles[t]), triangleCentre - centroid), 0.0)
        << "triangle " << t;
    }
  }
}

// The mixed mesh is conforming: its only boundary faces lie on the outside of its domain
// ([0,3]x[0,1]x[0,1] plus [1,2]x[0,1]x[1,2]); an unmatched interior face would be a crack.
TEST(FaceSet, MixedMeshIsWatertight)
{
  const sq::Mesh mesh = sqtest::mixedCells(2);
  const sq::FaceSet faces = sq::FaceSet::build(mesh);
  double boundaryArea = 0.0;
  for (std::size_t t = 0; t < faces.triangles.size(); ++t)
  {
    if (faces.faces[faces.faceOfTriangle(static_cast<std::uint32_t>(t))].outerCell < 0)
    {
      const glm::dvec3 a = mesh.points[faces.triangles[t].x], b = mesh.points[faces.triangles[t].y],
                       c = mesh.points[faces.triangles[t].z];
      boundaryArea += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
  }
  // Surface of the union of the 3x1x1 slab and the 1x1x1 cube on its middle: 14 + 4 = 18.
  EXPECT_NEAR(boundaryArea, 18.0, 1e-9);
}

TEST(FaceSet, QuadDiagonalDependsOnGlobalIdsOnly)
{
  // Two hexahedra sharing a quad: the shared face is stored once, so both cells see the same
  // two triangles; the diagonal goes through the smallest global id of the quad.
  const sq::Mesh mesh = sqtest::boxOfHexahedra(2, glm::dvec3(0), glm::dvec3(1));
  const sq::FaceSet faces = sq::FaceSet::build(mesh);
  for (const sq::Face& f : faces.faces)
  {
    // The quad's vertices are those of its two triangles.
    ASSERT_EQ(f.triangleCount, 2);
    std::uint32_t smallest = ~0u;
    for (int k = 0; k < 2; ++k)
    {
      const glm::u32vec3 t = faces.triangles[f.firstTriangle + k];
      smallest = std::min({ smallest, t.x, t.y, t.z });
    }
    for (int k = 0; k < 2; ++k)
    {
      const glm::u32vec3 t = faces.triangles[f.firstTriangle + k];
      EXPECT_TRUE(t.x == smallest || t.y == smallest || t.z == smallest);
    }
  }
  EXPECT_EQ(faces.statistics.interiorFaces, 12u); // 3 internal planes x 4 quads
}

TEST(FaceSet, ZeroVolumeCellsAreDroppedAndInvertedCellsReoriented)
{
  sq::Mesh mesh;
  mesh.setWorldPoints({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 } });
  const std::int32_t inverted[4] = { 0, 2, 1, 3 };
  const std::int32_t flat[4] = { 0, 1, 2, 4 }; // four points in the plane z = 0
  mesh.addCell(sq::CellShape::Tetrahedron, inverted);
  mesh.addCell(sq::CellShape::Tetrahedron, flat);
  const sq::FaceSet faces = sq::FaceSet::build(mesh);
  EXPECT_EQ(faces.statistics.degenerateCellsDropped, 1u);
  EXPECT_EQ(faces.statistics.invertedCellsReoriented, 1u);
  EXPECT_EQ(faces.faces.size(), 4u);
  EXPECT_FALSE(faces.cellRendered[1]);
  // Re-oriented: normals still point out of the inverted cell.
  const glm::dvec3 centroid =
    0.25 * (mesh.points[0] + mesh.points[1] + mesh.points[2] + mesh.points[3]);
  for (std::size_t t = 0; t < faces.triangles.size(); ++t)
  {
    const glm::dvec3 centre = (mesh.points[faces.triangles[t].x] +
      mesh.points[faces.triangles[t].y] + mesh.points[faces.triangles[t].z]) / 3.0;
    EXPECT_GT(glm::dot(sq::triangleNormal(mesh, faces.triangles[t]), centre - centroid), 0.0);
  }
}

// Each cell lists exactly the faces that name it as their inner or outer cell, each once.
void expectCellFaceListsMatchTheFaces(const sq::FaceSet& faces)
{
  std::vector<int> listed(faces.faces.size(), 0);
  for (std::size_t c = 0; c + 1 < faces.cellFaceOffsets.size(); ++c)
  {
    for (std::uint32_t k = faces.cellFaceOffsets[c]; k < faces.cellFaceOffsets[c + 1]; ++k)
    {
      ASSERT_LT(faces.cellFace(k), faces.faces.size()) << "cell " << c;
      const sq::Face& face = faces.faces[faces.cellFace(k)];
      EXPECT_TRUE(face.innerCell == std::int32_t(c) || face.outerCell == std::int32_t(c)) << "cell " << c;
      // Out of the inner cell; into the outer one unless the two are folded.
      const double expected = face.innerCell == std::int32_t(c) || face.folded ? 1.0 : -1.0;
      EXPECT_EQ(faces.cellFaceOutward(k), expected) << "cell " << c;
      ++listed[faces.cellFace(k)];
    }
  }
  for (std::size_t f = 0; f < faces.faces.size(); ++f)
  {
    EXPECT_EQ(listed[f], faces.faces[f].outerCell >= 0 ? 2 : 1) << "face " << f;
  }
}

// The build runs in parallel chunks whose bounds depend on the cell count alone: one thread and
// all threads give the same arrays, bit for bit (82,944 tetrahedra make two chunks of cells and
// several of vertices).
TEST(FaceSet, TheBuildIsTheSameOnOneThreadAsOnAll)
{
  for (const sq::Mesh& mesh : { sqtest::boxOfTetrahedra(24, glm::dvec3(0), glm::dvec3(1)), sqtest::mixedCells(6) })
  {
    const sq::FaceSet all = sq::FaceSet::build(mesh);
    sq::FaceSet one;
    {
      tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
      one = sq::FaceSet::build(mesh);
    }
    ASSERT_EQ(all.faces.size(), one.faces.size());
    for (std::size_t f = 0; f < all.faces.size(); ++f)
    {
      EXPECT_EQ(all.faces[f].innerCell, one.faces[f].innerCell);
      EXPECT_EQ(all.faces[f].outerCell, one.faces[f].outerCell);
      EXPECT_EQ(all.faces[f].firstTriangle, one.faces[f].firstTriangle);
    }
    EXPECT_EQ(all.triangles, one.triangles);
    EXPECT_EQ(all.cellFaces, one.cellFaces);
    EXPECT_EQ(all.cellConvex, one.cellConvex);
    EXPECT_EQ(all.statistics.renderedVolume, one.statistics.renderedVolume); // summed in chunk order
    expectCellFaceListsMatchTheFaces(all);
  }
}

// Each triangle belongs to the face whose triangle range holds it. A tetrahedral mesh's faces
// are one triangle each, and the map is then left empty (triangle t is face t); a mesh with
// quads keeps it.
TEST(FaceSet, EachTriangleKnowsItsFaceWithTheMapOnlyWhereNeeded)
{
  const sq::FaceSet tets = sq::FaceSet::build(sqtest::boxOfTetrahedra(3, glm::dvec3(0), glm::dvec3(1)));
  const sq::FaceSet mixed = sq::FaceSet::build(sqtest::mixedCells(2));
  EXPECT_TRUE(tets.triangleFace.empty());
  EXPECT_EQ(tets.triangles.size(), tets.faces.size());
  EXPECT_EQ(mixed.triangleFace.size(), mixed.triangles.size());
  for (const sq::FaceSet* set : { &tets, &mixed })
  {
    for (std::uint32_t f = 0; f < set->faces.size(); ++f)
    {
      const sq::Face& face = set->faces[f];
      for (std::uint32_t t = face.firstTriangle; t < face.firstTriangle + face.triangleCount; ++t)
      {
        EXPECT_EQ(set->faceOfTriangle(t), f);
      }
    }
  }
}

// Three tetrahedra on one triangle (two on one side): the face keeps the first two cells (the
// smallest ids), the third cell lists only its other three faces.
TEST(FaceSet, AThirdCellOnAFaceIsLeftOutOfThatFace)
{
  sq::Mesh mesh;
  mesh.setWorldPoints({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 0, 0, -1 }, { 0.2, 0.2, 2 } });
  const std::int32_t above[4] = { 0, 1, 2, 3 }, below[4] = { 0, 2, 1, 4 }, alsoAbove[4] = { 0, 1, 2, 5 };
  mesh.addCell(sq::CellShape::Tetrahedron, above);
  mesh.addCell(sq::CellShape::Tetrahedron, below);
  mesh.addCell(sq::CellShape::Tetrahedron, alsoAbove);
  const sq::FaceSet faces = sq::FaceSet::build(mesh);
  EXPECT_EQ(faces.statistics.nonManifoldFaces, 1u);
  EXPECT_EQ(faces.faces.size(), 10u); // 3 x 4 faces, the shared one counted once
  EXPECT_EQ(faces.cellFaceOffsets[1] - faces.cellFaceOffsets[0], 4u);
  EXPECT_EQ(faces.cellFaceOffsets[2] - faces.cellFaceOffsets[1], 4u);
  EXPECT_EQ(faces.cellFaceOffsets[3] - faces.cellFaceOffsets[2], 3u);
  expectCellFaceListsMatchTheFaces(faces);
}

TEST(CellGeometry, SignedVolumesOfReferenceCells)
{
  // Tet 1/6, hex 1, wedge 1/2, pyramid 1/3 (unit reference cells of TestMeshes).
  const std::pair<sq::CellShape, double> expected[] = { { sq::CellShape::Tetrahedron, 1.0 / 6 },
    { sq::CellShape::Hexahedron, 1.0 }, { sq::CellShape::Wedge, 0.5 }, { sq::CellShape::Pyramid, 1.0 / 3 } };
  for (const auto& [shape, volume] : expected)
  {
    const sq::Mesh mesh = sqtest::singleCell(shape);
    std::vector<glm::dvec3> v;
    for (int k = 0; k < sq::vertexCount(shape); ++k)
      v.push_back(mesh.points[k]);
    EXPECT_NEAR(sq::signedCellVolume(shape, v.data()), volume, 1e-12) << sq::cellShapeName(shape);
  }
}

} // namespace
