// The mesh as the GPU receives it (Mapper/core/DeviceMesh.cxx; Documentation/ARCHITECTURE.md,
// "The device's layouts"): the tetrahedral layout decodes, through the functions the shaders use
// (Shaders/SqTetrahedralLayout.h), to exactly the face set it was made from: every face's
// triangle with its winding and first vertex, its cells and folded bit, every cell's vertices,
// form and cell-face entries, on meshes with inverted, dropped and folded cells; a mesh it cannot
// hold takes the general layout.
#include <gtest/gtest.h>

#include <string>

#include "DeviceMesh.h"
#include "MeshGeometry.h"
#include "SqTetrahedralLayout.h"
#include "TestMeshes.h"

namespace
{

using sq::shared::tetFaceTriangle;
using sq::shared::tetForm;
using sq::shared::tetSideOfFace;
using sq::shared::tetVertex;

// Every record of `d` against the face set of `g`, decoded as Bindings.glsl decodes it.
void expectDecodesToTheFaceSet(const sq::MeshGeometry& g, const sq::DeviceMesh& d)
{
  const sq::FaceSet& fs = g.faces;
  const sq::BuildArray<std::int32_t>& entries = d.cellFaceList(fs);
  ASSERT_EQ(entries.size(), 4 * g.mesh.cellCount());
  for (std::size_t c = 0; c < g.mesh.cellCount(); ++c)
  {
    const sq::IndexRange range = fs.cellFaceRange(c);
    if (range.end == range.begin)
      continue; // dropped: no face names it, its records are never read
    const std::int32_t* ids = g.mesh.cellVertices(c);
    for (int i = 0; i < 4; ++i)
    {
      EXPECT_EQ(tetVertex(d.cells[c], i), std::uint32_t(ids[i])) << "cell " << c;
      EXPECT_EQ(entries[4 * c + i], fs.cellFaces[range.begin + i]) << "cell " << c;
    }
    EXPECT_EQ(tetForm(d.cells[c]), int(fs.cellForm[c])) << "cell " << c;
  }
  for (std::uint32_t f = 0; f < fs.faces.size(); ++f)
  {
    const glm::uvec2 record = d.tetrahedralFaces[f];
    const auto inner = static_cast<std::int32_t>(record.x & SQ_TET_ID_BITS);
    EXPECT_EQ(inner, fs.faces[f].innerCell) << "face " << f;
    // A boundary face on the convex hull holds SQ_OUTSIDE_HULL as its outer cell.
    const std::int32_t outer = static_cast<std::int32_t>(record.y);
    EXPECT_EQ(outer == SQ_OUTSIDE_HULL ? -1 : outer, fs.faces[f].outerCell) << "face " << f;
    EXPECT_EQ(outer == SQ_OUTSIDE_HULL, g.onHull(f)) << "face " << f;
    EXPECT_EQ((record.x & SQ_TET_FACE_FOLDED) != 0, fs.folded(f)) << "face " << f;
    const glm::ivec4 own(entries[4 * inner], entries[4 * inner + 1], entries[4 * inner + 2], entries[4 * inner + 3]);
    EXPECT_EQ(tetFaceTriangle(d.cells[inner], tetSideOfFace(own, f)), fs.triangles[f]) << "face " << f;
  }
}

struct Case
{
  std::string name;
  sq::Mesh mesh;
};

TEST(DeviceMesh, TheTetrahedralLayoutDecodesToTheFaceSetItWasMadeFrom)
{
  const sq::Mesh box = sqtest::boxOfTetrahedra(4, glm::dvec3(0.0), glm::dvec3(1.0));
  Case cases[] = {
    { "Kuhn box", box },
    { "every third cell inverted", sqtest::invertCells(box, [](std::size_t c) { return c % 3 == 0; }) },
    { "zero-volume cells dropped", sqtest::withZeroVolumeCells(box, 5) },
    // Interior points moved by up to 0.9 of the spacing: cells fold over their neighbours.
    { "folded", sqtest::jitterPoints(box, 0.25, 0.9, 7u) },
  };
  bool sawFolded = false, sawDropped = false, sawInverted = false;
  for (Case& c : cases)
  {
    SCOPED_TRACE(c.name);
    const auto g = sq::MeshGeometry::build(std::move(c.mesh));
    const sq::DeviceMesh d = sq::deviceMesh(*g);
    ASSERT_TRUE(d.tetrahedralLayout);
    EXPECT_TRUE(d.triangles.empty());
    EXPECT_TRUE(d.faces.empty());
    expectDecodesToTheFaceSet(*g, d);
    sawFolded = sawFolded || g->faces.statistics.foldedFaces > 0;
    sawDropped = sawDropped || g->faces.statistics.degenerateCellsDropped > 0;
    sawInverted = sawInverted || g->faces.statistics.invertedCellsReoriented > 0;
    EXPECT_EQ(!d.tetrahedralCellFaces.empty(), !g->faces.cellFaceOffsets.empty());
  }
  // The cases reach what they are for: the folded bit, the copied cell-face list, the winding bit.
  EXPECT_TRUE(sawFolded);
  EXPECT_TRUE(sawDropped);
  EXPECT_TRUE(sawInverted);
}

TEST(DeviceMesh, OtherCellsTakeTheGeneralLayout)
{
  for (const sq::Mesh& mesh : { sqtest::boxOfHexahedra(3, glm::dvec3(0.0), glm::dvec3(1.0)), sqtest::mixedCells(3) })
  {
    const auto g = sq::MeshGeometry::build(sq::Mesh(mesh));
    const sq::DeviceMesh d = sq::deviceMesh(*g);
    EXPECT_FALSE(d.tetrahedralLayout);
    EXPECT_EQ(d.triangles.size(), g->faces.triangles.size());
    EXPECT_EQ(d.faces.size(), g->faces.faces.size());
    EXPECT_TRUE(d.tetrahedralFaces.empty());
  }
}

} // namespace
