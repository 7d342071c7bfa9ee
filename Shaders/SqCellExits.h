// One cell: where a ray leaves it (its planes, a tetrahedron's own vertices, a star-shaped cell's
// triangles) and whether it holds a point. Written once for both cores (SqLanguage.h), against
// the scene's accessors of the mesh, which each core defines over its own storage
// (Mapper/core/traversal/CpuScene.h over the face set, Shaders/Bindings.glsl over the buffers):
//   meshPoint(id)                 a point, local frame
//   triangleVertices(t)           uvec3, in the triangle's winding
//   triangleNormal(t)             its face's normal by the right-hand rule, out of the inner cell,
//                                 of any length (the CPU's from the points in double, the GPU's
//                                 a stored unit vector, or from the points in float in the
//                                 tetrahedral layout)
//   triangleFace(t)               its face
//   faceCells(f)                  ivec2 (inner cell, outer cell; -1 outside the mesh)
//   faceTriangles(f)              uvec2 (first triangle, one past the last)
//   faceFolded(f)                 both cells on one side (FaceSet::folded)
//   faceOnHull(f)                 a boundary face on the mesh's convex hull (MeshGeometry::onHull)
//   cellFaceEntries(c)            uvec2 (first cell-face entry, one past the last)
//   cellFaceAt(k), cellFaceOutward(k)  entry k's face, and +1 where its normal points out of the cell
//   cellForm(c), cellShape(c)     SQ_CELL_*, SQ_SHAPE_*
//   cellVertex(c, i)              the cell's i-th vertex id
//   scalarAt(i)                   the scalar of point (or cell) i
// Documentation/ARCHITECTURE.md, "The traversal methods and what they guarantee", has the why.
#ifndef SQ_CELL_EXITS_H
#define SQ_CELL_EXITS_H

#include "SqCellShapes.h"
#include "SqTetrahedralLayout.h"
#include "SqTraversalTypes.h"

SQ_TRAVERSAL_BEGIN

// Where a ray that entered a cell at distance `entry` leaves it.
struct CellExit
{
  Real distance SQ_INIT(0.0);
  int cellAfter SQ_INIT(-1);
  // A walk may follow this exit (hybrid traversal): the nearest face is nearer than every other
  // face by more than the tolerance (no tie at an edge or vertex), it lies beyond the entry by
  // more than the tolerance (the ray does not merely touch the cell, and the planes came in
  // float order), and it is not folded.
  bool clear SQ_INIT(false);
  uint face SQ_INIT(SQ_NO_FACE); // the face the ray leaves through; SQ_NO_FACE where none faces along it
  // exitStarShapedCell: the cosine between the ray and the exit triangle's outward normal, the
  // distance from the face per unit of distance along the ray beyond the exit.
  Real normalCosine SQ_INIT(1.0);
};

SQ_FUNCTION CellExit noExit()
{
  CellExit exit;
  exit.distance = SQ_REAL_MAX;
  exit.cellAfter = -1;
  exit.clear = false;
  exit.face = SQ_NO_FACE;
  exit.normalCosine = 1.0;
  return exit;
}

// FaceSet::convex, walkable and walkableTetrahedron of a cell of this form.
SQ_FUNCTION bool formConvex(int form)
{
  return form == SQ_CELL_CONVEX || form >= SQ_CELL_TETRAHEDRON;
}

SQ_FUNCTION bool formWalkable(int form)
{
  return form != SQ_CELL_NOT_WALKABLE;
}

SQ_SCENE_FUNCTION bool cellConvex(SQ_SCENE_PARAM int cell)
{
  return formConvex(cellForm(SQ_SCENE cell));
}

SQ_SCENE_FUNCTION bool cellWalkable(SQ_SCENE_PARAM int cell)
{
  return formWalkable(cellForm(SQ_SCENE cell));
}

// How a ray of direction `d` crossing triangle t relates to the cells on the triangle's two
// sides: (the cell before the face, the cell after it; -1 outside the mesh). The normal points
// out of the face's inner cell, so the ray leaves the inner cell where it runs along the normal.
SQ_SCENE_FUNCTION ivec2 crossing(SQ_SCENE_PARAM uint t, vec3 d)
{
  const ivec2 cells = faceCells(SQ_SCENE triangleFace(SQ_SCENE t));
  return dot(triangleNormal(SQ_SCENE t), SqVec3(d)) > 0.0 ? cells : ivec2(cells.y, cells.x);
}

