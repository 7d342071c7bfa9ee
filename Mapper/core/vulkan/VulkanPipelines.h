// The traversal's pipelines: the one descriptor set layout and set (the bindings of
// Shaders/SqShared.h), the shader modules of the query path, and one pipeline per combination
// of specialization constants a frame asks for (made on first use, kept).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "VulkanContext.h"

namespace sq::vulkan
{

/// The specialization constants of one frame (SQ_SPEC_* of SqShared.h).
struct PipelineKey
{
  int method = 0;   ///< 0 segment query, 1 point query, 2 hybrid
  int cellData = 0; ///< 1: cell-centred scalars
  int hasDepth = 0; ///< 1: the opaque geometry's depth is read
  int shapes = 1;   ///< bit mask of the cell shapes present
  int adaptive = 0; ///< 1: adaptive sampling
  int exact = 0;    ///< 1: exact integration
  int shade = 0;    ///< 1: gradient shading
  int clipPlanes = 0; ///< number of clipping planes
  int chunkBits = 0; ///< log2 of the bytes of a chunk of the mesh's arrays; 0: one chunk each
  int jitter = 0;    ///< 1: samples jittered per pixel (RenderRequest::jitter)
  int tetrahedralLayout = 0; ///< 1: the mesh's arrays in the tetrahedral layout (DeviceMesh::tetrahedralLayout)
  int tiledLaunch = 0; ///< 1: the ray-tracing launch in tiles (VulkanOptions::tiledLaunch)
  int componentMix = 0; ///< SQ_MIX_*: how multi-component scalars mix (0: one component)
  int split = 0; ///< 1: the split walk's kernels (Shaders/Traversal.glsl), the pipeline path only
};

struct Pipeline
{
  Buffer shaderBindingTable; // ray-tracing pipelines only
  /// The traversal; with PipelineKey::split the finisher (Shaders/TraverseSplitFinish.rgen).
  DeviceObject<VkPipeline> pipeline;
  VkStridedDeviceAddressRegionKHR raygen{}, miss{}, hit{}, callable{};
  /// PipelineKey::split: the walker (Shaders/TraverseSplitWalk.comp, compute) and the query pass
  /// (Shaders/TraverseSplitQuery.rgen, a ray-tracing pipeline of its own).
  DeviceObject<VkPipeline> splitWalk;
  std::unique_ptr<Pipeline> splitQuery;
  /// The compiler's statistics, one line per executable (Context::capturesStatistics()).
  std::string statistics;
};

class Pipelines
{
public:
  explicit Pipelines(const Context& context);
  Pipelines(const Pipelines&) = delete;
  Pipelines& operator=(const Pipelines&) = delete;

  VkPipelineLayout layout() const { return pipelineLayout_.get(); }
  VkDescriptorSet descriptorSet() const { return descriptorSet_; }
  /// The pipeline specialized for `key`.
  const Pipeline& pipelineFor(const PipelineKey& key);
  /// The frame's finishing pass (Shaders/FinishFrame.comp), a compute pipeline on both paths.
  VkPipeline finishPipeline() const { return finish_.get(); }

private:
  /// The module of shader `name` (e.g. "TraversePipeline.rgen"): the embedded SPIR-V, or
  /// $SQ_VULKAN_SHADER_DIR/name.spv where that file exists.
  DeviceObject<VkShaderModule> createModule(const char* name, const std::uint32_t* code, std::size_t bytes) const;
  /// A ray-tracing pipeline with raygen shader `raygen` and the query's hit and miss shaders.
  void createRayTracingPipeline(Pipeline& p, VkShaderModule raygen, const VkSpecializationInfo& specialization) const;
  DeviceObject<VkPipeline> createComputePipeline(VkShaderModule module, const VkSpecializationInfo& specialization) const;
  std::string describeExecutables(VkPipeline pipeline) const;

  const Context& context_;
  DeviceObject<VkDescriptorSetLayout> setLayout_;
  DeviceObject<VkPipelineLayout> pipelineLayout_;
  DeviceObject<VkDescriptorPool> descriptorPool_; // frees the set with it
  VkDescriptorSet descriptorSet_ = VK_NULL_HANDLE;
  // Ray query: [0]; pipeline: rgen, rahit, rchit, rmiss, the split walk's walker, query pass and
  // finisher.
  DeviceObject<VkShaderModule> modules_[8];
  DeviceObject<VkShaderModule> finishModule_;
  DeviceObject<VkPipeline> finish_;
  std::map<std::uint32_t, Pipeline> pipelines_;
};

} // namespace sq::vulkan
