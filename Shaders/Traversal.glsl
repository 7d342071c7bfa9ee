// One primary ray per pixel on the GPU. The traversal itself is written once for both cores
// (SqCellExits.h, SqCellSearch.h, SqSegments.h, SqRayLoops.h, through SqLanguage.h); this file
// gives it, in the order the CPU's scene does (Mapper/core/traversal/CpuScene.h), what differs:
// the mesh's accessors (Bindings.glsl, over the buffers), the query (queryFace, which the
// including shader defines with a ray query or a ray-tracing pipeline), the sampler in float,
// the frame's tables, and the pixel's ray (tracePixel). What stays mirrored and why:
// Documentation/ARCHITECTURE.md, "Where the CPU and the GPU mirror each other".

#include "SqCellShapes.h"
#include "SqInterpolation.h"
#include "SqCompositing.h"
#include "SqPreIntegration.h"
#include "SqRayBox.h"
#include "SqTraversalTypes.h"

// ---- the query ----

// The closest face hit with the tie rule, each variant's (TraverseRayQuery.comp,
// TraversePipeline.rgen).
QueryHit queryFace(vec3 origin, vec3 direction);

// Queries of this ray asked again with the tie rule (queryFace counts them).
uint tieRuleQueries = 0u;

#ifdef SQ_PHASE_CLOCKS
// The diagnostic build (CMake SQ_PHASE_CLOCKS): the subgroup's clock ticks this pixel spent in
// its queries, against its whole traversal (tracePixel writes both; VulkanFrame.cxx sums them).
uint queryTicks = 0u;
#endif

// ---- the split walk ----
// Where the device has ray-tracing pipelines but no ray queries (NVIDIA's data-centre GPUs), a
// kernel that traces rays runs the walk itself about 3x slower than a compute kernel does (the
// same walk, its queries replayed: 46 against 14.8 fps, 35M tetrahedra, 1024 x 1024, an NVIDIA
// H200; Bench/VULKAN_GPU.md). So the hybrid method's sampled frame is split: a compute kernel
// (TraverseSplitWalk.comp) walks each ray until it needs a query, stores the sample loop's
// state there (SuspendedRay) and stops; a ray-tracing kernel (TraverseSplitQuery.rgen) answers
// the stopped rays' queries; the compute kernel resumes them, a few rounds; the rays still
// stopped then are finished by the traversal kernel compiled as the finisher (queries traced as
// usual), as is a ray whose one locate needs a second query (recoverCell's). The state is the
// loop's before the query, so a resumed ray does what an unbroken one does (VulkanFrame.cxx
// dispatches the passes; SQ_RAY_* of SqShared.h).
// The walker is compiled with SQ_SPLIT_WALK, the finisher (TraverseSplitFinish.rgen) with
// SQ_SPLIT_FINISH; the one traversal kernel with neither, unchanged.
uint splitPixel = 0u;          // this invocation's pixel
bool splitAnswerReady = false; // a resumed ray's answered query waits for closestFace
QueryHit splitAnswer;
bool raySuspended = false;     // the walker stopped this ray: tracePixel writes nothing

// The query the traversal asks (SqCellSearch.h, SqSegments.h).
QueryHit closestFace(vec3 origin, vec3 direction)
{
#if defined(SQ_SPLIT_WALK)
  // The walker traces nothing: the answer of the query it stopped for, once; a second query in
  // the same locate leaves the ray to the finisher.
  if (splitAnswerReady)
  {
    splitAnswerReady = false;
    return splitAnswer;
  }
  rayStatus[splitPixel] = SQ_RAY_ABANDONED;
  raySuspended = true;
  return QueryHit(false, 0.0, 0u);
#elif defined(SQ_PHASE_CLOCKS)
  const uint start = clock2x32ARB().x;
  const QueryHit hit = queryFace(origin, direction);
  queryTicks += clock2x32ARB().x - start;
  return hit;
#else
  return queryFace(origin, direction);
#endif
}

