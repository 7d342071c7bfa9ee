#include "VulkanContext.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace sq::vulkan
{

void check(VkResult result, const char* what)
{
  if (result != VK_SUCCESS)
  {
    std::ostringstream message;
    message << what << " failed (VkResult " << static_cast<int>(result) << ")";
    if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY)
    {
      message << ": out of memory";
    }
    throw std::runtime_error(message.str());
  }
}

namespace
{

std::string environment(const char* name)
{
  const char* value = std::getenv(name);
  return value ? value : "";
}

const char* deviceTypeName(VkPhysicalDeviceType type)
{
  switch (type)
  {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

bool hasExtension(const std::vector<VkExtensionProperties>& list, const char* name)
{
  return std::any_of(list.begin(), list.end(),
    [name](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

std::vector<VkExtensionProperties> deviceExtensions(VkPhysicalDevice device)
{
  std::uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> list(count);
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, list.data());
  return list;
}

} // namespace

VulkanDeviceInfo describe(VkPhysicalDevice device, int index)
{
  const std::vector<VkExtensionProperties> extensions = deviceExtensions(device);
  VkPhysicalDeviceMaintenance4Properties maintenance4{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_PROPERTIES };
  VkPhysicalDeviceMaintenance3Properties maintenance3{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES };
  const bool hasMaintenance4 = hasExtension(extensions, VK_KHR_MAINTENANCE_4_EXTENSION_NAME);
  maintenance3.pNext = hasMaintenance4 ? &maintenance4 : nullptr;
  VkPhysicalDeviceDriverProperties driver{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES };
  driver.pNext = &maintenance3;
  VkPhysicalDeviceProperties2 properties{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2 };
  properties.pNext = &driver;
  vkGetPhysicalDeviceProperties2(device, &properties);
  VulkanDeviceInfo info;
  info.maxStorageBufferRange = properties.properties.limits.maxStorageBufferRange;
  info.maxMemoryAllocationSize = maintenance3.maxMemoryAllocationSize;
  info.maxBufferSize = hasMaintenance4 ? maintenance4.maxBufferSize : 0;
  info.index = index;
  info.name = properties.properties.deviceName;
  info.type = deviceTypeName(properties.properties.deviceType);
  info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
  info.accelerationStructure = hasExtension(extensions, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME) &&
    hasExtension(extensions, VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME);
  info.rayQuery = hasExtension(extensions, VK_KHR_RAY_QUERY_EXTENSION_NAME);
  info.rayTracingPipeline = hasExtension(extensions, VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME);
  return info;
}

Instance createInstance(bool validation, bool& validationEnabled, std::string& error)
{
  VkApplicationInfo app{ VK_STRUCTURE_TYPE_APPLICATION_INFO };
  app.pApplicationName = "SegmentQueryVolumeMapper";
  app.apiVersion = VK_API_VERSION_1_2;
  std::vector<const char*> layers, extensions;
  validationEnabled = false;
  if (validation)
  {
    std::uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> available(count);
    vkEnumerateInstanceLayerProperties(&count, available.data());
    for (const VkLayerProperties& layer : available)
    {
      if (std::strcmp(layer.layerName, "VK_LAYER_KHRONOS_validation") == 0)
      {
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        validationEnabled = true;
      }
    }
  }
  VkInstanceCreateInfo info{ VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO };
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult result = vkCreateInstance(&info, nullptr, &instance);
  if (result != VK_SUCCESS)
  {
    error = "no Vulkan driver could be loaded (vkCreateInstance returned " +
      std::to_string(static_cast<int>(result)) + ")";
    return Instance();
  }
  return Instance(instance);
  }


void Instance::addMessenger(PFN_vkDebugUtilsMessengerCallbackEXT callback, void* user)
{
  auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
    vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
  VkDebugUtilsMessengerCreateInfoEXT info{ VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT };
  info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
    VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  info.pfnUserCallback = callback;
  info.pUserData = user;
  if (createMessenger)
  {
    createMessenger(instance_, &info, nullptr, &messenger_);
  }
}

void Instance::reset()
{
  if (messenger_ != VK_NULL_HANDLE)
  {
    auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroyMessenger)
      destroyMessenger(instance_, messenger_, nullptr);
  }
  if (instance_ != VK_NULL_HANDLE)
  {
    vkDestroyInstance(instance_, nullptr);
  }
  messenger_ = VK_NULL_HANDLE;
  instance_ = VK_NULL_HANDLE;
}

Context::Context(const VulkanOptions& options)
  : bufferLimitForTesting_(options.bufferLimitForTesting)
  , capturesStatistics_(options.pipelineStatistics)
  , tiledLaunch_(options.tiledLaunch || environment("SQ_VULKAN_TILED_LAUNCH") == "1")
  , splitGeneralLayout_(options.splitGeneralLayout)
  , structureBuildFlags_(VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR |
      (options.fastTraceStructures || environment("SQ_VULKAN_STRUCTURES") == "fast-trace"
          ? 0
          : VK_BUILD_ACCELERATION_STRUCTURE_LOW_MEMORY_BIT_KHR))
{
  // The split walk: on unless the options or $SQ_VULKAN_SPLIT_WALK=0 turn it off; at least one
  // round of queries, at most 64.
  const std::string rounds = environment("SQ_VULKAN_SPLIT_ROUNDS");
  splitRounds_ = std::clamp(rounds.empty() ? options.splitRounds : std::atoi(rounds.c_str()), 1, 64);
  if (!options.splitWalk || environment("SQ_VULKAN_SPLIT_WALK") == "0")
    splitRounds_ = 0;
  const bool validation = options.validation || environment("SQ_VULKAN_VALIDATION") == "1";
  bool validationEnabled = false;
  std::string error;
  instance_ = createInstance(validation, validationEnabled, error);
  if (!instance_)
  {
    throw std::runtime_error(error);
  }
  if (validation && !validationEnabled)
  {
    throw std::runtime_error(
      "the Vulkan validation layer was asked for but is not installed (vulkan-validationlayers)");
  }
  if (validationEnabled)
  {
    instance_.addMessenger(&Context::onMessage, this);
  }
  choosePhysicalDevice(options);
  createDevice();
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
  VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
{
  auto* self = static_cast<Context*>(user);
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT)
  {
    std::lock_guard<std::mutex> lock(self->messageMutex_);
    ++self->messages_;
    self->lastMessage_ = data && data->pMessage ? data->pMessage : "";
    // Validation is asked for by whoever wants to read its findings.
    std::fprintf(stderr, "vulkan validation: %s\n", self->lastMessage_.c_str());
  }
  return VK_FALSE;
}

std::uint64_t Context::validationMessages() const
{
  std::lock_guard<std::mutex> lock(messageMutex_);
  return messages_;
}

std::string Context::lastValidationMessage() const
{
  std::lock_guard<std::mutex> lock(messageMutex_);
  return lastMessage_;
}

void Context::choosePhysicalDevice(const VulkanOptions& options)
{
  std::uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance_.get(), &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance_.get(), &count, devices.data());
  if (devices.empty())
  {
    throw std::runtime_error("Vulkan found no device (is a driver such as mesa-vulkan-drivers installed?)");
  }
  std::vector<VulkanDeviceInfo> infos;
  for (std::uint32_t i = 0; i < count; ++i)
  {
    infos.push_back(describe(devices[i], static_cast<int>(i)));
  }
  const std::string wanted = !options.device.empty() ? options.device : environment("SQ_VULKAN_DEVICE");
  int chosen = -1;
  if (!wanted.empty())
  {
    const bool numeric = std::all_of(wanted.begin(), wanted.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; });
    for (const VulkanDeviceInfo& d : infos)
    {
      if ((numeric && d.index == std::atoi(wanted.c_str())) ||
        (!numeric && d.name.find(wanted) != std::string::npos))
      {
        chosen = d.index;
        break;
      }
    }
    if (chosen < 0)
    {
      std::string names;
      for (const VulkanDeviceInfo& d : infos)
      {
        names += (names.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
      }
      throw std::runtime_error("no Vulkan device matches '" + wanted + "' (devices: " + names + ")");
    }
    if (!infos[chosen].usable())
    {
      throw std::runtime_error("the Vulkan device '" + infos[chosen].name +
        "' has no ray tracing (VK_KHR_acceleration_structure with VK_KHR_ray_query or "
        "VK_KHR_ray_tracing_pipeline)");
    }
  }
  else
  {
    // The first usable GPU, else the first usable device of any kind (lavapipe).
    for (int pass = 0; pass < 2 && chosen < 0; ++pass)
    {
      for (const VulkanDeviceInfo& d : infos)
      {
        if (d.usable() && (pass == 1 || d.isGpu()))
        {
          chosen = d.index;
          break;
        }
      }
    }
    if (chosen < 0)
    {
      throw std::runtime_error("no Vulkan device has ray tracing (VK_KHR_acceleration_structure "
                               "with VK_KHR_ray_query or VK_KHR_ray_tracing_pipeline); devices: " +
        std::to_string(infos.size()));
    }
  }
  info_ = infos[chosen];
  physical_ = devices[chosen];
  if (options.requireGpu && !info_.isGpu())
  {
    throw std::runtime_error("no GPU with Vulkan ray tracing (only '" + info_.name + "', a CPU device)");
  }
  VulkanQueryPath requested = options.path;
  if (requested == VulkanQueryPath::Auto)
  {
    const std::string env = environment("SQ_VULKAN_QUERY_PATH");
    requested = env == "pipeline" ? VulkanQueryPath::Pipeline
      : env == "ray-query"        ? VulkanQueryPath::RayQuery
                                  : VulkanQueryPath::Auto;
  }
  if (requested == VulkanQueryPath::Auto)
  {
    path_ = info_.rayQuery ? VulkanQueryPath::RayQuery : VulkanQueryPath::Pipeline;
  }
  else
  {
    path_ = requested;
    if ((path_ == VulkanQueryPath::RayQuery && !info_.rayQuery) ||
      (path_ == VulkanQueryPath::Pipeline && !info_.rayTracingPipeline))
    {
      throw std::runtime_error(std::string("the Vulkan device '") + info_.name + "' has no " +
        (path_ == VulkanQueryPath::RayQuery ? "VK_KHR_ray_query" : "VK_KHR_ray_tracing_pipeline"));
    }
  }
  vkGetPhysicalDeviceMemoryProperties(physical_, &memoryProperties_);
  VkPhysicalDeviceProperties2 properties{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2 };
  asProperties_.pNext = path_ == VulkanQueryPath::Pipeline ? &rtProperties_ : nullptr;
  properties.pNext = &asProperties_;
  vkGetPhysicalDeviceProperties2(physical_, &properties);
  timestampPeriod_ = properties.properties.limits.timestampPeriod;
}


void Context::createDevice()
{
  std::uint32_t familyCount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &familyCount, families.data());
  queueFamily_ = UINT32_MAX;
  for (std::uint32_t i = 0; i < familyCount; ++i)
  {
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)
    {
      queueFamily_ = i;
      break;
    }
  }
  if (queueFamily_ == UINT32_MAX)
  {
    throw std::runtime_error("the Vulkan device '" + info_.name + "' has no compute queue");
  }
  if (families[queueFamily_].timestampValidBits == 0)
  {
    timestampPeriod_ = 0.0f; // the queue writes no timestamps
  }
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{ VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO };
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  std::vector<const char*> extensions = { VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME,
    VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME };
  VkPhysicalDeviceRayQueryFeaturesKHR rayQuery{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR };
  VkPhysicalDeviceRayTracingPipelineFeaturesKHR pipeline{
    VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR
  };
  VkPhysicalDeviceAccelerationStructureFeaturesKHR structure{
    VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR
  };
  VkPhysicalDeviceVulkan12Features vulkan12{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES };
  structure.accelerationStructure = VK_TRUE;
  vulkan12.bufferDeviceAddress = VK_TRUE;
  structure.pNext = &vulkan12;
  if (path_ == VulkanQueryPath::RayQuery)
  {
    extensions.push_back(VK_KHR_RAY_QUERY_EXTENSION_NAME);
    rayQuery.rayQuery = VK_TRUE;
    rayQuery.pNext = &structure;
  }
  else
  {
    extensions.push_back(VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME);
    pipeline.rayTracingPipeline = VK_TRUE;
    pipeline.pNext = &structure;
  }
  // The compilers' statistics of each pipeline (registers, spills, instructions), where asked
  // for and the driver reports them.
  VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR executables{
    VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR
  };
  capturesStatistics_ = capturesStatistics_ &&
    hasExtension(deviceExtensions(physical_), VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
  if (capturesStatistics_)
  {
    extensions.push_back(VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
    executables.pipelineExecutableInfo = VK_TRUE;
    executables.pNext = vulkan12.pNext;
    vulkan12.pNext = &executables;
  }
#if SQ_PHASE_CLOCKS
  // The diagnostic build's shader clocks (CMake SQ_PHASE_CLOCKS).
  VkPhysicalDeviceShaderClockFeaturesKHR clocks{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_CLOCK_FEATURES_KHR };
  extensions.push_back(VK_KHR_SHADER_CLOCK_EXTENSION_NAME);
  clocks.shaderSubgroupClock = VK_TRUE;
  clocks.pNext = vulkan12.pNext;
  vulkan12.pNext = &clocks;
#endif
  VkDeviceCreateInfo deviceInfo{ VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO };
  deviceInfo.pNext = path_ == VulkanQueryPath::RayQuery ? static_cast<void*>(&rayQuery) : &pipeline;
  deviceInfo.queueCreateInfoCount = 1;
  deviceInfo.pQueueCreateInfos = &queueInfo;
  deviceInfo.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  deviceInfo.ppEnabledExtensionNames = extensions.data();
  VkDevice device = VK_NULL_HANDLE;
  check(vkCreateDevice(physical_, &deviceInfo, nullptr, &device), "vkCreateDevice");
  device_ = Device(device);
  vkGetDeviceQueue(device, queueFamily_, 0, &queue_);

  auto load = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(vkGetDeviceProcAddr(device, name));
    if (!fn)
    {
      throw std::runtime_error(std::string("the Vulkan driver lacks ") + name);
    }
  };
  load(getBuildSizes, "vkGetAccelerationStructureBuildSizesKHR");
  load(createAS, "vkCreateAccelerationStructureKHR");
  load(destroyAS, "vkDestroyAccelerationStructureKHR");
  load(cmdBuildAS, "vkCmdBuildAccelerationStructuresKHR");
  load(getASAddress, "vkGetAccelerationStructureDeviceAddressKHR");
  load(cmdWriteASProperties, "vkCmdWriteAccelerationStructuresPropertiesKHR");
  load(cmdCopyAS, "vkCmdCopyAccelerationStructureKHR");
  if (path_ == VulkanQueryPath::Pipeline)
  {
    load(createRtPipelines, "vkCreateRayTracingPipelinesKHR");
    load(getGroupHandles, "vkGetRayTracingShaderGroupHandlesKHR");
    load(cmdTraceRays, "vkCmdTraceRaysKHR");
  }
  if (capturesStatistics_)
  {
    load(getExecutableProperties, "vkGetPipelineExecutablePropertiesKHR");
    load(getExecutableStatistics, "vkGetPipelineExecutableStatisticsKHR");
  }

  VkCommandPoolCreateInfo poolInfo{ VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO };
  poolInfo.queueFamilyIndex = queueFamily_;
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vkCreateCommandPool(device, &poolInfo, nullptr, &pool), "vkCreateCommandPool");
  commandPool_ = DeviceObject<VkCommandPool>(device, pool, vkDestroyCommandPool);
  VkFenceCreateInfo fenceInfo{ VK_STRUCTURE_TYPE_FENCE_CREATE_INFO };
  VkFence fence = VK_NULL_HANDLE;
  check(vkCreateFence(device, &fenceInfo, nullptr, &fence), "vkCreateFence");
  fence_ = DeviceObject<VkFence>(device, fence, vkDestroyFence);
}


