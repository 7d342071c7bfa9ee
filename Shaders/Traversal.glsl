// One primary ray through the mesh with point query or segment query: the GLSL twin of
// Mapper/core/RayTraversal.h (same sample positions, same tie and re-entry rules, same
// statistics), written against `QueryHit closestFace(vec3 origin, vec3 direction)`, which the
// including shader defines with a ray query or a ray-tracing pipeline.

struct QueryHit
{
  bool hit;
  float distance;
  uint triangle;
};

QueryHit closestFace(vec3 origin, vec3 direction);

// Queries of this ray asked again with the tie rule (closestFace counts them), and cells the
// hybrid method walked into.
uint tieRuleQueries = 0u;
uint walkedCells = 0u;

#ifdef SQ_LOST_RAY_REPORT
// The diagnostic build (CMake SQ_LOST_RAY_REPORT): a pixel whose ray is lost hands back, instead
// of its colour and counters, what its first lost query saw (VulkanFrame.cxx prints it).
// closestFace sets lostQueryBits: 1 the opaque query hit a face, 2 the tie-rule query was asked,
// 4 it found an exit face; lostQueryDistance: the opaque query's distance.
uint lostQueryBits = 0u;
float lostQueryDistance = -1.0;
bool lostRecorded = false;
vec4 lostColor = vec4(0.0);
uvec3 lostCounts = uvec3(0u);
// The nearest face beyond tMin, whatever its side (each variant's opaque query).
QueryHit nearestFace(vec3 origin, vec3 direction, float tMin);

// The lost query at distance t, point p, traced again: bit 0 the same query, 1 from 1e3 face
// tolerances back (its distance in y), 2 from as far ahead, 3 with tMin at that offset, 4 the
// reversed ray. walkedExit, entry: where the walk that recovered it found the cell's exit and
// its entry.
void recordLostRay(float t, vec3 p, vec3 direction, int walked, float walkedExit, float entry)
{
  if (lostRecorded)
    return;
  lostRecorded = true;
  const uint queryBits = lostQueryBits;
  const float queryDistance = lostQueryDistance;
  const float offset = 1e3 * frame.faceTolerance;
  const QueryHit back = nearestFace(p - offset * direction, direction, 0.0);
  uint probes = nearestFace(p, direction, 0.0).hit ? 1u : 0u;
  probes |= back.hit ? 2u : 0u;
  probes |= nearestFace(p + offset * direction, direction, 0.0).hit ? 4u : 0u;
  probes |= nearestFace(p, direction, offset).hit ? 8u : 0u;
  probes |= nearestFace(p, -direction, 0.0).hit ? 16u : 0u;
  lostColor = vec4(t, walkedExit - t, entry - t, queryDistance);
  lostCounts = uvec3(uint(walked), queryBits | (probes << 8), floatBitsToUint(back.hit ? back.distance : -1.0));
}
#endif

// ---- the math shared with C++: cells, interpolation, compositing, pre-integration ----

#include "SqCellShapes.h"
#include "SqInterpolation.h"
#include "SqCompositing.h"
#include "SqPreIntegration.h"


// ---- the sampler of one cell (CellSampler.h) ----

int sampleShape;
vec3 sampleVertices[8];
float sampleValues[8];
float sampleLow, sampleHigh, sampleConstant;
bool sampleFinite;
vec3 sampleGradient;
vec3 samplePcoords;
bool sampleAffine; // a parallelepiped or straight prism: samplePcoords from sampleInverseRows, no Newton
vec3 sampleInverseRows[3];
// The cell whose setup waits for the first sampleValue (CellSampler::prepare): exact
// integration along a walk takes a tetrahedron's values from its faces (exitFaceValue) and
// never asks most cells for one. -1: the sampler is set up.
int samplePendingCell = -1;

void prepareCell(int cell)
{
  samplePendingCell = cell;
}

// CellSampler::setUp: the cell's vertices and values, and its gradient or its affine inverse.
void setUpSampler(int cell)
{
  if (CellData != 0)
  {
    sampleConstant = scalarAt(cell);
    return;
  }
  const uvec4 c = cellRecord(cell);
  sampleShape = (Shapes == 1) ? SQ_SHAPE_TETRAHEDRON : int(c.y & 0xFFu);
  const int n = vertexCount(sampleShape);
  sampleLow = 1e38;
  sampleHigh = -1e38;
  sampleFinite = true;
  for (int i = 0; i < n; ++i)
  {
    const int id = connectivityAt(c.x + i);
    sampleVertices[i] = meshPoint(id);
    sampleValues[i] = scalarAt(id);
    sampleLow = min(sampleLow, sampleValues[i]);
    sampleHigh = max(sampleHigh, sampleValues[i]);
    sampleFinite = sampleFinite && !isnan(sampleValues[i]) && !isinf(sampleValues[i]);
  }
  if (sampleShape == SQ_SHAPE_TETRAHEDRON)
    sampleGradient = tetrahedronGradient(sampleVertices, sampleValues);
  else
  {
    samplePcoords = parametricCenter(sampleShape);
    // Float: a box's corners rounded to float twist it by a few 1e-7 of the coordinates, which
    // lie up to the mesh's size from its origin; 1e-5 of the cell, Newton's own float tolerance.
    sampleAffine = affineCellInverse(sampleShape, sampleVertices, 1e-5, sampleInverseRows);
  }
}

