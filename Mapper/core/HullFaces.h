// The boundary faces that lie on the convex hull of the rendered cells: a ray that leaves the
// mesh through one is on the outer side of a plane with the whole mesh on its inner side, and
// never comes back, so the traversal needs no query after it to look for a re-entry
// (Shaders/SqSegments.h leftForGood; Documentation/ARCHITECTURE.md, "Hybrid").
#pragma once

#include <cstdint>

#include "BuildArray.h"
#include "BuildProgress.h"
#include "FaceSet.h"
#include "Mesh.h"

namespace sq
{

/// Bit f % 64 of word f / 64 is set where face f is a boundary face every one of whose triangles
/// has all the boundary's vertices on its inner side or within `tolerance` of its plane (the
/// hull of the rendered cells is the hull of their boundary). Empty where no face is (a mesh with
/// non-manifold faces gets none: its ignored faces may hide part of its boundary). A bounding
/// volume hierarchy of the boundary's vertices answers each face in about the logarithm of their
/// number: a node whose box lies on the inner side of the plane is passed over whole.
BuildArray<std::uint64_t> findHullFaces(
  const Mesh& mesh, const FaceSet& faces, double tolerance, const BuildProgress& progress = BuildProgress());

} // namespace sq