#ifdef SQ_LOST_RAY_REPORT
// The diagnostic build (CMake SQ_LOST_RAY_REPORT): a pixel whose ray is lost hands back, instead
// of its colour and counters, what its first lost query saw (VulkanFrame.cxx prints it).
// queryFace sets lostQueryBits: 1 the opaque query hit a face, 2 the tie-rule query was asked,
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

// ---- the sampler of one cell, in float (the CPU's in double: CellSampler.h) ----

struct CellSamplerState
{
  int shape;
  vec3 vertices[8];
  float values[8];
  float low, high, cellValue; // cellValue: cell data's one value
  bool allFinite; // every vertex value finite
  vec3 gradient;
  vec3 pcoords;
  bool affine; // a parallelepiped or straight prism: pcoords from inverseRows, no Newton
  vec3 inverseRows[3];
  // The cell whose setup waits for the first samplerValue (CellSampler::prepare): exact
  // integration along a walk takes a tetrahedron's values from its faces (exitFaceValue) and
  // never asks most cells for one. -1: set up.
  int pendingCell;
};

CellSamplerState cellSampler;

// Multi-component scalars (ComponentMix not SQ_MIX_ONE): each vertex's components, their range,
// and in a tetrahedron their gradients (row a: every component's derivative along axis a); cell
// data's one tuple. A variable of its own, which one component's kernels never touch.
struct ComponentSamplerState
{
  vec4 values[8];
  vec4 low, high;
  vec4 gradientRows[3];
  bool allFinite;
};

ComponentSamplerState componentSampler;

// Component k of the cell's vertex values, as the shared interpolation functions take them (0
// past the cell's vertices: no value is read that the setup did not write).
void componentValuesOf(int k, out float f[8])
{
  const int n = vertexCount(cellSampler.shape);
  for (int i = 0; i < 8; ++i)
    f[i] = i < n ? componentSampler.values[i][k] : 0.0;
}

// samplerSetUp's part for the components (CellSampler::setUpComponents).
void samplerSetUpComponents(int cell, int n)
{
  if (CellData != 0)
  {
    componentSampler.values[0] = componentsAt(cell);
    return;
  }
  componentSampler.low = vec4(1e38);
  componentSampler.high = vec4(-1e38);
  componentSampler.allFinite = true;
  for (int i = 0; i < n; ++i)
  {
    const vec4 v = componentsAt(cellVertex(cell, i));
    componentSampler.values[i] = v;
    componentSampler.low = min(componentSampler.low, v);
    componentSampler.high = max(componentSampler.high, v);
    componentSampler.allFinite = componentSampler.allFinite && isFiniteValue(v.x) && isFiniteValue(v.y) &&
      isFiniteValue(v.z) && isFiniteValue(v.w);
  }
  if (cellSampler.shape == SQ_SHAPE_TETRAHEDRON)
  {
    for (int k = 0; k < 4; ++k)
    {
      float f[8];
      componentValuesOf(k, f);
      const vec3 g = tetrahedronGradient(cellSampler.vertices, f);
      componentSampler.gradientRows[0][k] = g.x;
      componentSampler.gradientRows[1][k] = g.y;
      componentSampler.gradientRows[2][k] = g.z;
    }
  }
}

void samplerPrepare(int cell)
{
  cellSampler.pendingCell = cell;
}

