// One frame on the GPU: the frame's uniform block (FrameParams), the opaque geometry's depth,
// the colour and counter buffers and their host read-backs, the descriptor writes, the dispatch
// (compute with ray queries, or trace rays, then the finishing pass FinishFrame.comp) and the
// statistics from the counters' per-group sums.
#pragma once

#include "RenderTypes.h"
#include "VulkanPipelines.h"
#include "VulkanScene.h"

namespace sq::vulkan
{

class Frame
{
public:
  explicit Frame(const Context& context);
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;

  /// Renders `request` with what `scene` holds (prepared for it) through `pipelines`.
  RenderResult render(const RenderRequest& request, const Scene& scene, Pipelines& pipelines);
  /// The compiler's statistics of the last frame's traversal pipeline (Pipeline::statistics).
  const std::string& lastPipelineStatistics() const { return lastStatistics_; }

private:
  void ensureBuffer(Buffer& b, VkDeviceSize bytes, VkBufferUsageFlags usage, bool hostVisible, const char* what);
  void allocate(const RenderRequest& request, bool split);
  gpu::FrameParams params(const RenderRequest& request, const Scene& scene) const;
  void writeDescriptors(const Scene& scene, VkDescriptorSet set, bool adaptive, bool exact) const;
  void dispatch(const RenderRequest& request, const Pipeline& pipeline, const Pipelines& pipelines, bool split);
  /// The split walk's passes (Shaders/Traversal.glsl): the walker, rounds of queries and walks,
  /// the finisher.
  void recordSplitWalk(VkCommandBuffer commands, const RenderRequest& request, const Pipeline& p, VkDescriptorSet set,
    VkPipelineLayout layout) const;
  /// Timestamp `index` written once the commands before it are done (none where the queue
  /// writes no timestamps).
  void stamp(VkCommandBuffer commands, std::uint32_t index) const;
  void traceRays(VkCommandBuffer commands, const Pipeline& p, int width, int height) const;
  /// The bound compute pipeline over the image, 8 x 8 pixels a workgroup.
  static void dispatchPixels(VkCommandBuffer commands, int width, int height);
  RenderResult readBack(const RenderRequest& request) const;
  void readPassTimes(RenderStats& stats, int splitRounds) const;

  /// Workgroups of the finishing pass for `pixels`.
  static std::size_t groupCount(std::size_t pixels) { return (pixels + SQ_FINISH_GROUP_SIZE - 1) / SQ_FINISH_GROUP_SIZE; }
  /// Bytes per pixel of the colour the host reads back.
  static std::size_t colorBytes(ImageFormat format) { return format == ImageFormat::Unorm8 ? 4 : sizeof(glm::vec4); }

  // Before the traversal, after it, after the finishing pass, after the copies; then the split
  // walk's: after its first walk, after each round's query pass and walk (at most 64 rounds).
  static constexpr std::uint32_t PassTimestamps = 4;
  static constexpr std::uint32_t SplitTimestamps = 1 + 2 * 64;
  const Context& context_;
  // The device's buffers (colour as float and as RGBA8, per-pixel counters, the groups' sums),
  // then what the host reads back.
  Buffer frame_, depth_, color_, counts_, color8_, groups_;
  Buffer colorReadback_, countsReadback_, groupsReadback_;
  // Timestamps before the traversal, after it, after the finishing pass and after the copies
  // (none where the queue writes no timestamps).
  DeviceObject<VkQueryPool> timestamps_;
  // SQ_BINDING_PHASE_CLOCKS, the SQ_PHASE_CLOCKS build only (elsewhere the binding, which no
  // shader then declares, gets the scene's placeholder).
  Buffer clocks_, clocksReadback_;
  // The split walk's suspended rays and their status (SQ_BINDING_SUSPENDED_RAYS,
  // SQ_BINDING_RAY_STATUS): a pixel's each where the context splits, else 16 bytes.
  Buffer suspendedRays_, rayStatus_;
  std::string lastStatistics_;
};

} // namespace sq::vulkan
