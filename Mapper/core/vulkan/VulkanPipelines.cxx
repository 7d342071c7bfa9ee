#include "VulkanPipelines.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "SqShared.h"

// SPIR-V of the shaders in Shaders/, compiled by glslangValidator at build time.
#include "TraversePipeline.rahit.h"
#include "TraversePipeline.rchit.h"
#include "TraversePipeline.rgen.h"
#include "TraversePipeline.rmiss.h"
#include "TraverseRayQuery.comp.h"
#include "TraverseSplitFinish.rgen.h"
#include "TraverseSplitQuery.rgen.h"
#include "TraverseSplitWalk.comp.h"
#include "FinishFrame.comp.h"

namespace sq::vulkan
{

namespace
{

// $SQ_VULKAN_SHADER_DIR/<name>.spv where that is set (a developer's setting: another SPIR-V build
// of a shader, to tell a driver's result from the optimizer's without rebuilding), else empty.
std::vector<std::uint32_t> shaderOverride(const char* name)
{
  const char* directory = std::getenv("SQ_VULKAN_SHADER_DIR");
  if (!directory || !*directory)
    return {};
  const std::string path = std::string(directory) + "/" + name + ".spv";
  std::ifstream file(path, std::ios::binary);
  if (!file)
    return {};
  const std::vector<char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.empty() || bytes.size() % 4 != 0)
    throw std::runtime_error(path + " (SQ_VULKAN_SHADER_DIR) is not SPIR-V: " + std::to_string(bytes.size()) + " bytes");
  std::vector<std::uint32_t> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), bytes.size());
  return words;
}

} // namespace

DeviceObject<VkShaderModule> Pipelines::createModule(const char* name, const std::uint32_t* code, std::size_t bytes) const
{
  const std::vector<std::uint32_t> replacement = shaderOverride(name);
  if (!replacement.empty())
  {
    code = replacement.data();
    bytes = replacement.size() * 4;
  }
  VkShaderModuleCreateInfo info{ VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO };
  info.codeSize = bytes;
  info.pCode = code;
  VkShaderModule module;
  check(vkCreateShaderModule(context_.device(), &info, nullptr, &module), "vkCreateShaderModule");
  return DeviceObject<VkShaderModule>(context_.device(), module, vkDestroyShaderModule);
}

