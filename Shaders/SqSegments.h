// Segment query's state along one ray and what moves it: one query from a sample
// (locateSegment), the hybrid method's walk from cell to cell (walkToSample, enterAfterQuery),
// the value where a walk leaves a tetrahedron (exitFaceValue), and the tie rule's answer
// (tieRuleAnswer, the last step of each core's query). Written once for both cores (SqLanguage.h)
// against SqCellExits.h's accessors, the scene's query closestFace(origin, direction) and its
// sampler: samplerPrepare(cell) names the cell the next samplerValue(p) calls are in (its setup
// waits for the first of them).
#ifndef SQ_SEGMENTS_H
#define SQ_SEGMENTS_H

#include "SqCellSearch.h"
#include "SqInterpolation.h"
#include "SqRayBox.h"

// What locateSegment found.
#define SQ_FOUND_IN_CELL 0       // SegmentState::cell holds the sample; its segment ends at `end`
#define SQ_FOUND_OUTSIDE 1       // the sample is outside the mesh; the ray re-enters at cellAfterEntry
#define SQ_FOUND_NOTHING_AHEAD 2 // nothing of the mesh lies ahead
// A walk crosses at most this many cells between two samples: past them (adaptive sampling's
// long strides) a query is cheaper than the walk's plane tests.
#define SQ_MAX_WALK 64
// A sampled walk guesses its way past at most this many exits that are not clear between two
// samples (walkToSample): the cells around a vertex a ray passes by.
#define SQ_MAX_GUESSES 8

SQ_TRAVERSAL_BEGIN

// Segment query's state along one ray.
struct SegmentState
{
  int cell SQ_INIT(-1);               // the cell holding the current sample; -1 outside the mesh
  Real end SQ_INIT(-SQ_REAL_MAX);     // where the ray leaves `cell`
  // The cell behind the face the last query or walk named (-1: outside the mesh), and the
  // distance at which the ray enters it: the end of `cell`'s segment, or the re-entry into the
  // mesh when the sample was outside.
  int cellAfter SQ_INIT(-1);
  Real cellAfterEntry SQ_INIT(0.0);
  // Hybrid: `cell` is walkable and its exit (end, cellAfter) comes from its own faces and is
  // clear (CellExit::clear), so a walk may follow it; false after a query, and where the walk
  // guessed its way into `cell` and its own exit is not clear (walkToSample).
  bool exitClear SQ_INIT(false);
  uint endFace SQ_INIT(SQ_NO_FACE);   // the face at `end` where a walk found it (the next cell's way in)
  // Where the last query was made from (a sample in `cell`): where a star-shaped cell's own faces
  // are asked for its exit when a walk starts after that query.
  Real queriedFrom SQ_INIT(0.0);
};

SQ_FUNCTION SegmentState noSegment()
{
  SegmentState state;
  state.cell = -1;
  state.end = -SQ_REAL_MAX;
  state.cellAfter = -1;
  state.cellAfterEntry = 0.0;
  state.exitClear = false;
  state.endFace = SQ_NO_FACE;
  state.queriedFrom = 0.0;
  return state;
}

// Whether a query's plain closest hit is checked again with the tie rule (ARCHITECTURE.md,
// "Ties"): it is an entry face (an answer "outside the mesh", or a crack), and the query starts
// in the box of the rendered cells (from outside it no cell holds the origin: the entry face is
// the answer, and an exit face at the same distance belongs to a cell the ray only touches). In
// float on both cores, as the GPU decides it.
SQ_SCENE_FUNCTION bool needsTieRule(SQ_SCENE_PARAM QueryHit plain, vec3 origin, vec3 direction)
{
  return plain.hit && crossing(SQ_SCENE plain.triangle, direction).x < 0 &&
    !outsideBox(origin, vec3(boundsLower(SQ_SCENE_ONLY)), vec3(boundsUpper(SQ_SCENE_ONLY)));
}

// Where the tie rule's second query looks for the nearest exit face: from the tolerance before
// the plain hit to the tolerance beyond it. Beyond, an exit face loses to the entry face anyway;
// before, there is none (the plain hit is the closest face of any side: the query starts there,
// not at its origin, and its traversal skips the boxes along the way, which the first query
// already proved empty).
SQ_FUNCTION vec2 tieRuleRange(QueryHit plain, float tolerance)
{
  return vec2(max(plain.distance - tolerance, 0.0f), plain.distance + tolerance);
}

// The tie rule's answer (ARCHITECTURE.md, "Ties"): a query's plain closest hit was an entry face,
// and a second query that passes entry faces over found `exit`, the nearest exit face; the entry
// face wins only where it is closer by more than the tolerance.
SQ_FUNCTION QueryHit tieRuleAnswer(QueryHit plain, QueryHit exit, float tolerance)
{
  return exit.hit && !(plain.distance < exit.distance - tolerance) ? exit : plain;
}

