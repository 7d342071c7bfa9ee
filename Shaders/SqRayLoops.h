// The traversal's entry points, one ray each, written once for both cores (SqLanguage.h): the
// caller has clipped the ray to the mesh's box, its clipping planes and opaque geometry (the
// stretch tEnter .. tExit) and gives its constants; the scene's kernel constants (SQ_K) select
// the method (SQ_METHOD_*), cell or point data, fixed or adaptive sampling, shading.
//   traceSamples   samples at whole multiples of the step from the ray's origin (adaptive
//                  sampling takes a subset: strides of the macrocells), each in the cell segment
//                  query, the hybrid walk or point query finds, composited front to back
//   traceSegments  exact integration (segment query or hybrid): one query or walk per cell
//                  crossed, each cell's segment integrated in closed form over the transfer
//                  function's linear pieces (PreIntegration.h)
//   clipRay        the caller's clipping: the ray's stretch in the box of the rendered cells,
//                  before maxDistance (the far plane, opaque geometry) and the clipping planes
// Besides SqSegments.h's, the scene gives: samplerValue(p), samplerGradient() (at the last
// value's point), samplerComponents(p) (a multi-component sample's components; samplerGradient() then
// the primary component's, samplerComponentGradient(j) component j's), componentMix() (SQ_MIX_*), componentCount(), componentTableEntry(j, value),
// componentWeights(), componentColorScale(), integrateComponents(v0, v1, length, color) (exact
// integration of multi-component scalars), stepTableEntry(value) (rgb and opacity of one step, or optical depth of one
// minimum step with adaptive sampling), shadeColor(rgb, gradient, viewDirection) (the lights),
// integrateSegment(v0, v1, length, color) (the transfer function's linear pieces), the box
// boundsLower(), boundsUpper(), the clipping planes clipPlaneCount(), clipPlaneNormal(i),
// clipPlaneOffset(i) (kept: normal . p + offset >= 0), and the macrocells macrocellLower(),
// macrocellSize(), macrocellDims(), macrocellStride(index) (MacrocellGrid).
#ifndef SQ_RAY_LOOPS_H
#define SQ_RAY_LOOPS_H

#include "SqCompositing.h"
#include "SqPreIntegration.h"
#include "SqRayBox.h"
#include "SqSegments.h"

// Samples up to this many steps outside the box are still taken to the query: a sample on a
// boundary face must not fall off where the ray setup rounds (the GPU's is float); the face
// tolerance then decides whether it lies on the mesh.
#define SQ_BOUNDARY_SLACK 1e-3
// Exact integration: the most segments of one ray (a guard against a pathological mesh).
#define SQ_MAX_SEGMENTS 1000000

SQ_TRAVERSAL_BEGIN

SQ_SCENE_HOT RayOutcome traceSamples(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, Real tEnter, Real tExit,
  RayConstants constants);
SQ_SCENE_HOT RayOutcome traceSegments(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, Real tEnter, Real tExit,
  RayConstants constants);

// The ray's stretch inside the box of the rendered cells, beyond `nearDistance` (the near plane,
// where jittering moved the ray's origin back) and before `maxDistance` (the far plane, opaque
// geometry), cut by the clipping planes (none on a kernel that has none); false where there is
// none.
SQ_SCENE_FUNCTION bool clipRay(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, Real nearDistance, Real maxDistance,
  SQ_OUT(Real) tEnter, SQ_OUT(Real) tExit)
{
  if (!clipToBox(origin, direction, boundsLower(SQ_SCENE_ONLY), boundsUpper(SQ_SCENE_ONLY), tEnter, tExit))
    return false;
  tEnter = max(tEnter, nearDistance);
  tExit = min(tExit, maxDistance);
  for (int i = 0; i < clipPlaneCount(SQ_SCENE_ONLY); ++i)
  {
    if (!clipToHalfSpace(origin, direction, clipPlaneNormal(SQ_SCENE i), clipPlaneOffset(SQ_SCENE i), tEnter, tExit))
      return false;
  }
  return tEnter <= tExit;
}