Pipelines::Pipelines(const Context& context)
  : context_(context)
{
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (std::uint32_t b = SQ_BINDING_TLAS; b < SQ_BINDING_END; ++b)
  {
    VkDescriptorSetLayoutBinding binding{};
    binding.binding = b;
    binding.descriptorCount = 1;
    binding.stageFlags = context.stages();
    binding.descriptorType = b == SQ_BINDING_TLAS ? VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR
      : b == SQ_BINDING_FRAME                     ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                  : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    bindings.push_back(binding);
  }
  VkDescriptorSetLayoutCreateInfo layoutInfo{ VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO };
  layoutInfo.bindingCount = static_cast<std::uint32_t>(bindings.size());
  layoutInfo.pBindings = bindings.data();
  const VkDevice device = context.device();
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(device, &layoutInfo, nullptr, &setLayout), "vkCreateDescriptorSetLayout");
  setLayout_ = DeviceObject<VkDescriptorSetLayout>(device, setLayout, vkDestroyDescriptorSetLayout);
  VkPipelineLayoutCreateInfo pipelineInfo{ VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO };
  pipelineInfo.setLayoutCount = 1;
  pipelineInfo.pSetLayouts = &setLayout;
  VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(device, &pipelineInfo, nullptr, &pipelineLayout), "vkCreatePipelineLayout");
  pipelineLayout_ = DeviceObject<VkPipelineLayout>(device, pipelineLayout, vkDestroyPipelineLayout);
  const VkDescriptorPoolSize sizes[] = { { VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1 },
    { VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1 }, { VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, SQ_BINDING_END - 2 } };
  VkDescriptorPoolCreateInfo poolInfo{ VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO };
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = 3;
  poolInfo.pPoolSizes = sizes;
  VkDescriptorPool descriptorPool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(device, &poolInfo, nullptr, &descriptorPool), "vkCreateDescriptorPool");
  descriptorPool_ = DeviceObject<VkDescriptorPool>(device, descriptorPool, vkDestroyDescriptorPool);
  VkDescriptorSetAllocateInfo setInfo{ VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO };
  setInfo.descriptorPool = descriptorPool;
  setInfo.descriptorSetCount = 1;
  setInfo.pSetLayouts = &setLayout;
  check(vkAllocateDescriptorSets(device, &setInfo, &descriptorSet_), "vkAllocateDescriptorSets");

  if (context.path() == VulkanQueryPath::RayQuery)
  {
    modules_[0] = createModule("TraverseRayQuery.comp", TraverseRayQuery_comp, sizeof(TraverseRayQuery_comp));
  }
  else
  {
    modules_[1] = createModule("TraversePipeline.rgen", TraversePipeline_rgen, sizeof(TraversePipeline_rgen));
    modules_[2] = createModule("TraversePipeline.rahit", TraversePipeline_rahit, sizeof(TraversePipeline_rahit));
    modules_[3] = createModule("TraversePipeline.rchit", TraversePipeline_rchit, sizeof(TraversePipeline_rchit));
    modules_[4] = createModule("TraversePipeline.rmiss", TraversePipeline_rmiss, sizeof(TraversePipeline_rmiss));
    modules_[5] = createModule("TraverseSplitWalk.comp", TraverseSplitWalk_comp, sizeof(TraverseSplitWalk_comp));
    modules_[6] = createModule("TraverseSplitQuery.rgen", TraverseSplitQuery_rgen, sizeof(TraverseSplitQuery_rgen));
    modules_[7] = createModule("TraverseSplitFinish.rgen", TraverseSplitFinish_rgen, sizeof(TraverseSplitFinish_rgen));
  }
  finishModule_ = createModule("FinishFrame.comp", FinishFrame_comp, sizeof(FinishFrame_comp));
  VkComputePipelineCreateInfo info{ VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO };
  info.stage = { VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO };
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = finishModule_.get();
  info.stage.pName = "main";
  info.layout = pipelineLayout_.get();
  VkPipeline finish = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &finish), "vkCreateComputePipelines");
  finish_ = DeviceObject<VkPipeline>(device, finish, vkDestroyPipeline);
}


/// The pipeline specialized for one combination of method, centering, depth, cell shapes,
/// sampling, integration, shading, clipping planes, chunking, jittering, the mesh's layout and
/// the launch's.
const Pipeline& Pipelines::pipelineFor(const PipelineKey& k)
{
  const int method = k.method, cellData = k.cellData, hasDepth = k.hasDepth, shapes = k.shapes,
    adaptive = k.adaptive, exact = k.exact, shade = k.shade, clipPlanes = k.clipPlanes, chunkBits = k.chunkBits,
    jitter = k.jitter, tetrahedralLayout = k.tetrahedralLayout, tiledLaunch = k.tiledLaunch,
    componentMix = k.componentMix, split = k.split;
  // Bits: method 0-1 (0, 1, 2), cell data 2, depth 3, shapes 4-7, adaptive 8, exact 9, shade 10,
  // clipping planes 11-13 (at most SQ_MAX_CLIP_PLANES = 6), chunk bits 14-19 (at most 63),
  // jitter 20, tetrahedral layout 21, tiled launch 22, component mix 23-24, split 25.
  const std::uint32_t key = method | (cellData << 2) | (hasDepth << 3) | (shapes << 4) | (adaptive << 8) |
    (exact << 9) | (shade << 10) | (clipPlanes << 11) | (chunkBits << 14) | (jitter << 20) |
    (tetrahedralLayout << 21) | (tiledLaunch << 22) | (componentMix << 23) | (split << 25);
  auto found = pipelines_.find(key);
  if (found != pipelines_.end())
  {
    return found->second;
  }
  const std::int32_t values[SQ_SPEC_COUNT] = { method, cellData, hasDepth, shapes, adaptive, exact, shade,
    clipPlanes, chunkBits, jitter, tetrahedralLayout, tiledLaunch, componentMix };
  VkSpecializationMapEntry entries[SQ_SPEC_COUNT];
  for (std::uint32_t i = 0; i < SQ_SPEC_COUNT; ++i)
  {
    entries[i] = { i, static_cast<std::uint32_t>(i * sizeof(std::int32_t)), sizeof(std::int32_t) };
  }
  static_assert(SQ_SPEC_METHOD == 0 && SQ_SPEC_CELL_DATA == 1 && SQ_SPEC_DEPTH == 2 &&
      SQ_SPEC_SHAPES == 3 && SQ_SPEC_SAMPLING == 4 && SQ_SPEC_INTEGRATION == 5 && SQ_SPEC_SHADING == 6 &&
      SQ_SPEC_CLIP_PLANES == 7 && SQ_SPEC_CHUNK_BITS == 8 && SQ_SPEC_JITTER == 9 &&
      SQ_SPEC_TETRAHEDRAL_LAYOUT == 10 && SQ_SPEC_TILED_LAUNCH == 11 && SQ_SPEC_COMPONENT_MIX == 12,
    "specialization constant ids are the indices of `values`");
  VkSpecializationInfo specialization{ SQ_SPEC_COUNT, entries, sizeof(values), values };
  Pipeline p;
  if (context_.path() == VulkanQueryPath::RayQuery)
  {
    p.pipeline = createComputePipeline(modules_[0].get(), specialization);
  }
  else
  {
    // The split walk's finisher is the traversal kernel compiled to resume stopped rays.
    createRayTracingPipeline(p, modules_[split ? 7 : 1].get(), specialization);
    if (split)
    {
      p.splitWalk = createComputePipeline(modules_[5].get(), specialization);
      p.splitQuery = std::make_unique<Pipeline>();
      createRayTracingPipeline(*p.splitQuery, modules_[6].get(), specialization);
    }
  }
  if (context_.capturesStatistics())
  {
    p.statistics = describeExecutables(p.pipeline.get());
    if (split)
      p.statistics += describeExecutables(p.splitWalk.get()) + describeExecutables(p.splitQuery->pipeline.get());
  }
  return pipelines_.emplace(key, std::move(p)).first->second;
}

