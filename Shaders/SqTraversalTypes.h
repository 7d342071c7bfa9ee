// What the traversal's shared headers and both cores' ray loops hand each other: a query's
// answer, one ray's outcome, the constants of a frame's rays. Compiles as C++ (namespace
// sq::traversal, Real double) and as GLSL (Real float) through SqLanguage.h.
//
// The traversal's files, in the order both cores include them (Documentation/ARCHITECTURE.md,
// "Where the CPU and the GPU mirror each other"):
//   the scene's accessors     the mesh, the query, the sampler: Mapper/core/traversal/CpuScene.h
//                             (C++) and Shaders/Bindings.glsl, Traversal.glsl (GLSL), mirrored
//   SqTraversalTypes.h        these types
//   SqCellExits.h             one cell: where a ray leaves it, whether it holds a point
//   SqCellSearch.h            the cell holding a point when a query named the wrong one
//   SqSegments.h              segment query's state along a ray: locate, walk, the exit's value
//   SqRayLoops.h              the entry points: a ray's samples (traceSamples) or its segments
//                             integrated in closed form (traceSegments)
#ifndef SQ_TRAVERSAL_TYPES_H
#define SQ_TRAVERSAL_TYPES_H

#include "SqCellShapes.h" // and the names of sq::shared (SqLanguage.h)
#include "SqLanguage.h"
#include "SqShared.h"

#ifdef __cplusplus
#define SQ_NAN (std::numeric_limits<float>::quiet_NaN())
#else
#define SQ_NAN uintBitsToFloat(0x7fc00000u)
#endif

SQ_TRAVERSAL_BEGIN

// The closest face hit of one query ray.
struct QueryHit
{
  bool hit SQ_INIT(false);
  float distance SQ_INIT(0.0f); // from the query's origin
  uint triangle SQ_INIT(0u);    // the face set's triangle
};

// What one ray did: its colour (premultiplied RGBA) and what RenderStats counts of it.
struct RayOutcome
{
  vec4 color SQ_INIT(vec4(0.0f));
  uint queries SQ_INIT(0u);
  uint samples SQ_INIT(0u);      // samples taken, or segments integrated (exact integration)
  uint cellsCrossed SQ_INIT(0u); // segments of the ray spent in one cell
  uint walkedCells SQ_INIT(0u);  // hybrid: cells entered through an exit face, not by a query
  bool reachedMesh SQ_INIT(false);
  bool lost SQ_INIT(false);      // a query from inside a cell found no face (RenderStats::lostRays)
};

// The constants of a frame's rays.
struct RayConstants
{
  Real step;                     // the step (fixed sampling) or the minimum step (adaptive), local units
  Real faceTolerance;            // MeshGeometry::faceTolerance()
  float earlyTerminationOpacity; // a ray stops once its opacity reaches this
  float curvedSegmentTolerance;  // exact integration: PiecewiseLinearTransfer::scalarTolerance()
};

// Adaptive sampling: the macrocell a ray is in, where the ray leaves it and its stride.
struct MacrocellCursor
{
  uint index SQ_INIT(0xFFFFFFFFu);
  Real exit SQ_INIT(0.0);
  int stride SQ_INIT(1); // in minimum steps; 0 where nothing in it is visible (MacrocellGrid::Empty)
};

// A ray that has done nothing yet.
SQ_FUNCTION RayOutcome noOutcome()
{
  RayOutcome outcome;
  outcome.color = vec4(0.0f);
  outcome.queries = 0u;
  outcome.samples = 0u;
  outcome.cellsCrossed = 0u;
  outcome.walkedCells = 0u;
  outcome.reachedMesh = false;
  outcome.lost = false;
  return outcome;
}

SQ_FUNCTION bool isFiniteValue(float v)
{
  return !isnan(v) && !isinf(v);
}

SQ_TRAVERSAL_END

#endif // SQ_TRAVERSAL_TYPES_H