VkShaderStageFlags Context::stages() const
{
  // Compute on both paths: the frame's finishing pass (FinishFrame.comp) is a compute shader.
  return path_ == VulkanQueryPath::RayQuery
    ? VK_SHADER_STAGE_COMPUTE_BIT
    : VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR | VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR |
      VK_SHADER_STAGE_COMPUTE_BIT;
}

std::uint32_t Context::memoryType(std::uint32_t bits, VkMemoryPropertyFlags wanted) const
{
  for (std::uint32_t i = 0; i < memoryProperties_.memoryTypeCount; ++i)
  {
    if ((bits & (1u << i)) && (memoryProperties_.memoryTypes[i].propertyFlags & wanted) == wanted)
    {
      return i;
    }
  }
  return UINT32_MAX;
}


VkDeviceSize Context::bufferLimit() const
{
  VkDeviceSize limit = std::min<VkDeviceSize>(info_.maxStorageBufferRange, info_.maxMemoryAllocationSize);
  if (info_.maxBufferSize > 0)
  {
    limit = std::min<VkDeviceSize>(limit, info_.maxBufferSize);
  }
  if (bufferLimitForTesting_ > 0)
  {
    limit = std::min<VkDeviceSize>(limit, bufferLimitForTesting_);
  }
  return limit;
}