// The cell on the other side of `face` from `cell`.
SQ_SCENE_FUNCTION int otherCell(SQ_SCENE_PARAM uint face, int cell)
{
  const ivec2 cells = faceCells(SQ_SCENE face);
  return cells.x == cell ? cells.y : cells.x;
}

// Whether a ray of `direction` (unit) lies in the plane of normal `normal` (any length):
// MeshGeometry::InPlaneCosine, SQ_IN_PLANE_COSINE.
SQ_FUNCTION bool liesInPlane(SqVec3 normal, SqVec3 direction)
{
  const Real along = dot(normal, direction);
  return along * along <= SQ_IN_PLANE_COSINE * SQ_IN_PLANE_COSINE * dot(normal, normal);
}

// The nearest plane of the cell's face triangles that faces along the ray; exact for convex
// cells with planar faces. A plane the ray lies in is no exit: where the ray is on it, its
// crossing is anywhere along the ray; where it is not, it lies beyond the mesh (tested only for
// a plane that would be the nearest, a few per cell). `clear` is judged against `tolerance`.
SQ_SCENE_FUNCTION CellExit exitCell(SQ_SCENE_PARAM int cell, SqVec3 origin, SqVec3 direction, Real entry, Real tolerance)
{
  CellExit exit = noExit();
  Real runnerUp = SQ_REAL_MAX; // the nearest exit plane of another face
  const uvec2 entries = cellFaceEntries(SQ_SCENE cell);
  for (uint k = entries.x; k < entries.y; ++k)
  {
    const uint f = cellFaceAt(SQ_SCENE k);
    const Real sign = cellFaceOutward(SQ_SCENE k);
    const uvec2 triangles = faceTriangles(SQ_SCENE f);
    for (uint t = triangles.x; t < triangles.y; ++t)
    {
      // Not normalised: the plane's distance along the ray is a ratio of two of its products.
      const SqVec3 normal = sign * triangleNormal(SQ_SCENE t);
      const Real along = dot(normal, direction);
      if (!(along > 0.0))
        continue;
      const Real distance = dot(normal, meshPoint(SQ_SCENE triangleVertices(SQ_SCENE t).x) - origin) / along;
      if (distance < exit.distance)
      {
        if (liesInPlane(normal, direction))
          continue;
        runnerUp = f == exit.face ? runnerUp : exit.distance;
        exit.distance = distance;
        exit.face = f;
      }
      else if (f != exit.face)
        runnerUp = min(runnerUp, distance);
    }
  }
  if (exit.face != SQ_NO_FACE)
  {
    exit.cellAfter = otherCell(SQ_SCENE exit.face, cell);
    exit.clear = runnerUp - exit.distance > tolerance && exit.distance - entry > tolerance &&
      !faceFolded(SQ_SCENE exit.face);
  }
  exit.distance = max(exit.distance, entry);
  return exit;
}