// CellSampler::setUp: the cell's vertices and values, and its gradient or its affine inverse.
void samplerSetUp(int cell)
{
  if (CellData != 0)
  {
    cellSampler.cellValue = scalarAt(cell);
    if (ComponentMix != SQ_MIX_ONE)
      samplerSetUpComponents(cell, 0);
    return;
  }
  cellSampler.shape = cellShape(cell);
  const int n = vertexCount(cellSampler.shape);
  cellSampler.low = 1e38;
  cellSampler.high = -1e38;
  cellSampler.allFinite = true;
  for (int i = 0; i < n; ++i)
  {
    const int id = cellVertex(cell, i);
    cellSampler.vertices[i] = meshPoint(id);
    cellSampler.values[i] = scalarAt(id);
    cellSampler.low = min(cellSampler.low, cellSampler.values[i]);
    cellSampler.high = max(cellSampler.high, cellSampler.values[i]);
    cellSampler.allFinite = cellSampler.allFinite && isFiniteValue(cellSampler.values[i]);
  }
  if (cellSampler.shape == SQ_SHAPE_TETRAHEDRON)
    cellSampler.gradient = tetrahedronGradient(cellSampler.vertices, cellSampler.values);
  else
  {
    cellSampler.pcoords = parametricCenter(cellSampler.shape);
    // Float: a box's corners rounded to float twist it by a few 1e-7 of the coordinates, which
    // lie up to the mesh's size from its origin; 1e-5 of the cell, Newton's own float tolerance.
    cellSampler.affine = affineCellInverse(cellSampler.shape, cellSampler.vertices, 1e-5, cellSampler.inverseRows);
  }
  if (ComponentMix != SQ_MIX_ONE)
    samplerSetUpComponents(cell, n);
}

// The setup samplerPrepare deferred, on the first value or gradient asked in the cell.
void samplerSetUpPending()
{
  if (cellSampler.pendingCell >= 0)
  {
    samplerSetUp(cellSampler.pendingCell);
    cellSampler.pendingCell = -1;
  }
}

// The parametric point of p in a cell other than a tetrahedron (the affine inverse, or Newton's
// iteration, SqInterpolation.h, warm-started from the previous sample; float precision: updates
// under 1e-5 parametric units, the float counterpart of the CPU's 1e-10 in double, singular below
// 1e-7 of the columns' lengths, at most 12 iterations).
void samplerLocate(vec3 p)
{
  if (cellSampler.affine)
    cellSampler.pcoords = affineParametricPoint(cellSampler.shape, cellSampler.inverseRows, cellSampler.vertices[0], p);
  else
  {
    int iterations;
    bool converged;
    cellSampler.pcoords = invertCellMap(cellSampler.shape, cellSampler.vertices, p, cellSampler.pcoords, 1e-5, 1e-7, 12,
      false, iterations, converged);
  }
}

float samplerValue(vec3 p)
{
  samplerSetUpPending();
  if (CellData != 0)
    return cellSampler.cellValue;
  if (!cellSampler.allFinite)
    return SQ_NAN; // a non-finite vertex value, skipped
  if (cellSampler.shape == SQ_SHAPE_TETRAHEDRON)
    return clamp(cellSampler.values[0] + dot(cellSampler.gradient, p - cellSampler.vertices[0]), cellSampler.low, cellSampler.high);
  samplerLocate(p);
  return clamp(interpolate(cellSampler.shape, cellSampler.values, cellSampler.pcoords), cellSampler.low, cellSampler.high);
}

// CellSampler::components: a multi-component sample's components at p, each interpolated as
// samplerValue interpolates and clamped to its vertices' range; NaN where a vertex's component
// is not finite (the sample is then transparent).
vec4 samplerComponents(vec3 p)
{
  samplerSetUpPending();
  if (CellData != 0)
    return componentSampler.values[0];
  if (!componentSampler.allFinite)
    return vec4(SQ_NAN);
  vec4 v;
  if (cellSampler.shape == SQ_SHAPE_TETRAHEDRON)
  {
    const vec3 d = p - cellSampler.vertices[0];
    v = componentSampler.values[0] + d.x * componentSampler.gradientRows[0] + d.y * componentSampler.gradientRows[1] +
      d.z * componentSampler.gradientRows[2];
  }
  else
  {
    samplerLocate(p);
    for (int k = 0; k < 4; ++k)
    {
      float f[8];
      componentValuesOf(k, f);
      v[k] = interpolate(cellSampler.shape, f, cellSampler.pcoords);
    }
  }
  return clamp(v, componentSampler.low, componentSampler.high);
}

