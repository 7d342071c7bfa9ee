// One primary ray through the mesh with point query or segment query, front-to-back
// emission-absorption compositing and early ray termination (Documentation/ARCHITECTURE.md, "The
// traversal methods and what they guarantee").
//
// The traversal is written once against a `Query` callable that returns the closest face hit
// from a point along a direction; the Embree backend passes its BVH query, tests can pass a
// brute-force double-precision one. It is a template on the scalar centering and the method so
// that each combination compiles to a kernel that does only its own work
// (Documentation/ARCHITECTURE.md, "Only the effects a scene calls for").
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "CellSampler.h"
#include "SqCompositing.h"
#include "SqRayBox.h"
#include "FaceSet.h"
#include "Macrocells.h"
#include "MeshGeometry.h"
#include "PreIntegration.h"
#include "RenderTypes.h"
#include "TransferFunction.h"

// The traversal loop is inlined into the backend's pixel loop and the rare recovery paths are
// kept out of it: with them inlined GCC stopped inlining the loop, 20% slower on bluntfin_tet.
#if defined(__GNUC__)
#define SQ_COLD_PATH __attribute__((noinline, cold))
#define SQ_HOT_LOOP __attribute__((always_inline))
#else
#define SQ_COLD_PATH
#define SQ_HOT_LOOP
#endif

