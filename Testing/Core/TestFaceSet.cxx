// Unique faces, their cells and the quad triangulation (Documentation/ARCHITECTURE.md, "The face
// set's orientation").
#include <gtest/gtest.h>

#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <tbb/global_control.h>

#include "CellGeometry.h"
#include "FaceSet.h"
#include "MeshGeometry.h"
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
  for (std::uint32_t f = 0; f < faces.faces.size(); ++f)
  {
    const sq::IndexRange triangles = faces.triangleRange(f);
    EXPECT_EQ(triangles.end - triangles.begin, 2u);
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
  for (std::uint32_t f = 0; f < faces.faces.size(); ++f)
  {
    // The quad's vertices are those of its two triangles.
    const sq::IndexRange triangles = faces.triangleRange(f);
    ASSERT_EQ(triangles.end - triangles.begin, 2u);
    std::uint32_t smallest = ~0u;
    for (std::uint32_t k = triangles.begin; k < triangles.end; ++k)
    {
      const glm::u32vec3 t = faces.triangles[k];
      smallest = std::min({ smallest, t.x, t.y, t.z });
    }
    for (std::uint32_t k = triangles.begin; k < triangles.end; ++k)
    {
      const glm::u32vec3 t = faces.triangles[k];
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
  ASSERT_FALSE(faces.cellRendered.empty());
  std::size_t entries = 0;
  for (std::size_t c = 0; c < faces.cellRendered.size(); ++c)
  {
    const sq::IndexRange range = faces.cellFaceRange(c);
    EXPECT_EQ(range.begin, entries) << "cell " << c; // the lists follow each other
    entries = range.end;
    for (std::uint32_t k = range.begin; k < range.end; ++k)
    {
      ASSERT_LT(faces.cellFace(k), faces.faces.size()) << "cell " << c;
      const sq::Face& face = faces.faces[faces.cellFace(k)];
      EXPECT_TRUE(face.innerCell == std::int32_t(c) || face.outerCell == std::int32_t(c)) << "cell " << c;
      // Out of the inner cell; into the outer one unless the two are folded.
      const double expected = face.innerCell == std::int32_t(c) || faces.folded(faces.cellFace(k)) ? 1.0 : -1.0;
      EXPECT_EQ(faces.cellFaceOutward(k), expected) << "cell " << c;
      ++listed[faces.cellFace(k)];
    }
  }
  EXPECT_EQ(entries, faces.cellFaces.size());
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
    }
    EXPECT_EQ(all.faceTriangleOffsets, one.faceTriangleOffsets);
    EXPECT_EQ(all.triangles, one.triangles);
    EXPECT_EQ(all.cellFaces, one.cellFaces);
    EXPECT_EQ(all.cellForm, one.cellForm);
    EXPECT_EQ(all.statistics.renderedVolume, one.statistics.renderedVolume); // summed in chunk order
    expectCellFaceListsMatchTheFaces(all);
  }
}

// Each triangle belongs to the face whose triangle range holds it, and the ranges follow each
// other. A tetrahedral mesh's faces are one triangle each, and the maps are then left empty
// (triangle t is face t); a mesh with quads keeps them.
TEST(FaceSet, EachTriangleKnowsItsFaceWithTheMapOnlyWhereNeeded)
{
  const sq::FaceSet tets = sq::FaceSet::build(sqtest::boxOfTetrahedra(3, glm::dvec3(0), glm::dvec3(1)));
  const sq::FaceSet mixed = sq::FaceSet::build(sqtest::mixedCells(2));
  EXPECT_TRUE(tets.triangleFace.empty());
  EXPECT_TRUE(tets.faceTriangleOffsets.empty());
  EXPECT_EQ(tets.triangles.size(), tets.faces.size());
  EXPECT_EQ(mixed.triangleFace.size(), mixed.triangles.size());
  EXPECT_EQ(mixed.faceTriangleOffsets.size(), mixed.faces.size() + 1);
  for (const sq::FaceSet* set : { &tets, &mixed })
  {
    std::uint32_t next = 0;
    for (std::uint32_t f = 0; f < set->faces.size(); ++f)
    {
      const sq::IndexRange triangles = set->triangleRange(f);
      EXPECT_EQ(triangles.begin, next);
      EXPECT_GT(triangles.end, triangles.begin);
      next = triangles.end;
      for (std::uint32_t t = triangles.begin; t < triangles.end; ++t)
      {
        EXPECT_EQ(set->faceOfTriangle(t), f);
      }
    }
    EXPECT_EQ(next, set->triangles.size());
  }
}