// One segment query from the sample at distance t (point p) along the ray's own direction (in
// float: `queryDirection`): the cell holding the sample and where the ray leaves it, checked and
// recovered as described inline. SQ_FOUND_*. Shared by sampled and exact integration.
SQ_SCENE_HOT int locateSegment(SQ_SCENE_PARAM Real t, SqVec3 p, SqVec3 origin, SqVec3 direction, vec3 queryDirection,
  Real faceTolerance, SQ_INOUT(SegmentState) state, SQ_INOUT(RayOutcome) outcome)
{
  const QueryHit hit = closestFace(SQ_SCENE p, queryDirection);
  ++outcome.queries;
  ivec2 crossed = ivec2(-1, -1);
  Real hitDistance = 0.0;
  if (hit.hit)
  {
    crossed = crossing(SQ_SCENE hit.triangle, queryDirection);
    hitDistance = t + Real(hit.distance);
  }
  const bool onHitFace = hit.hit && Real(hit.distance) <= faceTolerance;
  if (onHitFace && liesInPlane(triangleNormal(SQ_SCENE hit.triangle), direction))
  {
    // The query ray lies in the plane of the face it hit (a view along a mesh's grid planes): it
    // runs along that face between its two cells, the hit could be anywhere on it and ends
    // nothing. Either cell holds the sample: the one on the face's inner side, whose exit its
    // other planes give (exitCell passes over the plane the ray lies in). Taking the hit as the
    // exit instead made a zero-length segment per query, and exact integration, whose next query
    // starts two tolerances on, crept along the face.
    const int side = faceCells(SQ_SCENE triangleFace(SQ_SCENE hit.triangle)).x;
    const CellExit exit = exitCell(SQ_SCENE side, origin, direction, t, 0.0);
    crossed = ivec2(side, exit.cellAfter);
    hitDistance = exit.distance;
  }
  if (crossed.x < 0 && crossed.y >= 0 && onHitFace)
  {
    // The sample lies on a face where the ray enters the mesh: it belongs to the cell behind the
    // face, whose exit the cell's own faces give.
    const CellExit exit = exitCell(SQ_SCENE crossed.y, origin, direction, t, 0.0);
    crossed = ivec2(crossed.y, exit.cellAfter);
    hitDistance = exit.distance;
  }
  // The cell named must hold the sample. Checked only where the answer does not chain with the
  // last exit face (a first query, a re-entry, cells crossed between two samples): a chained
  // answer was checked by the face it shares with the last cell.
  if (crossed.x >= 0 && crossed.x != state.cellAfter && !claimHolds(SQ_SCENE crossed.x, p, faceTolerance))
  {
    // It does not (recoverCell); else the walk below from the previous segment's exit.
    const int found = recoverCell(SQ_SCENE p, queryDirection, crossed.x, faceTolerance, outcome);
    crossed = ivec2(-1, -1);
    if (found >= 0)
    {
      const CellExit exit = exitCell(SQ_SCENE found, origin, direction, t, 0.0);
      crossed = ivec2(found, exit.cellAfter);
      hitDistance = exit.distance;
    }
  }
  if (crossed.x < 0 && state.cellAfter >= 0)
  {
    // The query says "outside", but the last face crossed led into a cell. Either the ray left
    // the mesh between samples (the walk reaches the boundary), or the query slipped through a
    // crack between triangles: a lost ray, recovered by the walk.
    CellExit exit;
    const int walked = walkToDistance(SQ_SCENE state.cellAfter, state.cellAfterEntry, origin, direction, t,
      faceTolerance, exit);
    if (walked >= 0)
    {
      // A query that hit a face at or before the walked cell's exit reported the nearest face
      // correctly: that face belongs to an unconnected cell touching or overlapping this one (a
      // non-conforming interface). Only a query that found nothing at all from inside a cell
      // missed a face: a lost ray, unless the sample lies on the cell's exit face (float rounding
      // put that hit behind it).
      const bool onExitFace = exit.distance - t <= faceTolerance;
      if (!hit.hit && !onExitFace)
      {
        outcome.lost = true;
#if defined(SQ_LOST_RAY_REPORT) && !defined(__cplusplus)
        recordLostRay(t, p, direction, walked, exit.distance, state.cellAfterEntry);
#endif
      }
      crossed = ivec2(walked, exit.cellAfter);
      hitDistance = exit.distance;
    }
  }
  if (crossed.x < 0)
  {
    state.cell = -1;
    if (!hit.hit)
      return SQ_FOUND_NOTHING_AHEAD;
    state.cellAfter = crossed.y;
    state.cellAfterEntry = hitDistance;
    return SQ_FOUND_OUTSIDE;
  }
  if (crossed.x != state.cell)
  {
    ++outcome.cellsCrossed;
    samplerPrepare(SQ_SCENE crossed.x);
  }
  state.cell = crossed.x;
  state.end = hitDistance;
  state.cellAfter = crossed.y;
  state.cellAfterEntry = hitDistance;
  state.exitClear = false;
  state.endFace = SQ_NO_FACE;
  state.queriedFrom = t;
  return SQ_FOUND_IN_CELL;
}