// Component k's gradient at the last samplerComponents point (samplerGradient's rule).
vec3 samplerComponentGradient(int k)
{
  if (CellData != 0)
    return vec3(0.0);
  samplerSetUpPending();
  if (cellSampler.shape == SQ_SHAPE_TETRAHEDRON)
    return vec3(componentSampler.gradientRows[0][k], componentSampler.gradientRows[1][k], componentSampler.gradientRows[2][k]);
  float f[8];
  componentValuesOf(k, f);
  return interpolantGradient(cellSampler.shape, cellSampler.vertices, f, cellSampler.pcoords);
}

// The interpolant's gradient at the last samplerValue point (CellSampler::gradient): constant in
// a tetrahedron, J^-T times the parametric gradient elsewhere; asked before any value in the
// cell, it sets the cell up, never answers with the previous cell's.
vec3 samplerGradient()
{
  if (CellData != 0)
    return vec3(0.0);
  samplerSetUpPending();
  if (cellSampler.shape == SQ_SHAPE_TETRAHEDRON)
    return cellSampler.gradient;
  return interpolantGradient(cellSampler.shape, cellSampler.vertices, cellSampler.values, cellSampler.pcoords);
}

// ---- the frame's tables ----

vec3 pointQueryDirection()
{
  return frame.pointQueryDirection.xyz;
}

vec4 stepTableEntry(float value)
{
  return lookupStepTable(tableCoordinate(value, frame.tableScalarMin, frame.tableEntriesPerUnit, frame.tableLastEntry),
    int(frame.tableLastEntry), 0);
}

// Multi-component scalars (ComponentStepTables of TransferFunction.h, FrameParams).
int componentMix()
{
  return ComponentMix;
}

int componentCount()
{
  return int(frame.componentMix.x);
}

vec4 componentTableEntry(int j, float value)
{
  const vec4 table = frame.componentTables[j];
  return lookupStepTable(tableCoordinate(value, table.x, table.y, table.z), int(table.z), int(table.w));
}

vec4 componentWeights()
{
  return frame.componentWeights;
}

float componentColorScale()
{
  return frame.componentMix.y;
}

// ComponentTransfers::integrate: the segment of length `len` along which every component goes
// linearly from s0 to s1.
void integrateComponents(vec4 s0, vec4 s1, float len, inout vec4 color)
{
  vec4 x0 = vec4(0.0), x1 = vec4(0.0);
  ivec4 entryFirst = ivec4(0);
  for (int j = 0; j < componentCount(); ++j)
  {
    const vec4 table = frame.componentTables[j];
    x0[j] = tableCoordinate(s0[j], table.x, table.y, table.z);
    x1[j] = tableCoordinate(s1[j], table.x, table.y, table.z);
    entryFirst[j] = int(table.w);
  }
  const float scale = componentColorScale();
  color = integrateComponentSegment(ComponentMix, componentCount(), frame.componentWeights, x0, x1,
    ivec4(frame.componentKnots), entryFirst, clamp(s0.rgb * scale, 0.0, 1.0), clamp(s1.rgb * scale, 0.0, 1.0), len, color);
}

// Shading::apply of RenderTypes.h, in float: the loop over the frame's lights.
vec3 shadeColor(vec3 c, vec3 gradient, vec3 viewDirection)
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

vec3 boundsLower()
{
  return frame.boundsLower.xyz;
}

vec3 boundsUpper()
{
  return frame.boundsUpper.xyz;
}

int clipPlaneCount()
{
  return ClipPlanes; // a specialization constant: no loop where the frame has no planes
}

vec3 clipPlaneNormal(int i)
{
  return frame.clipPlanes[i].xyz;
}

float clipPlaneOffset(int i)
{
  return frame.clipPlanes[i].w;
}

vec3 macrocellLower()
{
  return frame.macrocellLower.xyz;
}

vec3 macrocellSize()
{
  return frame.macrocellSize.xyz;
}

vec3 macrocellDims()
{
  return frame.macrocellDims.xyz;
}

int macrocellStride(uint index)
{
  return int(macrocellStrides[index]);
}