DeviceObject<VkPipeline> Pipelines::createComputePipeline(
  VkShaderModule module, const VkSpecializationInfo& specialization) const
{
  VkComputePipelineCreateInfo info{ VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO };
  info.stage = { VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO };
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &specialization;
  info.layout = pipelineLayout_.get();
  info.flags = context_.capturesStatistics() ? VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR : 0;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(context_.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline),
    "vkCreateComputePipelines");
  return DeviceObject<VkPipeline>(context_.device(), pipeline, vkDestroyPipeline);
}

// "NAME: statistic value, ..." per executable of `pipeline` (VK_KHR_pipeline_executable_properties):
// what the driver's compiler made of each stage, such as its registers and spilled bytes.
std::string Pipelines::describeExecutables(VkPipeline pipeline) const
{
  const VkDevice device = context_.device();
  VkPipelineInfoKHR pipelineInfo{ VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR };
  pipelineInfo.pipeline = pipeline;
  std::uint32_t count = 0;
  check(context_.getExecutableProperties(device, &pipelineInfo, &count, nullptr), "vkGetPipelineExecutablePropertiesKHR");
  std::vector<VkPipelineExecutablePropertiesKHR> executables(count, { VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR });
  check(context_.getExecutableProperties(device, &pipelineInfo, &count, executables.data()),
    "vkGetPipelineExecutablePropertiesKHR");
  std::string text;
  for (std::uint32_t e = 0; e < count; ++e)
  {
    VkPipelineExecutableInfoKHR executable{ VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR };
    executable.pipeline = pipeline;
    executable.executableIndex = e;
    std::uint32_t statisticCount = 0;
    check(context_.getExecutableStatistics(device, &executable, &statisticCount, nullptr),
      "vkGetPipelineExecutableStatisticsKHR");
    std::vector<VkPipelineExecutableStatisticKHR> statistics(
      statisticCount, { VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR });
    check(context_.getExecutableStatistics(device, &executable, &statisticCount, statistics.data()),
      "vkGetPipelineExecutableStatisticsKHR");
    text += std::string(executables[e].name) + " (subgroup " + std::to_string(executables[e].subgroupSize) + "):";
    for (std::uint32_t i = 0; i < statisticCount; ++i)
    {
      const VkPipelineExecutableStatisticKHR& s = statistics[i];
      std::string value;
      switch (s.format)
      {
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR: value = s.value.b32 ? "yes" : "no"; break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR: value = std::to_string(s.value.i64); break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR: value = std::to_string(s.value.u64); break;
        default: value = std::to_string(s.value.f64); break;
      }
      text += std::string(i ? ", " : " ") + s.name + " " + value;
    }
    text += "\n";
  }
  return text;
}