// The walk entered `cell`, which it leaves by `exit` (from the cell's own faces; clear unless the
// walk guessed, walkToSample).
SQ_FUNCTION void walkInto(SQ_INOUT(SegmentState) state, int cell, CellExit exit)
{
  state.cell = cell;
  state.end = exit.distance;
  state.cellAfter = exit.cellAfter;
  state.cellAfterEntry = exit.distance;
  state.exitClear = exit.clear;
  state.endFace = exit.face;
}

// Hybrid, after a query found the sample outside the mesh and the face where the ray enters it
// again (state.cellAfter, at state.cellAfterEntry): the cell behind that face becomes the current
// cell, with its exit from its own faces, where the sample at t is not before that face (by more
// than the face tolerance: one so close lies on it, as a query from it says too), the cell is
// convex, its exit is clear and the middle of the stretch from the entry to the exit lies in it
// (the entry the query reported is then where the ray enters the cell: a ray through an edge of
// the boundary may hit the triangle of a cell it does not pass through). False, with the state
// unchanged, otherwise: a query then locates the sample as before.
SQ_SCENE_FUNCTION bool enterAfterQuery(SQ_SCENE_PARAM Real t, SqVec3 origin, SqVec3 direction, Real faceTolerance,
  SQ_INOUT(SegmentState) state, SQ_INOUT(RayOutcome) outcome)
{
  const int cell = state.cellAfter;
  const Real entry = state.cellAfterEntry;
  if (cell < 0 || !cellConvex(SQ_SCENE cell) || t < entry - faceTolerance)
    return false;
  const CellExit exit = exitWalkableCell(SQ_SCENE cell, origin, direction, entry, faceTolerance, SQ_NO_FACE);
  if (!exit.clear || !cellContains(SQ_SCENE cell, origin + Real(0.5) * (entry + exit.distance) * direction, 0.0))
    return false;
  ++outcome.walkedCells;
  walkInto(state, cell, exit);
  return true;
}

// Hybrid: from the current cell's exit, the cells behind the exit faces in turn, each exit from
// the cell's own faces (exitWalkableCell), until the cell holding the sample at distance t (true:
// the state as locateSegment leaves it). False, with the state describing the last face crossed
// (what a segment query from the sample then checks its answer against), where the walk cannot
// be trusted: a cell that is not walkable, an exit that is not clear, the mesh's boundary (a
// non-convex mesh may be re-entered, a crack may hide an unconnected neighbour), a cell reached
// after a query whose faces do not confirm the query's exit, more than SQ_MAX_WALK cells.
//
// With `guess` (sampled frames) the walk goes on past a convex cell's exit that is not clear, at
// most SQ_MAX_GUESSES times, through the nearest face: where the ray passes within the tolerance
// of an edge or vertex, or only touches a cell, each face there leads to a cell at the same
// place along the ray. Where it guessed, the cell it ends in must hold the sample (cellContains:
// any cell holding it gives the sample its value); if not, the state is still the one at the
// first unclear exit, and the query runs as without the guess. Exact integration, which
// integrates every cell's stretch, does not guess: a wrong way round an edge could skip a cell.
// On generated meshes of 35M tetrahedra these exits were a sixth of all queries (2.48 -> 2.08 a
// ray), and where a GPU walks apart from its queries (the split walk) each such ray waited for
// a query pass. No copy of the state to put back: with one, NVIDIA's ray-tracing stage ran the
// optimized kernel wrong (ARCHITECTURE.md).
SQ_SCENE_HOT bool walkToSample(SQ_SCENE_PARAM Real t, SqVec3 origin, SqVec3 direction, Real faceTolerance, bool guess,
  SQ_INOUT(SegmentState) state, SQ_INOUT(RayOutcome) outcome)
{
  if (state.cell < 0)
  {
    if (!enterAfterQuery(SQ_SCENE t, origin, direction, faceTolerance, state, outcome))
      return false;
    if (state.end > t)
    {
      ++outcome.cellsCrossed;
      samplerPrepare(SQ_SCENE state.cell);
      return true;
    }
  }
  if (state.cellAfter < 0 || !cellWalkable(SQ_SCENE state.cell))
    return false;
  if (!state.exitClear)
  {
    // The exit came from a query (or was a guess's): the cell's own faces must name the same
    // face, clearly (a convex cell's planes from anywhere on the ray's line, a star-shaped
    // cell's triangles from the sample the query was made from).
    const Real from = cellConvex(SQ_SCENE state.cell) ? -SQ_REAL_MAX : state.queriedFrom;
    const CellExit exit = exitWalkableCell(SQ_SCENE state.cell, origin, direction, from, faceTolerance, SQ_NO_FACE);
    state.endFace = exit.face;
    if (!exit.clear || exit.cellAfter != state.cellAfter || abs(exit.distance - state.end) > faceTolerance)
      return false;
  }
  // The walk's way on; `state` follows it while every exit was clear, and where it guessed only
  // once the cell reached holds the sample.
  int next = state.cellAfter;
  Real entry = state.end;
  uint entryFace = state.endFace;
  int guesses = 0;
  for (int i = 0; i < SQ_MAX_WALK; ++i)
  {
    if (next < 0 || !cellWalkable(SQ_SCENE next))
      return false;
    const CellExit exit = exitWalkableCell(SQ_SCENE next, origin, direction, entry, faceTolerance, entryFace);
    if (!exit.clear)
    {
      if (!guess || guesses == SQ_MAX_GUESSES || exit.face == SQ_NO_FACE || !cellConvex(SQ_SCENE next))
        return false;
      ++guesses;
    }
    ++outcome.walkedCells;
    if (exit.distance > t && guesses > 0 && !cellContains(SQ_SCENE next, origin + t * direction, faceTolerance))
      return false;
    if (guesses == 0 || exit.distance > t)
      walkInto(state, next, exit);
    if (exit.distance > t)
    {
      ++outcome.cellsCrossed;
      samplerPrepare(SQ_SCENE next);
      return true;
    }
    next = exit.cellAfter;
    entry = exit.distance;
    entryFace = exit.face;
  }
  return false;
}