// The setup prepareCell deferred, on the first value or gradient asked in the cell.
void setUpPendingCell()
{
  if (samplePendingCell >= 0)
  {
    setUpSampler(samplePendingCell);
    samplePendingCell = -1;
  }
}

float sampleValue(vec3 p)
{
  setUpPendingCell();
  if (CellData != 0)
    return sampleConstant;
  if (!sampleFinite)
    return uintBitsToFloat(0x7fc00000u); // NaN: a non-finite vertex value, skipped
  if (sampleShape == SQ_SHAPE_TETRAHEDRON)
    return clamp(sampleValues[0] + dot(sampleGradient, p - sampleVertices[0]), sampleLow, sampleHigh);
  if (sampleAffine)
  {
    samplePcoords = affineParametricPoint(sampleShape, sampleInverseRows, sampleVertices[0], p);
  }
  else
  {
    // Newton's iteration (SqInterpolation.h), warm-started from the previous sample. Float
    // precision: updates under 1e-5 parametric units (the float counterpart of the CPU's 1e-10
    // in double), singular below 1e-7 of the columns' lengths, at most 12 iterations.
    int iterations;
    bool converged;
    samplePcoords = invertCellMap(sampleShape, sampleVertices, p, samplePcoords, 1e-5, 1e-7, 12, iterations, converged);
  }
  return clamp(interpolate(sampleShape, sampleValues, samplePcoords), sampleLow, sampleHigh);
}

// The interpolant's gradient at the last sampleValue point (CellSampler::gradient): constant in
// a tetrahedron, J^-T times the parametric gradient elsewhere.
vec3 sampleGradientAt()
{
  if (CellData != 0)
    return vec3(0.0);
  // Asked before any value in the cell (CellSampler::gradient): set it up, never answer with the
  // previous cell's.
  setUpPendingCell();
  if (sampleShape == SQ_SHAPE_TETRAHEDRON)
    return sampleGradient;
  return interpolantGradient(sampleShape, sampleVertices, sampleValues, samplePcoords);
}

// Shading::apply// Shading::apply of RenderTypes.h, in float.
vec3 shadeSample(vec3 c, vec3 gradient, vec3 viewDirection)
{
  vec3 lit = ambientLight(c, frame.shading);
  const float len = length(gradient);
  if (!(len > 0.0) || isinf(len))
    return clamp(lit, 0.0, 1.0);
  const vec3 normal = gradient / len, toViewer = -viewDirection;
  for (uint i = 0u; i < frame.lightCount.x; ++i) // a headlight (w != 0) shines from the viewer
    lit += lightTerm(c, normal, toViewer, frame.lightDirections[i].w != 0.0 ? toViewer : frame.lightDirections[i].xyz,
      frame.lightDiffuse[i].rgb, frame.lightSpecular[i].rgb, frame.shading);
  return clamp(lit, 0.0, 1.0);
}

// ---- walking from cell to cell, to check a query that says "outside" (RayTraversal.h) ----

struct CellExit
{
  float distance;
  int cellAfter;
  bool clear; // CellExit::clear of RayTraversal.h: a walk may follow it
  float normalCosine; // CellExit::normalCosine (exitStarShapedCell)
  int triangle; // the exit's triangle (its vertex ids: exitFaceValue); -1: none
};

// Entry k of the cell-face list (SQ_BINDING_CELL_FACES): the face's record (inner cell, outer
// cell, first triangle, triangle count) and `outward`, the sign that turns its normal out of
// the cell (FaceSet::cellFaceOutward; the buffer is FaceSet::cellFaces as it is).
ivec4 cellFace(uint k, out float outward)
{
  const int code = cellFaceEntry(k);
  outward = code >= 0 ? 1.0 : -1.0;
  return faceRecord(code >= 0 ? code : -code - 1);
}