void Pipelines::createRayTracingPipeline(Pipeline& p, VkShaderModule raygen, const VkSpecializationInfo& specialization) const
{
  const VkShaderStageFlagBits stageBits[4] = { VK_SHADER_STAGE_RAYGEN_BIT_KHR,
    VK_SHADER_STAGE_ANY_HIT_BIT_KHR, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, VK_SHADER_STAGE_MISS_BIT_KHR };
  VkPipelineShaderStageCreateInfo stageInfos[4];
  for (int i = 0; i < 4; ++i)
  {
    stageInfos[i] = { VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO };
    stageInfos[i].stage = stageBits[i];
    stageInfos[i].module = i == 0 ? raygen : modules_[i + 1].get();
    stageInfos[i].pName = "main";
    stageInfos[i].pSpecializationInfo = &specialization;
  }
  VkRayTracingShaderGroupCreateInfoKHR groups[3];
  for (auto& g : groups)
  {
    g = { VK_STRUCTURE_TYPE_RAY_TRACING_SHADER_GROUP_CREATE_INFO_KHR };
    g.generalShader = g.closestHitShader = g.anyHitShader = g.intersectionShader = VK_SHADER_UNUSED_KHR;
  }
  groups[0].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  groups[0].generalShader = 0;
  groups[1].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  groups[1].generalShader = 3;
  groups[2].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR;
  groups[2].anyHitShader = 1;
  groups[2].closestHitShader = 2;
  VkRayTracingPipelineCreateInfoKHR info{ VK_STRUCTURE_TYPE_RAY_TRACING_PIPELINE_CREATE_INFO_KHR };
  info.stageCount = 4;
  info.pStages = stageInfos;
  info.groupCount = 3;
  info.pGroups = groups;
  info.maxPipelineRayRecursionDepth = 1;
  info.layout = pipelineLayout_.get();
  info.flags = context_.capturesStatistics() ? VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR : 0;
  const VkDevice device = context_.device();
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(context_.createRtPipelines(device, VK_NULL_HANDLE, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline),
    "vkCreateRayTracingPipelinesKHR");
  p.pipeline = DeviceObject<VkPipeline>(device, pipeline, vkDestroyPipeline);

  // Shader binding table: raygen, miss, hit group, each in a region aligned to the base
  // alignment (one record per region).
  const VkPhysicalDeviceRayTracingPipelinePropertiesKHR& rtProperties = context_.pipelineProperties();
  const std::uint32_t handleSize = rtProperties.shaderGroupHandleSize;
  const auto align = [](std::uint32_t x, std::uint32_t a) { return (x + a - 1) / a * a; };
  const std::uint32_t stride = align(handleSize, rtProperties.shaderGroupHandleAlignment);
  const std::uint32_t region = align(stride, rtProperties.shaderGroupBaseAlignment);
  std::vector<std::uint8_t> handles(3 * handleSize);
  check(context_.getGroupHandles(device, pipeline, 0, 3, handles.size(), handles.data()),
    "vkGetRayTracingShaderGroupHandlesKHR");
  p.shaderBindingTable = context_.createBuffer(3 * region + rtProperties.shaderGroupBaseAlignment,
    VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR, true, "the shader binding table");
  const VkDeviceSize baseAlignment = rtProperties.shaderGroupBaseAlignment;
  const VkDeviceAddress base =
    (p.shaderBindingTable.address + baseAlignment - 1) / baseAlignment * baseAlignment;
  auto* bytes = static_cast<std::uint8_t*>(p.shaderBindingTable.mapped) + (base - p.shaderBindingTable.address);
  for (int g = 0; g < 3; ++g)
  {
    std::memcpy(bytes + g * region, handles.data() + g * handleSize, handleSize);
  }
  p.raygen = { base, region, region };
  p.miss = { base + region, stride, stride };
  p.hit = { base + 2 * region, stride, stride };
}

} // namespace sq::vulkan