std::string Context::describeBufferLimit() const
{
  std::ostringstream text;
  text << "one buffer of the Vulkan device '" << info_.name << "' holds at most " << bufferLimit()
       << " bytes (maxStorageBufferRange " << info_.maxStorageBufferRange << ", maxMemoryAllocationSize "
       << info_.maxMemoryAllocationSize;
  if (info_.maxBufferSize > 0)
  {
    text << ", maxBufferSize " << info_.maxBufferSize;
  }
  if (bufferLimitForTesting_ > 0)
  {
    text << ", the test's cap " << bufferLimitForTesting_;
  }
  text << ")";
  return text.str();
}

Buffer Context::createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible, const char* what) const
{
  if (size > bufferLimit())
  {
    // Past the limit a binding would not reach its end, an allocation may fail or not: refused
    // here, by name, never left to the driver.
    std::ostringstream message;
    message << what << " needs " << size << " bytes, but " << describeBufferLimit();
    throw std::runtime_error(message.str());
  }
  Buffer b;
  b.size = std::max<VkDeviceSize>(size, 16);
  VkBufferCreateInfo info{ VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO };
  info.size = b.size;
  info.usage = usage | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  const VkDevice device = device_.get();
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vkCreateBuffer(device, &info, nullptr, &buffer), "vkCreateBuffer");
  b.buffer = DeviceObject<VkBuffer>(device, buffer, vkDestroyBuffer);
  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device, buffer, &requirements);
  const VkMemoryPropertyFlags wanted = hostVisible
    ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
    : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  std::uint32_t type = memoryType(requirements.memoryTypeBits, wanted);
  if (type == UINT32_MAX)
  {
    type = memoryType(requirements.memoryTypeBits, 0);
  }
  VkMemoryAllocateFlagsInfo flags{ VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO };
  flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  VkMemoryAllocateInfo allocate{ VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO };
  allocate.pNext = &flags;
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device, &allocate, nullptr, &memory), "vkAllocateMemory");
  b.memory = DeviceObject<VkDeviceMemory>(device, memory, vkFreeMemory);
  vkBindBufferMemory(device, buffer, memory, 0);
  if (hostVisible)
  {
    check(vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
  }
  VkBufferDeviceAddressInfo address{ VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO };
  address.buffer = buffer;
  b.address = vkGetBufferDeviceAddress(device, &address);
  return b;
}