// exitCell of RayTraversal.h, with `clear` judged against `tolerance`.
CellExit exitCell(int cell, vec3 origin, vec3 direction, float entry, float tolerance)
{
  CellExit exit = CellExit(3.0e38, -1, false, 1.0, -1);
  float runnerUp = 3.0e38; // the nearest exit plane of another face
  uint nearest = 0xFFFFFFFFu; // its cell-face entry
  bool folded = false;
  const uvec4 c = cellRecord(cell);
  for (uint k = c.z; k < c.z + c.w; ++k)
  {
    float sign;
    const ivec4 face = cellFace(k, sign);
    for (int t = face.z; t < face.z + face.w; ++t)
    {
      const vec3 normal = sign * triangleNormal(t).xyz;
      const float along = dot(normal, direction);
      if (!(along > SQ_IN_PLANE_COSINE)) // a plane the ray lies in is no exit (exitCell of RayTraversal.h)
        continue;
      const vec3 onPlane = meshPoint(triangleRecord(t).y);
      const float distance = dot(normal, onPlane - origin) / along;
      if (distance < exit.distance)
      {
        runnerUp = k == nearest ? runnerUp : exit.distance;
        exit.distance = distance;
        exit.cellAfter = face.x == cell ? face.y : face.x;
        exit.triangle = t;
        nearest = k;
        folded = triangleNormal(t).w != 0.0;
      }
      else if (k != nearest)
        runnerUp = min(runnerUp, distance);
    }
  }
  exit.clear = nearest != 0xFFFFFFFFu && runnerUp - exit.distance > tolerance &&
    exit.distance - entry > tolerance && !folded;
  exit.distance = max(exit.distance, entry);
  return exit;
}

bool cellContains(int cell, vec3 p, float tolerance)
{
  const uvec4 c = cellRecord(cell);
  for (uint k = c.z; k < c.z + c.w; ++k)
  {
    float sign;
    const ivec4 face = cellFace(k, sign);
    for (int t = face.z; t < face.z + face.w; ++t)
    {
      if (dot(sign * triangleNormal(t).xyz, p - meshPoint(triangleRecord(t).y)) > tolerance)
        return false;
    }
  }
  return true;
}

bool cellConvex(int cell)
{
  return (cellRecord(cell).y & 0x100u) != 0u;
}

// FaceSet::CellStarShaped: not convex, star-shaped from its vertices' centroid.
bool cellStarShaped(int cell)
{
  return (cellRecord(cell).y & 0x200u) != 0u;
}

// FaceSet::walkable: convex or star-shaped.
bool cellWalkable(int cell)
{
  return (cellRecord(cell).y & 0x300u) != 0u;
}

// exitStarShapedCell of RayTraversal.h: where a ray inside the star-shaped `cell` at `from`
// first crosses one of its face triangles leaving it, with the point-in-triangle test; clear
// where that crossing lies inside its triangle by more than `tolerance`, beyond `from` by more,
// no other face's triangle comes within `tolerance` of it, no exit lies within `tolerance` of
// `from`, and its face is not folded. No exit found: distance 3.0e38.
CellExit exitStarShapedCell(int cell, vec3 origin, vec3 direction, float from, float tolerance)
{
  // The planes' crossings beyond from - tolerance, nearest first: at most a hexahedron's 12.
  float distances[12];
  int crossed[12];  // the triangle
  uint entries[12]; // its cell-face entry (the face's cells and which way its normal points)
  int count = 0;
  const uvec4 c = cellRecord(cell);
  for (uint k = c.z; k < c.z + c.w; ++k)
  {
    float sign;
    const ivec4 face = cellFace(k, sign);
    for (int t = face.z; t < face.z + face.w && count < 12; ++t)
    {
      const vec3 normal = sign * triangleNormal(t).xyz;
      const float along = dot(normal, direction);
      const float distance = dot(normal, meshPoint(triangleRecord(t).y) - origin) / along;
      if (along != 0.0 && distance > from - tolerance)
      {
        int i = count++;
        for (; i > 0 && distances[i - 1] > distance; --i)
        {
          distances[i] = distances[i - 1];
          crossed[i] = crossed[i - 1];
          entries[i] = entries[i - 1];
        }
        distances[i] = distance;
        crossed[i] = t;
        entries[i] = k;
      }
    }
  }
  CellExit exit = CellExit(3.0e38, -1, false, 1.0, -1);
  int exitFace = -1;
  bool exitInside = false, exitFolded = false, clear = true;
  for (int i = 0; i < count && distances[i] <= exit.distance + tolerance; ++i)
  {
    float sign;
    const ivec4 face = cellFace(entries[i], sign);
    const int t = crossed[i];
    const ivec4 record = triangleRecord(t);
    // How far the crossing lies inside each edge of the triangle's own winding, times |edge|
    // (a unit normal): inside where every margin exceeds the tolerance, touching where none
    // falls below minus the tolerance.
    const vec3 corners[3] = vec3[3](meshPoint(record.y), meshPoint(record.z), meshPoint(record.w));
    const vec3 p = origin + distances[i] * direction;
    bool touching = true, inside = true;
    for (int e = 0; e < 3 && touching; ++e)
    {
      const vec3 edge = corners[(e + 1) % 3] - corners[e];
      const float margin = dot(cross(edge, p - corners[e]), triangleNormal(t).xyz);
      const float slackSquared = tolerance * tolerance * dot(edge, edge);
      touching = margin > 0.0 || margin * margin < slackSquared;
      inside = inside && margin > 0.0 && margin * margin > slackSquared;
    }
    if (!touching)
      continue;
    const float cosine = sign * dot(triangleNormal(t).xyz, direction); // outward normal . ray
    const bool leaving = cosine > 0.0;
    if (distances[i] <= from + tolerance)
      clear = clear && !leaving; // an exit here: the ray only touches the cell; an entry is the way in
    else if (exitFace < 0 && leaving)
    {
      exit.distance = distances[i];
      exit.normalCosine = cosine;
      exit.cellAfter = face.x == cell ? face.y : face.x;
      exit.triangle = t;
      exitFace = record.x;
      exitInside = inside;
      exitFolded = triangleNormal(t).w != 0.0;
    }
    else if (record.x != exitFace)
      clear = false; // another face at the exit (an edge or vertex), or a way in before it
  }
  exit.clear = clear && exitFace >= 0 && exitInside && !exitFolded;
  return exit;
}