// Hybrid: whether the ray left the mesh for good before the sample at t: a walk took it out
// through a face of the mesh's convex hull (faceOnHull; walkInto set endFace with `end`), and t
// lies beyond that face by more than the face tolerance. The ray is then on the outer side of a
// plane with the whole mesh on its inner side (to the face tolerance, MeshGeometry::onHull) and
// meets nothing of it again: no query need look for a re-entry. Where the exit came from a query
// (endFace SQ_NO_FACE) the query after it runs as before.
SQ_SCENE_FUNCTION bool leftForGood(SQ_SCENE_PARAM Real t, Real faceTolerance, SegmentState state)
{
  return state.cell >= 0 && state.cellAfter < 0 && state.endFace != SQ_NO_FACE && t > state.end + faceTolerance &&
    faceOnHull(SQ_SCENE state.endFace);
}

// Point data, exact integration: the value where a walk leaves the tetrahedron `segment.cell`
// through its exit face, from that face's three vertex values at the ray's crossing
// (triangleValueAlongRay, relative to the crossing, where the weights do not cancel), clamped to
// their range as the sampler clamps; NaN where the exit is not a face a walk found in a
// tetrahedron (the sampler answers there). A tetrahedron's field is linear, so this is its value
// at the exit, without the cell's gradient: along a walk, whose entry value is carried from the
// last cell, a tetrahedron then needs no setup at all (the sampler's setup was a sixth of exact
// frames on tetrahedra on the CPU, `perf`). The entry and exit faces hold all four vertices, so a
// non-finite vertex value still reaches one end.
SQ_SCENE_FUNCTION float exitFaceValue(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, SegmentState segment)
{
  if (!segment.exitClear || segment.endFace == SQ_NO_FACE || cellShape(SQ_SCENE segment.cell) != SQ_SHAPE_TETRAHEDRON)
    return SQ_NAN;
  const uvec3 corner = triangleVertices(SQ_SCENE faceTriangles(SQ_SCENE segment.endFace).x);
  const Real fa = scalarAt(SQ_SCENE corner.x), fb = scalarAt(SQ_SCENE corner.y), fc = scalarAt(SQ_SCENE corner.z);
  const SqVec3 exit = origin + segment.end * direction;
  const Real v = triangleValueAlongRay(meshPoint(SQ_SCENE corner.x) - exit, meshPoint(SQ_SCENE corner.y) - exit,
    meshPoint(SQ_SCENE corner.z) - exit, direction, fa, fb, fc);
  const Real low = min(fa, min(fb, fc)), high = max(fa, max(fb, fc));
  return float(v < low ? low : (v > high ? high : v));
}

SQ_TRAVERSAL_END

#endif // SQ_SEGMENTS_H