Buffer Context::upload(const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage, const char* what) const
{
  Buffer target = createBuffer(bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false, what);
  if (bytes == 0)
  {
    return target;
  }
  Buffer staging = createBuffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, what);
  std::memcpy(staging.mapped, data, bytes);
  submitAndWait([&](VkCommandBuffer commands) {
    VkBufferCopy region{ 0, 0, bytes };
    vkCmdCopyBuffer(commands, staging.get(), target.get(), 1, &region);
  });
  return target;
}


VkCommandBuffer Context::beginCommands() const
{
  VkCommandBufferAllocateInfo allocate{ VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO };
  allocate.commandPool = commandPool_.get();
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  VkCommandBuffer commands;
  check(vkAllocateCommandBuffers(device_.get(), &allocate, &commands), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo begin{ VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO };
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vkBeginCommandBuffer(commands, &begin);
  return commands;
}

void Context::submit(VkCommandBuffer commands) const
{
  vkEndCommandBuffer(commands);
  VkSubmitInfo submitInfo{ VK_STRUCTURE_TYPE_SUBMIT_INFO };
  submitInfo.commandBufferCount = 1;
  submitInfo.pCommandBuffers = &commands;
  const VkFence fence = fence_.get();
  vkResetFences(device_.get(), 1, &fence);
  VkResult result = vkQueueSubmit(queue_, 1, &submitInfo, fence);
  if (result == VK_SUCCESS)
  {
    result = vkWaitForFences(device_.get(), 1, &fence, VK_TRUE, UINT64_MAX);
  }
  vkFreeCommandBuffers(device_.get(), commandPool_.get(), 1, &commands);
  check(result, "vkQueueSubmit/vkWaitForFences");
}

void Context::barrier(VkCommandBuffer commands, VkPipelineStageFlags from, VkPipelineStageFlags to)
{
  VkMemoryBarrier memory{ VK_STRUCTURE_TYPE_MEMORY_BARRIER };
  memory.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  memory.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  vkCmdPipelineBarrier(commands, from, to, 0, 1, &memory, 0, nullptr, 0, nullptr);
}

} // namespace sq::vulkan
