// The query and the launch of the ray-tracing-pipeline variant (TraversePipeline.rgen and the
// split walk's TraverseSplitQuery.rgen, TraverseSplitFinish.rgen): an opaque traceRayEXT and,
// where it answers an entry face, one whose any-hit shader ignores entry faces, for the same tie
// rule as the ray-query path (TraverseRayQuery.comp).
#include "Payload.glsl"

layout(location = 0) rayPayloadEXT QueryPayload payload;

// The nearest face beyond tMin whatever its side: an opaque trace skips the any-hit shader,
// and its closest-hit shader records the face.
QueryHit nearestFace(vec3 origin, vec3 direction, float tMin)
{
  payload = QueryPayload(-1.0, 0u);
  traceRayEXT(faceStructure, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 0, origin, tMin, direction, 3.0e38, 0);
  return QueryHit(payload.exitDistance >= 0.0, payload.exitDistance, payload.exitTriangle);
}

// Opaque first, then the tie rule only for an entry face (TraverseRayQuery.comp says why).
QueryHit queryFace(vec3 origin, vec3 direction)
{
  const QueryHit closest = nearestFace(origin, direction, 0.0);
#ifdef SQ_LOST_RAY_REPORT
  lostQueryBits = closest.hit ? 1u : 0u;
  lostQueryDistance = closest.hit ? closest.distance : -1.0;
#endif
  if (!needsTieRule(closest, origin, direction)) // SqSegments.h
    return closest;
  ++tieRuleQueries;
  // The nearest exit face within the tolerance of the entry face (tieRuleRange); the entry face
  // wins unless an exit face comes within the tolerance of it.
  payload = QueryPayload(-1.0, 0u);
  const vec2 range = tieRuleRange(closest, frame.faceTolerance); // SqSegments.h
  traceRayEXT(faceStructure, gl_RayFlagsNoOpaqueEXT, 0xFF, 0, 0, 0, origin, range.x, direction, range.y, 0);
#ifdef SQ_LOST_RAY_REPORT
  lostQueryBits |= 2u | (payload.exitDistance >= 0.0 ? 4u : 0u);
#endif
  const QueryHit exit = QueryHit(payload.exitDistance >= 0.0, payload.exitDistance, payload.exitTriangle);
  return tieRuleAnswer(closest, exit, frame.faceTolerance); // SqSegments.h
}

// The pixel of this invocation: the launch's own coordinates, or, with TiledLaunch, invocation i
// of a one-row launch is pixel i % 64 of tile i / 64, the tiles in rows across the image, so
// that each 32 consecutive invocations (a warp, where the driver groups them in order) are an
// 8 x 4 block of neighbouring rays rather than 32 pixels of one row.
uvec2 launchPixel()
{
  if (TiledLaunch == 0)
    return gl_LaunchIDEXT.xy;
  const uint tileArea = SQ_LAUNCH_TILE * SQ_LAUNCH_TILE;
  const uint i = gl_LaunchIDEXT.x, tile = i / tileArea, within = i % tileArea;
  const uint tilesAcross = (frame.width + SQ_LAUNCH_TILE - 1) / SQ_LAUNCH_TILE;
  return uvec2((tile % tilesAcross) * SQ_LAUNCH_TILE + within % SQ_LAUNCH_TILE,
    (tile / tilesAcross) * SQ_LAUNCH_TILE + within / SQ_LAUNCH_TILE);
}
