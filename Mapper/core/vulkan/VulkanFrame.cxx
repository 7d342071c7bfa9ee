#include "VulkanFrame.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "Backend.h"
#include "DeviceMesh.h"

namespace sq::vulkan
{

Frame::Frame(const Context& context)
  : context_(context)
  , frame_(context.createBuffer(sizeof(gpu::FrameParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true, "the frame's parameters"))
{
  if (context.timestampPeriod() > 0.0f)
  {
    VkQueryPoolCreateInfo info{ VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO };
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = PassTimestamps + SplitTimestamps;
    VkQueryPool pool = VK_NULL_HANDLE;
    check(vkCreateQueryPool(context.device(), &info, nullptr, &pool), "vkCreateQueryPool");
    timestamps_ = DeviceObject<VkQueryPool>(context.device(), pool, vkDestroyQueryPool);
  }
}

// The passes' GPU times from the timestamps dispatch() wrote (RenderStats::device*Seconds).
void Frame::readPassTimes(RenderStats& stats, int splitRounds) const
{
  if (!timestamps_)
  {
    return;
  }
  // Only the timestamps this frame wrote (waiting on another would not return).
  const std::uint32_t written = PassTimestamps + (splitRounds > 0 ? 1 + 2 * splitRounds : 0);
  std::uint64_t ticks[PassTimestamps + SplitTimestamps] = {};
  check(vkGetQueryPoolResults(context_.device(), timestamps_.get(), 0, written, written * sizeof(std::uint64_t), ticks,
          sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
    "vkGetQueryPoolResults");
  const double secondsPerTick = 1e-9 * context_.timestampPeriod();
  const auto between = [&](std::uint32_t a, std::uint32_t b) { return secondsPerTick * static_cast<double>(ticks[b] - ticks[a]); };
  stats.deviceTraversalSeconds = between(0, 1);
  stats.deviceFinishSeconds = between(1, 2);
  stats.deviceCopySeconds = between(2, 3);
  if (splitRounds > 0)
  {
    // Slot 4: after the first walk; 5 + 2r after round r's query pass, 6 + 2r after its walk.
    stats.deviceSplitWalkSeconds = between(0, 4);
    for (std::uint32_t r = 0; r < static_cast<std::uint32_t>(splitRounds); ++r)
    {
      stats.deviceSplitQuerySeconds += between(4 + 2 * r, 5 + 2 * r);
      stats.deviceSplitWalkSeconds += between(5 + 2 * r, 6 + 2 * r);
    }
  }
}

// A buffer of at least `bytes`: kept while large enough, else replaced.
void Frame::ensureBuffer(Buffer& b, VkDeviceSize bytes, VkBufferUsageFlags usage, bool hostVisible, const char* what)
{
  if (b && b.size >= bytes)
  {
    return;
  }
  context_.waitIdle();
  b = Buffer{};
  b = context_.createBuffer(bytes, usage, hostVisible, what);
}

#if SQ_LOST_RAY_REPORT
namespace
{
// The diagnostic build's report (Traversal.glsl, recordLostRay): the lost rays of a frame and
// the first few of them, from the float image and the per-pixel counters that hold their record.
void reportLostRays(const RenderResult& result, const gpu::PixelCounts* counts, int width, int method)
{
  std::size_t lost = 0;
  for (std::size_t i = 0; i < result.rgba.size(); ++i)
  {
    if (((counts[i].counts.w >> 1) & 1u) == 0u || lost++ >= 6)
    {
      continue;
    }
    const glm::vec4& c = result.rgba[i];
    float back;
    std::memcpy(&back, &counts[i].counts.z, sizeof(back));
    std::fprintf(stderr,
      "lost ray: method %d, pixel (%d, %d), t %.9g, walked cell %u, its exit - t %.9g, its entry - t %.9g, "
      "query distance %.9g, query bits 0x%x, probes 0x%x, back probe's distance %.9g\n",
      method, static_cast<int>(i % width), static_cast<int>(i / width), c.x, counts[i].counts.x, c.y, c.z, c.w,
      counts[i].counts.y & 0xFFu, counts[i].counts.y >> 8, back);
  }
  std::fprintf(stderr, "lost rays: %zu of %zu pixels (method %d)\n", lost, result.rgba.size(), method);
}
} // namespace
#endif

namespace
{
// Whether `request` takes the split walk (Shaders/Traversal.glsl): the ray-tracing pipeline
// path with the split walk on, the hybrid method, sampled integration, a mesh in the
// tetrahedral layout (VulkanOptions::splitGeneralLayout), an image whose stopped rays fit one
// buffer (else the one traversal kernel traces it); not in the diagnostic builds, whose records
// the one traversal kernel writes.
bool splits(const RenderRequest& request, const Scene& scene, const Context& context)
{
#if SQ_LOST_RAY_REPORT || SQ_PHASE_CLOCKS
  return false;
#else
  const VkDeviceSize pixels = static_cast<VkDeviceSize>(request.camera.width) * request.camera.height;
  return context.splitRounds() > 0 && request.method == TraversalMethod::Hybrid &&
    request.integration != Integration::Exact && (scene.tetrahedralLayout() || context.splitsGeneralLayout()) &&
    pixels * sizeof(gpu::SuspendedRay) <= context.bufferLimit();
#endif
}
} // namespace

RenderResult Frame::render(const RenderRequest& original, const Scene& scene, Pipelines& pipelines)
{
#if SQ_LOST_RAY_REPORT
  RenderRequest request = original; // the record is in the float image and the counters
  request.imageFormat = ImageFormat::Float;
  request.queryCounts = true;
#else
  const RenderRequest& request = original;
#endif
  const bool adaptive = request.sampling == Sampling::Adaptive;
  const bool exact = request.integration == Integration::Exact;
  const bool hasDepth = !request.depthNdc.empty();
  const bool split = splits(request, scene, context_);
  const int splitRounds = split ? context_.splitRounds() : 0;
  allocate(request, split);
  const gpu::FrameParams frameParams = params(request, scene);
  std::memcpy(frame_.mapped, &frameParams, sizeof(frameParams));
  writeDescriptors(scene, pipelines.descriptorSet(), adaptive, exact);

  const int cellData = scene.field()->centering == ScalarCentering::Cell ? 1 : 0;
  PipelineKey key;
  key.method = static_cast<int>(request.method); // SQ_SPEC_METHOD: 0 segment, 1 point, 2 hybrid
  static_assert(static_cast<int>(TraversalMethod::Segment) == 0 &&
    static_cast<int>(TraversalMethod::Point) == 1 && static_cast<int>(TraversalMethod::Hybrid) == 2);
  key.cellData = cellData;
  key.hasDepth = hasDepth ? 1 : 0;
  key.shapes = static_cast<int>(scene.shapeMask());
  key.adaptive = adaptive ? 1 : 0;
  key.exact = exact ? 1 : 0;
  key.shade = request.shading.enabled && !cellData ? 1 : 0;
  key.clipPlanes = static_cast<int>(request.clipPlanes.size());
  key.chunkBits = static_cast<int>(scene.chunkBits());
  key.jitter = request.jittersSamples() ? 1 : 0;
  key.tetrahedralLayout = scene.tetrahedralLayout() ? 1 : 0;
  key.tiledLaunch = context_.tiledLaunch() ? 1 : 0;
  key.componentMix = static_cast<int>(scene.transferFunction()->mix);
  key.split = split ? 1 : 0;
  const Pipeline& pipeline = pipelines.pipelineFor(key);
  lastStatistics_ = pipeline.statistics;

  const auto start = std::chrono::steady_clock::now();
  dispatch(request, pipeline, pipelines, split);
  const auto stop = std::chrono::steady_clock::now();
  RenderResult result = readBack(request);
  readPassTimes(result.stats, splitRounds);
#if SQ_PHASE_CLOCKS
  {
    const auto* clocks = static_cast<const glm::uvec2*>(clocksReadback_.mapped);
    double queryTicks = 0.0, pixelTicks = 0.0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(request.camera.width) * request.camera.height; ++i)
    {
      queryTicks += clocks[i].x;
      pixelTicks += clocks[i].y;
    }
    result.stats.deviceQueryTickShare = pixelTicks > 0.0 ? queryTicks / pixelTicks : 0.0;
  }
#endif
#if SQ_LOST_RAY_REPORT
  reportLostRays(result, static_cast<const gpu::PixelCounts*>(countsReadback_.mapped), request.camera.width,
    key.method);
  if (original.imageFormat == ImageFormat::Unorm8)
  {
    result.rgba8 = quantizeImage(result.rgba);
  }
#endif
  finishRenderStats(result.stats, BackendKind::Vulkan, request, *scene.geometry(),
    std::chrono::duration<double>(stop - start).count(), scene.buildSeconds(), scene.structureBytes());
  result.stats.device = context_.info().name;
  result.stats.deviceMeshBytes = scene.meshBytes();
  result.stats.deviceLayout = scene.tetrahedralLayout() ? "tetrahedral" : "general";
  result.stats.deviceSplitRounds = splitRounds;
  return result;
}

void Frame::allocate(const RenderRequest& request, bool split)
{
  const int width = request.camera.width, height = request.camera.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const bool hasDepth = !request.depthNdc.empty();
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  // A buffer past the device's limit names the image's size (an image of 16384 x 16384 pixels
  // needs 4 GiB of float colour).
  const std::string image = " of an image of " + std::to_string(width) + " x " + std::to_string(height) + " pixels";
  const std::string depth = "the opaque geometry's depth" + image, color = "the colour" + image,
                    counts = "the counters" + image, color8 = "the 8-bit colour" + image;
  ensureBuffer(depth_, hasDepth ? pixels * sizeof(float) : 16, storage, true, depth.c_str());
  if (hasDepth)
  {
    std::memcpy(depth_.mapped, request.depthNdc.data(), pixels * sizeof(float));
  }
  const VkBufferUsageFlags source = storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  ensureBuffer(color_, pixels * sizeof(glm::vec4), source, false, color.c_str());
  ensureBuffer(counts_, pixels * sizeof(gpu::PixelCounts), source, false, counts.c_str());
  ensureBuffer(color8_, pixels * sizeof(gpu::uint), source, false, color8.c_str());
  ensureBuffer(groups_, groupCount(pixels) * sizeof(gpu::GroupCounts), source, false, counts.c_str());
  // The host gets what the request asks for: one form of the colour, the per-pixel counters only
  // for a query-count image; the statistics come from the groups' sums.
  const VkBufferUsageFlags destination = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  ensureBuffer(colorReadback_, pixels * colorBytes(request.imageFormat), destination, true, color.c_str());
  ensureBuffer(countsReadback_, request.queryCounts ? pixels * sizeof(gpu::PixelCounts) : 16, destination, true,
    counts.c_str());
  ensureBuffer(groupsReadback_, groupCount(pixels) * sizeof(gpu::GroupCounts), destination, true, counts.c_str());
  ensureBuffer(suspendedRays_, split ? pixels * sizeof(gpu::SuspendedRay) : 16, storage, false,
    ("the split walk's suspended rays" + image).c_str());
  ensureBuffer(rayStatus_, split ? pixels * sizeof(gpu::uint) : 16, storage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false,
    ("the split walk's ray status" + image).c_str());
#if SQ_PHASE_CLOCKS
  ensureBuffer(clocks_, pixels * sizeof(glm::uvec2), source, false, counts.c_str());
  ensureBuffer(clocksReadback_, pixels * sizeof(glm::uvec2), destination, true, counts.c_str());
#endif
}

gpu::FrameParams Frame::params(const RenderRequest& request, const Scene& scene) const
{
  const int width = request.camera.width, height = request.camera.height;
  gpu::FrameParams params{};
  scene.fillFrameParams(params);
  const MeshGeometry* geometry = scene.geometry();
  params.ndcToLocal = glm::mat4(request.camera.ndcToLocal);
  params.boundsLower = glm::vec4(glm::vec3(geometry->boundsLower), 0.0f);
  params.boundsUpper = glm::vec4(glm::vec3(geometry->boundsUpper), 0.0f);
  params.pointQueryDirection = glm::vec4(pointQueryDirection(), 0.0f);
  params.step = static_cast<float>(request.step);
  params.faceTolerance = static_cast<float>(geometry->faceTolerance());
  params.earlyTerminationOpacity = request.earlyTerminationOpacity;
  params.width = static_cast<gpu::uint>(width);
  params.height = static_cast<gpu::uint>(height);
  const DevicePixelRays rays = devicePixelRays(request.camera);
  params.nearCorner = rays.nearCorner;
  params.nearDx = rays.nearDx;
  params.nearDy = rays.nearDy;
  params.farCorner = rays.farCorner;
  params.farDx = rays.farDx;
  params.farDy = rays.farDy;
  params.shading = gpu::vec4(request.shading.ambient, request.shading.diffuse, request.shading.specular,
    request.shading.specularPower);
  const std::vector<Light>& lights = request.shading.shiningLights();
  params.lightCount = gpu::uvec4(static_cast<gpu::uint>(std::min<std::size_t>(lights.size(), SQ_MAX_LIGHTS)), 0u, 0u, 0u);
  for (gpu::uint i = 0; i < params.lightCount.x; ++i)
  {
    params.lightDirections[i] = glm::vec4(lights[i].direction, lights[i].headlight ? 1.0f : 0.0f);
    params.lightDiffuse[i] = glm::vec4(lights[i].diffuse, 0.0f);
    params.lightSpecular[i] = glm::vec4(lights[i].specular, 0.0f);
  }
  for (std::size_t i = 0; i < request.clipPlanes.size() && i < SQ_MAX_CLIP_PLANES; ++i)
  {
    params.clipPlanes[i] = glm::vec4(request.clipPlanes[i]);
  }
  return params;
}

void Frame::writeDescriptors(const Scene& scene, VkDescriptorSet set, bool adaptive, bool exact) const
{
  VkWriteDescriptorSetAccelerationStructureKHR structureWrite{
    VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR
  };
  structureWrite.accelerationStructureCount = 1;
  structureWrite.pAccelerationStructures = scene.tlas();
  // The frame's own buffers; the scene's for the rest (placeholders for unused features).
  auto bufferOf = [&](std::uint32_t binding) -> const Buffer& {
    switch (binding)
    {
      case SQ_BINDING_FRAME: return frame_;
      case SQ_BINDING_DEPTH: return depth_;
      case SQ_BINDING_COLOR: return color_;
      case SQ_BINDING_COUNTS: return counts_;
      case SQ_BINDING_COLOR8: return color8_;
      case SQ_BINDING_GROUP_COUNTS: return groups_;
      case SQ_BINDING_SUSPENDED_RAYS: return suspendedRays_;
      case SQ_BINDING_RAY_STATUS: return rayStatus_;
#if SQ_PHASE_CLOCKS
      case SQ_BINDING_PHASE_CLOCKS: return clocks_;
#endif
      default: return scene.buffer(binding, adaptive, exact);
    }
  };
  VkDescriptorBufferInfo infos[SQ_BINDING_END];
  VkWriteDescriptorSet writes[SQ_BINDING_END];
  for (std::uint32_t b = 0; b < SQ_BINDING_END; ++b)
  {
    writes[b] = { VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET };
    writes[b].dstSet = set;
    writes[b].dstBinding = b;
    writes[b].descriptorCount = 1;
    if (b == SQ_BINDING_TLAS)
    {
      writes[b].pNext = &structureWrite;
      writes[b].descriptorType = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
      continue;
    }
    infos[b] = { bufferOf(b).get(), 0, VK_WHOLE_SIZE };
    writes[b].descriptorType = b == SQ_BINDING_FRAME ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[b].pBufferInfo = &infos[b];
  }
  vkUpdateDescriptorSets(context_.device(), SQ_BINDING_END, writes, 0, nullptr);
}

// The traversal, then the finishing pass (FinishFrame.comp), then the copies the host reads.
void Frame::dispatch(const RenderRequest& request, const Pipeline& p, const Pipelines& pipelines, bool split)
{
  const int width = request.camera.width, height = request.camera.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const VkDescriptorSet set = pipelines.descriptorSet();
  const VkQueryPool timestamps = timestamps_.get();
  context_.submitAndWait([&](VkCommandBuffer commands) {
    if (timestamps != VK_NULL_HANDLE)
      vkCmdResetQueryPool(commands, timestamps, 0, PassTimestamps + SplitTimestamps);
    stamp(commands, 0);
    const bool rayQuery = context_.path() == VulkanQueryPath::RayQuery;
    const VkPipelineBindPoint bindPoint = rayQuery ? VK_PIPELINE_BIND_POINT_COMPUTE : VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR;
    if (split)
    {
      recordSplitWalk(commands, request, p, set, pipelines.layout());
    }
    else
    {
      vkCmdBindPipeline(commands, bindPoint, p.pipeline.get());
      vkCmdBindDescriptorSets(commands, bindPoint, pipelines.layout(), 0, 1, &set, 0, nullptr);
      if (rayQuery)
      {
        dispatchPixels(commands, width, height);
      }
      else
      {
        traceRays(commands, p, width, height);
      }
    }
    stamp(commands, 1);
    Context::barrier(commands,
      rayQuery ? VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT : VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR,
      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines.finishPipeline());
    vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines.layout(), 0, 1, &set, 0, nullptr);
    vkCmdDispatch(commands, static_cast<std::uint32_t>(groupCount(pixels)), 1, 1);
    stamp(commands, 2);
    Context::barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    const bool unorm8 = request.imageFormat == ImageFormat::Unorm8;
    const VkBufferCopy colorRegion{ 0, 0, pixels * colorBytes(request.imageFormat) };
    vkCmdCopyBuffer(commands, unorm8 ? color8_.get() : color_.get(), colorReadback_.get(), 1, &colorRegion);
    const VkBufferCopy groupRegion{ 0, 0, groupCount(pixels) * sizeof(gpu::GroupCounts) };
    vkCmdCopyBuffer(commands, groups_.get(), groupsReadback_.get(), 1, &groupRegion);
    if (request.queryCounts)
    {
      const VkBufferCopy countRegion{ 0, 0, pixels * sizeof(gpu::PixelCounts) };
      vkCmdCopyBuffer(commands, counts_.get(), countsReadback_.get(), 1, &countRegion);
    }
#if SQ_PHASE_CLOCKS
    const VkBufferCopy clockRegion{ 0, 0, pixels * sizeof(glm::uvec2) };
    vkCmdCopyBuffer(commands, clocks_.get(), clocksReadback_.get(), 1, &clockRegion);
#endif
    stamp(commands, 3);
    Context::barrier(commands, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT);
  });
}

void Frame::stamp(VkCommandBuffer commands, std::uint32_t index) const
{
  if (timestamps_)
    vkCmdWriteTimestamp(commands, index ? VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT : VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
      timestamps_.get(), index);
}

void Frame::dispatchPixels(VkCommandBuffer commands, int width, int height)
{
  vkCmdDispatch(commands, (width + SQ_WORKGROUP_SIZE - 1) / SQ_WORKGROUP_SIZE,
    (height + SQ_WORKGROUP_SIZE - 1) / SQ_WORKGROUP_SIZE, 1);
}

// The ray-tracing launch of `p` over the image: its rows and columns, or one row of tiles.
void Frame::traceRays(VkCommandBuffer commands, const Pipeline& p, int width, int height) const
{
  if (context_.tiledLaunch())
  {
    const std::uint32_t tiles =
      ((width + SQ_LAUNCH_TILE - 1) / SQ_LAUNCH_TILE) * ((height + SQ_LAUNCH_TILE - 1) / SQ_LAUNCH_TILE);
    context_.cmdTraceRays(commands, &p.raygen, &p.miss, &p.hit, &p.callable, tiles * SQ_LAUNCH_TILE * SQ_LAUNCH_TILE, 1, 1);
  }
  else
  {
    context_.cmdTraceRays(commands, &p.raygen, &p.miss, &p.hit, &p.callable, width, height, 1);
  }
}

// The split walk (Shaders/Traversal.glsl): every ray fresh; the walker; each round the query
// pass, then the walker again; the finisher. Each pass runs over the whole image and passes over
// the pixels whose status is not its own (SQ_RAY_* of SqShared.h).
void Frame::recordSplitWalk(VkCommandBuffer commands, const RenderRequest& request, const Pipeline& p,
  VkDescriptorSet set, VkPipelineLayout layout) const
{
  const int width = request.camera.width, height = request.camera.height;
  const VkPipelineStageFlags compute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                             tracing = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR;
  vkCmdFillBuffer(commands, rayStatus_.get(), 0, VK_WHOLE_SIZE, SQ_RAY_FRESH);
  Context::barrier(commands, VK_PIPELINE_STAGE_TRANSFER_BIT, compute);
  vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
  const auto walk = [&] {
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, p.splitWalk.get());
    dispatchPixels(commands, width, height);
    Context::barrier(commands, compute, tracing);
  };
  walk();
  stamp(commands, PassTimestamps);
  for (int round = 0; round < context_.splitRounds(); ++round)
  {
    const Pipeline& query = *p.splitQuery;
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, query.pipeline.get());
    context_.cmdTraceRays(commands, &query.raygen, &query.miss, &query.hit, &query.callable, width, height, 1);
    Context::barrier(commands, tracing, compute);
    stamp(commands, PassTimestamps + 1 + 2 * round);
    walk();
    stamp(commands, PassTimestamps + 2 + 2 * round);
  }
  vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, p.pipeline.get());
  traceRays(commands, p, width, height);
}