// Where every cell is rendered and of one shape, each cell's faces lie at a fixed stride and no
// offsets are stored; a dropped cell or a second shape brings the offsets back. Both list the
// same faces.
TEST(FaceSet, CellFaceOffsetsAreStoredOnlyWhereCellsDiffer)
{
  const sq::FaceSet tets = sq::FaceSet::build(sqtest::boxOfTetrahedra(3, glm::dvec3(0), glm::dvec3(1)));
  EXPECT_TRUE(tets.cellFaceOffsets.empty());
  EXPECT_EQ(tets.cellFaceStride, 4u);
  EXPECT_EQ(tets.cellFaces.size(), 4 * tets.cellRendered.size());
  expectCellFaceListsMatchTheFaces(tets);
  const sq::FaceSet hexahedra = sq::FaceSet::build(sqtest::boxOfHexahedra(2, glm::dvec3(0), glm::dvec3(1)));
  EXPECT_TRUE(hexahedra.cellFaceOffsets.empty());
  EXPECT_EQ(hexahedra.cellFaceStride, 6u);
  expectCellFaceListsMatchTheFaces(hexahedra);
  const sq::FaceSet mixed = sq::FaceSet::build(sqtest::mixedCells(2));
  EXPECT_EQ(mixed.cellFaceOffsets.size(), mixed.cellRendered.size() + 1);
  expectCellFaceListsMatchTheFaces(mixed);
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
  // Three tetrahedra without the offsets until the third lost a face.
  ASSERT_EQ(faces.cellFaceOffsets.size(), 4u);
  EXPECT_EQ(faces.cellFaceOffsets[1] - faces.cellFaceOffsets[0], 4u);
  EXPECT_EQ(faces.cellFaceOffsets[2] - faces.cellFaceOffsets[1], 4u);
  EXPECT_EQ(faces.cellFaceOffsets[3] - faces.cellFaceOffsets[2], 3u);
  expectCellFaceListsMatchTheFaces(faces);
}

// Two tetrahedra on the same side of the triangle they share (the second folded over the
// first): the face is folded, the only one, and its cells list it outwards both.
TEST(FaceSet, AFaceWithBothCellsOnOneSideIsFolded)
{
  sq::Mesh mesh;
  mesh.setWorldPoints({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 0.2, 0.2, 2 } });
  const std::int32_t above[4] = { 0, 1, 2, 3 }, alsoAbove[4] = { 0, 1, 2, 4 };
  mesh.addCell(sq::CellShape::Tetrahedron, above);
  mesh.addCell(sq::CellShape::Tetrahedron, alsoAbove);
  const sq::FaceSet faces = sq::FaceSet::build(mesh);
  EXPECT_EQ(faces.statistics.foldedFaces, 1u);
  int folded = 0;
  for (std::uint32_t f = 0; f < faces.faces.size(); ++f)
  {
    if (faces.folded(f))
    {
      ++folded;
      EXPECT_EQ(faces.faces[f].innerCell, 0);
      EXPECT_EQ(faces.faces[f].outerCell, 1);
    }
  }
  EXPECT_EQ(folded, 1);
  expectCellFaceListsMatchTheFaces(faces);
  // Without folded faces no bits are kept.
  EXPECT_TRUE(sq::FaceSet::build(sqtest::twoTetrahedra()).foldedFaceBits.empty());
}

// The boundary faces on the convex hull (MeshGeometry::onHull, HullFaces.h), counted against
// each mesh's known shape: a box has all its boundary on the hull, turned or not and with its
// inner points moved (its boundary stays flat: the tolerance takes the rounding); the U shape's
// notch (two walls of 2n x n quads and a floor of n x n) and the facing sides of two pieces
// (n x n each) are not on it.
TEST(FaceSet, TheBoundaryFacesOnTheConvexHullAreKnown)
{
  const auto hull = [](sq::Mesh mesh) {
    const auto g = sq::MeshGeometry::build(std::move(mesh));
    std::size_t count = 0;
    for (std::uint32_t f = 0; f < g->faces.faces.size(); ++f)
    {
      EXPECT_TRUE(!g->onHull(f) || g->faces.faces[f].outerCell < 0) << "interior face " << f << " on the hull";
      count += g->onHull(f) ? 1 : 0;
    }
    EXPECT_EQ(count, g->faces.statistics.hullFaces);
    return std::make_pair(count, g->faces.statistics.boundaryFaces);
  };
  const int n = 3;
  const sq::Mesh box = sqtest::boxOfTetrahedra(n, glm::dvec3(0.0), glm::dvec3(1.0));
  const auto [boxHull, boxBoundary] = hull(box);
  EXPECT_EQ(boxBoundary, std::size_t(6 * 2 * n * n));
  EXPECT_EQ(boxHull, boxBoundary);
  // Turned about an axis off every coordinate axis, far from the origin.
  const glm::dmat3 turn = glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1.0, 2.0, 3.0))));
  std::vector<glm::dvec3> turned;
  for (const glm::dvec3& p : box.points)
    turned.push_back(turn * (p + box.origin) + glm::dvec3(1e4, -2e4, 3e4));
  sq::Mesh turnedBox = box;
  turnedBox.setWorldPoints(turned);
  EXPECT_EQ(hull(turnedBox).first, boxBoundary);
  EXPECT_EQ(hull(sqtest::jitterPoints(box, 1.0 / n, 0.4, 3u)).first, boxBoundary);
  const auto [uHull, uBoundary] = hull(sqtest::uShape(n));
  EXPECT_EQ(uHull, uBoundary - std::size_t(5 * n * n));
  const auto [piecesHull, piecesBoundary] = hull(sqtest::twoPieces(n));
  EXPECT_EQ(piecesBoundary, std::size_t(2 * 6 * n * n));
  EXPECT_EQ(piecesHull, piecesBoundary - std::size_t(2 * n * n));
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