// exitCell for a convex tetrahedron (SQ_CELL_TETRAHEDRON or _INVERTED, whose cell-face entries
// are in VTK's face order), from its own four vertices instead of its faces' triangles: the same
// planes, each anchored at a vertex of the cell, the cell's form giving their orientation, with
// the same nearest, runner-up and `clear` rules. Four point reads instead of twelve: on the CPU
// two thirds of the hybrid method's time on tetrahedral meshes was exitCell (`perf`,
// bluntfin_tet). `entryFace`, where the walk came in (SQ_NO_FACE: unknown), is passed over: it
// faces against the ray, but for rounding at grazing.
SQ_SCENE_FUNCTION CellExit exitTetrahedron(SQ_SCENE_PARAM int cell, SqVec3 origin, SqVec3 direction, Real entry,
  Real tolerance, uint entryFace)
{
  // Relative to the ray's origin: a plane's distance is then n . q / n . d.
  SqVec3 q[4];
  for (int i = 0; i < 4; ++i)
    q[i] = meshPoint(SQ_SCENE uint(cellVertex(SQ_SCENE cell, i))) - origin;
  const Real orientation = cellForm(SQ_SCENE cell) == SQ_CELL_TETRAHEDRON ? 1.0 : -1.0;
  // Each facing plane's distance is the fraction n . q / n . d with n . d > 0: the two nearest
  // are kept as fractions and compared by cross-multiplying, two divisions instead of four.
  Real nearestNum = 1.0, nearestAlong = 0.0, secondNum = 1.0, secondAlong = 0.0;
  int nearestSide = -1;
  const uint first = cellFaceEntries(SQ_SCENE cell).x;
  for (int k = 0; k < 4; ++k)
  {
    if (cellFaceAt(SQ_SCENE first + uint(k)) == entryFace)
      continue;
    const SqVec3 a = q[tetrahedronCorner(k, 0)];
    const SqVec3 normal = orientation * cross(q[tetrahedronCorner(k, 1)] - a, q[tetrahedronCorner(k, 2)] - a);
    const Real along = dot(normal, direction);
    if (!(along > 0.0))
      continue;
    const Real num = dot(normal, a);
    if (nearestSide < 0 || num * nearestAlong < nearestNum * along)
    {
      secondNum = nearestNum;
      secondAlong = nearestAlong;
      nearestNum = num;
      nearestAlong = along;
      nearestSide = k;
    }
    else if (secondAlong == 0.0 || num * secondAlong < secondNum * along)
    {
      secondNum = num;
      secondAlong = along;
    }
  }
  CellExit exit = noExit();
  if (nearestSide < 0)
  {
    exit.distance = max(exit.distance, entry);
    return exit;
  }
  const Real nearest = nearestNum / nearestAlong;
  const Real runnerUp = secondAlong > 0.0 ? secondNum / secondAlong : SQ_REAL_MAX;
  exit.face = cellFaceAt(SQ_SCENE first + uint(nearestSide));
  exit.distance = max(nearest, entry);
  exit.cellAfter = otherCell(SQ_SCENE exit.face, cell);
  exit.clear = runnerUp - nearest > tolerance && nearest - entry > tolerance && !faceFolded(SQ_SCENE exit.face);
  return exit;
}