// exitWalkableCell of RayTraversal.h: a walkable cell's exit, entered or sampled at `from`.
CellExit exitWalkableCell(int cell, vec3 origin, vec3 direction, float from, float tolerance)
{
  if (cellStarShaped(cell))
    return exitStarShapedCell(cell, origin, direction, from, tolerance);
  return exitCell(cell, origin, direction, from, tolerance);
}

// starShapedCellHolds of RayTraversal.h: whether p lies in the star-shaped `cell`, along the ray
// from its vertices' centroid through p: 1 yes, 0 no, -1 no answer (that ray found no exit).
int starShapedCellHolds(int cell, vec3 p, float tolerance)
{
  const uvec4 c = cellRecord(cell);
  const int n = vertexCount(int(c.y & 0xFFu));
  vec3 center = vec3(0.0);
  for (int i = 0; i < n; ++i)
    center += meshPoint(connectivityAt(c.x + i)) / float(n);
  const float distance = length(p - center);
  if (distance <= tolerance)
    return 1;
  const CellExit exit = exitStarShapedCell(cell, center, (p - center) / distance, 0.0, tolerance);
  if (exit.distance >= 3.0e38)
    return -1;
  return (distance - exit.distance) * exit.normalCosine <= tolerance ? 1 : 0;
}

// claimHolds of RayTraversal.h: a convex cell by its planes, a star-shaped one along the ray
// from its centroid, any other (or where that ray finds no exit) by its vertices' box.
bool claimHolds(int cell, vec3 p, float tolerance)
{
  if (cellConvex(cell))
    return cellContains(cell, p, tolerance);
  if (cellStarShaped(cell))
  {
    const int holds = starShapedCellHolds(cell, p, tolerance);
    if (holds >= 0)
      return holds == 1;
  }
  const uvec4 c = cellRecord(cell);
  const int n = vertexCount(int(c.y & 0xFFu));
  vec3 lower = meshPoint(connectivityAt(c.x)), upper = lower;
  for (int i = 1; i < n; ++i)
  {
    const vec3 v = meshPoint(connectivityAt(c.x + i));
    lower = min(lower, v);
    upper = max(upper, v);
  }
  return all(greaterThanEqual(p, lower - tolerance)) && all(lessThanEqual(p, upper + tolerance));
}

// stepBackToPoint of RayTraversal.h.
int stepBackToPoint(int cell, vec3 p, vec3 direction, float tolerance)
{
  for (int i = 0; i < 4 && cell >= 0 && cellConvex(cell); ++i)
  {
    if (cellContains(cell, p, tolerance))
      return cell;
    // Where the line enters the cell is where the reversed line leaves it.
    cell = exitCell(cell, p, -direction, -3.0e38, 0.0).cellAfter;
  }
  return -1;
}

// searchAround of RayTraversal.h: breadth first over face neighbours, at most 32 cells.
int searchAround(int start, vec3 p, float tolerance)
{
  int queue[32];
  int size = 1;
  queue[0] = start;
  for (int head = 0; head < size; ++head)
  {
    const int cell = queue[head];
    if (cellConvex(cell) && cellContains(cell, p, tolerance))
      return cell;
    const uvec4 c = cellRecord(cell);
    for (uint k = c.z; k < c.z + c.w && size < 32; ++k)
    {
      float sign;
      const ivec4 face = cellFace(k, sign);
      const int next = face.x == cell ? face.y : face.x;
      bool seen = next < 0;
      for (int i = 0; i < size && !seen; ++i)
        seen = queue[i] == next;
      if (!seen)
        queue[size++] = next;
    }
  }
  return -1;
}

// recoverCell of RayTraversal.h: the cell holding p when the query named a cell that
// does not hold it (a tie at a junction, or a sliver's two faces in the wrong order).
int recoverCell(vec3 p, vec3 direction, int claimed, float faceTolerance, inout uint queries)
{
  int cell = stepBackToPoint(claimed, p, direction, faceTolerance);
  if (cell < 0)
    cell = searchAround(claimed, p, faceTolerance);
  if (cell >= 0)
    return cell;
  const vec3 axis = abs(direction.x) < 0.6 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
  const vec3 turned = normalize(direction + 1e-3 * normalize(cross(direction, axis)));
  const QueryHit hit = closestFace(p, turned);
  ++queries;
  if (!hit.hit)
    return -1;
  const ivec2 crossed = crossing(hit.triangle, turned);
  cell = crossed.x >= 0 || hit.distance > faceTolerance ? crossed.x : crossed.y;
  return stepBackToPoint(cell, p, turned, faceTolerance);
}

