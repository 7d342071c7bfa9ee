// The traversal's float path on the CPU: the headers of Shaders/ that both cores share, compiled
// in float as the GPU compiles them, over the mesh as the GPU receives it (sq::deviceMesh) and read
// as Shaders/Bindings.glsl reads it, each pixel's ray made from the float corners as
// Traversal.glsl's tracePixel makes it, with Embree's query. What the GPU does apart from the
// shared headers (its accessors, its rays, its query) is all that its counts can differ by from
// these (TestFloatPath.cxx).
#pragma once

#include <cstdint>
#include <vector>

#include "EmbreeBackend.h"
#include "MeshGeometry.h"
#include "RenderTypes.h"

namespace sqtest
{

struct PixelCounters
{
  std::vector<std::uint32_t> queries, samples, walked;
};

/// Per pixel of `request` (fixed sampling or exact integration; any method; no clipping planes,
/// no opaque geometry), the float path's counts; `embree` holds `geometry`. No sample is
/// composited (what a sample adds is the sampler's, which stays mirrored), so no ray stops early:
/// compare with a render whose transfer function is transparent throughout.
PixelCounters traceFloatPath(const sq::EmbreeBackend& embree, const sq::MeshGeometry& geometry,
  const sq::RenderRequest& request);

} // namespace sqtest