// Where a ray inside a star-shaped cell (SQ_CELL_STAR_SHAPED: a hexahedron with a warped face,
// whose two triangles fold inwards) leaves it: the first of its face triangles the ray crosses
// beyond `from`, a distance at which the ray is in the cell (its entry, or a sample in it), by
// the point-in-triangle test. Clear where that crossing is an exit that lies inside its triangle
// by more than `tolerance`, beyond `from` by more, no triangle of another face comes within
// `tolerance` of it (an edge or vertex), no exit lies within `tolerance` of `from` (the ray only
// touches the cell there), and its face is not folded. Crossings into the cell within
// `tolerance` of `from` are the face the ray came in through. No exit: distance SQ_REAL_MAX.
SQ_SCENE_FUNCTION CellExit exitStarShapedCell(SQ_SCENE_PARAM int cell, SqVec3 origin, SqVec3 direction, Real from,
  Real tolerance)
{
  // The planes' crossings first, nearest first (at most a hexahedron's 12 triangles); the
  // point-in-triangle test only for those that can decide (from the way in to just beyond the
  // exit): 2 to 4 of them. The sort moves indices: moving the records stalled on store
  // forwarding on the CPU, a third of this function's time.
  Real distances[12];
  uint crossedTriangles[12];
  uint crossedEntries[12];
  int order[12];
  int count = 0;
  const uvec2 entries = cellFaceEntries(SQ_SCENE cell);
  for (uint k = entries.x; k < entries.y; ++k)
  {
    const Real sign = cellFaceOutward(SQ_SCENE k);
    const uvec2 triangles = faceTriangles(SQ_SCENE cellFaceAt(SQ_SCENE k));
    for (uint t = triangles.x; t < triangles.y && count < 12; ++t)
    {
      const SqVec3 normal = sign * triangleNormal(SQ_SCENE t);
      const Real along = dot(normal, direction);
      const Real distance = dot(normal, meshPoint(SQ_SCENE triangleVertices(SQ_SCENE t).x) - origin) / along;
      if (along != 0.0 && distance > from - tolerance)
      {
        distances[count] = distance;
        crossedTriangles[count] = t;
        crossedEntries[count] = k;
        int i = count++;
        for (; i > 0 && distances[order[i - 1]] > distance; --i)
          order[i] = order[i - 1];
        order[i] = count - 1;
      }
    }
  }
  CellExit exit = noExit();
  bool exitInside = false, clear = true;
  for (int i = 0; i < count && distances[order[i]] <= exit.distance + tolerance; ++i)
  {
    const int c = order[i];
    const uint t = crossedTriangles[c];
    // How far the plane's crossing lies inside each edge of the triangle's own winding, times
    // |edge| |normal| (no square roots): inside the triangle where every margin exceeds the
    // tolerance, touching it where none falls below minus the tolerance.
    const SqVec3 own = triangleNormal(SQ_SCENE t);
    const uvec3 v = triangleVertices(SQ_SCENE t);
    SqVec3 corners[3];
    corners[0] = meshPoint(SQ_SCENE v.x);
    corners[1] = meshPoint(SQ_SCENE v.y);
    corners[2] = meshPoint(SQ_SCENE v.z);
    const SqVec3 p = origin + distances[c] * direction;
    const Real normalSquared = dot(own, own);
    bool touching = true, inside = true;
    for (int e = 0; e < 3 && touching; ++e)
    {
      const SqVec3 edge = corners[(e + 1) % 3] - corners[e];
      const Real margin = dot(cross(edge, p - corners[e]), own);
      const Real slackSquared = tolerance * tolerance * dot(edge, edge) * normalSquared;
      touching = margin > 0.0 || margin * margin < slackSquared;
      inside = inside && margin > 0.0 && margin * margin > slackSquared;
    }
    if (!touching)
      continue;
    const uint f = cellFaceAt(SQ_SCENE crossedEntries[c]);
    const Real cosine = cellFaceOutward(SQ_SCENE crossedEntries[c]) * dot(own, direction); // outward normal . ray, times |own|
    const bool leaving = cosine > 0.0;
    if (distances[c] <= from + tolerance)
      clear = clear && !leaving; // an exit here: the ray only touches the cell; an entry is the way in
    else if (exit.face == SQ_NO_FACE && leaving)
    {
      exit.distance = distances[c];
      exit.normalCosine = cosine / sqrt(normalSquared);
      exit.face = f;
      exitInside = inside;
    }
    else if (f != exit.face)
      clear = false; // another face at the exit (an edge or vertex), or a way in before it
  }
  if (exit.face != SQ_NO_FACE)
  {
    exit.cellAfter = otherCell(SQ_SCENE exit.face, cell);
    exit.clear = clear && exitInside && !faceFolded(SQ_SCENE exit.face);
  }
  return exit;
}

// The exit of a walkable cell entered, or holding a sample, at `from`; `entryFace`: the face the
// walk came in through where known (tetrahedra pass it over), else SQ_NO_FACE.
SQ_SCENE_FUNCTION CellExit exitWalkableCell(SQ_SCENE_PARAM int cell, SqVec3 origin, SqVec3 direction, Real from,
  Real tolerance, uint entryFace)
{
  const int form = cellForm(SQ_SCENE cell);
  // In the GPU's tetrahedral layout every walkable cell is a tetrahedron: the kernel keeps
  // neither the star-shaped cell's arrays nor the planes' loop (registers, local memory).
  if (SQ_K(TetrahedralLayout) != 0)
    return exitTetrahedron(SQ_SCENE cell, origin, direction, from, tolerance, entryFace);
  if (!formConvex(form))
    return exitStarShapedCell(SQ_SCENE cell, origin, direction, from, tolerance);
  if (form >= SQ_CELL_TETRAHEDRON)
    return exitTetrahedron(SQ_SCENE cell, origin, direction, from, tolerance, entryFace);
  return exitCell(SQ_SCENE cell, origin, direction, from, tolerance);
}