namespace sq
{

/// The closest face hit of one query ray.
struct QueryHit
{
  bool hit = false;
  float distance = 0.0f; ///< from the query's origin
  std::uint32_t triangle = 0; ///< index into FaceSet::triangles
};

struct TraversalContext
{
  const MeshGeometry* geometry = nullptr;
  const ScalarField* field = nullptr;
  /// Sampling::Fixed: rgb and the opacity of one step. Sampling::Adaptive: rgb and the optical
  /// depth of one minimum step (StepTable::Stores::OpticalDepth).
  const StepTable* table = nullptr;
  /// The step (Sampling::Fixed) or the minimum step (Sampling::Adaptive).
  double step = 0.0;
  /// Sampling::Adaptive only: the macrocells with their strides.
  const MacrocellGrid* macrocells = nullptr;
  /// Integration::Exact only: the transfer function as linear pieces.
  const PiecewiseLinearTransfer* transfer = nullptr;
  /// Used where the kernel is compiled with Shade.
  Shading shading;
  /// RenderRequest::clipPlanes, or null where there are none (no work per ray then).
  const std::vector<glm::dvec4>* clipPlanes = nullptr;
  float earlyTerminationOpacity = 0.99f;
  /// MeshGeometry::faceTolerance(): a query hit closer than this is on the face it hit.
  double faceTolerance = 0.0;
};

struct RayOutcome
{
  glm::vec4 color{ 0.0f }; ///< premultiplied RGBA
  std::uint32_t queries = 0;
  std::uint32_t samples = 0;
  std::uint32_t cellsCrossed = 0;
  std::uint32_t walkedCells = 0;
  bool reachedMesh = false;
  bool lost = false;
};

/// The fixed direction of point-query rays. Any direction works (Wald et al. 2019); one that
/// is not aligned with the axes or with the diagonals of axis-aligned grids keeps query rays
/// away from the edges and faces of structured-looking meshes.
inline glm::vec3 pointQueryDirection()
{
  return glm::normalize(glm::vec3(0.267261f, 0.534522f, 0.801784f)); // (1, 2, 3) / sqrt(14)
}

/// Slab test of a ray against an axis-aligned box; false when it misses.
inline bool clipRayToBox(const Ray& ray, const glm::dvec3& lower, const glm::dvec3& upper,
  double& tEnter, double& tExit)
{
  return shared::clipToBox(ray.origin, ray.direction, lower, upper, tEnter, tExit);
}

/// The stretch of the ray inside the mesh's bounding box and before `maxDistance` (the far plane
/// or opaque geometry); false when there is none.
inline bool clipRayToMesh(
  const TraversalContext& context, const Ray& ray, double maxDistance, double& tEnter, double& tExit)
{
  const MeshGeometry& geometry = *context.geometry;
  if (!clipRayToBox(ray, geometry.boundsLower, geometry.boundsUpper, tEnter, tExit))
  {
    return false;
  }
  tExit = std::min(tExit, maxDistance);
  // The clipping planes (Shaders/SqRayBox.h, shared with the shaders): none is a null list.
  if (context.clipPlanes)
  {
    for (const glm::dvec4& plane : *context.clipPlanes)
    {
      if (!shared::clipToHalfSpace(ray.origin, ray.direction, glm::dvec3(plane), plane.w, tEnter, tExit))
      {
        return false;
      }
    }
  }
  return tEnter <= tExit;
}

/// Where a ray that entered `cell` at distance `entry` leaves it: the nearest plane of the
/// cell's face triangles that faces along the ray. Exact for convex cells with planar faces.
struct CellExit
{
  double distance = 0.0;
  std::int32_t cellAfter = -1;
  /// A walk may follow this exit (hybrid traversal): the nearest face is nearer than every
  /// other face by more than `tolerance` (no tie at an edge or vertex), it lies beyond the
  /// entry by more than `tolerance` (the ray does not merely touch the cell, and the planes
  /// came in float order), and it is not folded.
  bool clear = false;
  /// The face the ray leaves through (~0u where none faces along the ray).
  std::uint32_t face = ~0u;
  /// exitStarShapedCell: the cosine between the ray and the exit triangle's outward normal, the
  /// distance from the face per unit of distance along the ray beyond the exit.
  double normalCosine = 1.0;
};

inline CellExit exitCell(const MeshGeometry& geometry, std::int32_t cell, const Ray& ray,
  double entry, double tolerance = 0.0)
{
  const FaceSet& faces = geometry.faces;
  const Mesh& mesh = geometry.mesh;
  constexpr double Far = std::numeric_limits<double>::max();
  CellExit exit{ Far, -1 };
  double runnerUp = Far; // the nearest exit plane of another face
  std::uint32_t nearestFace = ~0u;
  const IndexRange entries = faces.cellFaceRange(cell);
  for (std::uint32_t k = entries.begin; k < entries.end; ++k)
  {
    const std::uint32_t f = faces.cellFace(k);
    const Face& face = faces.faces[f];
    const double sign = faces.cellFaceOutward(k);
    const IndexRange triangles = faces.triangleRange(f);
    for (std::uint32_t t = triangles.begin; t < triangles.end; ++t)
    {
      // Not normalised: the plane's distance along the ray is a ratio of two of its products.
      const glm::dvec3 normal = sign * geometry.triangleNormal(t);
      const double along = glm::dot(normal, ray.direction);
      if (!(along > 0.0))
      {
        continue;
      }
      const glm::dvec3& a = mesh.points[faces.triangles[t].x];
      const double distance = glm::dot(normal, a - ray.origin) / along;
      if (distance < exit.distance)
      {
        // A plane the ray lies in (MeshGeometry::InPlaneCosine) is no exit: where the ray is on
        // it, its crossing is anywhere along the ray; where it is not, it lies beyond the mesh.
        // Tested only for a plane that would be the nearest (a few per cell, not all).
        if (MeshGeometry::liesInPlane(normal, ray.direction))
        {
          continue;
        }
        runnerUp = f == nearestFace ? runnerUp : exit.distance;
        exit.distance = distance;
        exit.cellAfter = face.innerCell == cell ? face.outerCell : face.innerCell;
        nearestFace = f;
      }
      else if (f != nearestFace)
      {
        runnerUp = std::min(runnerUp, distance);
      }
    }
  }
  exit.clear = nearestFace != ~0u && runnerUp - exit.distance > tolerance &&
    exit.distance - entry > tolerance && !faces.folded(nearestFace);
  exit.face = nearestFace;
  exit.distance = std::max(exit.distance, entry);
  return exit;
}

/// exitCell for a convex tetrahedron, from its own four vertices instead of its faces' triangles:
/// the same planes, each anchored at a vertex of the cell and oriented away from the vertex
/// opposite it (so whatever the cell's winding), with the same nearest, runner-up and `clear`
/// rules. Four point loads instead of twelve through the face and triangle arrays: two thirds
/// of the hybrid method's time on tetrahedral meshes was exitCell (`perf`, bluntfin_tet).
/// For cells FaceSet::walkableTetrahedron, whose form gives the winding and whose cellFaces are
/// in the cell's own face order (VTK's, CellGeometry.cxx).
inline CellExit exitTetrahedron(const MeshGeometry& geometry, std::int32_t cell, const Ray& ray,
  double entry, double tolerance, std::uint32_t entryFace = ~0u)
{
  const FaceSet& faces = geometry.faces;
  const Mesh& mesh = geometry.mesh;
  const std::int32_t* ids = mesh.cellVertices(static_cast<std::size_t>(cell));
  // Relative to the ray's origin: a plane's distance is then n . q / n . d.
  const glm::dvec3 q[4] = { mesh.points[ids[0]] - ray.origin, mesh.points[ids[1]] - ray.origin,
    mesh.points[ids[2]] - ray.origin, mesh.points[ids[3]] - ray.origin };
  // VTK's tetrahedron faces (CellGeometry.cxx) and the vertex opposite each.
  static constexpr int Corners[4][3] = { { 0, 1, 3 }, { 1, 2, 3 }, { 2, 0, 3 }, { 0, 2, 1 } };
  // The faces' right-hand normals point out of a cell of positive VTK volume, into one of negative.
  const double orientation = faces.cellForm[cell] == FaceSet::CellTetrahedron ? 1.0 : -1.0;
  // Each facing plane's distance is the fraction n . q / n . d with n . d > 0: the two nearest
  // are kept as fractions and compared by cross-multiplying, two divisions instead of four.
  double nearestNum = 1.0, nearestAlong = 0.0, secondNum = 1.0, secondAlong = 0.0;
  int nearestFace = -1;
  const std::uint32_t first = faces.cellFaceRange(static_cast<std::size_t>(cell)).begin;
  for (int k = 0; k < 4; ++k)
  {
    if (faces.cellFace(first + k) == entryFace)
    {
      continue; // where the walk came in: it faces against the ray (but for rounding at grazing)
    }
    const glm::dvec3& a = q[Corners[k][0]];
    const glm::dvec3 normal = orientation * glm::cross(q[Corners[k][1]] - a, q[Corners[k][2]] - a);
    const double along = glm::dot(normal, ray.direction);
    if (!(along > 0.0))
    {
      continue;
    }
    const double num = glm::dot(normal, a);
    if (nearestFace < 0 || num * nearestAlong < nearestNum * along)
    {
      secondNum = nearestNum;
      secondAlong = nearestAlong;
      nearestNum = num;
      nearestAlong = along;
      nearestFace = k;
    }
    else if (secondAlong == 0.0 || num * secondAlong < secondNum * along)
    {
      secondNum = num;
      secondAlong = along;
    }
  }
  constexpr double Far = std::numeric_limits<double>::max();
  const double nearest = nearestFace < 0 ? Far : nearestNum / nearestAlong;
  const double runnerUp = secondAlong > 0.0 ? secondNum / secondAlong : Far;
  CellExit exit{ Far, -1 };
  if (nearestFace < 0)
  {
    exit.distance = std::max(exit.distance, entry);
    return exit;
  }
  const std::uint32_t f = faces.cellFace(first + nearestFace);
  const Face& face = faces.faces[f];
  exit.distance = std::max(nearest, entry);
  exit.cellAfter = face.innerCell == cell ? face.outerCell : face.innerCell;
  exit.clear = runnerUp - nearest > tolerance && nearest - entry > tolerance && !faces.folded(f);
  exit.face = f;
  return exit;
}

/// Where a ray inside a star-shaped `cell` (FaceSet::walkable, not convex: a hexahedron with a
/// warped face, whose two triangles fold inwards) leaves it: the first of its face triangles the
/// ray crosses beyond `from`, a distance at which the ray is in the cell (its entry, or a sample
/// in it), with the point-in-triangle test in double precision. Clear (a walk may follow it)
/// where that crossing is an exit that lies inside its triangle by more than `tolerance`, beyond
/// `from` by more than `tolerance`, no triangle of another face comes within `tolerance` of it
/// (an edge or vertex), no exit lies within `tolerance` of `from` (the ray only touches the
/// cell there), and its face is not folded. Crossings into the cell within `tolerance` of
/// `from` are the face the ray came in through.
inline CellExit exitStarShapedCell(const MeshGeometry& geometry, std::int32_t cell, const Ray& ray,
  double from, double tolerance)
{
  const FaceSet& faces = geometry.faces;
  const Mesh& mesh = geometry.mesh;
  // The planes' crossings first, nearest first; the point-in-triangle test only for those that
  // can decide (from the way in to just beyond the exit): 2 to 4 of a hexahedron's 12.
  struct Crossing
  {
    double distance;
    glm::dvec3 normal; // out of the cell
    double sign;       // +1 where that is the triangle's own winding's normal, -1 where it is not
    bool leaving;      // the ray leaves the cell through this plane
    std::uint32_t triangle, face;
  };
  constexpr int MaxTriangles = 12; // a hexahedron's; wedges 8, pyramids 6
  // Each crossing is written once where it is found; the sort moves one-byte indices (moving
  // the records themselves stalled on store forwarding: a third of this function's time).
  Crossing crossings[MaxTriangles];
  std::uint8_t order[MaxTriangles];
  int count = 0;
  const IndexRange entries = faces.cellFaceRange(cell);
  for (std::uint32_t k = entries.begin; k < entries.end; ++k)
  {
    const std::uint32_t f = faces.cellFace(k);
    const double sign = faces.cellFaceOutward(k);
    const IndexRange triangles = faces.triangleRange(f);
    for (std::uint32_t t = triangles.begin; t < triangles.end && count < MaxTriangles; ++t)
    {
      const glm::dvec3 normal = sign * geometry.triangleNormal(t);
      const double along = glm::dot(normal, ray.direction);
      const double distance = glm::dot(normal, mesh.points[faces.triangles[t].x] - ray.origin) / along;
      if (along != 0.0 && distance > from - tolerance)
      {
        Crossing& c = crossings[count];
        c.distance = distance;
        c.normal = normal;
        c.sign = sign;
        c.leaving = along > 0.0;
        c.triangle = t;
        c.face = f;
        int i = count++;
        for (; i > 0 && crossings[order[i - 1]].distance > distance; --i)
        {
          order[i] = order[i - 1];
        }
        order[i] = static_cast<std::uint8_t>(count - 1);
      }
    }
  }
  CellExit exit{ std::numeric_limits<double>::max(), -1 };
  std::uint32_t exitFace = ~0u;
  bool exitInside = false, clear = true;
  for (int i = 0; i < count && crossings[order[i]].distance <= exit.distance + tolerance; ++i)
  {
    const Crossing& c = crossings[order[i]];
    // How far the plane's crossing lies inside each edge (of the triangle's own winding), times
    // |edge| |normal| (no square roots): inside the triangle where every margin exceeds the
    // tolerance, touching it where none falls below minus the tolerance.
    const glm::u32vec3& v = faces.triangles[c.triangle];
    const glm::dvec3 corners[3] = { mesh.points[v.x], mesh.points[v.y], mesh.points[v.z] };
    const glm::dvec3 p = ray.origin + c.distance * ray.direction;
    const double normalSquared = glm::dot(c.normal, c.normal);
    bool touching = true, inside = true;
    for (int e = 0; e < 3 && touching; ++e)
    {
      const glm::dvec3 edge = corners[(e + 1) % 3] - corners[e];
      const double margin = c.sign * glm::dot(glm::cross(edge, p - corners[e]), c.normal);
      const double slackSquared = tolerance * tolerance * glm::dot(edge, edge) * normalSquared;
      touching = margin > 0.0 || margin * margin < slackSquared;
      inside = inside && margin > 0.0 && margin * margin > slackSquared;
    }
    if (!touching)
    {
      continue;
    }
    if (c.distance <= from + tolerance)
    {
      clear = clear && !c.leaving; // an exit here: the ray only touches the cell; an entry is the way in
    }
    else if (exitFace == ~0u && c.leaving)
    {
      exit.distance = c.distance;
      exit.normalCosine = glm::dot(c.normal, ray.direction) / std::sqrt(normalSquared);
      exit.cellAfter = faces.faces[c.face].innerCell == cell ? faces.faces[c.face].outerCell : faces.faces[c.face].innerCell;
      exitFace = c.face;
      exitInside = inside;
    }
    else if (c.face != exitFace)
    {
      clear = false; // another face at the exit (an edge or vertex), or a way in before it
    }
  }
  exit.clear = clear && exitFace != ~0u && exitInside && !faces.folded(exitFace);
  exit.face = exitFace;
  return exit;
}

/// The exit of a walkable cell (FaceSet::walkable) entered, or holding a sample, at `from`.
/// `entryFace`: the face the walk came in through, where known (tetrahedra skip it).
inline CellExit exitWalkableCell(const MeshGeometry& geometry, std::int32_t cell, const Ray& ray,
  double from, double tolerance, std::uint32_t entryFace = ~0u)
{
  if (!geometry.faces.convex(cell))
  {
    return exitStarShapedCell(geometry, cell, ray, from, tolerance);
  }
  return geometry.faces.walkableTetrahedron(cell)
    ? exitTetrahedron(geometry, cell, ray, from, tolerance, entryFace)
    : exitCell(geometry, cell, ray, from, tolerance);
}

/// True when `p` lies inside `cell` or within `tolerance` of it: on the inner side of the plane
/// of each of the cell's face triangles (exact for convex cells with planar faces).
inline bool cellContains(
  const MeshGeometry& geometry, std::int32_t cell, const glm::dvec3& p, double tolerance)
{
  const FaceSet& faces = geometry.faces;
  const IndexRange entries = faces.cellFaceRange(cell);
  for (std::uint32_t k = entries.begin; k < entries.end; ++k)
  {
    const double sign = faces.cellFaceOutward(k);
    const IndexRange triangles = faces.triangleRange(faces.cellFace(k));
    for (std::uint32_t t = triangles.begin; t < triangles.end; ++t)
    {
      const glm::dvec3 normal = sign * geometry.triangleNormal(t);
      if (glm::dot(normal, p - geometry.mesh.points[faces.triangles[t].x]) > tolerance * glm::length(normal))
      {
        return false;
      }
    }
  }
  return true;
}

/// Whether `p` lies in the star-shaped `cell` (FaceSet::CellStarShaped) or within `tolerance` of
/// it: the ray from the cell's vertex centroid (from which the cell is star-shaped) through `p`
/// leaves the cell (exitStarShapedCell: its first crossing of a face triangle) no nearer than
/// `p`, or `p` lies beyond that triangle by no more than the tolerance from its plane (along the
/// ray that is tolerance / cosine: a point just outside a face seen obliquely from the centroid
/// is as near the cell as one seen head-on; measured along the ray alone, points within the
/// tolerance of a face were refused, and exact integration, whose queries start a tolerance
/// before a face, crept along such a face a tolerance per query). No answer where that ray
/// finds no exit (rounding at an edge): the caller falls back to a looser test.
inline std::optional<bool> starShapedCellHolds(
  const MeshGeometry& geometry, std::int32_t cell, const glm::dvec3& p, double tolerance)
{
  const Mesh& mesh = geometry.mesh;
  const std::int32_t* ids = mesh.cellVertices(cell);
  const int n = vertexCount(mesh.cellShapes[cell]);
  glm::dvec3 centroid(0.0);
  for (int i = 0; i < n; ++i)
  {
    centroid += mesh.points[ids[i]] / static_cast<double>(n); // FaceSet's centroid, term by term
  }
  const double distance = glm::length(p - centroid);
  if (distance <= tolerance)
  {
    return true;
  }
  const Ray ray{ centroid, (p - centroid) / distance, 0.0 };
  const CellExit exit = exitStarShapedCell(geometry, cell, ray, 0.0, tolerance);
  if (exit.face == ~0u)
  {
    return std::nullopt;
  }
  return (distance - exit.distance) * exit.normalCosine <= tolerance;
}

/// Whether a query's claim that `cell` holds `p` stands: by the planes of its face triangles
/// where the cell is convex (cellContains), along the ray from its centroid where it is
/// star-shaped (starShapedCellHolds); otherwise (folded: neither bounds it) by the bounding box
/// of its vertices, widened by `tolerance`, which holds the cell (a trilinear cell and its
/// triangulated faces lie in its vertices' convex hull). The box rejects the claims that
/// matter: a query ray from outside the mesh through an edge where a boundary face meets a face
/// between two cells finds both at one distance, and the tie rule, made for samples inside a
/// cell, gives the ray to the cell the ray only touches there, however far away the sample is
/// (a ray grazing a warped hexahedron of a mixed mesh took 34 samples outside the mesh as that
/// cell's, extrapolated). A claim inside the box of a folded cell stands unchecked.
inline bool claimHolds(const MeshGeometry& geometry, std::int32_t cell, const glm::dvec3& p, double tolerance)
{
  if (geometry.faces.convex(cell))
  {
    return cellContains(geometry, cell, p, tolerance);
  }
  if (geometry.faces.cellForm[cell] == FaceSet::CellStarShaped)
  {
    if (const std::optional<bool> holds = starShapedCellHolds(geometry, cell, p, tolerance))
    {
      return *holds;
    }
  }
  const Mesh& mesh = geometry.mesh;
  const std::int32_t* ids = mesh.cellVertices(cell);
  glm::dvec3 lower = mesh.points[ids[0]], upper = lower;
  for (int i = 1; i < vertexCount(mesh.cellShapes[cell]); ++i)
  {
    lower = glm::min(lower, mesh.points[ids[i]]);
    upper = glm::max(upper, mesh.points[ids[i]]);
  }
  return glm::all(glm::greaterThanEqual(p, lower - tolerance)) && glm::all(glm::lessThanEqual(p, upper + tolerance));
}

/// Walks from `cell`, entered at `entry`, cell by cell along the ray until the cell holding
/// distance `target` is found (returns it, with its exit) or the ray leaves the mesh (returns
/// cell -1). Used only to check a query that claimed the ray is outside the mesh.
struct WalkResult
{
  std::int32_t cell = -1;
  CellExit exit;
};

SQ_COLD_PATH inline WalkResult walkToDistance(const MeshGeometry& geometry, std::int32_t cell, double entry,
  const Ray& ray, double target, double tolerance)
{
  // A walk is a check, not a traversal: bound it so a pathological mesh cannot stall a ray.
  constexpr int MaxCells = 4096;
  for (int i = 0; i < MaxCells && cell >= 0; ++i)
  {
    const CellExit exit = exitCell(geometry, cell, ray, entry);
    if (target < exit.distance)
    {
      // The faces' labels led here; the cell's own planes must agree. They do not where an
      // inverted neighbour folds over this cell: then the query's answer stands.
      if (!cellContains(geometry, cell, ray.origin + target * ray.direction, tolerance))
      {
        return {};
      }
      return { cell, exit };
    }
    entry = exit.distance;
    cell = exit.cellAfter;
  }
  return {};
}

/// From a convex `cell` that lies ahead of `p` along `direction`, back across the face where the
/// line p + s direction enters it, at most four times, to the cell holding `p` (-1 if none).
SQ_COLD_PATH inline std::int32_t stepBackToPoint(
  const MeshGeometry& geometry, std::int32_t cell, const glm::dvec3& p, const glm::dvec3& direction, double tolerance)
{
  const FaceSet& faces = geometry.faces;
  for (int i = 0; i < 4 && cell >= 0 && faces.convex(cell); ++i)
  {
    if (cellContains(geometry, cell, p, tolerance))
    {
      return cell;
    }
    // Where the line enters the cell is where the reversed line leaves it.
    Ray backwards;
    backwards.origin = p;
    backwards.direction = -direction;
    cell = exitCell(geometry, cell, backwards, -std::numeric_limits<double>::max()).cellAfter;
  }
  return -1;
}

/// The cells around `start` (across faces, breadth first, at most 32 cells): the first convex
/// one that holds `p`, or -1. For where an inverted cell folds over its neighbours and the
/// faces' labels no longer say which side is which.
SQ_COLD_PATH inline std::int32_t searchAround(
  const MeshGeometry& geometry, std::int32_t start, const glm::dvec3& p, double tolerance)
{
  constexpr int MaxCells = 32;
  const FaceSet& faces = geometry.faces;
  std::int32_t queue[MaxCells];
  int size = 0;
  queue[size++] = start;
  for (int head = 0; head < size; ++head)
  {
    const std::int32_t cell = queue[head];
    if (faces.convex(cell) && cellContains(geometry, cell, p, tolerance))
    {
      return cell;
    }
    const IndexRange entries = faces.cellFaceRange(cell);
    for (std::uint32_t k = entries.begin; k < entries.end && size < MaxCells; ++k)
    {
      const Face& face = faces.faces[faces.cellFace(k)];
      const std::int32_t next = face.innerCell == cell ? face.outerCell : face.innerCell;
      bool seen = next < 0;
      for (int i = 0; i < size && !seen; ++i)
      {
        seen = queue[i] == next;
      }
      if (!seen)
      {
        queue[size++] = next;
      }
    }
  }
  return -1;
}

/// The cell holding `p` when the closest face a query reported bounds a `claimed` cell that does
/// not hold `p` (claimHolds). Two ways this happens: the query ray passed exactly through an edge
/// or vertex where faces of several cells are equally close (a ray in a face's plane crossing an
/// edge) and the face reported bounds a cell the ray only touches there; or two faces closer
/// together than float resolves (a sliver's) came out in the wrong order; or an inverted cell
/// folds over its neighbours. The claimed cell lies just ahead along the query ray: step back
/// from it; failing that, search the cells around it; failing that, ask again along a
/// direction turned by 1e-3 radians, which misses the junction. -1 when none tells.
template <class Query>
SQ_COLD_PATH std::int32_t recoverCell(const TraversalContext& context, const Query& query, const glm::dvec3& p,
  const glm::vec3& direction, std::int32_t claimed, std::uint32_t& queries)
{
  const MeshGeometry& geometry = *context.geometry;
  std::int32_t cell = stepBackToPoint(geometry, claimed, p, glm::dvec3(direction), context.faceTolerance);
  if (cell < 0)
  {
    cell = searchAround(geometry, claimed, p, context.faceTolerance);
  }
  if (cell >= 0)
  {
    return cell;
  }
  const glm::vec3 axis = std::abs(direction.x) < 0.6f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 turned = glm::normalize(direction + 1e-3f * glm::normalize(glm::cross(direction, axis)));
  const QueryHit hit = query(p, turned);
  ++queries;
  if (!hit.hit)
  {
    return -1;
  }
  const FaceCrossing crossing = geometry.crossing(hit.triangle, turned);
  cell = crossing.cellBefore >= 0 || hit.distance > context.faceTolerance ? crossing.cellBefore
                                                                         : crossing.cellAfter;
  return stepBackToPoint(geometry, cell, p, glm::dvec3(turned), context.faceTolerance);
}

/// Segment query's state along one ray: the current cell (-1: none), where its segment ends,
/// the cell beyond its exit face and the distance of that face (after "outside": the re-entry).
struct SegmentState
{
  std::int32_t cell = -1; ///< the cell holding the current sample; -1 outside the mesh
  double end = -std::numeric_limits<double>::max(); ///< where the ray leaves `cell`
  /// The cell behind the face the last query named (-1: outside the mesh), and the distance
  /// at which the ray enters it: the end of `cell`'s segment, or the re-entry into the mesh
  /// when the sample was outside.
  std::int32_t cellAfter = -1;
  double cellAfterEntry = 0.0;
  /// Hybrid traversal: `cell` is walkable and its exit (end, cellAfter) comes from its own faces
  /// and is clear (CellExit::clear), so a walk may follow it; false after a query.
  bool exitClear = false;
  /// The face at `end` where a walk found it (the next cell's way in), else ~0u.
  std::uint32_t endFace = ~0u;