// Returns the cell holding distance `target` (with its exit in `exit`), or -1.
int walkToDistance(int cell, float entry, vec3 origin, vec3 direction, float target,
  float tolerance, out CellExit exit)
{
  for (int i = 0; i < 4096 && cell >= 0; ++i)
  {
    exit = exitCell(cell, origin, direction, entry, 0.0);
    if (target < exit.distance)
      return cellContains(cell, origin + target * direction, tolerance) ? cell : -1;
    entry = exit.distance;
    cell = exit.cellAfter;
  }
  return -1;
}

// ---- segment query from one sample (locateSegment of RayTraversal.h) ----

const int FoundInCell = 0, FoundOutside = 1, FoundNothingAhead = 2;

// Segment query's state along one ray (SegmentState of RayTraversal.h).
int segmentCell = -1;
float segmentEnd = -3.0e38;
int segmentCellAfter = -1;
float segmentCellAfterEntry = 0.0;
bool segmentExitClear = false; // hybrid: the exit came from the cell's own planes, clear
int segmentEndTriangle = -1; // hybrid: the exit's triangle where a walk found it (SegmentState::endFace)
float segmentQueriedFrom = 0.0; // where the last query that found the cell was made from

int locateSegment(float t, vec3 p, vec3 origin, vec3 direction, float faceTolerance, inout uvec4 counts)
{
  const QueryHit hit = closestFace(p, direction);
  ++counts.x;
  ivec2 crossed = ivec2(-1, -1);
  float hitDistance = 0.0;
  if (hit.hit)
  {
    crossed = crossing(hit.triangle, direction);
    hitDistance = t + hit.distance;
  }
  if (hit.hit && hit.distance <= faceTolerance && abs(dot(triangleNormal(hit.triangle).xyz, direction)) <= SQ_IN_PLANE_COSINE)
  {
    // The query ray lies in the plane of the face it hit: the face's inner cell holds the
    // sample, its exit from its other planes (locateSegment of RayTraversal.h).
    const int side = faceRecord(triangleRecord(hit.triangle).x).x;
    const CellExit exit = exitCell(side, origin, direction, t, 0.0);
    crossed = ivec2(side, exit.cellAfter);
    hitDistance = exit.distance;
  }
  if (crossed.x < 0 && crossed.y >= 0 && hit.distance <= faceTolerance)
  {
    // On a face where the ray enters the mesh: the sample belongs to the cell behind.
    const CellExit exit = exitCell(crossed.y, origin, direction, t, 0.0);
    crossed = ivec2(crossed.y, exit.cellAfter);
    hitDistance = exit.distance;
  }
  // Checked only where the answer does not chain with the last exit (RayTraversal.h).
  if (crossed.x >= 0 && crossed.x != segmentCellAfter && !claimHolds(crossed.x, p, faceTolerance))
  {
    // The claimed cell does not hold the sample (recoverCell); else the walk below.
    const int found = recoverCell(p, direction, crossed.x, faceTolerance, counts.x);
    crossed = ivec2(-1, -1);
    if (found >= 0)
    {
      const CellExit exit = exitCell(found, origin, direction, t, 0.0);
      crossed = ivec2(found, exit.cellAfter);
      hitDistance = exit.distance;
    }
  }
  if (crossed.x < 0 && segmentCellAfter >= 0)
  {
    // "Outside", though the last face crossed led into a cell: walk to check.
    CellExit exit;
    const int walked = walkToDistance(segmentCellAfter, segmentCellAfterEntry, origin, direction, t,
      faceTolerance, exit);
    if (walked >= 0)
    {
      const bool onExitFace = exit.distance - t <= faceTolerance;
      if (!hit.hit && !onExitFace)
      {
        counts.w |= 2u;
#ifdef SQ_LOST_RAY_REPORT
        recordLostRay(t, p, direction, walked, exit.distance, segmentCellAfterEntry);
#endif
      }
      crossed = ivec2(walked, exit.cellAfter);
      hitDistance = exit.distance;
    }
  }
  if (crossed.x < 0)
  {
    segmentCell = -1;
    if (!hit.hit)
      return FoundNothingAhead;
    segmentCellAfter = crossed.y;
    segmentCellAfterEntry = hitDistance;
    return FoundOutside;
  }
  if (crossed.x != segmentCell)
  {
    ++counts.z;
    prepareCell(crossed.x);
  }
  segmentCell = crossed.x;
  segmentEnd = hitDistance;
  segmentCellAfter = crossed.y;
  segmentCellAfterEntry = hitDistance;
  segmentExitClear = false;
  segmentQueriedFrom = t;
  return FoundInCell;
}