// Whether p lies inside the cell or within `tolerance` of it: on the inner side of the plane of
// each of its face triangles (exact for convex cells with planar faces).
SQ_SCENE_FUNCTION bool cellContains(SQ_SCENE_PARAM int cell, SqVec3 p, Real tolerance)
{
  const uvec2 entries = cellFaceEntries(SQ_SCENE cell);
  for (uint k = entries.x; k < entries.y; ++k)
  {
    const Real sign = cellFaceOutward(SQ_SCENE k);
    const uvec2 triangles = faceTriangles(SQ_SCENE cellFaceAt(SQ_SCENE k));
    for (uint t = triangles.x; t < triangles.y; ++t)
    {
      const SqVec3 normal = sign * triangleNormal(SQ_SCENE t);
      if (dot(normal, p - meshPoint(SQ_SCENE triangleVertices(SQ_SCENE t).x)) > tolerance * length(normal))
        return false;
    }
  }
  return true;
}

// Whether p lies in the star-shaped cell or within `tolerance` of it: the ray from the cell's
// vertex centroid (from which the cell is star-shaped) through p leaves the cell
// (exitStarShapedCell) no nearer than p, or p lies beyond that triangle by no more than the
// tolerance from its plane (along the ray that is tolerance / cosine: a point just outside a face
// seen obliquely from the centroid is as near the cell as one seen head-on; measured along the
// ray alone, exact integration, whose queries start a tolerance before a face, crept along such
// a face a tolerance per query). 1 yes, 0 no, -1 no answer: that ray finds no exit (rounding at
// an edge), and the caller falls back to a looser test.
SQ_SCENE_FUNCTION int starShapedCellHolds(SQ_SCENE_PARAM int cell, SqVec3 p, Real tolerance)
{
  const int n = vertexCount(cellShape(SQ_SCENE cell));
  SqVec3 center = SqVec3(0.0); // the vertices' centroid, summed term by term as FaceSet's
  for (int i = 0; i < n; ++i)
    center += meshPoint(SQ_SCENE uint(cellVertex(SQ_SCENE cell, i))) / Real(n);
  const Real distance = length(p - center);
  if (distance <= tolerance)
    return 1;
  const CellExit exit = exitStarShapedCell(SQ_SCENE cell, center, (p - center) / distance, 0.0, tolerance);
  if (exit.face == SQ_NO_FACE)
    return -1;
  return (distance - exit.distance) * exit.normalCosine <= tolerance ? 1 : 0;
}

// Whether a query's claim that the cell holds p stands: by the planes of its face triangles
// where the cell is convex (cellContains), along the ray from its centroid where it is
// star-shaped (starShapedCellHolds); otherwise (folded: neither bounds it) by the bounding box of
// its vertices widened by `tolerance`, which holds the cell (a trilinear cell and its
// triangulated faces lie in its vertices' convex hull). The box rejects the claims that matter:
// a query ray from outside the mesh through an edge where a boundary face meets a face between
// two cells finds both at one distance, and the tie rule, made for samples inside a cell, gives
// the ray to the cell the ray only touches there, however far away the sample is (a ray grazing a
// warped hexahedron of a mixed mesh took 34 samples outside the mesh as that cell's,
// extrapolated). A claim inside the box of a folded cell stands unchecked.
SQ_SCENE_FUNCTION bool claimHolds(SQ_SCENE_PARAM int cell, SqVec3 p, Real tolerance)
{
  const int form = cellForm(SQ_SCENE cell);
  if (formConvex(form))
    return cellContains(SQ_SCENE cell, p, tolerance);
  if (SQ_K(TetrahedralLayout) == 0 && form == SQ_CELL_STAR_SHAPED) // no such cell in the tetrahedral layout
  {
    const int holds = starShapedCellHolds(SQ_SCENE cell, p, tolerance);
    if (holds >= 0)
      return holds == 1;
  }
  SqVec3 lower = meshPoint(SQ_SCENE uint(cellVertex(SQ_SCENE cell, 0)));
  SqVec3 upper = lower;
  for (int i = 1; i < vertexCount(cellShape(SQ_SCENE cell)); ++i)
  {
    const SqVec3 v = meshPoint(SQ_SCENE uint(cellVertex(SQ_SCENE cell, i)));
    lower = min(lower, v);
    upper = max(upper, v);
  }
  return all(greaterThanEqual(p, lower - tolerance)) && all(lessThanEqual(p, upper + tolerance));
}

SQ_TRAVERSAL_END

#endif // SQ_CELL_EXITS_H