// Moves the cursor to the macrocell holding p = origin + t direction (no work while it stays).
SQ_SCENE_FUNCTION void enterMacrocell(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, SqVec3 p, Real t,
  SQ_INOUT(MacrocellCursor) cursor)
{
  const SqVec3 lower = macrocellLower(SQ_SCENE_ONLY), size = macrocellSize(SQ_SCENE_ONLY);
  const SqVec3 dims = macrocellDims(SQ_SCENE_ONLY);
  const SqVec3 c = macrocellOf(p, lower, size, dims);
  const uint index = uint((c.z * dims.y + c.y) * dims.x + c.x); // MacrocellGrid::index, x fastest
  if (index == cursor.index)
    return;
  cursor.index = index;
  cursor.stride = macrocellStride(SQ_SCENE index);
  cursor.exit = macrocellExit(origin, direction, lower, size, c, t);
}

// Jittering (RenderRequest::jitter): the fraction of a step by which pixel (x, y) moves its ray's
// origin back, so that its samples lie that far along from its neighbours'. Roberts' R2
// sequence over the pixel grid (x a1 + y a2 mod 1, a1 = 1 / g, a2 = 1 / g^2 for g the plastic
// number 1.3247...: M. Roberts, "The unreasonable effectiveness of quasirandom sequences", 2018),
// a dither mask whose neighbouring values are far apart, as blue noise's are; in 32-bit fixed
// point, so that both cores compute it to the bit. The same every frame: images stay
// reproducible.
SQ_FUNCTION float sampleJitter(uint x, uint y)
{
  const uint h = x * 3242174889u + y * 2447445413u; // a1, a2 times 2^32
  return float(h >> 8) * (1.0f / 16777216.0f);
}

// The index of the first sample of a ray that enters the mesh's box at tEnter: samples sit at
// whole multiples of the step from the ray's origin, so their positions do not depend on where
// the ray meets the box.
SQ_FUNCTION SqIndex firstSampleIndex(Real tEnter, Real step)
{
  return SqIndex(ceil(tEnter / step - SQ_BOUNDARY_SLACK));
}

// Where exact integration's first query starts: just before the box, so that a cell whose face
// lies on the box is entered from its face.
SQ_FUNCTION Real firstExactDistance(Real tEnter, Real faceTolerance)
{
  return max(Real(0.0), tEnter - faceTolerance);
}

// Adaptive sampling: sets nextK, the index of the sample after sample k (at distance t, point p),
// from the macrocell's stride, cut at the macrocell's exit so that a finer neighbour starts on
// time. False where the macrocell is empty: sample k is skipped, nextK is the first sample beyond
// the macrocell, and a query after the jump does not chain with the last exit face (cells were
// passed unseen).
SQ_SCENE_FUNCTION bool nextAdaptiveSample(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, SqVec3 p, Real t, Real step,
  SqIndex k, SQ_INOUT(MacrocellCursor) macrocell, SQ_INOUT(SegmentState) segment, SQ_INOUT(SqIndex) nextK)
{
  enterMacrocell(SQ_SCENE origin, direction, p, t, macrocell);
  const SqIndex exitK = SqIndex(ceil(macrocell.exit / step));
  if (macrocell.stride == 0)
  {
    nextK = max(k + 1, exitK);
    if (Real(nextK) * step >= segment.end)
      segment.cellAfter = -1;
    return false;
  }
  nextK = k + SqIndex(macrocell.stride);
  if (Real(nextK) * step > macrocell.exit)
    nextK = max(k + 1, exitK);
  return true;
}

// Point query for the sample at p: its cell (the sampler prepared where it changes from the last
// sample's `cell`), or -1 outside the mesh.
SQ_SCENE_HOT int pointQueryCell(SQ_SCENE_PARAM SqVec3 p, vec3 queryDirection, int cell, Real faceTolerance,
  SQ_INOUT(RayOutcome) outcome)
{
  const QueryHit hit = closestFace(SQ_SCENE p, queryDirection);
  ++outcome.queries;
  if (!hit.hit)
    return -1;
  const ivec2 crossed = crossing(SQ_SCENE hit.triangle, queryDirection);
  // A sample on a boundary face belongs to the mesh (closed cells, as in segment query): the face
  // it lies on is where the query ray enters the mesh.
  int sampleCell = crossed.x >= 0 || Real(hit.distance) > faceTolerance ? crossed.x : crossed.y;
  // Checked where the cell changes from the previous sample's (see locateSegment).
  if (sampleCell >= 0 && sampleCell != cell && !claimHolds(SQ_SCENE sampleCell, p, faceTolerance))
    sampleCell = recoverCell(SQ_SCENE p, queryDirection, sampleCell, faceTolerance, outcome);
  if (sampleCell >= 0 && sampleCell != cell)
  {
    ++outcome.cellsCrossed;
    samplerPrepare(SQ_SCENE sampleCell);
  }
  return sampleCell;
}

