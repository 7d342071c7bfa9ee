// The cell holding a point when a query named one that does not hold it, or said "outside" while
// the ray was inside: walking along the ray from the last cell crossed, stepping back across the
// face where the query ray entered the named cell, searching the cells around it, asking again
// along a turned direction. The rare paths of the traversal, kept out of the loops (SQ_SCENE_COLD).
// Written once for both cores (SqLanguage.h); the scene's accessors are SqCellExits.h's, and its
// query closestFace(origin, direction): the closest face hit with the tie rule (SqSegments.h).
#ifndef SQ_CELL_SEARCH_H
#define SQ_CELL_SEARCH_H

#include "SqCellExits.h"

SQ_TRAVERSAL_BEGIN

// Walks from `cell`, entered at `entry`, cell by cell along the ray until the cell holding
// distance `target` (returned, with its exit in `exit`) or the mesh's boundary (-1). Used only to
// check a query that claimed the ray is outside the mesh: a check, not a traversal, so at most
// 4096 cells, and a pathological mesh cannot stall a ray.
// Through cells that are not convex exitCell's planes can lead round in a circle with the ray
// going no further: the two triangles of a warped face each facing along the ray from one side,
// four cells around an edge. A step depends on its cell and entry alone, so once a pair comes
// back it comes back for ever, and the walk would end at -1 after its 4096 steps: it ends there
// at once, found by Brent's cycle detection (the pair after step i saved where i + 1 is a power
// of two, compared with every pair after it; R. P. Brent, BIT 20, 1980): two values of state,
// the loop's index the only counter. On can.vtu these circles were two thirds of a hybrid frame.
SQ_SCENE_COLD int walkToDistance(SQ_SCENE_PARAM int cell, Real entry, SqVec3 origin, SqVec3 direction, Real target,
  Real tolerance, SQ_OUT(CellExit) exit)
{
  exit = noExit();
  int savedCell = cell;
  Real savedEntry = entry;
  for (int i = 0; i < 4096 && cell >= 0; ++i)
  {
    exit = exitCell(SQ_SCENE cell, origin, direction, entry, 0.0);
    if (target < exit.distance)
    {
      // The faces' labels led here; the cell's own planes must agree. They do not where an
      // inverted neighbour folds over this cell: then the query's answer stands.
      return cellContains(SQ_SCENE cell, origin + target * direction, tolerance) ? cell : -1;
    }
    entry = exit.distance;
    cell = exit.cellAfter;
    if (cell == savedCell && entry == savedEntry)
      return -1;
    if ((i & (i + 1)) == 0)
    {
      savedCell = cell;
      savedEntry = entry;
    }
  }
  return -1;
}

// From a convex cell that lies ahead of p along `direction`, back across the face where the line
// p + s direction enters it, at most four times, to the cell holding p (-1 if none).
SQ_SCENE_COLD int stepBackToPoint(SQ_SCENE_PARAM int cell, SqVec3 p, SqVec3 direction, Real tolerance)
{
  for (int i = 0; i < 4 && cell >= 0 && cellConvex(SQ_SCENE cell); ++i)
  {
    if (cellContains(SQ_SCENE cell, p, tolerance))
      return cell;
    // Where the line enters the cell is where the reversed line leaves it.
    cell = exitCell(SQ_SCENE cell, p, -direction, -SQ_REAL_MAX, 0.0).cellAfter;
  }
  return -1;
}

// The cells around `start` (across faces, breadth first, at most 32): the first convex one that
// holds p, or -1. For where an inverted cell folds over its neighbours and the faces' labels no
// longer say which side is which.
SQ_SCENE_COLD int searchAround(SQ_SCENE_PARAM int start, SqVec3 p, Real tolerance)
{
  int queue[32];
  int size = 1;
  queue[0] = start;
  for (int head = 0; head < size; ++head)
  {
    const int cell = queue[head];
    if (cellConvex(SQ_SCENE cell) && cellContains(SQ_SCENE cell, p, tolerance))
      return cell;
    const uvec2 entries = cellFaceEntries(SQ_SCENE cell);
    for (uint k = entries.x; k < entries.y && size < 32; ++k)
    {
      const int next = otherCell(SQ_SCENE cellFaceAt(SQ_SCENE k), cell);
      bool seen = next < 0;
      for (int i = 0; i < size && !seen; ++i)
        seen = queue[i] == next;
      if (!seen)
        queue[size++] = next;
    }
  }
  return -1;
}

// The cell holding p when the closest face a query reported bounds a `claimed` cell that does not
// hold p (claimHolds). Three ways this happens: the query ray passed exactly through an edge or
// vertex where faces of several cells are equally close and the face reported bounds a cell the
// ray only touches there; two faces closer together than float resolves (a sliver's) came out in
// the wrong order; an inverted cell folds over its neighbours. The claimed cell lies just ahead
// along the query ray: step back from it; failing that, search the cells around it; failing
// that, ask again along a direction turned by 1e-3 radians, which misses the junction (one more
// query, counted). -1 when none tells.
SQ_SCENE_COLD int recoverCell(SQ_SCENE_PARAM SqVec3 p, vec3 direction, int claimed, Real tolerance,
  SQ_INOUT(RayOutcome) outcome)
{
  int cell = stepBackToPoint(SQ_SCENE claimed, p, SqVec3(direction), tolerance);
  if (cell < 0)
    cell = searchAround(SQ_SCENE claimed, p, tolerance);
  if (cell >= 0)
    return cell;
  // Turned about an axis of no grid's, the one of two further from the ray: a ray in a grid
  // plane (a view down a grid's axes) turned about a grid axis stays in that plane and grazes
  // the same edges (cracks_down_a_grid_axis, HARD_CASES.md).
  const vec3 first = pointQueryDirection(), second = normalize(vec3(3.0f, -2.0f, 1.0f));
  const vec3 axis = abs(dot(direction, first)) < abs(dot(direction, second)) ? first : second;
  const vec3 turned = normalize(direction + 1e-3f * normalize(cross(direction, axis)));
  const QueryHit hit = closestFace(SQ_SCENE p, turned);
  ++outcome.queries;
  if (!hit.hit)
    return -1;
  const ivec2 crossed = crossing(SQ_SCENE hit.triangle, turned);
  cell = crossed.x >= 0 || Real(hit.distance) > tolerance ? crossed.x : crossed.y;
  return stepBackToPoint(SQ_SCENE cell, p, SqVec3(turned), tolerance);
}

SQ_TRAVERSAL_END

#endif // SQ_CELL_SEARCH_H
