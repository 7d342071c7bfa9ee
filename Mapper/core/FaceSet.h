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
/// 16 bytes: its vertices are those of its triangles (the inner cell's face, wound outwards).
struct Face
{
  /// The cell the face's normal points out of (always a valid cell).
  std::int32_t innerCell;
  /// The cell on the side the normal points into; -1 where the face is on the boundary.
  std::int32_t outerCell;
  /// The face's triangles are triangles[firstTriangle .. firstTriangle + triangleCount).
  std::uint32_t firstTriangle;
  std::uint8_t triangleCount;
  std::uint8_t vertexCount; ///< 3 or 4
  /// Both cells lie on the same side of the face (an inverted cell folded over its
  /// neighbour): crossing it does not lead from one to the other.
  std::uint8_t folded;
};
static_assert(sizeof(Face) == 16, "Face is kept at 16 bytes (Documentation/ARCHITECTURE.md, \"Memory\")");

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
  double renderedVolume = 0.0; ///< sum of |volume| of the rendered cells
  std::size_t bytes = 0; ///< memory held by the FaceSet's arrays
};

/// How a ray crossing a face relates to the cells on its two sides.
struct FaceCrossing
{
  std::int32_t cellBefore; ///< the cell the ray is in before the face (-1: outside the mesh)
  std::int32_t cellAfter; ///< the cell the ray enters after the face (-1: outside the mesh)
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
  /// triangleFace[i] is the face that triangle i belongs to; empty where every face is one
  /// triangle (tetrahedral meshes), triangle i then being face i's. Read it through faceOfTriangle.
  BuildArray<std::uint32_t> triangleFace;
  std::uint32_t faceOfTriangle(std::uint32_t t) const { return triangleFace.empty() ? t : triangleFace[t]; }
  /// cellFaces[cellFaceOffsets[c] .. cellFaceOffsets[c+1]) are the faces of cell c (empty for
  /// dropped cells), each with its orientation in the sign: the face id f where its normal
  /// points out of the cell, ~f (= -f - 1) where it points in (each cell's own winding decides,
  /// also across folded faces). The GPU's cell-face buffer holds the same values.
  BuildArray<std::uint32_t> cellFaceOffsets;
  BuildArray<std::int32_t> cellFaces;
  /// The face of entry k of cellFaces.
  std::uint32_t cellFace(std::size_t k) const
  {
    const std::int32_t e = cellFaces[k];
    return static_cast<std::uint32_t>(e >= 0 ? e : ~e);
  }
  /// +1 where the normal of the face of entry k points out of its cell, -1 where it points in.
  double cellFaceOutward(std::size_t k) const { return cellFaces[k] >= 0 ? 1.0 : -1.0; }
  /// false for cells dropped as degenerate.
  BuildArray<std::uint8_t> cellRendered;
  /// true for rendered cells that are convex: every vertex lies on the inner side of the plane
  /// of each of the cell's face triangles (tetrahedra always; hexahedra with warped faces or
  /// folded corners not). For these alone does the plane test of cellContains decide.
  BuildArray<std::uint8_t> cellConvex;

  FaceSetStatistics statistics;
};

} // namespace sq
