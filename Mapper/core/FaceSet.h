// The unique faces of a mesh, each knowing the cells on both of its sides, and their triangulation:
// what goes into a ray-tracing acceleration structure (Documentation/ARCHITECTURE.md, "The face
// set's orientation").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "BuildArray.h"
#include "BuildProgress.h"
#include "Mesh.h"

namespace sq
{

/// A face shared by at most two cells. Its vertex order defines its normal by the right-hand
/// rule; the normal points out of `innerCell` and into `outerCell`.
/// 8 bytes: its vertices are those of its triangles (the inner cell's face, wound outwards), its
/// triangles are FaceSet::triangleRange's, whether it is folded FaceSet::folded's.
struct Face
{
  /// The cell the face's normal points out of (always a valid cell).
  std::int32_t innerCell;
  /// The cell on the side the normal points into; -1 where the face is on the boundary.
  std::int32_t outerCell;
};
static_assert(sizeof(Face) == 8, "Face is kept at 8 bytes (Documentation/ARCHITECTURE.md, \"Memory\")");

/// A range [begin, end) of indices into one of FaceSet's arrays.
struct IndexRange
{
  std::uint32_t begin;
  std::uint32_t end;
};

/// Counts and sizes reported with the build (RenderStats takes them over).
struct FaceSetStatistics
{
  std::size_t inputCells = 0;
  std::size_t degenerateCellsDropped = 0; ///< zero-volume cells, not rendered
  std::size_t invertedCellsReoriented = 0; ///< negative volume in VTK's convention
  std::size_t boundaryFaces = 0;
  std::size_t interiorFaces = 0;
  std::size_t nonManifoldFaces = 0; ///< a third or later cell on one face; ignored
  /// Interior faces whose two cells lie on the same side (an inverted cell folded over its
  /// neighbour); the outer cell's own orientation is kept in cellFaces.
  std::size_t foldedFaces = 0;
  /// Boundary faces on the convex hull of the rendered cells (MeshGeometry::onHull; counted
  /// when the geometry is built).
  std::size_t hullFaces = 0;
  double renderedVolume = 0.0; ///< sum of |volume| of the rendered cells
  std::size_t bytes = 0; ///< memory held by the FaceSet's arrays
};

/// The normal of triangle `t` (point ids of `mesh`) by the right-hand rule, not normalised: for
/// a face set's triangle it points out of its face's inner cell.
inline glm::dvec3 triangleNormal(const Mesh& mesh, const glm::u32vec3& t)
{
  const glm::dvec3& a = mesh.points[t.x];
  return glm::cross(mesh.points[t.y] - a, mesh.points[t.z] - a);
}

class FaceSet
{
public:
  /// Builds the unique faces of `mesh`. A cell whose |volume| is at most 1e-12 times the cube
  /// of its longest vertex distance (the relative precision of a double-precision determinant
  /// of O(1) entries, with margin) is treated as zero-volume and dropped.
  /// Reports to `progress` as it goes; throws BuildAborted when it says stop.
  static FaceSet build(const Mesh& mesh, const BuildProgress& progress = BuildProgress());

  BuildArray<Face> faces;
  /// Triangles in local point ids, wound like their face: their normal by the right-hand rule
  /// (MeshGeometry::triangleNormal, from the points in double precision) is the face's.
  BuildArray<glm::u32vec3> triangles;

  /// The triangles of face f: triangles[range.begin .. range.end).
  IndexRange triangleRange(std::uint32_t f) const
  {
    return faceTriangleOffsets.empty() ? IndexRange{ f, f + 1 }
                                       : IndexRange{ faceTriangleOffsets[f], faceTriangleOffsets[f + 1] };
  }
  /// The face that triangle t belongs to.
  std::uint32_t faceOfTriangle(std::uint32_t t) const { return triangleFace.empty() ? t : triangleFace[t]; }
  /// Both cells of face f lie on the same side of it (an inverted cell folded over its
  /// neighbour): crossing it does not lead from one to the other.
  bool folded(std::uint32_t f) const
  {
    return !foldedFaceBits.empty() && ((foldedFaceBits[f >> 6] >> (f & 63u)) & 1u) != 0;
  }

