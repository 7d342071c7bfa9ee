#version 460
// The frame's finishing pass, after the traversal: each pixel's colour made finite (a non-finite
// colour is counted and written as transparent black: no NaN reaches the image) and quantised
// to RGBA8, and the pixels' counters summed per workgroup, so that the host reads back 4 bytes
// of colour per pixel (RenderRequest::imageFormat Unorm8) and 48 bytes of counts per 256 pixels
// instead of 32 bytes per pixel.
#extension GL_GOOGLE_include_directive : require

#include "SqShared.h"
#include "SqPixel.h"

layout(local_size_x = SQ_FINISH_GROUP_SIZE) in;

layout(std140, set = 0, binding = SQ_BINDING_FRAME) uniform Frame { FrameParams frame; };
layout(std430, set = 0, binding = SQ_BINDING_COLOR) buffer Color { vec4 color[]; };
layout(std430, set = 0, binding = SQ_BINDING_COUNTS) readonly buffer Counts { PixelCounts pixelCounts[]; };
layout(std430, set = 0, binding = SQ_BINDING_COLOR8) writeonly buffer Color8 { uint color8[]; };
layout(std430, set = 0, binding = SQ_BINDING_GROUP_COUNTS) writeonly buffer Groups { GroupCounts groupCounts[]; };

// The workgroup's sums: rays, lost, tie-rule queries, walked cells, queries, most queries,
// samples, cells crossed, non-finite pixels.
shared uint sums[9];

void main()
{
  const uint local = gl_LocalInvocationID.x;
  if (local < 9u)
    sums[local] = 0u;
  barrier();
  const uint pixel = gl_GlobalInvocationID.x;
  if (pixel < frame.width * frame.height)
  {
    vec4 c = color[pixel];
    if (any(isnan(c)) || any(isinf(c)))
    {
      c = vec4(0.0);
      color[pixel] = c;
      atomicAdd(sums[8], 1u);
    }
    color8[pixel] = uint(unorm8(c.r)) | (uint(unorm8(c.g)) << 8) | (uint(unorm8(c.b)) << 16) |
      (uint(unorm8(c.a)) << 24);
    const uvec4 counts = pixelCounts[pixel].counts; // the bits of PixelCounts (SqShared.h)
    atomicAdd(sums[0], counts.w & 1u);
    atomicAdd(sums[1], (counts.w >> 1) & 1u);
    atomicAdd(sums[2], (counts.w >> 2) & 0x3FFFu);
    atomicAdd(sums[3], counts.w >> 16);
    atomicAdd(sums[4], counts.x);
    atomicMax(sums[5], counts.x);
    atomicAdd(sums[6], counts.y);
    atomicAdd(sums[7], counts.z);
  }
  barrier();
  if (local == 0u)
  {
    groupCounts[gl_WorkGroupID.x].rays = uvec4(sums[0], sums[1], sums[2], sums[3]);
    groupCounts[gl_WorkGroupID.x].queries = uvec4(sums[4], sums[5], sums[6], sums[7]);
    groupCounts[gl_WorkGroupID.x].pixels = uvec4(sums[8], 0u, 0u, 0u);
  }
}