// PiecewiseLinearTransfer::integrate: the segment of length `len` along which the scalar goes
// linearly from s0 to s1.
void integrateSegment(float s0, float s1, float len, inout vec4 color)
{
  const float x0 = tableCoordinate(s0, frame.transferScalarMin, frame.transferEntriesPerUnit, frame.transferLastEntry);
  const float x1 = tableCoordinate(s1, frame.transferScalarMin, frame.transferEntriesPerUnit, frame.transferLastEntry);
  color = integrateLinearSegment(x0, x1, len, color);
}

// ---- the traversal, written once ----

#include "SqCellExits.h"
#include "SqCellSearch.h"
#include "SqSegments.h"

#if defined(SQ_SPLIT_WALK) || defined(SQ_SPLIT_FINISH)
// The split walk's state (SuspendedRay, SqShared.h): the sample loop's k and next k, its
// segment state and the outcome so far, restored where the pixel's ray was stopped (true), with
// the answer of its query where the query pass gave one. The sampler sets the cell up again.
bool resumeSuspendedRay(inout int k, inout int nextK, inout SegmentState segment, inout RayOutcome outcome)
{
  const uint status = rayStatus[splitPixel];
  if (status == SQ_RAY_FRESH)
    return false;
  const SuspendedRay r = suspendedRays[splitPixel];
  outcome.color = r.color;
  outcome.queries = r.counts.x;
  outcome.samples = r.counts.y;
  outcome.cellsCrossed = r.counts.z;
  outcome.walkedCells = r.counts.w;
  outcome.reachedMesh = (r.loop.z & 1) != 0;
  outcome.lost = (r.loop.z & 2) != 0;
  tieRuleQueries = uint(r.loop.w);
  k = r.loop.x;
  nextK = r.loop.y;
  segment.cell = r.segmentIds.x;
  segment.cellAfter = r.segmentIds.y;
  segment.endFace = uint(r.segmentIds.z);
  segment.exitClear = r.segmentIds.w != 0;
  segment.end = r.segmentDistances.x;
  segment.cellAfterEntry = r.segmentDistances.y;
  segment.queriedFrom = r.segmentDistances.z;
  if (segment.cell >= 0)
    samplerPrepare(segment.cell);
  if (status == SQ_RAY_ANSWERED)
  {
    splitAnswerReady = true;
    splitAnswer = QueryHit(r.answer.x != 0u, uintBitsToFloat(r.answer.w), r.answer.y);
    tieRuleQueries += r.answer.z;
  }
  return true;
}

// The walker, before each query: the loop's state stored (what the finisher resumes from if the
// locate needs a second query); true, the ray stopped, unless the query's answer is waiting.
bool suspendBeforeQuery(int k, int nextK, SegmentState segment, RayOutcome outcome, vec3 origin, vec3 direction)
{
  suspendedRays[splitPixel].color = outcome.color;
  suspendedRays[splitPixel].counts = uvec4(outcome.queries, outcome.samples, outcome.cellsCrossed, outcome.walkedCells);
  suspendedRays[splitPixel].loop = ivec4(k, nextK, (outcome.reachedMesh ? 1 : 0) | (outcome.lost ? 2 : 0),
    int(tieRuleQueries));
  suspendedRays[splitPixel].segmentIds = ivec4(segment.cell, segment.cellAfter, int(segment.endFace),
    segment.exitClear ? 1 : 0);
  suspendedRays[splitPixel].segmentDistances = vec4(segment.end, segment.cellAfterEntry, segment.queriedFrom, 0.0);
  if (splitAnswerReady)
    return false;
  suspendedRays[splitPixel].queryOrigin = vec4(origin, 0.0);
  suspendedRays[splitPixel].queryDirection = vec4(direction, 0.0);
  rayStatus[splitPixel] = SQ_RAY_PENDING;
  raySuspended = true;
  return true;
}
#endif

#include "SqRayLoops.h"

// ---- the pixel's ray ----

vec3 unproject(vec2 ndc, float z)
{
  const vec4 p = frame.ndcToLocal * vec4(ndc, z, 1.0);
  return p.xyz / p.w;
}