// Multi-component scalars (ComponentMix of TransferFunction.h): rgb and the optical depth of one
// step of a sample whose components are v, each component's entry from its own table, mixed by
// mixComponentValues (SqPreIntegration.h). A non-finite component makes the sample transparent,
// as a NaN scalar.
SQ_SCENE_FUNCTION vec4 componentsEntry(SQ_SCENE_PARAM vec4 v)
{
  if (!isFiniteValue(v.x) || !isFiniteValue(v.y) || !isFiniteValue(v.z) || !isFiniteValue(v.w))
    return vec4(0.0f);
  const int rule = componentMix(SQ_SCENE_ONLY);
  vec4 entries[4];
  for (int j = 0; j < 4; ++j)
  {
    entries[j] = vec4(0.0f);
    if (j < componentCount(SQ_SCENE_ONLY) && mixReadsComponent(rule, j))
      entries[j] = componentTableEntry(SQ_SCENE j, v[j]);
  }
  return mixComponentValues(rule, componentCount(SQ_SCENE_ONLY), componentWeights(SQ_SCENE_ONLY), entries,
    clamp(vec3(v) * componentColorScale(SQ_SCENE_ONLY), 0.0f, 1.0f));
}

// Shading of independent components (as VTK's GPU ray cast mapper shades them): each
// component's colour lit by its own gradient (samplerComponentGradient, at the last
// samplerComponents point), then mixed as componentsEntry mixes them; `depth` is their mix's
// (positive). Dependent components are lit by the gradient of their opacity component, the
// sampler's own (vtkVolumeProperty).
SQ_SCENE_FUNCTION vec3 shadedComponentsColor(SQ_SCENE_PARAM vec4 v, float depth, vec3 viewDirection)
{
  vec3 lit = vec3(0.0f);
  for (int j = 0; j < componentCount(SQ_SCENE_ONLY); ++j)
  {
    const vec4 e = componentTableEntry(SQ_SCENE j, v[j]);
    const float d = componentWeights(SQ_SCENE_ONLY)[j] * e.a;
    if (d > 0.0f)
      lit += d * shadeColor(SQ_SCENE vec3(e), samplerComponentGradient(SQ_SCENE j), viewDirection);
  }
  return lit / depth;
}

// One sample at p in the sampler's cell, weighing `steps` steps (adaptive sampling), composited
// behind the ray's colour. True once the ray's opacity reaches early termination.
SQ_SCENE_HOT bool addSample(SQ_SCENE_PARAM SqVec3 p, vec3 viewDirection, SqIndex steps, float earlyTerminationOpacity,
  SQ_INOUT(RayOutcome) outcome)
{
  ++outcome.samples;
  vec4 entry;
  vec4 components = vec4(0.0f);
  if (componentMix(SQ_SCENE_ONLY) == SQ_MIX_ONE)
  {
    const float value = samplerValue(SQ_SCENE p);
    if (!isFiniteValue(value))
      return false; // NaN scalars are transparent
    entry = stepTableEntry(SQ_SCENE value);
  }
  else
  {
    components = samplerComponents(SQ_SCENE p);
    entry = componentsEntry(SQ_SCENE components);
  }
  if (!(entry.a > 0.0f))
    return false;
  float alpha = entry.a;
  // Adaptive sampling's table and the components' tables hold the optical depth of one step.
  if (SQ_K(Adaptive) != 0 || componentMix(SQ_SCENE_ONLY) != SQ_MIX_ONE)
    alpha = opacityOfDepth(entry.a * float(steps));
  vec3 rgb = vec3(entry);
  if (SQ_K(Shade) != 0 && componentMix(SQ_SCENE_ONLY) == SQ_MIX_INDEPENDENT)
    rgb = shadedComponentsColor(SQ_SCENE components, entry.a, viewDirection);
  else if (SQ_K(Shade) != 0)
    rgb = shadeColor(SQ_SCENE rgb, samplerGradient(SQ_SCENE_ONLY), viewDirection);
  outcome.color = compositeBehind(outcome.color, rgb, alpha);
  return outcome.color.a >= earlyTerminationOpacity;
}

