#version 460
// Closest-hit shader of the pipeline variant: the nearest accepted (exit) face.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "Payload.glsl"

layout(location = 0) rayPayloadInEXT QueryPayload payload;

void main()
{
  payload.exitDistance = gl_HitTEXT;
  payload.exitTriangle = gl_PrimitiveID;
}