  /// The entries of cellFaces that are cell c's faces (none for dropped cells).
  IndexRange cellFaceRange(std::size_t c) const
  {
    if (cellFaceOffsets.empty())
    {
      const auto begin = static_cast<std::uint32_t>(c * cellFaceStride);
      return { begin, begin + cellFaceStride };
    }
    return { cellFaceOffsets[c], cellFaceOffsets[c + 1] };
  }
  /// Each cell's faces, each with its orientation in the sign: the face id f where its normal
  /// points out of the cell, ~f (= -f - 1) where it points in (each cell's own winding decides,
  /// also across folded faces). The GPU's cell-face buffer holds the same values.
  BuildArray<std::int32_t> cellFaces;
  /// The face of entry k of cellFaces.
  std::uint32_t cellFace(std::size_t k) const
  {
    const std::int32_t e = cellFaces[k];
    return static_cast<std::uint32_t>(e >= 0 ? e : ~e);
  }
  /// +1 where the normal of the face of entry k points out of its cell, -1 where it points in.
  double cellFaceOutward(std::size_t k) const { return cellFaces[k] >= 0 ? 1.0 : -1.0; }

  /// Where the common case needs no array, the array stays empty and its accessor above answers
  /// without it (Documentation/ARCHITECTURE.md, "Memory"):
  /// - faceTriangleOffsets, triangleFace: face f's triangles are triangles[faceTriangleOffsets[f]
  ///   .. faceTriangleOffsets[f + 1]) and triangle t is face triangleFace[t]'s; empty where
  ///   every face is one triangle (tetrahedral meshes), triangle f then being face f's.
  /// - cellFaceOffsets: cell c's entries are cellFaces[cellFaceOffsets[c] .. cellFaceOffsets[c +
  ///   1]); empty where every cell is rendered, of one shape and has all its faces, cell c's
  ///   entries then being cellFaces[c * cellFaceStride ..) (cellFaceStride: that shape's faces).
  /// - foldedFaceBits: bit f % 64 of word f / 64 is set for folded faces; empty where none is.
  BuildArray<std::uint32_t> faceTriangleOffsets;
  BuildArray<std::uint32_t> triangleFace;
  BuildArray<std::uint32_t> cellFaceOffsets;
  std::uint32_t cellFaceStride = 0;
  BuildArray<std::uint64_t> foldedFaceBits;

  /// false for cells dropped as degenerate.
  BuildArray<std::uint8_t> cellRendered;
  /// How the traversal may treat each cell (CellForm), read through convex and walkable.
  BuildArray<std::uint8_t> cellForm;
  /// Cell c is convex: every vertex lies on the inner side of the plane of each of its face
  /// triangles (tetrahedra always; hexahedra with warped faces or folded corners not). For
  /// these alone does the plane test of cellContains decide.
  bool convex(std::size_t c) const { return cellForm[c] == CellConvex || cellForm[c] >= CellTetrahedron; }
  /// A ray inside cell c leaves it where it first crosses one of its face triangles: convex, or
  /// star-shaped from its vertices' centroid (the centroid on the inner side of every face
  /// triangle's plane: a hexahedron with warped faces) with all its faces, none folded, and
  /// every corner turning the same way (cornersAgree of CellGeometry.h). The hybrid traversal
  /// walks through these (Shaders/SqCellExits.h exitCell, exitStarShapedCell).
  bool walkable(std::size_t c) const { return cellForm[c] != CellNotWalkable; }
  enum CellForm : std::uint8_t
  {
    CellNotWalkable = 0, ///< dropped, folded, self-overlapping or missing a face
    CellConvex = 1,
    CellStarShaped = 2, ///< not convex, star-shaped from its centroid
    /// A convex tetrahedron with all its faces, of positive volume in VTK's winding (its faces
    /// of CellGeometry.cxx point out of it), or of negative volume: the walk takes its exit
    /// from its four vertices (Shaders/SqCellExits.h exitTetrahedron) and needs the winding.
    CellTetrahedron = 3,
    CellTetrahedronInverted = 4,
  };
  /// Cell c is a tetrahedron the walk takes the exit of from its vertices (CellTetrahedron...).
  bool walkableTetrahedron(std::size_t c) const { return cellForm[c] >= CellTetrahedron; }

  FaceSetStatistics statistics;
};

} // namespace sq
