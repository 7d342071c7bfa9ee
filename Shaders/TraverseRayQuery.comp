#version 460
// The traversal as a compute shader with ray queries (VK_KHR_ray_query): one invocation per
// pixel, 8 x 8 pixels per workgroup.
#extension GL_EXT_ray_query : require
#extension GL_GOOGLE_include_directive : require

#include "Bindings.glsl"
#include "Traversal.glsl"

layout(local_size_x = SQ_WORKGROUP_SIZE, local_size_y = SQ_WORKGROUP_SIZE) in;

// The triangle of the query's committed (true) or candidate (false) intersection, from its
// instance's structure and its primitive there (a macro: `committed` must be a constant).
#define intersectionTriangle(query, committed)                                                   \
  hitTriangle(rayQueryGetIntersectionInstanceIdEXT(query, committed),                              \
    rayQueryGetIntersectionPrimitiveIndexEXT(query, committed))

// The nearest face beyond tMin whatever its side: an opaque query (the hardware's closest hit).
QueryHit nearestFace(vec3 origin, vec3 direction, float tMin)
{
  rayQueryEXT query;
  rayQueryInitializeEXT(query, faceStructure, gl_RayFlagsOpaqueEXT, 0xFF, origin, tMin, direction, 3.0e38);
  while (rayQueryProceedEXT(query))
  {
  }
  if (rayQueryGetIntersectionTypeEXT(query, true) != gl_RayQueryCommittedIntersectionTriangleEXT)
    return QueryHit(false, 0.0, 0u);
  return QueryHit(true, rayQueryGetIntersectionTEXT(query, true), intersectionTriangle(query, true));
}

// The closest face, with the tie rule of the Embree backend (EmbreeBackend.cxx,
// EmbreeClosestHit): first an opaque query (the hardware's closest hit, no candidate comes to
// the shader); from inside a cell that is the cell's exit face and the query is done. Only an
// entry face (an answer "outside the mesh") is checked again with the tie rule (up to the face
// tolerance beyond the entry face) where the query starts in the box of the rendered cells
// (outsideBox in SqRayBox.h: from outside it an entry face is the answer), where every
// candidate comes here: exit faces are committed, entry faces passed over (the nearest of them
// is the opaque query's answer), and the entry face wins only when closer than the nearest
// exit face by more than the face tolerance.
QueryHit queryFace(vec3 origin, vec3 direction)
{
  const QueryHit closest = nearestFace(origin, direction, 0.0);
#ifdef SQ_LOST_RAY_REPORT
  lostQueryBits = closest.hit ? 1u : 0u;
  lostQueryDistance = closest.hit ? closest.distance : -1.0;
#endif
  if (!needsTieRule(closest, origin, direction)) // SqSegments.h
    return closest;
  // The tie-rule query looks only within the tolerance of the entry face (tieRuleRange): a
  // farther exit face loses to it anyway, and none lies before it.
  ++tieRuleQueries;
  rayQueryEXT query;
  const vec2 range = tieRuleRange(closest, frame.faceTolerance); // SqSegments.h
  rayQueryInitializeEXT(query, faceStructure, gl_RayFlagsNoOpaqueEXT, 0xFF, origin, range.x, direction, range.y);
  while (rayQueryProceedEXT(query))
  {
    if (crossing(intersectionTriangle(query, false), direction).x >= 0)
      rayQueryConfirmIntersectionEXT(query);
  }
  const bool exitHit = rayQueryGetIntersectionTypeEXT(query, true) == gl_RayQueryCommittedIntersectionTriangleEXT;
#ifdef SQ_LOST_RAY_REPORT
  lostQueryBits |= 2u | (exitHit ? 4u : 0u);
#endif
  QueryHit exit = QueryHit(false, 0.0, 0u);
  if (exitHit)
    exit = QueryHit(true, rayQueryGetIntersectionTEXT(query, true), intersectionTriangle(query, true));
  return tieRuleAnswer(closest, exit, frame.faceTolerance); // SqSegments.h
}

void main()
{
  tracePixel(gl_GlobalInvocationID.xy);
}