  /// A walk entered `walked`, which it leaves by `exit` (clear, from the cell's own faces).
  void walkInto(std::int32_t walked, const CellExit& exit)
  {
    cell = walked;
    end = exit.distance;
    cellAfter = exit.cellAfter;
    cellAfterEntry = exit.distance;
    exitClear = true;
    endFace = exit.face;
  }
  /// Where the last query was made from (a sample in `cell`): where a star-shaped cell's own
  /// faces are asked for its exit when a walk starts after that query.
  double queriedFrom = 0.0;
};

enum class SegmentFound
{
  InCell,       ///< state.cell holds the sample; its segment ends at state.end
  Outside,      ///< the sample is outside the mesh; the ray re-enters at state.cellAfterEntry
  NothingAhead, ///< nothing of the mesh lies ahead
};

/// One segment query from the sample at distance t (point p) along the ray's own direction:
/// the cell holding the sample and where the ray leaves it, checked and recovered as described
/// inline. Shared by sampled and exact integration.
template <ScalarCentering Centering, class Query>
SQ_HOT_LOOP inline SegmentFound locateSegment(const TraversalContext& context, const Query& query,
  const Ray& ray, double t, const glm::dvec3& p, const glm::vec3& direction, SegmentState& state,
  CellSampler<Centering>& sampler, RayOutcome& outcome)
{
  const MeshGeometry& geometry = *context.geometry;
  const QueryHit hit = query(p, direction);
  ++outcome.queries;
  FaceCrossing crossing{ -1, -1 };
  double hitDistance = 0.0;
  if (hit.hit)
  {
    crossing = geometry.crossing(hit.triangle, direction);
    hitDistance = t + hit.distance;
  }
  if (hit.hit && hit.distance <= context.faceTolerance)
  {
    if (MeshGeometry::liesInPlane(geometry.triangleNormal(hit.triangle), glm::dvec3(direction)))
    {
      // The query ray lies in the plane of the face it hit (a view along a mesh's grid planes):
      // it runs along that face between its two cells, the hit could be anywhere on it and ends
      // nothing. Either cell holds the sample; the one on the face's inner side, whose exit its
      // other planes give (exitCell passes over the plane the ray lies in). Taking the hit as
      // the exit instead made a zero-length segment per query, and exact integration, whose
      // next query starts two tolerances on, crept along the face.
      const std::int32_t side = geometry.faces.faces[geometry.faces.faceOfTriangle(hit.triangle)].innerCell;
      const CellExit exit = exitCell(geometry, side, ray, t);
      crossing = { side, exit.cellAfter };
      hitDistance = exit.distance;
    }
  }
  if (crossing.cellBefore < 0 && crossing.cellAfter >= 0 &&
    hit.distance <= context.faceTolerance)
  {
    // The sample lies on a face where the ray enters the mesh: it belongs to the cell
    // behind the face, whose exit the cell's own faces give.
    const CellExit exit = exitCell(geometry, crossing.cellAfter, ray, t);
    crossing = { crossing.cellAfter, exit.cellAfter };
    hitDistance = exit.distance;
  }
  // The cell named must hold the sample. Checked only where the answer does not chain
  // with the last exit face (a first query, a re-entry, cells crossed between two
  // samples): a chained answer was checked by the face it shares with the last cell.
  if (crossing.cellBefore >= 0 && crossing.cellBefore != state.cellAfter &&
    !claimHolds(geometry, crossing.cellBefore, p, context.faceTolerance))
  {
    // It does not (recoverCell); else the walk below from the previous segment's exit.
    const std::int32_t found =
      recoverCell(context, query, p, direction, crossing.cellBefore, outcome.queries);
    crossing = { -1, -1 };
    if (found >= 0)
    {
      const CellExit exit = exitCell(geometry, found, ray, t);
      crossing = { found, exit.cellAfter };
      hitDistance = exit.distance;
    }
  }
  if (crossing.cellBefore < 0 && state.cellAfter >= 0)
  {
    // The query says "outside", but the last face crossed led into a cell. Either the
    // ray left the mesh between samples (the walk reaches the boundary), or the query
    // slipped through a crack between triangles: a lost ray, recovered by the walk.
    const WalkResult walk = walkToDistance(geometry, state.cellAfter, state.cellAfterEntry, ray, t, context.faceTolerance);
    if (walk.cell >= 0)
    {
      // A query that hit a face at or before the walked cell's exit reported the nearest
      // face correctly: that face belongs to an unconnected cell touching or overlapping
      // this one (a non-conforming interface, e.g. two parts in contact). Only a query
      // that found nothing at all from inside a cell missed a face: a lost ray, unless the
      // sample lies on the cell's exit face (float rounding put that hit behind it).
      const bool onExitFace = walk.exit.distance - t <= context.faceTolerance;
      outcome.lost = outcome.lost || (!hit.hit && !onExitFace);
      crossing = { walk.cell, walk.exit.cellAfter };
      hitDistance = walk.exit.distance;
    }
  }
  if (crossing.cellBefore < 0)
  {
    state.cell = -1;
    if (!hit.hit)
    {
      return SegmentFound::NothingAhead;
    }
    state.cellAfter = crossing.cellAfter;
    state.cellAfterEntry = hitDistance;
    return SegmentFound::Outside;
  }
  if (crossing.cellBefore != state.cell)
  {
    ++outcome.cellsCrossed;
    sampler.prepare(crossing.cellBefore);
  }
  state.cell = crossing.cellBefore;
  state.end = hitDistance;
  state.cellAfter = crossing.cellAfter;
  state.cellAfterEntry = hitDistance;
  state.exitClear = false;
  state.endFace = ~0u;
  state.queriedFrom = t;
  return SegmentFound::InCell;
}

/// Hybrid traversal, after a query found the sample outside the mesh and the face where the ray
/// enters it again (state.cellAfter, at state.cellAfterEntry): the cell behind that face becomes
/// the current cell, with its exit from its own faces, where the sample at t is not before that
/// face (by more than the face tolerance: one so close lies on it, as a query from it says too),
/// the cell is convex, its exit is clear and the middle of the stretch from the entry to the exit
/// lies in it (the entry the query reported is then where the ray enters the cell: a ray through
/// an edge of the boundary may hit the triangle of a cell it does not pass through). False, with
/// the state unchanged, otherwise: a query then locates the sample as before.
inline bool enterAfterQuery(const TraversalContext& context, const Ray& ray, double t, SegmentState& state,
  RayOutcome& outcome)
{
  const MeshGeometry& geometry = *context.geometry;
  const std::int32_t cell = state.cellAfter;
  const double entry = state.cellAfterEntry;
  if (cell < 0 || !geometry.faces.convex(cell) || t < entry - context.faceTolerance)
  {
    return false;
  }
  const CellExit exit = exitWalkableCell(geometry, cell, ray, entry, context.faceTolerance);
  if (!exit.clear ||
    !cellContains(geometry, cell, ray.origin + 0.5 * (entry + exit.distance) * ray.direction, 0.0))
  {
    return false;
  }
  ++outcome.walkedCells;
  state.walkInto(cell, exit);
  return true;
}

/// Hybrid traversal: from the current cell's exit, the cells behind the exit faces in turn, each
/// exit from the cell's own faces (exitWalkableCell), until the cell holding the sample at
/// distance t (true: state as locateSegment leaves it). False, with state describing the last
/// face crossed (what a segment query from the sample then checks its answer against), where the
/// walk cannot be trusted: a cell that is not walkable, an exit that is not clear, the mesh's
/// boundary (a non-convex mesh may be re-entered, a crack may hide an unconnected neighbour), or
/// a cell reached after a query whose faces do not confirm the query's exit.
template <ScalarCentering Centering>
SQ_HOT_LOOP inline bool walkToSample(const TraversalContext& context, const Ray& ray, double t,
  SegmentState& state, CellSampler<Centering>& sampler, RayOutcome& outcome)
{
  const MeshGeometry& geometry = *context.geometry;
  const FaceSet& faces = geometry.faces;
  if (state.cell < 0)
  {
    if (!enterAfterQuery(context, ray, t, state, outcome))
    {
      return false;
    }
    if (state.end > t)
    {
      ++outcome.cellsCrossed;
      sampler.prepare(state.cell);
      return true;
    }
  }
  if (state.cellAfter < 0 || !faces.walkable(state.cell))
  {
    return false;
  }
  if (!state.exitClear)
  {
    // The exit came from a query: the cell's own faces must name the same face, clearly (a
    // convex cell's planes from anywhere on the ray's line, a star-shaped cell's triangles from
    // the sample the query was made from).
    const double from = faces.convex(state.cell) ? -std::numeric_limits<double>::max() : state.queriedFrom;
    const CellExit exit = exitWalkableCell(geometry, state.cell, ray, from, context.faceTolerance);
    state.endFace = exit.face;
    if (!exit.clear || exit.cellAfter != state.cellAfter ||
      std::abs(exit.distance - state.end) > context.faceTolerance)
    {
      return false;
    }
  }
  // A long walk crosses cells no sample lands in (adaptive sampling's long strides): a query is
  // then cheaper than the walk's plane tests.
  constexpr int MaxWalk = 64;
  for (int i = 0; i < MaxWalk; ++i)
  {
    const std::int32_t next = state.cellAfter;
    if (next < 0 || !faces.walkable(next))
    {
      return false;
    }
    const CellExit exit = exitWalkableCell(geometry, next, ray, state.end, context.faceTolerance, state.endFace);
    if (!exit.clear)
    {
      return false;
    }
    ++outcome.walkedCells;
    state.walkInto(next, exit);
    if (exit.distance > t)
    {
      ++outcome.cellsCrossed;
      sampler.prepare(next);
      return true;
    }
  }
  return false;
}

/// The macrocell a ray is in and where the ray leaves it.
struct MacrocellCursor
{
  std::size_t index = std::numeric_limits<std::size_t>::max();
  double exit = 0.0;
  int stride = 1; ///< in minimum steps; MacrocellGrid::Empty where nothing is visible
};

/// Moves the cursor to the macrocell holding p = ray at distance t (no work while it stays).
inline void enterMacrocell(
  const MacrocellGrid& grid, const Ray& ray, const glm::dvec3& p, double t, MacrocellCursor& cursor)
{
  const glm::ivec3 c = grid.cellOf(p);
  const std::size_t index = grid.index(c);
  if (index == cursor.index)
  {
    return;
  }
  cursor.index = index;
  cursor.stride = grid.strides[index];
  // Shaders/SqCompositing.h, shared with the shaders.
  cursor.exit = shared::macrocellExit(ray.origin, ray.direction, grid.lower, grid.size, glm::dvec3(c), t);
}

/// Adaptive sampling: sets nextK, the index of the sample after sample k (at distance t, point
/// p), from the macrocell's stride, cut at the macrocell's exit so that a finer neighbour starts
/// on time. False where the macrocell is empty (nothing in it is visible): sample k is skipped,
/// nextK is the first sample beyond the macrocell, and a query after the jump does not chain
/// with the last exit face (cells were passed unseen).
inline bool nextAdaptiveSample(const MacrocellGrid& grid, const Ray& ray, const glm::dvec3& p, double t,
  double step, std::int64_t k, MacrocellCursor& macrocell, SegmentState& segment, std::int64_t& nextK)
{
  enterMacrocell(grid, ray, p, t, macrocell);
  const auto exitK = static_cast<std::int64_t>(std::ceil(macrocell.exit / step));
  if (macrocell.stride == MacrocellGrid::Empty)
  {
    nextK = std::max(k + 1, exitK);
    if (static_cast<double>(nextK) * step >= segment.end)
    {
      segment.cellAfter = -1;
    }
    return false;
  }
  nextK = k + macrocell.stride;
  if (static_cast<double>(nextK) * step > macrocell.exit)
  {
    nextK = std::max(k + 1, exitK);
  }
  return true;
}

/// Point query for the sample at p: its cell (prepared in the sampler when it changes from the
/// last sample's `cell`), or -1 outside the mesh.
template <ScalarCentering Centering, class Query>
SQ_HOT_LOOP inline std::int32_t pointQueryCell(const TraversalContext& context, const Query& query,
  const glm::dvec3& p, const glm::vec3& queryDirection, std::int32_t cell, CellSampler<Centering>& sampler,
  RayOutcome& outcome)
{
  const QueryHit hit = query(p, queryDirection);
  ++outcome.queries;
  if (!hit.hit)
  {
    return -1;
  }
  const FaceCrossing crossing = context.geometry->crossing(hit.triangle, queryDirection);
  // A sample on a boundary face belongs to the mesh (closed cells, as in segment query): the
  // face it lies on is where the query ray enters the mesh.
  std::int32_t sampleCell = crossing.cellBefore >= 0 || hit.distance > context.faceTolerance
    ? crossing.cellBefore
    : crossing.cellAfter;
  // Checked where the cell changes from the previous sample's (see locateSegment).
  if (sampleCell >= 0 && sampleCell != cell && !claimHolds(*context.geometry, sampleCell, p, context.faceTolerance))
  {
    sampleCell = recoverCell(context, query, p, queryDirection, sampleCell, outcome.queries);
  }
  if (sampleCell >= 0 && sampleCell != cell)
  {
    ++outcome.cellsCrossed;
    sampler.prepare(sampleCell);
  }
  return sampleCell;
}

/// Samples sit at whole multiples of the step from the ray origin, so that the sample positions
/// do not depend on where the ray meets the bounding box. A sample up to this many steps outside
/// the box is still taken to the query: a sample on a boundary face must not fall off where the
/// ray setup rounds (the GPU's is float); the face tolerance then decides whether it lies on the
/// mesh.
constexpr double BoundarySlack = 1e-3;

/// The index of the first sample of a ray that enters the mesh's box at tEnter.
inline std::int64_t firstSampleIndex(double tEnter, double step)
{
  return static_cast<std::int64_t>(std::ceil(tEnter / step - BoundarySlack));
}

/// Where traceRayExact's first query starts: just before the box, so that a cell whose face
/// lies on the box is entered from its face.
inline double firstExactDistance(const TraversalContext& context, double tEnter)
{
  return std::max(0.0, tEnter - context.faceTolerance);
}

/// Whether a kernel's first query is known before its traversal: with fixed steps (segment
/// query or hybrid) and with exact integration; not with adaptive sampling (it passes over empty
/// macrocells first) nor with point query (it asks along its own direction).
template <TraversalMethod Method, Sampling Mode, Integration Integrate>
constexpr bool firstQueryKnownAhead()
{
  return Method != TraversalMethod::Point && (Integrate == Integration::Exact || Mode == Sampling::Fixed);
}

/// The distance along the ray of the first query that traceRay or traceRayExact makes, for
/// kernels firstQueryKnownAhead, so that a backend can trace the first queries of neighbouring
/// rays together (EmbreeBackend's packets). False where the ray makes none (it misses the box,
/// no sample lies in it) or the kernel's is not known ahead.
template <TraversalMethod Method, Sampling Mode, Integration Integrate>
inline bool firstQueryDistance(const TraversalContext& context, const Ray& ray, double maxDistance, double& t)
{
  double tEnter, tExit;
  if (!firstQueryKnownAhead<Method, Mode, Integrate>() || !clipRayToMesh(context, ray, maxDistance, tEnter, tExit))
  {
    return false;
  }
  if (Integrate == Integration::Exact)
  {
    t = firstExactDistance(context, tEnter);
    return t <= tExit;
  }
  t = static_cast<double>(firstSampleIndex(tEnter, context.step)) * context.step;
  return t <= tExit + BoundarySlack * context.step;
}

/// One sample at p in the sampler's cell, weighing `steps` steps (adaptive sampling), composited
/// behind `color`. True once the ray's opacity reaches early termination.
template <ScalarCentering Centering, Sampling Mode, bool Shade>
SQ_HOT_LOOP inline bool addSample(const TraversalContext& context, CellSampler<Centering>& sampler,
  const glm::dvec3& p, const glm::vec3& direction, std::int64_t steps, glm::vec4& color, RayOutcome& outcome)
{
  ++outcome.samples;
  const float value = sampler.value(p);
  if (!std::isfinite(value))
  {
    return false; // NaN scalars are transparent
  }
  const glm::vec4 entry = context.table->lookup(value);
  if (!(entry.a > 0.0f))
  {
    return false;
  }
  float alpha = entry.a;
  if constexpr (Mode == Sampling::Adaptive)
  {
    alpha = shared::opacityOfDepth(entry.a * static_cast<float>(steps));
  }
  glm::vec3 rgb(entry);
  if constexpr (Shade)
  {
    rgb = context.shading.apply(rgb, sampler.gradient(), direction);
  }
  color = shared::compositeBehind(color, rgb, alpha);
  return color.a >= context.earlyTerminationOpacity;
}

/// Sampling::Fixed takes a sample every step; Sampling::Adaptive asks the macrocells. Shade:
/// each sample's colour lit by its gradient (Shading).
template <ScalarCentering Centering, TraversalMethod Method, Sampling Mode, bool Shade, class Query>
SQ_HOT_LOOP inline RayOutcome traceRay(const TraversalContext& context, const Query& query, const Ray& ray,
  double maxDistance, CellSampler<Centering>& sampler)
{
  RayOutcome outcome;
  double tEnter, tExit;
  if (!clipRayToMesh(context, ray, maxDistance, tEnter, tExit))
  {
    return outcome;
  }
  outcome.reachedMesh = true;

  const double step = context.step;
  const glm::vec3 direction(ray.direction);
  const glm::vec3 queryDirection =
    Method == TraversalMethod::Point ? pointQueryDirection() : direction;
  std::int64_t k = firstSampleIndex(tEnter, step); // BoundarySlack has why
  // The next sample's index: k + 1 for fixed steps; adaptive sampling takes the macrocell's
  // stride, cut at the macrocell's exit so a finer neighbour starts on time. A sample's weight
  // is the distance to the next one (in steps: nextK - k).
  std::int64_t nextK = k + 1;
  MacrocellCursor macrocell;
  SegmentState segment;    // segment query
  std::int32_t cell = -1;  // point query: the last sample's cell
  glm::vec4 color(0.0f);

  for (;; k = nextK)
  {
    const double t = static_cast<double>(k) * step;
    if (t > tExit + BoundarySlack * step)
    {
      break;
    }
    const glm::dvec3 p = ray.origin + t * ray.direction;
    nextK = k + 1;
    if constexpr (Mode == Sampling::Adaptive)
    {
      if (!nextAdaptiveSample(*context.macrocells, ray, p, t, step, k, macrocell, segment, nextK))
      {
        continue;
      }
    }
    if constexpr (Method != TraversalMethod::Point)
    {
      const bool walked = Method == TraversalMethod::Hybrid &&
        (segment.cell >= 0 ? t >= segment.end : segment.cellAfter >= 0) &&
        walkToSample<Centering>(context, ray, t, segment, sampler, outcome);
      if (!walked && (segment.cell < 0 || t >= segment.end))
      {
        const SegmentFound found = locateSegment<Centering>(context, query, ray, t, p, direction, segment, sampler, outcome);
        if (found == SegmentFound::NothingAhead)
        {
          break;
        }
        if (found == SegmentFound::Outside)
        {
          // Outside the mesh: the hit is where the ray re-enters. Continue at the first
          // sample at or beyond it.
          const std::int64_t next = static_cast<std::int64_t>(std::ceil(segment.cellAfterEntry / step - BoundarySlack));
          nextK = std::max(k + 1, next);
          continue;
        }
      }
    }
    else
    {
      const std::int32_t sampleCell = pointQueryCell<Centering>(context, query, p, queryDirection, cell, sampler, outcome);
      if (sampleCell < 0)
      {
        continue;
      }
      cell = sampleCell;
    }
    if (addSample<Centering, Mode, Shade>(context, sampler, p, direction, nextK - k, color, outcome))
    {
      break;
    }
  }
  outcome.color = color;
  return outcome;
}

/// Point data, exact integration: the value where a walk leaves tetrahedron `segment.cell`
/// through its exit face, from that face's three vertex values at the ray's crossing
/// (shared::triangleValueAlongRay), clamped to their range as the sampler clamps; NaN where the
/// exit is not a face a walk found in a tetrahedron (the sampler answers there). A tetrahedron's
/// field is linear, so this is its value at the exit, without the cell's gradient: along a walk,
/// whose entry value is carried from the last cell, a tetrahedron then needs no setup at all
/// (CellSampler::prepare was a sixth of exact frames on tetrahedra, `perf`). The entry and exit
/// faces hold all four vertices, so a non-finite vertex value still reaches one end.
inline float exitFaceValue(const TraversalContext& context, const Ray& ray, const SegmentState& segment)
{
  const MeshGeometry& geometry = *context.geometry;
  const Mesh& mesh = geometry.mesh;
  if (!segment.exitClear || segment.endFace == ~0u ||
    mesh.cellShapes[segment.cell] != CellShape::Tetrahedron)
  {
    return std::numeric_limits<float>::quiet_NaN();
  }
  const FaceSet& faces = geometry.faces;
  const glm::u32vec3 corner = faces.triangles[faces.triangleRange(segment.endFace).begin];
  const float* values = context.field->values.data();
  const double fa = values[corner.x], fb = values[corner.y], fc = values[corner.z];
  // Relative to the crossing on the ray, where the weights do not cancel (their comment).
  const glm::dvec3 exit = ray.origin + segment.end * ray.direction;
  const double v = shared::triangleValueAlongRay(mesh.points[corner.x] - exit,
    mesh.points[corner.y] - exit, mesh.points[corner.z] - exit, ray.direction, fa, fb, fc);
  const double low = std::min(fa, std::min(fb, fc)), high = std::max(fa, std::max(fb, fc));
  return static_cast<float>(v < low ? low : (v > high ? high : v));
}

/// Integration::Exact along one ray (segment query or hybrid): one query per cell crossed (the
/// hybrid method walks where it can), from just beyond the last exit; each cell's segment, from
/// where the ray entered it to its exit, is integrated in closed form (PreIntegration.h). No
/// samples, no step.
template <ScalarCentering Centering, TraversalMethod Method, class Query>
SQ_HOT_LOOP inline RayOutcome traceRayExact(const TraversalContext& context, const Query& query,
  const Ray& ray, double maxDistance, CellSampler<Centering>& sampler)
{
  RayOutcome outcome;
  const MeshGeometry& geometry = *context.geometry;
  double tEnter, tExit;
  if (!clipRayToMesh(context, ray, maxDistance, tEnter, tExit))
  {
    return outcome;
  }
  outcome.reachedMesh = true;
  const glm::vec3 direction(ray.direction);
  // Each query starts this far beyond the last exit face, inside the next cell: a query from
  // on the face could report that face again. A cell thinner than this along the ray is passed;
  // the stretch is integrated with the next cell.
  const double nudge = 2.0 * context.faceTolerance;
  const float tolerance = static_cast<float>(context.transfer->scalarTolerance());
  SegmentState segment;
  double t = firstExactDistance(context, tEnter);
  double from = t; // how far along the ray the integral has come
  // Point data: the value where the last segment ended, at `from`. A walk crosses a face the
  // two cells share (FaceSet matches faces by their vertices), on which both interpolate the
  // same vertex values: the next segment starts from it instead of evaluating the new cell
  // there again (a Newton solve in a hexahedron). NaN: none (after a query, which may have
  // crossed a crack, or a skipped stretch).
  float carried = std::numeric_limits<float>::quiet_NaN();
  glm::vec4 color(0.0f);
  while (t <= tExit)
  {
    const glm::dvec3 p = ray.origin + t * ray.direction;
    const bool walked = Method == TraversalMethod::Hybrid &&
      walkToSample<Centering>(context, ray, t, segment, sampler, outcome);
    const SegmentFound found = walked
      ? SegmentFound::InCell
      : locateSegment<Centering>(context, query, ray, t, p, direction, segment, sampler, outcome);
    if (found == SegmentFound::NothingAhead)
    {
      break;
    }
    if (found == SegmentFound::Outside)
    {
      // The integral resumes at the re-entry; the next query at least a nudge ahead, so that a
      // ray running along boundary faces, each re-entry found within a tolerance of the last,
      // cannot creep a tolerance per query.
      from = segment.cellAfterEntry;
      t = std::max(from, t + nudge);
      carried = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const double to = std::min(segment.end, tExit);
    if (!walked)
    {
      carried = std::numeric_limits<float>::quiet_NaN();
    }
    if (to > from)
    {
      ++outcome.samples;
      const float v0 = Centering == ScalarCentering::Point && std::isfinite(carried)
        ? carried
        : sampler.value(ray.origin + from * ray.direction);
      float v1 = Centering == ScalarCentering::Point && walked && to == segment.end
        ? exitFaceValue(context, ray, segment)
        : std::numeric_limits<float>::quiet_NaN();
      if (!std::isfinite(v1))
      {
        v1 = sampler.value(ray.origin + to * ray.direction);
      }
      carried = v1;
      int pieces = 1;
      float vMid = 0.0f;
      if constexpr (Centering == ScalarCentering::Point)
      {
        if (geometry.mesh.cellShapes[segment.cell] != CellShape::Tetrahedron)
        {
          vMid = sampler.value(ray.origin + 0.5 * (from + to) * ray.direction);
          pieces = shared::curvedSegmentPieces(v0, vMid, v1, tolerance);
        }
      }
      if (std::isfinite(v0) && std::isfinite(v1)) // NaN scalars are transparent
      {
        const float length = static_cast<float>(to - from);
        if (pieces == 1)
        {
          context.transfer->integrate(v0, v1, length, color);
        }
        else
        {
          float va = v0;
          for (int i = 1; i <= pieces; ++i)
          {
            const float vb = i == pieces
              ? v1
              : sampler.value(ray.origin + (from + (to - from) * i / pieces) * ray.direction);
            context.transfer->integrate(va, vb, length / pieces, color);
            va = vb;
          }
        }
      }
    }
    from = std::max(from, to);
    if (to >= tExit || color.a >= context.earlyTerminationOpacity)
    {
      break;
    }
    t = std::max(t, segment.end) + nudge;
  }
  outcome.color = color;
  return outcome;
}

} // namespace sq