#if defined(SQ_SPLIT_WALK) || defined(SQ_SPLIT_FINISH)
// The GPU's split walk (Traversal.glsl): a resumed ray's stopped sample k, from its locate on
// (its walk was done before it stopped), as traceSamples' loop takes it. True where the ray goes
// on at sample nextK; false where it ended (nothing ahead, opaque) or stopped again. Kept out of
// traceSamples' loop, which the one traversal kernel compiles unchanged: NVIDIA's compiler made
// that kernel 4x slower with a resume flag inside its loop (Bench/VULKAN_GPU.md).
SQ_SCENE_FUNCTION bool resumeStoppedSample(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, vec3 queryDirection,
  RayConstants constants, SqIndex k, SQ_INOUT(SqIndex) nextK, SQ_INOUT(SegmentState) segment,
  SQ_INOUT(RayOutcome) outcome)
{
  const Real t = Real(k) * constants.step;
  const SqVec3 p = origin + t * direction;
#ifdef SQ_SPLIT_WALK
  suspendBeforeQuery(k, nextK, segment, outcome, p, queryDirection); // stores the state; the answer waits
#endif
  const int found = locateSegment(SQ_SCENE t, p, origin, direction, queryDirection, constants.faceTolerance,
    segment, outcome);
  if (raySuspended || found == SQ_FOUND_NOTHING_AHEAD)
    return false;
  if (found == SQ_FOUND_OUTSIDE)
  {
    nextK = max(k + 1, firstSampleIndex(segment.cellAfterEntry, constants.step)); // the re-entry's first sample
    return true;
  }
  return !addSample(SQ_SCENE p, vec3(direction), nextK - k, constants.earlyTerminationOpacity, outcome);
}
#endif