// The pixel's ray (from the near and far points the host computed in double), clipped to the
// mesh and to opaque geometry, traced (EmbreeBackend's pixel loop and traceRay on the CPU), and
// its colour and counters written.
void tracePixel(uvec2 pixelXY)
{
  const uint width = frame.width, height = frame.height;
  if (pixelXY.x >= width || pixelXY.y >= height)
    return;
#ifdef SQ_PHASE_CLOCKS
  const uint pixelStart = clock2x32ARB().x;
#endif
  const uint pixel = pixelXY.y * width + pixelXY.x;
  splitPixel = pixel;
  // The split walk: the walker takes fresh and answered rays, the finisher the stopped ones.
#if defined(SQ_SPLIT_WALK)
  const uint status = rayStatus[pixel];
  if (status != SQ_RAY_FRESH && status != SQ_RAY_ANSWERED)
    return;
#elif defined(SQ_SPLIT_FINISH)
  const uint status = rayStatus[pixel];
  if (status != SQ_RAY_PENDING && status != SQ_RAY_ABANDONED)
    return;
#endif
  const vec2 ndc = 2.0 * (vec2(pixelXY) + 0.5) / vec2(width, height) - 1.0;
  const vec2 centre = vec2(pixelXY) + 0.5;
  const vec3 nearPoint = frame.nearCorner.xyz + centre.x * frame.nearDx.xyz + centre.y * frame.nearDy.xyz;
  const vec3 span = frame.farCorner.xyz + centre.x * frame.farDx.xyz + centre.y * frame.farDy.xyz - nearPoint;
  const float farDistance = length(span);
  const vec3 direction = farDistance > 0.0 ? span / farDistance : vec3(0.0, 0.0, -1.0);
  float maxDistance = farDistance;
  if (HasDepth != 0)
    maxDistance = min(maxDistance, dot(unproject(ndc, depthNdc[pixel]) - nearPoint, direction));
  // Jittering (EmbreeBackend's setUpRow): the origin moved back by the pixel's fraction of a
  // step, distances measured from there.
  const float back = Jitter != 0 ? sampleJitter(pixelXY.x, pixelXY.y) * frame.step : 0.0;
  const vec3 origin = nearPoint - back * direction;
  maxDistance += back;

  cellSampler.pendingCell = -1;
  RayOutcome outcome = noOutcome();
  float tEnter, tExit;
  if (clipRay(origin, direction, back, maxDistance, tEnter, tExit))
  {
    RayConstants constants;
    constants.step = frame.step;
    constants.faceTolerance = frame.faceTolerance;
    constants.earlyTerminationOpacity = frame.earlyTerminationOpacity;
    constants.curvedSegmentTolerance = frame.curvedSegmentTolerance;
    if (Exact != 0)
      outcome = traceSegments(origin, direction, tEnter, tExit, constants);
    else
      outcome = traceSamples(origin, direction, tEnter, tExit, constants);
  }
#if defined(SQ_SPLIT_WALK) || defined(SQ_SPLIT_FINISH)
  if (raySuspended)
    return;
  rayStatus[pixel] = SQ_RAY_DONE;
#endif
  uvec3 counts = uvec3(outcome.queries, outcome.samples, outcome.cellsCrossed);
#ifdef SQ_LOST_RAY_REPORT
  if (lostRecorded)
  {
    outcome.color = lostColor;
    counts = lostCounts;
  }
#endif
  color[pixel] = outcome.color;
  // PixelCounts.w (SqShared.h): reached the mesh, lost, tie-rule queries in bits 2-15 and walked
  // cells in bits 16-31, each saturating.
  const uint flags = (outcome.reachedMesh ? 1u : 0u) | (outcome.lost ? 2u : 0u) | min(tieRuleQueries, 0x3FFFu) << 2 |
    min(outcome.walkedCells, 0xFFFFu) << 16;
  pixelCounts[pixel].counts = uvec4(counts, flags);
#ifdef SQ_PHASE_CLOCKS
  pixelClocks[pixel] = uvec2(queryTicks, clock2x32ARB().x - pixelStart);
#endif
}