// SegmentState::walkInto of RayTraversal.h: the walk entered `cell`, which it leaves by `exit`.
void walkInto(int cell, CellExit exit)
{
  segmentCell = cell;
  segmentEnd = exit.distance;
  segmentCellAfter = exit.cellAfter;
  segmentCellAfterEntry = exit.distance;
  segmentExitClear = true;
  segmentEndTriangle = exit.triangle;
}

// enterAfterQuery of RayTraversal.h (hybrid): after a query found the sample outside the mesh,
// the cell behind the face where the ray re-enters becomes the current cell where it is convex,
// its exit clear, and the middle of its stretch inside it.
bool enterAfterQuery(float t, vec3 origin, vec3 direction, float faceTolerance)
{
  const int cell = segmentCellAfter;
  const float entry = segmentCellAfterEntry;
  if (cell < 0 || !cellConvex(cell) || t < entry - faceTolerance)
    return false;
  const CellExit exit = exitCell(cell, origin, direction, entry, faceTolerance);
  if (!exit.clear || !cellContains(cell, origin + 0.5 * (entry + exit.distance) * direction, 0.0))
    return false;
  ++walkedCells;
  walkInto(cell, exit);
  return true;
}

// walkToSample of RayTraversal.h (hybrid): through the exit faces to the cell holding distance
// t; false, with the state at the last face crossed, where the walk cannot be trusted.
bool walkToSample(float t, vec3 origin, vec3 direction, float faceTolerance, inout uvec4 counts)
{
  if (segmentCell < 0)
  {
    if (!enterAfterQuery(t, origin, direction, faceTolerance))
      return false;
    if (segmentEnd > t)
    {
      ++counts.z;
      prepareCell(segmentCell);
      return true;
    }
  }
  if (segmentCellAfter < 0 || !cellWalkable(segmentCell))
    return false;
  if (!segmentExitClear)
  {
    // A convex cell's planes from anywhere on the ray's line, a star-shaped cell's triangles
    // from the sample the query was made from.
    const float from = cellConvex(segmentCell) ? -3.0e38 : segmentQueriedFrom;
    const CellExit exit = exitWalkableCell(segmentCell, origin, direction, from, faceTolerance);
    if (!exit.clear || exit.cellAfter != segmentCellAfter || abs(exit.distance - segmentEnd) > faceTolerance)
      return false;
  }
  for (int i = 0; i < 64; ++i) // MaxWalk of RayTraversal.h
  {
    const int next = segmentCellAfter;
    if (next < 0 || !cellWalkable(next))
      return false;
    const CellExit exit = exitWalkableCell(next, origin, direction, segmentEnd, faceTolerance);
    if (!exit.clear)
      return false;
    ++walkedCells;
    walkInto(next, exit);
    if (exit.distance > t)
    {
      ++counts.z;
      prepareCell(next);
      return true;
    }
  }
  return false;
}

// ---- adaptive sampling (Macrocells.h) ----

uint macrocellIndex = 0xFFFFFFFFu;
float macrocellExitDistance = 0.0;
int macrocellStride = 1; // 0: empty

void enterMacrocell(vec3 origin, vec3 direction, vec3 p, float t)
{
  const vec3 c = macrocellOf(p, frame.macrocellLower.xyz, frame.macrocellSize.xyz, frame.macrocellDims.xyz);
  const uint index = uint((c.z * frame.macrocellDims.y + c.y) * frame.macrocellDims.x + c.x);
  if (index == macrocellIndex)
    return;
  macrocellIndex = index;
  macrocellStride = int(macrocellStrides[index]);
  macrocellExitDistance = macrocellExit(origin, direction, frame.macrocellLower.xyz, frame.macrocellSize.xyz, c, t);
}

// ---- exact integration (PreIntegration.h) ----

// PiecewiseLinearTransfer::integrate: the segment of length `len` along which the scalar goes
// linearly from s0 to s1.
void integrateSegment(float s0, float s1, float len, inout vec4 result)
{
  const float x0 = tableCoordinate(s0, frame.transferScalarMin, frame.transferEntriesPerUnit, frame.transferLastEntry);
  const float x1 = tableCoordinate(s1, frame.transferScalarMin, frame.transferEntriesPerUnit, frame.transferLastEntry);
  result = integrateLinearSegment(x0, x1, len, result);
}

// exitFaceValue of RayTraversal.h: where a walk leaves a tetrahedron through a face it found,
// the face's three vertex values at the ray's crossing (relative to the crossing, where the
// weights do not cancel), clamped to their range; NaN elsewhere (the sampler answers there).
float exitFaceValue(vec3 origin, vec3 direction)
{
  const int shape = (Shapes == 1) ? SQ_SHAPE_TETRAHEDRON : int(cellRecord(segmentCell).y & 0xFFu);
  if (!segmentExitClear || segmentEndTriangle < 0 || shape != SQ_SHAPE_TETRAHEDRON)
    return uintBitsToFloat(0x7fc00000u);
  const ivec4 record = triangleRecord(segmentEndTriangle);
  const vec3 exit = origin + segmentEnd * direction;
  const float fa = scalarAt(record.y), fb = scalarAt(record.z), fc = scalarAt(record.w);
  const float v = triangleValueAlongRay(meshPoint(record.y) - exit, meshPoint(record.z) - exit,
    meshPoint(record.w) - exit, direction, fa, fb, fc);
  return clamp(v, min(fa, min(fb, fc)), max(fa, max(fb, fc)));
}

