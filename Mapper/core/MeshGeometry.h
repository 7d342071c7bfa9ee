// A mesh together with its face set: the geometry a backend builds its acceleration structure
// from. Shared (read-only) between the mapper and its backends.
#pragma once

#include <memory>

#include <glm/geometric.hpp>

#include "FaceSet.h"
#include "Mesh.h"
#include "SqShared.h"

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
  /// The boundary faces on the convex hull of the rendered cells (HullFaces.h), bit f % 64 of
  /// word f / 64; empty where there are none.
  BuildArray<std::uint64_t> hullFaceBits;
  /// Face f lies on the convex hull: a ray that leaves the mesh through it does not come back.
  bool onHull(std::uint32_t f) const
  {
    return !hullFaceBits.empty() && ((hullFaceBits[f >> 6] >> (f & 63u)) & 1u) != 0;
  }

  /// A query hit closer than this is a sample lying on the face it hit, and two hits closer
  /// than this to each other are one place: float positions of the local frame are good to
  /// ~1e-7 of the mesh's size, so 1e-6 of the bounding-box diagonal (about 16 float ulps)
  /// separates "on the face" from "before the face".
  double faceTolerance() const { return 1e-6 * glm::length(boundsUpper - boundsLower); }
  /// A ray whose direction makes a cosine of at most this with a face's normal lies in the face's
  /// plane: across the whole mesh (no longer than its diagonal) its distance from the plane
  /// changes by less than the face tolerance, so it runs along the face rather than crossing it.
  /// (SQ_IN_PLANE_COSINE of Shaders/SqShared.h, the shaders' too.)
  static constexpr double InPlaneCosine = SQ_IN_PLANE_COSINE;
  /// Whether a ray of `direction` (unit) lies in the plane of normal `normal` (any length).
  static bool liesInPlane(const glm::dvec3& normal, const glm::dvec3& direction)
  {
    const double along = glm::dot(normal, direction);
    return along * along <= InPlaneCosine * InPlaneCosine * glm::dot(normal, normal);
  }

  /// The normal of triangle `t` of the face set by the right-hand rule, not normalised: it
  /// points out of its face's inner cell.
  glm::dvec3 triangleNormal(std::uint32_t t) const { return sq::triangleNormal(mesh, faces.triangles[t]); }

  /// Validates `mesh` and builds its faces. Throws std::invalid_argument naming the problem
  /// when the mesh is invalid, has no renderable cell, or spans more than 1e18 or less than
  /// 1e-18 (what single-precision ray tracing holds). Reports to `progress` (the face set);
  /// throws BuildAborted when it says stop.
  static std::shared_ptr<const MeshGeometry> build(
    Mesh mesh, const BuildProgress& progress = BuildProgress());
};

} // namespace sq
