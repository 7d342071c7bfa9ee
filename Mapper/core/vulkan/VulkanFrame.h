// One frame on the GPU: the frame's uniform block (FrameParams), the opaque geometry's depth,
// the colour and per-pixel counter buffers and their host read-backs, the descriptor writes,
// the dispatch (compute with ray queries, or trace rays) and the statistics from the counters.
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

private:
  void ensureBuffer(Buffer& b, VkDeviceSize bytes, VkBufferUsageFlags usage, bool hostVisible);
  void allocate(const RenderRequest& request);
  gpu::FrameParams params(const RenderRequest& request, const Scene& scene) const;
  void writeDescriptors(const Scene& scene, VkDescriptorSet set, bool adaptive, bool exact) const;
  void dispatch(const Pipeline& pipeline, VkPipelineLayout layout, VkDescriptorSet set, int width, int height);
  RenderResult readBack(const RenderRequest& request) const;

  const Context& context_;
  Buffer frame_, depth_, color_, counts_, colorReadback_, countsReadback_;
};

} // namespace sq::vulkan