// traceRayExact of RayTraversal.h: one query per cell crossed, each cell's whole segment
// integrated in closed form.
vec4 traceExact(vec3 origin, vec3 direction, float tEnter, float tExit, inout uvec4 counts)
{
  const float faceTolerance = frame.faceTolerance;
  const float nudge = 2.0 * faceTolerance;
  float t = max(0.0, tEnter - faceTolerance);
  float from = t;
  // The last segment's end value at `from`, where a walk crossed a shared face (traceRayExact
  // of RayTraversal.h says why that is the next cell's value there).
  bool haveCarried = false;
  float carried = 0.0;
  vec4 result = vec4(0.0);
  for (int guard = 0; guard < 1000000 && t <= tExit; ++guard)
  {
    const vec3 p = origin + t * direction;
    // The calls with side effects stay out of && and ?: (explicit branches, whatever the
    // compiler makes of short-circuit evaluation).
    bool walked = false;
    if (Method == 2)
      walked = walkToSample(t, origin, direction, faceTolerance, counts);
    int found = FoundInCell;
    if (!walked)
      found = locateSegment(t, p, origin, direction, faceTolerance, counts);
    if (found == FoundNothingAhead)
      break;
    if (found == FoundOutside)
    {
      // Resume the integral at the re-entry, the next query at least a nudge ahead
      // (traceRayExact of RayTraversal.h says why).
      from = segmentCellAfterEntry;
      t = max(from, t + nudge);
      haveCarried = false;
      continue;
    }
    const float to = min(segmentEnd, tExit);
    if (!walked)
      haveCarried = false;
    if (to > from)
    {
      ++counts.y;
      float v0 = carried;
      if (CellData != 0 || !haveCarried)
        v0 = sampleValue(origin + from * direction);
      // A walked tetrahedron's end value from its exit face (exitFaceValue), without its setup.
      float v1 = uintBitsToFloat(0x7fc00000u);
      if (CellData == 0 && walked && to == segmentEnd)
        v1 = exitFaceValue(origin, direction);
      if (isnan(v1) || isinf(v1))
        v1 = sampleValue(origin + to * direction);
      carried = v1;
      haveCarried = !isnan(v1) && !isinf(v1);
      int pieces = 1;
      if (CellData == 0 && Shapes != 1 && sampleShape != SQ_SHAPE_TETRAHEDRON)
        pieces = curvedSegmentPieces(v0, sampleValue(origin + 0.5 * (from + to) * direction), v1, frame.curvedSegmentTolerance);
      if (!isnan(v0) && !isinf(v0) && !isnan(v1) && !isinf(v1))
      {
        const float len = to - from;
        float va = v0;
        for (int i = 1; i <= pieces; ++i)
        {
          const float vb = i == pieces ? v1 : sampleValue(origin + (from + len * float(i) / float(pieces)) * direction);
          integrateSegment(va, vb, len / float(pieces), result);
          va = vb;
        }
      }
    }
    from = max(from, to);
    if (to >= tExit || result.a >= frame.earlyTerminationOpacity)
      break;
    t = max(t, segmentEnd) + nudge;
  }
  return result;
}

// ---- the ray ----

#include "SqRayBox.h"

// clipRayToMesh of RayTraversal.h: the bounding box, then each clipping plane (none compiled
// in where the frame has none).
bool clipRayToBox(vec3 origin, vec3 direction, out float tEnter, out float tExit)
{
  bool kept = clipToBox(origin, direction, frame.boundsLower.xyz, frame.boundsUpper.xyz, tEnter, tExit);
  for (int i = 0; i < ClipPlanes && kept; ++i)
    kept = clipToHalfSpace(origin, direction, frame.clipPlanes[i].xyz, frame.clipPlanes[i].w, tEnter, tExit);
  return kept;
}

vec3 unproject(vec2 ndc, float z)
{
  const vec4 p = frame.ndcToLocal * vec4(ndc, z, 1.0);
  return p.xyz / p.w;
}