RenderResult Frame::readBack(const RenderRequest& request) const
{
  const int width = request.camera.width, height = request.camera.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  RenderResult result;
  result.width = width;
  result.height = height;
  if (request.imageFormat == ImageFormat::Unorm8)
  {
    result.rgba8.resize(4 * pixels);
    std::memcpy(result.rgba8.data(), colorReadback_.mapped, result.rgba8.size());
  }
  else
  {
    result.rgba.resize(pixels);
    std::memcpy(result.rgba.data(), colorReadback_.mapped, pixels * sizeof(glm::vec4));
  }
  RenderStats& stats = result.stats;
  const auto* groups = static_cast<const gpu::GroupCounts*>(groupsReadback_.mapped);
  for (std::size_t g = 0; g < groupCount(pixels); ++g)
  {
    stats.rays += groups[g].rays.x;
    stats.lostRays += groups[g].rays.y;
    stats.tieRuleQueries += groups[g].rays.z;
    stats.walkedCells += groups[g].rays.w;
    stats.queriesTotal += groups[g].queries.x;
    stats.queriesPerRayMax = std::max<std::uint64_t>(stats.queriesPerRayMax, groups[g].queries.y);
    stats.samplesTotal += groups[g].queries.z;
    stats.cellsCrossed += groups[g].queries.w;
    stats.nanPixels += groups[g].pixels.x;
  }
  if (request.queryCounts)
  {
    result.queryCounts.resize(pixels);
    result.sampleCounts.resize(pixels);
    result.walkedCounts.resize(pixels);
    const auto* pixelCounts = static_cast<const gpu::PixelCounts*>(countsReadback_.mapped);
    for (std::size_t i = 0; i < pixels; ++i)
    {
      result.queryCounts[i] = pixelCounts[i].counts.x;
      result.sampleCounts[i] = pixelCounts[i].counts.y;
      result.walkedCounts[i] = pixelCounts[i].counts.w >> 16; // PixelCounts (SqShared.h)
    }
  }
  return result;
}

} // namespace sq::vulkan
