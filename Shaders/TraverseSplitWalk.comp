#version 460
// The split walk's walker (Traversal.glsl, "the split walk"): the hybrid method's sampled
// traversal as a compute shader with no ray tracing in it, one invocation per pixel, 8 x 8 pixels
// per workgroup. Each ray runs until it needs a query it has no answer for, and stops there.
#define SQ_SPLIT_WALK 1
#extension GL_GOOGLE_include_directive : require

#include "Bindings.glsl"
#include "Traversal.glsl"

layout(local_size_x = SQ_WORKGROUP_SIZE, local_size_y = SQ_WORKGROUP_SIZE) in;

void main()
{
  tracePixel(gl_GlobalInvocationID.xy);
}