void tracePixel(uvec2 pixelXY)
{
  const uint width = frame.width, height = frame.height;
  if (pixelXY.x >= width || pixelXY.y >= height)
    return;
  const uint pixel = pixelXY.y * width + pixelXY.x;
  const vec2 ndc = 2.0 * (vec2(pixelXY) + 0.5) / vec2(width, height) - 1.0;
  const vec2 centre = vec2(pixelXY) + 0.5;
  const vec3 origin = frame.nearCorner.xyz + centre.x * frame.nearDx.xyz + centre.y * frame.nearDy.xyz;
  const vec3 span = frame.farCorner.xyz + centre.x * frame.farDx.xyz + centre.y * frame.farDy.xyz - origin;
  const float farDistance = length(span);
  const vec3 direction = farDistance > 0.0 ? span / farDistance : vec3(0.0, 0.0, -1.0);
  float maxDistance = farDistance;
  if (HasDepth != 0)
    maxDistance = min(maxDistance, dot(unproject(ndc, depthNdc[pixel]) - origin, direction));

  uvec4 counts = uvec4(0u);
  vec4 result = vec4(0.0);
  float tEnter, tExit;
  if (clipRayToBox(origin, direction, tEnter, tExit) && tEnter <= min(tExit, maxDistance))
  {
    tExit = min(tExit, maxDistance);
    counts.w |= 1u;
    if (Exact != 0)
    {
      result = traceExact(origin, direction, tEnter, tExit, counts);
    }
    else
    {
      const float step = frame.step;
      const float faceTolerance = frame.faceTolerance;
      const vec3 queryDirection = Method == 1 ? frame.pointQueryDirection.xyz : direction;
      // BoundarySlack of RayTraversal.h: samples within 1e-3 steps outside the box are tried.
      int k = int(ceil(tEnter / step - 1e-3));
      // The next sample's index; adaptive sampling takes the macrocell's stride (RayTraversal.h).
      int nextK = k + 1;
      int cell = -1; // point query: the last sample's cell
      for (;; k = nextK)
      {
        const float t = float(k) * step;
        if (t > tExit + 1e-3 * step)
          break;
        const vec3 p = origin + t * direction;
        nextK = k + 1;
        if (Adaptive != 0)
        {
          enterMacrocell(origin, direction, p, t);
          const int exitK = int(ceil(macrocellExitDistance / step));
          if (macrocellStride == 0)
          {
            // Empty: on to the first sample beyond it; the next query does not chain.
            nextK = max(k + 1, exitK);
            if (float(nextK) * step >= segmentEnd)
              segmentCellAfter = -1;
            continue;
          }
          nextK = k + macrocellStride;
          if (float(nextK) * step > macrocellExitDistance)
            nextK = max(k + 1, exitK);
        }
        if (Method != 1)
        {
          bool walked = false;
          if (Method == 2 && (segmentCell >= 0 ? t >= segmentEnd : segmentCellAfter >= 0))
            walked = walkToSample(t, origin, direction, faceTolerance, counts);
          if (!walked && (segmentCell < 0 || t >= segmentEnd))
          {
            const int found = locateSegment(t, p, origin, direction, faceTolerance, counts);
            if (found == FoundNothingAhead)
              break; // nothing of the mesh lies ahead
            if (found == FoundOutside)
            {
              nextK = max(k + 1, int(ceil(segmentCellAfterEntry / step - 1e-3)));
              continue;
            }
          }
        }
        else
        {
          const QueryHit hit = closestFace(p, queryDirection);
          ++counts.x;
          if (!hit.hit)
            continue;
          const ivec2 crossed = crossing(hit.triangle, queryDirection);
          // On a boundary face: the sample belongs to the cell behind it (closed cells).
          int sampleCell = crossed.x >= 0 || hit.distance > faceTolerance ? crossed.x : crossed.y;
          if (sampleCell >= 0 && sampleCell != cell && !claimHolds(sampleCell, p, faceTolerance))
          {
            sampleCell = recoverCell(p, queryDirection, sampleCell, faceTolerance, counts.x);
          }
          if (sampleCell < 0)
            continue;
          if (sampleCell != cell)
          {
            ++counts.z;
            prepareCell(sampleCell);
            cell = sampleCell;
          }
        }
        ++counts.y;
        const float value = sampleValue(p);
        if (isnan(value) || isinf(value))
          continue;
        const vec4 entry = lookupStepTable(tableCoordinate(value, frame.tableScalarMin,
          frame.tableEntriesPerUnit, frame.tableLastEntry), int(frame.tableLastEntry));
        if (!(entry.a > 0.0))
          continue;
        const float alpha = Adaptive != 0 ? opacityOfDepth(entry.a * float(nextK - k)) : entry.a;
        const vec3 rgb = Shade != 0 ? shadeSample(entry.rgb, sampleGradientAt(), direction) : entry.rgb;
        result = compositeBehind(result, rgb, alpha);
        if (result.a >= frame.earlyTerminationOpacity)
          break;
      }
    }
  }
#ifdef SQ_LOST_RAY_REPORT
  if (lostRecorded)
  {
    result = lostColor;
    counts.xyz = lostCounts;
  }
#endif
  color[pixel] = result;
  // PixelCounts.w (SqShared.h): tie-rule queries in bits 2-15, walked cells in bits 16-31,
  // each saturating.
  counts.w |= min(tieRuleQueries, 0x3FFFu) << 2 | min(walkedCells, 0xFFFFu) << 16;
  pixelCounts[pixel].counts = counts;
}
