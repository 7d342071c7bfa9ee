#version 460
// Miss shader of the pipeline variant: no exit face; the payload keeps exitDistance < 0.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "Payload.glsl"

layout(location = 0) rayPayloadInEXT QueryPayload payload;

void main()
{
}