SQ_SCENE_HOT RayOutcome traceSamples(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, Real tEnter, Real tExit,
  RayConstants constants)
{
  RayOutcome outcome = noOutcome();
  outcome.reachedMesh = true;
  const Real step = constants.step;
  const vec3 viewDirection = vec3(direction);
  const vec3 queryDirection = SQ_K(Method) == SQ_METHOD_POINT ? pointQueryDirection() : viewDirection;
  SqIndex k = firstSampleIndex(tEnter, step);
  // The next sample's index: k + 1 for fixed steps; adaptive sampling takes the macrocell's
  // stride. A sample's weight is the distance to the next one (in steps: nextK - k).
  SqIndex nextK = k + 1;
  MacrocellCursor macrocell;
  macrocell.index = 0xFFFFFFFFu;
  macrocell.exit = 0.0;
  macrocell.stride = 1;
  SegmentState segment = noSegment(); // segment query and hybrid
  int cell = -1;                      // point query: the last sample's cell
#if defined(SQ_SPLIT_WALK) || defined(SQ_SPLIT_FINISH)
  // The GPU's split walk: a stopped ray resumes at its stopped sample (the CPU traces each ray
  // whole, as the one traversal kernel does).
  if (resumeSuspendedRay(k, nextK, segment, outcome))
  {
    if (!resumeStoppedSample(SQ_SCENE origin, direction, queryDirection, constants, k, nextK, segment, outcome))
      return outcome;
    k = nextK;
  }
#endif
  for (;; k = nextK)
  {
    const Real t = Real(k) * step;
    if (t > tExit + SQ_BOUNDARY_SLACK * step)
      break;
    const SqVec3 p = origin + t * direction;
    nextK = k + 1;
    if (SQ_K(Adaptive) != 0)
    {
      if (!nextAdaptiveSample(SQ_SCENE origin, direction, p, t, step, k, macrocell, segment, nextK))
        continue;
    }
    if (SQ_K(Method) != SQ_METHOD_POINT)
    {
      // The calls with side effects stay out of && and ?: (explicit branches, whatever a compiler
      // makes of short-circuit evaluation).
      bool walked = false;
      if (SQ_K(Method) == SQ_METHOD_HYBRID && (segment.cell >= 0 ? t >= segment.end : segment.cellAfter >= 0))
        walked = walkToSample(SQ_SCENE t, origin, direction, constants.faceTolerance, true, segment, outcome);
      if (!walked && (segment.cell < 0 || t >= segment.end))
      {
        if (SQ_K(Method) == SQ_METHOD_HYBRID && leftForGood(SQ_SCENE t, constants.faceTolerance, segment))
          break;
#ifdef SQ_SPLIT_WALK
        if (suspendBeforeQuery(k, nextK, segment, outcome, p, queryDirection))
          return outcome; // stopped before its query
#endif
        const int found = locateSegment(SQ_SCENE t, p, origin, direction, queryDirection, constants.faceTolerance,
          segment, outcome);
#ifdef SQ_SPLIT_WALK
        if (raySuspended)
          return outcome; // the locate needed a second query: left to the finisher
#endif
        if (found == SQ_FOUND_NOTHING_AHEAD)
          break;
        if (found == SQ_FOUND_OUTSIDE)
        {
          // Outside the mesh: the hit is where the ray re-enters. On at the first sample at or
          // beyond it.
          nextK = max(k + 1, SqIndex(ceil(segment.cellAfterEntry / step - SQ_BOUNDARY_SLACK)));
          continue;
        }
      }
    }
    else
    {
      const int sampleCell = pointQueryCell(SQ_SCENE p, queryDirection, cell, constants.faceTolerance, outcome);
      if (sampleCell < 0)
        continue;
      cell = sampleCell;
    }
    if (addSample(SQ_SCENE p, viewDirection, nextK - k, constants.earlyTerminationOpacity, outcome))
      break;
  }
  return outcome;
}

// Exact integration of multi-component scalars over the current cell's stretch from..to: the
// components at both ends (a curved cell's stretch cut into pieces along which each component is
// nearly linear, as one component's), each piece integrated through every component's function
// (integrateComponents). A non-finite component makes the stretch transparent.
SQ_SCENE_FUNCTION void integrateComponentStretch(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, Real from, Real to,
  int cell, float curvedSegmentTolerance, SQ_INOUT(vec4) color)
{
  const vec4 first = samplerComponents(SQ_SCENE origin + from * direction);
  const vec4 end = samplerComponents(SQ_SCENE origin + to * direction);
  int pieces = 1;
  if (SQ_K(CellData) == 0 && cellShape(SQ_SCENE cell) != SQ_SHAPE_TETRAHEDRON)
  {
    const vec4 middle = samplerComponents(SQ_SCENE origin + Real(0.5) * (from + to) * direction);
    for (int k = 0; k < componentCount(SQ_SCENE_ONLY); ++k)
      pieces = max(pieces, curvedSegmentPieces(first[k], middle[k], end[k], curvedSegmentTolerance));
  }
  const vec4 both = first + end;
  if (!isFiniteValue(both.x) || !isFiniteValue(both.y) || !isFiniteValue(both.z) || !isFiniteValue(both.w))
    return;
  const float pieceLength = float(to - from) / float(pieces);
  vec4 va = first;
  for (int i = 1; i <= pieces; ++i)
  {
    vec4 vb = end;
    if (i < pieces)
      vb = samplerComponents(SQ_SCENE origin + (from + (to - from) * Real(i) / Real(pieces)) * direction);
    integrateComponents(SQ_SCENE va, vb, pieceLength, color);
    va = vb;
  }
}

