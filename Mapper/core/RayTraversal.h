// The CPU traversal's entry points: one primary ray with point query, segment query or the
// hybrid walk, sampled (traceRay) or integrated exactly (traceRayExact), front-to-back
// emission-absorption compositing and early ray termination (Documentation/ARCHITECTURE.md, "The
// traversal methods and what they guarantee").
//
// The traversal itself is written once for both cores, in Shaders/ (SqCellExits.h,
// SqCellSearch.h, SqSegments.h, SqRayLoops.h), against a scene (traversal/CpuScene.h here: the
// mesh's accessors, a `Query` callable that returns the closest face hit from a point along a
// direction, and the sampler): the Embree backend passes its BVH query, tests can pass a
// brute-force double-precision one. The kernel is a template on the scalar centering, the method,
// the sampling and shading, so that each combination compiles to a kernel that does only its own
// work (Documentation/ARCHITECTURE.md, "Only the effects a scene calls for"). What stays here: the
// ray's clipping to the mesh and the packets' look-ahead of the first query.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "Camera.h"
#include "traversal/CpuScene.h"
// The traversal written once (after the scene's accessors, which its calls find).
#include "SqRayLoops.h"

namespace sq
{

template <ScalarCentering Centering, TraversalMethod Method, Sampling Mode, bool Shade, bool Multi, class Query>
RayOutcome traceRay(const TraversalContext& context, const Query& query, const Ray& ray, double maxDistance,
  CellSampler<Centering>& sampler);
template <ScalarCentering Centering, TraversalMethod Method, bool Multi, class Query>
RayOutcome traceRayExact(const TraversalContext& context, const Query& query, const Ray& ray, double maxDistance,
  CellSampler<Centering>& sampler);

/// The stretch of the ray inside the mesh's bounding box, beyond ray.nearDistance and before
/// `maxDistance` (the far plane or opaque geometry), cut by the clipping planes
/// (Shaders/SqRayLoops.h clipRay); false when there is none.
inline bool clipRayToMesh(
  const TraversalContext& context, const Ray& ray, double maxDistance, double& tEnter, double& tExit)
{
  return traversal::clipRay(traversal::FrameScene{ *context.geometry, context }, ray.origin, ray.direction,
    ray.nearDistance, maxDistance, tEnter, tExit);
}

/// The constants of a frame's rays, as the shared loops take them.
inline traversal::RayConstants rayConstants(const TraversalContext& context)
{
  traversal::RayConstants constants;
  constants.step = context.step;
  constants.faceTolerance = context.faceTolerance;
  constants.earlyTerminationOpacity = context.earlyTerminationOpacity;
  constants.curvedSegmentTolerance = context.transfer ? static_cast<float>(context.transfer->scalarTolerance()) : 0.0f;
  return constants;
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
    t = traversal::firstExactDistance(tEnter, context.faceTolerance);
    return t <= tExit;
  }
  t = static_cast<double>(traversal::firstSampleIndex(tEnter, context.step)) * context.step;
  return t <= tExit + SQ_BOUNDARY_SLACK * context.step;
}

/// Sampling::Fixed takes a sample every step; Sampling::Adaptive asks the macrocells. Shade: each
/// sample's colour lit by its gradient (Shading). The traversal loop is inlined into the
/// backend's pixel loop and the rare recovery paths are kept out of it (SqCellSearch.h): with
/// them inlined GCC stopped inlining the loop, 20% slower on bluntfin_tet. Multi: multi-component
/// scalars (TraversalContext::componentMix).
template <ScalarCentering Centering, TraversalMethod Method, Sampling Mode, bool Shade, bool Multi, class Query>
inline RayOutcome traceRay(const TraversalContext& context, const Query& query, const Ray& ray, double maxDistance,
  CellSampler<Centering>& sampler)
{
  double tEnter, tExit;
  if (!clipRayToMesh(context, ray, maxDistance, tEnter, tExit))
  {
    return RayOutcome{};
  }
  const traversal::CpuScene<Centering, Method, Mode, Shade, Query, Multi> scene{ *context.geometry, context, query,
    sampler };
  return traversal::traceSamples(scene, ray.origin, ray.direction, tEnter, tExit, rayConstants(context));
}

/// Integration::Exact along one ray (segment query or hybrid): one query per cell crossed (the
/// hybrid method walks where it can), each cell's segment integrated in closed form.
template <ScalarCentering Centering, TraversalMethod Method, bool Multi, class Query>
inline RayOutcome traceRayExact(const TraversalContext& context, const Query& query, const Ray& ray,
  double maxDistance, CellSampler<Centering>& sampler)
{
  double tEnter, tExit;
  if (!clipRayToMesh(context, ray, maxDistance, tEnter, tExit))
  {
    return RayOutcome{};
  }
  const traversal::CpuScene<Centering, Method, Sampling::Fixed, false, Query, Multi> scene{ *context.geometry, context,
    query, sampler };
  return traversal::traceSegments(scene, ray.origin, ray.direction, tEnter, tExit, rayConstants(context));
}

} // namespace sq
