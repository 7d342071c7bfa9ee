// The Vulkan device the core runs on: instance (and validation messenger), the chosen physical
// device and its query path, the logical device with one compute queue, a command pool and a
// fence, the ray-tracing entry points, and the memory helpers everything else uses (buffers,
// uploads through a staging buffer, one-shot command submission).
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "VulkanBackend.h"
#include "VulkanHandles.h"

namespace sq::vulkan
{

/// What a device offers this renderer (index, name, type, driver, ray-tracing extensions).
VulkanDeviceInfo describe(VkPhysicalDevice device, int index);
/// An instance, with the validation layer and debug utils when `validation` is asked for and
/// installed; a null Instance and `error` set when no Vulkan driver can be loaded.
Instance createInstance(bool validation, bool& validationEnabled, std::string& error);

class Context
{
public:
  /// Throws std::runtime_error saying why when there is no Vulkan, no device with ray tracing,
  /// or the named device does not exist.
  explicit Context(const VulkanOptions& options);
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkDevice device() const { return device_.get(); }
  VulkanQueryPath path() const { return path_; }
  const VulkanDeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceAccelerationStructurePropertiesKHR& structureProperties() const { return asProperties_; }
  const VkPhysicalDeviceRayTracingPipelinePropertiesKHR& pipelineProperties() const { return rtProperties_; }
  /// The shader stages that read the descriptors: compute (ray query) or raygen, any-hit and
  /// closest-hit, and compute (the finishing pass) on both paths.
  VkShaderStageFlags stages() const;

  /// What one buffer may hold: the least of maxStorageBufferRange, maxMemoryAllocationSize,
  /// maxBufferSize (where reported) and VulkanOptions::bufferLimitForTesting (where set).
  VkDeviceSize bufferLimit() const;
  /// "one buffer of the Vulkan device 'NAME' holds at most N bytes (each limit)", for errors.
  std::string describeBufferLimit() const;
  /// A buffer of `size` bytes; throws std::runtime_error naming `what` where the size is past
  /// bufferLimit().
  Buffer createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible, const char* what) const;
  /// A device-local buffer holding `bytes`, filled through a host-visible staging buffer.
  Buffer upload(const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage, const char* what) const;
  /// Records with `record(VkCommandBuffer)`, submits, and waits for the queue to finish.
  template <class Record>
  void submitAndWait(Record record) const;
  static void barrier(VkCommandBuffer commands, VkPipelineStageFlags from, VkPipelineStageFlags to);
  void waitIdle() const { vkDeviceWaitIdle(device_.get()); }

  std::uint64_t validationMessages() const;
  std::string lastValidationMessage() const;
  /// Nanoseconds per tick of the queue's timestamps; 0 where it writes none.
  float timestampPeriod() const { return timestampPeriod_; }
  /// Whether pipelines are made with the compiler's statistics (VulkanOptions::pipelineStatistics
  /// where the driver has VK_KHR_pipeline_executable_properties).
  bool capturesStatistics() const { return capturesStatistics_; }
  /// Whether the ray-tracing pipeline's launch is in tiles (VulkanOptions::tiledLaunch; never on
  /// the ray-query path).
  bool tiledLaunch() const { return tiledLaunch_ && path_ == VulkanQueryPath::Pipeline; }
  /// The split walk's rounds of queries on the ray-tracing pipeline path (VulkanOptions::splitWalk,
  /// splitRounds); 0: no split walk (and always on the ray-query path, whose one compute kernel
  /// queries itself).
  int splitRounds() const { return path_ == VulkanQueryPath::Pipeline ? splitRounds_ : 0; }
  /// VulkanOptions::splitGeneralLayout.
  bool splitsGeneralLayout() const { return splitGeneralLayout_; }
  /// The build hints of every acceleration structure (VulkanOptions::fastTraceStructures).
  VkBuildAccelerationStructureFlagsKHR structureBuildFlags() const { return structureBuildFlags_; }

  // Extension entry points.
  PFN_vkGetAccelerationStructureBuildSizesKHR getBuildSizes = nullptr;
  PFN_vkCreateAccelerationStructureKHR createAS = nullptr;
  PFN_vkDestroyAccelerationStructureKHR destroyAS = nullptr;
  PFN_vkCmdBuildAccelerationStructuresKHR cmdBuildAS = nullptr;
  PFN_vkGetAccelerationStructureDeviceAddressKHR getASAddress = nullptr;
  PFN_vkCmdWriteAccelerationStructuresPropertiesKHR cmdWriteASProperties = nullptr;
  PFN_vkCmdCopyAccelerationStructureKHR cmdCopyAS = nullptr;
  PFN_vkCreateRayTracingPipelinesKHR createRtPipelines = nullptr;
  PFN_vkGetRayTracingShaderGroupHandlesKHR getGroupHandles = nullptr;
  PFN_vkCmdTraceRaysKHR cmdTraceRays = nullptr;
  PFN_vkGetPipelineExecutablePropertiesKHR getExecutableProperties = nullptr;
  PFN_vkGetPipelineExecutableStatisticsKHR getExecutableStatistics = nullptr;

private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
    VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);
  void choosePhysicalDevice(const VulkanOptions& options);
  void createDevice();
  std::uint32_t memoryType(std::uint32_t bits, VkMemoryPropertyFlags wanted) const;
  void submit(VkCommandBuffer commands) const;
  VkCommandBuffer beginCommands() const;

  // Validation messages (the messenger's callback may run on any thread).
  mutable std::mutex messageMutex_;
  std::uint64_t messages_ = 0;
  std::string lastMessage_;

  VkDeviceSize bufferLimitForTesting_ = 0;
  bool capturesStatistics_ = false;
  bool tiledLaunch_ = false;
  int splitRounds_ = 0;
  bool splitGeneralLayout_ = false;
  VkBuildAccelerationStructureFlagsKHR structureBuildFlags_ = 0;
  float timestampPeriod_ = 0.0f;
  Instance instance_;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VulkanDeviceInfo info_;
  VulkanQueryPath path_ = VulkanQueryPath::RayQuery;
  VkPhysicalDeviceMemoryProperties memoryProperties_{};
  VkPhysicalDeviceAccelerationStructurePropertiesKHR asProperties_{
    VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR
  };
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtProperties_{
    VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR
  };
  Device device_; // after the instance: destroyed before it
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queueFamily_ = 0;
  DeviceObject<VkCommandPool> commandPool_; // after the device: destroyed before it
  DeviceObject<VkFence> fence_;
};

template <class Record>
void Context::submitAndWait(Record record) const
{
  VkCommandBuffer commands = beginCommands();
  try
  {
    record(commands);
  }
  catch (...)
  {
    vkFreeCommandBuffers(device_.get(), commandPool_.get(), 1, &commands);
    throw;
  }
  submit(commands);
}

} // namespace sq::vulkan
