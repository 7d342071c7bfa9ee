// A mesh together with its face set: the geometry a backend builds its acceleration structure
// from. Shared (read-only) between the mapper and its backends.
#pragma once

#include <memory>

#include "FaceSet.h"
#include "Mesh.h"

namespace sq
{

struct MeshGeometry
{
  Mesh mesh;
  FaceSet faces;
  glm::dvec3 boundsLower{ 0.0 }; ///< local-frame bounds of the rendered cells' points
  glm::dvec3 boundsUpper{ 0.0 };
  /// Mean cell size: the cube root of (total volume of the rendered cells / their number).
  /// The default sampling step is relative to it.
  double meanCellSize = 0.0;
  double faceSetSeconds = 0.0;

  /// Validates `mesh` and builds its faces. Throws std::invalid_argument naming the problem
  /// when the mesh is invalid or has no renderable cell.
  static std::shared_ptr<const MeshGeometry> build(Mesh mesh);
};

} // namespace sq
