#version 460
// Closest-hit shader of the pipeline variant: the nearest face of an opaque trace, the nearest
// accepted (exit) face of a tie-rule trace.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "Bindings.glsl"
#include "Payload.glsl"

layout(location = 0) rayPayloadInEXT QueryPayload payload;

void main()
{
  payload.exitDistance = gl_HitTEXT;
  payload.exitTriangle = hitTriangle(gl_InstanceID, gl_PrimitiveID);
}