SQ_SCENE_HOT RayOutcome traceSegments(SQ_SCENE_PARAM SqVec3 origin, SqVec3 direction, Real tEnter, Real tExit,
  RayConstants constants)
{
  RayOutcome outcome = noOutcome();
  outcome.reachedMesh = true;
  const vec3 queryDirection = vec3(direction);
  const Real faceTolerance = constants.faceTolerance;
  // Each query starts this far beyond the last exit face, inside the next cell: a query from on
  // the face could report that face again. A cell thinner than this along the ray is passed; the
  // stretch is integrated with the next cell.
  const Real nudge = Real(2.0) * faceTolerance;
  SegmentState segment = noSegment();
  Real t = firstExactDistance(tEnter, faceTolerance);
  Real from = t; // how far along the ray the integral has come
  // Point data: the value where the last segment ended, at `from`. A walk crosses a face the two
  // cells share (FaceSet matches faces by their vertices), on which both interpolate the same
  // vertex values: the next segment starts from it instead of evaluating the new cell there
  // again (a Newton solve in a hexahedron). NaN: none (after a query, which may have crossed a
  // crack, or a skipped stretch).
  float carried = SQ_NAN;
  for (int guard = 0; guard < SQ_MAX_SEGMENTS && t <= tExit; ++guard)
  {
    const SqVec3 p = origin + t * direction;
    bool walked = false;
    if (SQ_K(Method) == SQ_METHOD_HYBRID)
      walked = walkToSample(SQ_SCENE t, origin, direction, faceTolerance, false, segment, outcome);
    if (!walked && SQ_K(Method) == SQ_METHOD_HYBRID && leftForGood(SQ_SCENE t, faceTolerance, segment))
      break;
    int found = SQ_FOUND_IN_CELL;
    if (!walked)
      found = locateSegment(SQ_SCENE t, p, origin, direction, queryDirection, faceTolerance, segment, outcome);
    if (found == SQ_FOUND_NOTHING_AHEAD)
      break;
    if (found == SQ_FOUND_OUTSIDE)
    {
      // The integral resumes at the re-entry; the next query at least a nudge ahead, so that a
      // ray running along boundary faces, each re-entry found within a tolerance of the last,
      // cannot creep a tolerance per query.
      from = segment.cellAfterEntry;
      t = max(from, t + nudge);
      carried = SQ_NAN;
      continue;
    }
    const Real to = min(segment.end, tExit);
    if (!walked)
      carried = SQ_NAN;
    if (to > from && componentMix(SQ_SCENE_ONLY) != SQ_MIX_ONE)
    {
      ++outcome.samples;
      integrateComponentStretch(SQ_SCENE origin, direction, from, to, segment.cell, constants.curvedSegmentTolerance,
        outcome.color);
    }
    else if (to > from)
    {
      ++outcome.samples;
      float v0 = carried;
      if (SQ_K(CellData) != 0 || !isFiniteValue(carried))
        v0 = samplerValue(SQ_SCENE origin + from * direction);
      // A walked tetrahedron's end value from its exit face (exitFaceValue), without its setup.
      float v1 = SQ_NAN;
      if (SQ_K(CellData) == 0 && walked && to == segment.end)
        v1 = exitFaceValue(SQ_SCENE origin, direction, segment);
      if (!isFiniteValue(v1))
        v1 = samplerValue(SQ_SCENE origin + to * direction);
      carried = v1;
      // A curved cell's segment is cut into pieces along which the scalar is nearly linear.
      int pieces = 1;
      if (SQ_K(CellData) == 0 && cellShape(SQ_SCENE segment.cell) != SQ_SHAPE_TETRAHEDRON)
        pieces = curvedSegmentPieces(v0, samplerValue(SQ_SCENE origin + Real(0.5) * (from + to) * direction), v1,
          constants.curvedSegmentTolerance);
      if (isFiniteValue(v0) && isFiniteValue(v1)) // NaN scalars are transparent
      {
        const float segmentLength = float(to - from);
        float va = v0;
        for (int i = 1; i <= pieces; ++i)
        {
          float vb = v1;
          if (i < pieces)
            vb = samplerValue(SQ_SCENE origin + (from + (to - from) * Real(i) / Real(pieces)) * direction);
          integrateSegment(SQ_SCENE va, vb, segmentLength / float(pieces), outcome.color);
          va = vb;
        }
      }
    }
    from = max(from, to);
    if (to >= tExit || outcome.color.a >= constants.earlyTerminationOpacity)
      break;
    t = max(t, segment.end) + nudge;
  }
  return outcome;
}

SQ_TRAVERSAL_END

#endif // SQ_RAY_LOOPS_H
