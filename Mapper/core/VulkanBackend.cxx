#include "VulkanBackend.h"

#include <vulkan/vulkan.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "SqShared.h"
#include "RayTraversal.h" // pointQueryDirection
#include "Macrocells.h"
#include "PreIntegration.h"
#include "TransferFunction.h"

// SPIR-V of the shaders in Shaders/, compiled by glslangValidator at build time.
#include "TraversePipeline.rahit.h"
#include "TraversePipeline.rchit.h"
#include "TraversePipeline.rgen.h"
#include "TraversePipeline.rmiss.h"
#include "TraverseRayQuery.comp.h"

namespace sq
{

const char* vulkanQueryPathName(VulkanQueryPath path)
{
  switch (path)
  {
    case VulkanQueryPath::Auto: return "auto";
    case VulkanQueryPath::RayQuery: return "ray-query";
    case VulkanQueryPath::Pipeline: return "pipeline";
  }
  return "unknown";
}

namespace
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

VulkanDeviceInfo describe(VkPhysicalDevice device, int index)
{
  VkPhysicalDeviceDriverProperties driver{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES };
  VkPhysicalDeviceProperties2 properties{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2 };
  properties.pNext = &driver;
  vkGetPhysicalDeviceProperties2(device, &properties);
  const std::vector<VkExtensionProperties> extensions = deviceExtensions(device);
  VulkanDeviceInfo info;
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

VkInstance createInstance(bool validation, bool& validationEnabled, std::string& error)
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
    return VK_NULL_HANDLE;
  }
  return instance;
}

struct Buffer
{
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;
  VkDeviceAddress address = 0;
};

} // namespace

struct VulkanBackend::Impl
{
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queueFamily = 0;
  VkCommandPool commandPool = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memoryProperties{};
  VkPhysicalDeviceAccelerationStructurePropertiesKHR asProperties{
    VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR
  };
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtProperties{
    VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR
  };
  VulkanDeviceInfo info;
  VulkanQueryPath path = VulkanQueryPath::RayQuery;

  // Extension entry points.
  PFN_vkGetAccelerationStructureBuildSizesKHR getBuildSizes = nullptr;
  PFN_vkCreateAccelerationStructureKHR createAS = nullptr;
  PFN_vkDestroyAccelerationStructureKHR destroyAS = nullptr;
  PFN_vkCmdBuildAccelerationStructuresKHR cmdBuildAS = nullptr;
  PFN_vkGetAccelerationStructureDeviceAddressKHR getASAddress = nullptr;
  PFN_vkCreateRayTracingPipelinesKHR createRtPipelines = nullptr;
  PFN_vkGetRayTracingShaderGroupHandlesKHR getGroupHandles = nullptr;
  PFN_vkCmdTraceRaysKHR cmdTraceRays = nullptr;

  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
  VkDescriptorPool descriptorPool = VK_NULL_HANDLE;
  VkDescriptorSet descriptorSet = VK_NULL_HANDLE;
  VkShaderModule modules[5] = {};
  struct Pipeline
  {
    VkPipeline pipeline = VK_NULL_HANDLE;
    Buffer shaderBindingTable;
    VkStridedDeviceAddressRegionKHR raygen{}, miss{}, hit{}, callable{};
  };
  std::map<std::uint32_t, Pipeline> pipelines;

  // Geometry.
  std::shared_ptr<const MeshGeometry> geometry;
  Buffer points, indices, triangles, faces, cells, connectivity, cellFaces;
  Buffer blasBuffer, tlasBuffer, instances;
  VkAccelerationStructureKHR blas = VK_NULL_HANDLE, tlas = VK_NULL_HANDLE;
  double buildSeconds = 0.0;
  std::uint64_t structureBytes = 0;
  int asBuilds = 0;
  std::uint32_t shapeMask = 0;

  // Scalars and transfer function.
  std::shared_ptr<const ScalarField> field;
  Buffer scalars;
  bool scalarsDirty = false;
  TransferFunction transferFunction;
  bool hasTransferFunction = false;
  bool tableDirty = true;
  double tableStep = 0.0;
  Buffer stepTable;
  float tableRangeMin = 0.0f, tableScale = 0.0f, tableLast = 0.0f;
  StepTable::Stores tableStores = StepTable::Stores::Opacity;
  // Adaptive sampling: the macrocells' strides (ranges rebuilt with the scalars, strides with
  // the transfer function: MacrocellCache), uploaded when either changed.
  MacrocellCache macrocellCache;
  Buffer macrocells;
  bool macrocellsDirty = true;
  gpu::vec4 macrocellLower{ 0.0f }, macrocellSize{ 1.0f }, macrocellDims{ 1.0f };
  // Exact integration: the pre-integration table (uploaded once) and the transfer function's
  // knots (with the transfer function).
  Buffer preIntegration, transferKnots, transferIntervals;
  bool knotsDirty = true;
  gpu::vec4 transferParams{ 0.0f };
  // Bound where a frame does not use a feature's buffer: the kernel of that frame never reads it.
  Buffer placeholder;
  int uploads = 0;

  // Per frame.
  Buffer frame, depth, color, counts, colorReadback, countsReadback;

  // Validation.
  mutable std::mutex messageMutex;
  std::uint64_t messages = 0;
  std::string lastMessage;

  static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
    VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
  {
    auto* self = static_cast<Impl*>(user);
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT)
    {
      std::lock_guard<std::mutex> lock(self->messageMutex);
      ++self->messages;
      self->lastMessage = data && data->pMessage ? data->pMessage : "";
      // Validation is asked for by whoever wants to read its findings.
      std::fprintf(stderr, "vulkan validation: %s\n", self->lastMessage.c_str());
    }
    return VK_FALSE;
  }

  // ---- memory ----

  std::uint32_t memoryType(std::uint32_t bits, VkMemoryPropertyFlags wanted) const
  {
    for (std::uint32_t i = 0; i < memoryProperties.memoryTypeCount; ++i)
    {
      if ((bits & (1u << i)) && (memoryProperties.memoryTypes[i].propertyFlags & wanted) == wanted)
      {
        return i;
      }
    }
    return UINT32_MAX;
  }

  Buffer createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible)
  {
    Buffer b;
    b.size = std::max<VkDeviceSize>(size, 16);
    VkBufferCreateInfo info{ VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO };
    info.size = b.size;
    info.usage = usage | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    check(vkCreateBuffer(device, &info, nullptr, &b.buffer), "vkCreateBuffer");
    VkMemoryRequirements requirements;
    vkGetBufferMemoryRequirements(device, b.buffer, &requirements);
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
    const VkResult result = vkAllocateMemory(device, &allocate, nullptr, &b.memory);
    if (result != VK_SUCCESS)
    {
      vkDestroyBuffer(device, b.buffer, nullptr);
      check(result, "vkAllocateMemory");
    }
    vkBindBufferMemory(device, b.buffer, b.memory, 0);
    if (hostVisible)
    {
      check(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    }
    VkBufferDeviceAddressInfo address{ VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO };
    address.buffer = b.buffer;
    b.address = vkGetBufferDeviceAddress(device, &address);
    return b;
  }

  void destroy(Buffer& b)
  {
    if (b.buffer)
    {
      vkDestroyBuffer(device, b.buffer, nullptr);
      vkFreeMemory(device, b.memory, nullptr);
    }
    b = Buffer{};
  }

  template <class Record>
  void submitAndWait(Record record)
  {
    VkCommandBufferAllocateInfo allocate{ VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO };
    allocate.commandPool = commandPool;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    VkCommandBuffer commands;
    check(vkAllocateCommandBuffers(device, &allocate, &commands), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{ VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO };
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(commands, &begin);
    record(commands);
    vkEndCommandBuffer(commands);
    VkSubmitInfo submit{ VK_STRUCTURE_TYPE_SUBMIT_INFO };
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &commands;
    vkResetFences(device, 1, &fence);
    VkResult result = vkQueueSubmit(queue, 1, &submit, fence);
    if (result == VK_SUCCESS)
    {
      result = vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX);
    }
    vkFreeCommandBuffers(device, commandPool, 1, &commands);
    check(result, "vkQueueSubmit/vkWaitForFences");
  }

  void barrier(VkCommandBuffer commands, VkPipelineStageFlags from, VkPipelineStageFlags to)
  {
    VkMemoryBarrier memory{ VK_STRUCTURE_TYPE_MEMORY_BARRIER };
    memory.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
    memory.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
    vkCmdPipelineBarrier(commands, from, to, 0, 1, &memory, 0, nullptr, 0, nullptr);
  }

  /// A device-local buffer holding `bytes`, filled through a host-visible staging buffer.
  Buffer upload(const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage)
  {
    Buffer target = createBuffer(bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
    if (bytes == 0)
    {
      return target;
    }
    Buffer staging = createBuffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    std::memcpy(staging.mapped, data, bytes);
    try
    {
      submitAndWait([&](VkCommandBuffer commands) {
        VkBufferCopy region{ 0, 0, bytes };
        vkCmdCopyBuffer(commands, staging.buffer, target.buffer, 1, &region);
      });
    }
    catch (...)
    {
      destroy(staging);
      destroy(target);
      throw;
    }
    destroy(staging);
    return target;
  }

  // ---- device ----

  void create(const VulkanOptions& options)
  {
    const bool validation = options.validation || environment("SQ_VULKAN_VALIDATION") == "1";
    bool validationEnabled = false;
    std::string error;
    instance = createInstance(validation, validationEnabled, error);
    if (!instance)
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
      auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
      VkDebugUtilsMessengerCreateInfoEXT info{ VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT };
      info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
        VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
      info.pfnUserCallback = &Impl::onMessage;
      info.pUserData = this;
      if (createMessenger)
      {
        createMessenger(instance, &info, nullptr, &messenger);
      }
    }
    choosePhysicalDevice(options);
    createDevice();
    createLayouts();
  }

  void choosePhysicalDevice(const VulkanOptions& options)
  {
    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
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
    info = infos[chosen];
    physical = devices[chosen];
    if (options.requireGpu && !info.isGpu())
    {
      throw std::runtime_error("no GPU with Vulkan ray tracing (only '" + info.name + "', a CPU device)");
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
      path = info.rayQuery ? VulkanQueryPath::RayQuery : VulkanQueryPath::Pipeline;
    }
    else
    {
      path = requested;
      if ((path == VulkanQueryPath::RayQuery && !info.rayQuery) ||
        (path == VulkanQueryPath::Pipeline && !info.rayTracingPipeline))
      {
        throw std::runtime_error(std::string("the Vulkan device '") + info.name + "' has no " +
          (path == VulkanQueryPath::RayQuery ? "VK_KHR_ray_query" : "VK_KHR_ray_tracing_pipeline"));
      }
    }
    vkGetPhysicalDeviceMemoryProperties(physical, &memoryProperties);
    VkPhysicalDeviceProperties2 properties{ VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2 };
    asProperties.pNext = path == VulkanQueryPath::Pipeline ? &rtProperties : nullptr;
    properties.pNext = &asProperties;
    vkGetPhysicalDeviceProperties2(physical, &properties);
  }

  void createDevice()
  {
    std::uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &familyCount, families.data());
    queueFamily = UINT32_MAX;
    for (std::uint32_t i = 0; i < familyCount; ++i)
    {
      if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)
      {
        queueFamily = i;
        break;
      }
    }
    if (queueFamily == UINT32_MAX)
    {
      throw std::runtime_error("the Vulkan device '" + info.name + "' has no compute queue");
    }
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{ VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO };
    queueInfo.queueFamilyIndex = queueFamily;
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
    if (path == VulkanQueryPath::RayQuery)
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
    VkDeviceCreateInfo deviceInfo{ VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO };
    deviceInfo.pNext = path == VulkanQueryPath::RayQuery ? static_cast<void*>(&rayQuery) : &pipeline;
    deviceInfo.queueCreateInfoCount = 1;
    deviceInfo.pQueueCreateInfos = &queueInfo;
    deviceInfo.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    deviceInfo.ppEnabledExtensionNames = extensions.data();
    check(vkCreateDevice(physical, &deviceInfo, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, queueFamily, 0, &queue);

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
    if (path == VulkanQueryPath::Pipeline)
    {
      load(createRtPipelines, "vkCreateRayTracingPipelinesKHR");
      load(getGroupHandles, "vkGetRayTracingShaderGroupHandlesKHR");
      load(cmdTraceRays, "vkCmdTraceRaysKHR");
    }

    VkCommandPoolCreateInfo poolInfo{ VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO };
    poolInfo.queueFamilyIndex = queueFamily;
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    check(vkCreateCommandPool(device, &poolInfo, nullptr, &commandPool), "vkCreateCommandPool");
    VkFenceCreateInfo fenceInfo{ VK_STRUCTURE_TYPE_FENCE_CREATE_INFO };
    check(vkCreateFence(device, &fenceInfo, nullptr, &fence), "vkCreateFence");
  }

  VkShaderModule createModule(const std::uint32_t* code, std::size_t bytes)
  {
    VkShaderModuleCreateInfo info{ VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO };
    info.codeSize = bytes;
    info.pCode = code;
    VkShaderModule module;
    check(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
    return module;
  }

  VkShaderStageFlags stages() const
  {
    return path == VulkanQueryPath::RayQuery ? VK_SHADER_STAGE_COMPUTE_BIT
                                             : VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR;
  }

  void createLayouts()
  {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (std::uint32_t b = SQ_BINDING_TLAS; b < SQ_BINDING_END; ++b)
    {
      VkDescriptorSetLayoutBinding binding{};
      binding.binding = b;
      binding.descriptorCount = 1;
      binding.stageFlags = stages();
      binding.descriptorType = b == SQ_BINDING_TLAS ? VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR
        : b == SQ_BINDING_FRAME                     ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                    : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      bindings.push_back(binding);
    }
    VkDescriptorSetLayoutCreateInfo layoutInfo{ VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO };
    layoutInfo.bindingCount = static_cast<std::uint32_t>(bindings.size());
    layoutInfo.pBindings = bindings.data();
    check(vkCreateDescriptorSetLayout(device, &layoutInfo, nullptr, &setLayout), "vkCreateDescriptorSetLayout");
    VkPipelineLayoutCreateInfo pipelineInfo{ VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO };
    pipelineInfo.setLayoutCount = 1;
    pipelineInfo.pSetLayouts = &setLayout;
    check(vkCreatePipelineLayout(device, &pipelineInfo, nullptr, &pipelineLayout), "vkCreatePipelineLayout");
    const VkDescriptorPoolSize sizes[] = { { VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1 },
      { VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1 }, { VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, SQ_BINDING_END - 2 } };
    VkDescriptorPoolCreateInfo poolInfo{ VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO };
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = 3;
    poolInfo.pPoolSizes = sizes;
    check(vkCreateDescriptorPool(device, &poolInfo, nullptr, &descriptorPool), "vkCreateDescriptorPool");
    VkDescriptorSetAllocateInfo setInfo{ VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO };
    setInfo.descriptorPool = descriptorPool;
    setInfo.descriptorSetCount = 1;
    setInfo.pSetLayouts = &setLayout;
    check(vkAllocateDescriptorSets(device, &setInfo, &descriptorSet), "vkAllocateDescriptorSets");

    if (path == VulkanQueryPath::RayQuery)
    {
      modules[0] = createModule(TraverseRayQuery_comp, sizeof(TraverseRayQuery_comp));
    }
    else
    {
      modules[1] = createModule(TraversePipeline_rgen, sizeof(TraversePipeline_rgen));
      modules[2] = createModule(TraversePipeline_rahit, sizeof(TraversePipeline_rahit));
      modules[3] = createModule(TraversePipeline_rchit, sizeof(TraversePipeline_rchit));
      modules[4] = createModule(TraversePipeline_rmiss, sizeof(TraversePipeline_rmiss));
    }
    frame = createBuffer(sizeof(gpu::FrameParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    placeholder = createBuffer(16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  }

  /// The pipeline specialized for one combination of method, centering, depth, cell shapes,
  /// sampling and integration.
  Pipeline& pipelineFor(int method, int cellData, int hasDepth, int shapes, int adaptive, int exact, int shade)
  {
    const std::uint32_t key = method | (cellData << 1) | (hasDepth << 2) | (shapes << 3) | (adaptive << 7) |
      (exact << 8) | (shade << 9);
    auto found = pipelines.find(key);
    if (found != pipelines.end())
    {
      return found->second;
    }
    const std::int32_t values[SQ_SPEC_COUNT] = { method, cellData, hasDepth, shapes, adaptive, exact, shade };
    VkSpecializationMapEntry entries[SQ_SPEC_COUNT];
    for (std::uint32_t i = 0; i < SQ_SPEC_COUNT; ++i)
    {
      entries[i] = { i, static_cast<std::uint32_t>(i * sizeof(std::int32_t)), sizeof(std::int32_t) };
    }
    static_assert(SQ_SPEC_METHOD == 0 && SQ_SPEC_CELL_DATA == 1 && SQ_SPEC_DEPTH == 2 &&
        SQ_SPEC_SHAPES == 3 && SQ_SPEC_SAMPLING == 4 && SQ_SPEC_INTEGRATION == 5 && SQ_SPEC_SHADING == 6,
      "specialization constant ids are the indices of `values`");
    VkSpecializationInfo specialization{ SQ_SPEC_COUNT, entries, sizeof(values), values };
    Pipeline p;
    if (path == VulkanQueryPath::RayQuery)
    {
      VkComputePipelineCreateInfo info{ VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO };
      info.stage = { VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO };
      info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
      info.stage.module = modules[0];
      info.stage.pName = "main";
      info.stage.pSpecializationInfo = &specialization;
      info.layout = pipelineLayout;
      check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline),
        "vkCreateComputePipelines");
    }
    else
    {
      createRayTracingPipeline(p, specialization);
    }
    return pipelines.emplace(key, p).first->second;
  }

  void createRayTracingPipeline(Pipeline& p, const VkSpecializationInfo& specialization)
  {
    const VkShaderStageFlagBits stageBits[4] = { VK_SHADER_STAGE_RAYGEN_BIT_KHR,
      VK_SHADER_STAGE_ANY_HIT_BIT_KHR, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, VK_SHADER_STAGE_MISS_BIT_KHR };
    VkPipelineShaderStageCreateInfo stageInfos[4];
    for (int i = 0; i < 4; ++i)
    {
      stageInfos[i] = { VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO };
      stageInfos[i].stage = stageBits[i];
      stageInfos[i].module = modules[i + 1];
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
    info.layout = pipelineLayout;
    check(createRtPipelines(device, VK_NULL_HANDLE, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline),
      "vkCreateRayTracingPipelinesKHR");

    // Shader binding table: raygen, miss, hit group, each in a region aligned to the base
    // alignment (one record per region).
    const std::uint32_t handleSize = rtProperties.shaderGroupHandleSize;
    const auto align = [](std::uint32_t x, std::uint32_t a) { return (x + a - 1) / a * a; };
    const std::uint32_t stride = align(handleSize, rtProperties.shaderGroupHandleAlignment);
    const std::uint32_t region = align(stride, rtProperties.shaderGroupBaseAlignment);
    std::vector<std::uint8_t> handles(3 * handleSize);
    check(getGroupHandles(device, p.pipeline, 0, 3, handles.size(), handles.data()),
      "vkGetRayTracingShaderGroupHandlesKHR");
    p.shaderBindingTable = createBuffer(3 * region + rtProperties.shaderGroupBaseAlignment,
      VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR, true);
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

  // ---- geometry ----

  void releaseGeometry()
  {
    if (!device)
    {
      return;
    }
    vkDeviceWaitIdle(device);
    if (tlas)
    {
      destroyAS(device, tlas, nullptr);
    }
    if (blas)
    {
      destroyAS(device, blas, nullptr);
    }
    tlas = blas = VK_NULL_HANDLE;
    for (Buffer* b : { &points, &indices, &triangles, &faces, &cells, &connectivity, &cellFaces,
           &blasBuffer, &tlasBuffer, &instances })
    {
      destroy(*b);
    }
    geometry.reset();
    structureBytes = 0;
  }

  VkAccelerationStructureKHR buildStructure(VkAccelerationStructureTypeKHR type,
    const VkAccelerationStructureGeometryKHR& geometryInfo, std::uint32_t primitiveCount, Buffer& storage)
  {
    VkAccelerationStructureBuildGeometryInfoKHR build{
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR
    };
    build.type = type;
    build.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
    build.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
    build.geometryCount = 1;
    build.pGeometries = &geometryInfo;
    VkAccelerationStructureBuildSizesInfoKHR sizes{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR };
    getBuildSizes(device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &build, &primitiveCount, &sizes);
    storage = createBuffer(sizes.accelerationStructureSize,
      VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR, false);
    VkAccelerationStructureCreateInfoKHR createInfo{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR };
    createInfo.buffer = storage.buffer;
    createInfo.size = sizes.accelerationStructureSize;
    createInfo.type = type;
    VkAccelerationStructureKHR structure;
    check(createAS(device, &createInfo, nullptr, &structure), "vkCreateAccelerationStructureKHR");
    const VkDeviceSize alignment = std::max<VkDeviceSize>(1, asProperties.minAccelerationStructureScratchOffsetAlignment);
    Buffer scratch = createBuffer(sizes.buildScratchSize + alignment, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
    build.dstAccelerationStructure = structure;
    build.scratchData.deviceAddress = (scratch.address + alignment - 1) / alignment * alignment;
    VkAccelerationStructureBuildRangeInfoKHR range{ primitiveCount, 0, 0, 0 };
    const VkAccelerationStructureBuildRangeInfoKHR* ranges = &range;
    try
    {
      submitAndWait([&](VkCommandBuffer commands) { cmdBuildAS(commands, 1, &build, &ranges); });
    }
    catch (...)
    {
      destroy(scratch);
      destroyAS(device, structure, nullptr);
      throw;
    }
    destroy(scratch);
    structureBytes += sizes.accelerationStructureSize;
    return structure;
  }

  void setGeometry(std::shared_ptr<const MeshGeometry> g)
  {
    releaseGeometry();
    const auto start = std::chrono::steady_clock::now();
    const FaceSet& fs = g->faces;
    const Mesh& mesh = g->mesh;
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    const VkBufferUsageFlags buildInput = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;

    std::vector<glm::vec4> pointData(mesh.pointCount());
    for (std::size_t i = 0; i < mesh.pointCount(); ++i)
    {
      pointData[i] = glm::vec4(glm::vec3(mesh.points[i]), 1.0f);
    }
    std::vector<gpu::TriangleRecord> triangleData(fs.triangles.size());
    for (std::size_t t = 0; t < fs.triangles.size(); ++t)
    {
      triangleData[t].normal = glm::vec4(fs.triangleNormals[t], 0.0f);
      triangleData[t].face = glm::ivec4(static_cast<int>(fs.triangleFace[t]), static_cast<int>(fs.triangles[t].x), 0, 0);
    }
    std::vector<gpu::FaceRecord> faceData(fs.faces.size());
    for (std::size_t f = 0; f < fs.faces.size(); ++f)
    {
      const Face& face = fs.faces[f];
      faceData[f].cells = glm::ivec4(face.innerCell, face.outerCell, static_cast<int>(face.firstTriangle),
        static_cast<int>(face.triangleCount));
    }
    std::vector<glm::uvec4> cellData(mesh.cellCount());
    shapeMask = 0;
    for (std::size_t c = 0; c < mesh.cellCount(); ++c)
    {
      const auto shape = static_cast<std::uint32_t>(mesh.cellShapes[c]);
      cellData[c] = glm::uvec4(static_cast<std::uint32_t>(mesh.cellOffsets[c]),
        shape | (fs.cellConvex[c] ? 0x100u : 0u), fs.cellFaceOffsets[c],
        fs.cellFaceOffsets[c + 1] - fs.cellFaceOffsets[c]);
      if (fs.cellFaceOffsets[c + 1] > fs.cellFaceOffsets[c])
      {
        shapeMask |= 1u << shape;
      }
    }
    std::vector<std::int32_t> cellFaceData(fs.cellFaces.size());
    for (std::size_t k = 0; k < fs.cellFaces.size(); ++k)
    {
      const auto id = static_cast<std::int32_t>(fs.cellFaces[k]);
      cellFaceData[k] = fs.cellFaceOutward[k] > 0 ? id : -id - 1;
    }

    try
    {
      points = upload(pointData.data(), pointData.size() * sizeof(glm::vec4), storage | buildInput);
      indices = upload(fs.triangles.data(), fs.triangles.size() * sizeof(glm::u32vec3), buildInput);
      triangles = upload(triangleData.data(), triangleData.size() * sizeof(gpu::TriangleRecord), storage);
      faces = upload(faceData.data(), faceData.size() * sizeof(gpu::FaceRecord), storage);
      cells = upload(cellData.data(), cellData.size() * sizeof(glm::uvec4), storage);
      connectivity = upload(mesh.connectivity.data(), mesh.connectivity.size() * sizeof(std::int32_t), storage);
      cellFaces = upload(cellFaceData.data(), cellFaceData.size() * sizeof(std::int32_t), storage);

      // BLAS over the face triangles. Not opaque: the traversal shaders see every candidate
      // and apply the exit-face tie rule.
      VkAccelerationStructureGeometryKHR triangleGeometry{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR };
      triangleGeometry.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
      auto& tri = triangleGeometry.geometry.triangles;
      tri = { VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR };
      tri.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
      tri.vertexData.deviceAddress = points.address;
      tri.vertexStride = sizeof(glm::vec4);
      tri.maxVertex = static_cast<std::uint32_t>(mesh.pointCount() - 1);
      tri.indexType = VK_INDEX_TYPE_UINT32;
      tri.indexData.deviceAddress = indices.address;
      blas = buildStructure(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, triangleGeometry,
        static_cast<std::uint32_t>(fs.triangles.size()), blasBuffer);

      // TLAS: one instance, identity transform (the mesh is already in its local frame).
      VkAccelerationStructureDeviceAddressInfoKHR addressInfo{
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR
      };
      addressInfo.accelerationStructure = blas;
      VkAccelerationStructureInstanceKHR instance{};
      instance.transform.matrix[0][0] = instance.transform.matrix[1][1] = instance.transform.matrix[2][2] = 1.0f;
      instance.mask = 0xFF;
      instance.flags = VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR;
      instance.accelerationStructureReference = getASAddress(device, &addressInfo);
      instances = createBuffer(sizeof(instance), buildInput, true);
      std::memcpy(instances.mapped, &instance, sizeof(instance));
      VkAccelerationStructureGeometryKHR instanceGeometry{ VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR };
      instanceGeometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
      instanceGeometry.geometry.instances = { VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR };
      instanceGeometry.geometry.instances.data.deviceAddress = instances.address;
      tlas = buildStructure(VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, instanceGeometry, 1, tlasBuffer);
    }
    catch (...)
    {
      releaseGeometry();
      throw;
    }
    structureBytes += points.size + indices.size + triangles.size + faces.size + cells.size +
      connectivity.size + cellFaces.size;
    geometry = std::move(g);
    ++asBuilds;
    const auto stop = std::chrono::steady_clock::now();
    buildSeconds = geometry->faceSetSeconds + std::chrono::duration<double>(stop - start).count();
  }

  // ---- a frame ----

  void ensureHostBuffer(Buffer& b, VkDeviceSize bytes, VkBufferUsageFlags usage, bool hostVisible)
  {
    if (b.buffer && b.size >= bytes)
    {
      return;
    }
    vkDeviceWaitIdle(device);
    destroy(b);
    b = createBuffer(bytes, usage, hostVisible);
  }

  void writeDescriptors(bool adaptive, bool exact)
  {
    VkWriteDescriptorSetAccelerationStructureKHR structureWrite{
      VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR
    };
    structureWrite.accelerationStructureCount = 1;
    structureWrite.pAccelerationStructures = &tlas;
    const Buffer* buffers[SQ_BINDING_END] = { nullptr, &frame, &points, &triangles, &faces, &cells,
      &connectivity, &cellFaces, &scalars, &stepTable, &depth, &color, &counts,
      adaptive ? &macrocells : &placeholder, exact ? &preIntegration : &placeholder,
      exact ? &transferKnots : &placeholder, exact ? &transferIntervals : &placeholder };
    static_assert(SQ_BINDING_TRANSFER_INTERVALS == 16 && SQ_BINDING_END == 17, "bindings are the indices of `buffers`");
    VkDescriptorBufferInfo infos[SQ_BINDING_END];
    VkWriteDescriptorSet writes[SQ_BINDING_END];
    for (std::uint32_t b = 0; b < SQ_BINDING_END; ++b)
    {
      writes[b] = { VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET };
      writes[b].dstSet = descriptorSet;
      writes[b].dstBinding = b;
      writes[b].descriptorCount = 1;
      if (b == SQ_BINDING_TLAS)
      {
        writes[b].pNext = &structureWrite;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
        continue;
      }
      infos[b] = { buffers[b]->buffer, 0, VK_WHOLE_SIZE };
      writes[b].descriptorType = b == SQ_BINDING_FRAME ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[b].pBufferInfo = &infos[b];
    }
    vkUpdateDescriptorSets(device, SQ_BINDING_END, writes, 0, nullptr);
  }

  RenderResult render(const RenderRequest& request);

  ~Impl()
  {
    if (device)
    {
      vkDeviceWaitIdle(device);
      releaseGeometry();
      for (Buffer* b : { &scalars, &stepTable, &frame, &depth, &color, &counts,
             &colorReadback, &countsReadback, &macrocells, &preIntegration, &transferKnots,
             &transferIntervals, &placeholder })
      {
        destroy(*b);
      }
      for (auto& [key, p] : pipelines)
      {
        vkDestroyPipeline(device, p.pipeline, nullptr);
        destroy(p.shaderBindingTable);
      }
      for (VkShaderModule m : modules)
      {
        if (m)
        {
          vkDestroyShaderModule(device, m, nullptr);
        }
      }
      if (descriptorPool)
        vkDestroyDescriptorPool(device, descriptorPool, nullptr);
      if (pipelineLayout)
        vkDestroyPipelineLayout(device, pipelineLayout, nullptr);
      if (setLayout)
        vkDestroyDescriptorSetLayout(device, setLayout, nullptr);
      if (fence)
        vkDestroyFence(device, fence, nullptr);
      if (commandPool)
        vkDestroyCommandPool(device, commandPool, nullptr);
      vkDestroyDevice(device, nullptr);
    }
    if (messenger)
    {
      auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
      if (destroyMessenger)
        destroyMessenger(instance, messenger, nullptr);
    }
    if (instance)
    {
      vkDestroyInstance(instance, nullptr);
    }
  }
};

RenderResult VulkanBackend::Impl::render(const RenderRequest& request)
{
  checkRenderInputs(request, geometry.get(), field.get(), hasTransferFunction ? &transferFunction : nullptr);

  // Scalars and the step table go up only when they changed.
  if (scalarsDirty)
  {
    vkDeviceWaitIdle(device);
    destroy(scalars);
    scalars = upload(field->values.data(), field->values.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    scalarsDirty = false;
    ++uploads;
  }
  const bool adaptive = request.sampling == Sampling::Adaptive;
  const bool exact = request.integration == Integration::Exact;
  const StepTable::Stores stores = adaptive ? StepTable::Stores::OpticalDepth : StepTable::Stores::Opacity;
  if (tableDirty || tableStep != request.step || tableStores != stores)
  {
    const StepTable table(transferFunction, request.step, stores);
    tableStores = stores;
    vkDeviceWaitIdle(device);
    destroy(stepTable);
    stepTable = upload(table.entries().data(), table.entries().size() * sizeof(glm::vec4),
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    tableRangeMin = static_cast<float>(table.rangeMin());
    tableScale = static_cast<float>(table.scale());
    tableLast = static_cast<float>(table.entries().size() - 1);
    tableStep = request.step;
    tableDirty = false;
    ++uploads;
  }
  if (adaptive && macrocellsDirty)
  {
    const MacrocellGrid& grid = macrocellCache.update(*geometry, *field, transferFunction);
    const std::vector<std::uint32_t> strides(grid.strides.begin(), grid.strides.end());
    vkDeviceWaitIdle(device);
    destroy(macrocells);
    macrocells = upload(strides.data(), strides.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    macrocellLower = gpu::vec4(glm::vec3(grid.lower), 0.0f);
    macrocellSize = gpu::vec4(glm::vec3(grid.size), 0.0f);
    macrocellDims = gpu::vec4(glm::vec3(grid.dims), 0.0f);
    macrocellsDirty = false;
  }
  if (exact && !preIntegration.buffer)
  {
    const std::vector<float>& values = PreIntegrationTable::instance().values();
    preIntegration = upload(values.data(), values.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  }
  if (exact && knotsDirty)
  {
    const PiecewiseLinearTransfer transfer(transferFunction);
    std::vector<gpu::TransferKnot> knots(transfer.knots().size());
    for (std::size_t i = 0; i < knots.size(); ++i)
    {
      knots[i].value = transfer.values()[i];
      knots[i].position = gpu::vec4(transfer.knots()[i], 0.0f, 0.0f, 0.0f);
    }
    vkDeviceWaitIdle(device);
    destroy(transferKnots);
    destroy(transferIntervals);
    transferKnots = upload(knots.data(), knots.size() * sizeof(gpu::TransferKnot), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    transferIntervals = upload(transfer.intervalOfEntry().data(),
      transfer.intervalOfEntry().size() * sizeof(int), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    transferParams = gpu::vec4(static_cast<float>(transfer.rangeMin()), static_cast<float>(transfer.scale()),
      transfer.last(), static_cast<float>(transfer.scalarTolerance()));
    knotsDirty = false;
  }

  const int width = request.camera.width, height = request.camera.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const bool hasDepth = !request.depthNdc.empty();
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  ensureHostBuffer(depth, hasDepth ? pixels * sizeof(float) : 16, storage, true);
  if (hasDepth)
  {
    std::memcpy(depth.mapped, request.depthNdc.data(), pixels * sizeof(float));
  }
  ensureHostBuffer(color, pixels * sizeof(glm::vec4), storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false);
  ensureHostBuffer(counts, pixels * sizeof(gpu::PixelCounts), storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false);
  ensureHostBuffer(colorReadback, pixels * sizeof(glm::vec4), VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  ensureHostBuffer(countsReadback, pixels * sizeof(gpu::PixelCounts), VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);

  gpu::FrameParams params{};
  params.ndcToLocal = glm::mat4(request.camera.ndcToLocal);
  params.boundsLower = glm::vec4(glm::vec3(geometry->boundsLower), 0.0f);
  params.boundsUpper = glm::vec4(glm::vec3(geometry->boundsUpper), 0.0f);
  params.pointQueryDirection = glm::vec4(pointQueryDirection(), 0.0f);
  params.tableScalarMin = tableRangeMin;
  params.tableEntriesPerUnit = tableScale;
  params.tableLastEntry = tableLast;
  params.step = static_cast<float>(request.step);
  params.faceTolerance = static_cast<float>(geometry->faceTolerance());
  params.earlyTerminationOpacity = request.earlyTerminationOpacity;
  params.width = static_cast<gpu::uint>(width);
  params.height = static_cast<gpu::uint>(height);
  {
    // Near and far points of the pixel rays, affine in the pixel centre (the unprojection's w
    // does not depend on x, y for perspective and parallel projections).
    const Ray r00 = request.camera.pixelRay(0, 0), r10 = request.camera.pixelRay(1, 0),
              r01 = request.camera.pixelRay(0, 1);
    auto farPoint = [](const Ray& r) { return r.origin + r.farDistance * r.direction; };
    const glm::dvec3 nearDx = r10.origin - r00.origin, nearDy = r01.origin - r00.origin;
    const glm::dvec3 farDx = farPoint(r10) - farPoint(r00), farDy = farPoint(r01) - farPoint(r00);
    params.nearCorner = glm::vec4(glm::vec3(r00.origin - 0.5 * (nearDx + nearDy)), 0.0f);
    params.nearDx = glm::vec4(glm::vec3(nearDx), 0.0f);
    params.nearDy = glm::vec4(glm::vec3(nearDy), 0.0f);
    params.farCorner = glm::vec4(glm::vec3(farPoint(r00) - 0.5 * (farDx + farDy)), 0.0f);
    params.farDx = glm::vec4(glm::vec3(farDx), 0.0f);
    params.farDy = glm::vec4(glm::vec3(farDy), 0.0f);
  }
  params.macrocellLower = macrocellLower;
  params.macrocellSize = macrocellSize;
  params.macrocellDims = macrocellDims;
  params.transferScalarMin = transferParams.x;
  params.transferEntriesPerUnit = transferParams.y;
  params.transferLastEntry = transferParams.z;
  params.curvedSegmentTolerance = transferParams.w;
  params.shading = gpu::vec4(request.shading.ambient, request.shading.diffuse, request.shading.specular,
    request.shading.specularPower);
  std::memcpy(frame.mapped, &params, sizeof(params));
  writeDescriptors(adaptive, exact);

  const int method = request.method == TraversalMethod::Point ? 1 : 0;
  const int cellData = field->centering == ScalarCentering::Cell ? 1 : 0;
  Pipeline& p = pipelineFor(method, cellData, hasDepth ? 1 : 0, static_cast<int>(shapeMask),
    adaptive ? 1 : 0, exact ? 1 : 0, request.shading.enabled && !cellData ? 1 : 0);

  const auto start = std::chrono::steady_clock::now();
  submitAndWait([&](VkCommandBuffer commands) {
    const VkPipelineBindPoint bindPoint = path == VulkanQueryPath::RayQuery
      ? VK_PIPELINE_BIND_POINT_COMPUTE
      : VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR;
    vkCmdBindPipeline(commands, bindPoint, p.pipeline);
    vkCmdBindDescriptorSets(commands, bindPoint, pipelineLayout, 0, 1, &descriptorSet, 0, nullptr);
    VkPipelineStageFlags shaderStage;
    if (path == VulkanQueryPath::RayQuery)
    {
      vkCmdDispatch(commands, (width + SQ_WORKGROUP_SIZE - 1) / SQ_WORKGROUP_SIZE,
        (height + SQ_WORKGROUP_SIZE - 1) / SQ_WORKGROUP_SIZE, 1);
      shaderStage = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    }
    else
    {
      cmdTraceRays(commands, &p.raygen, &p.miss, &p.hit, &p.callable, width, height, 1);
      shaderStage = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR;
    }
    barrier(commands, shaderStage, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferCopy colorRegion{ 0, 0, pixels * sizeof(glm::vec4) };
    vkCmdCopyBuffer(commands, color.buffer, colorReadback.buffer, 1, &colorRegion);
    VkBufferCopy countRegion{ 0, 0, pixels * sizeof(gpu::PixelCounts) };
    vkCmdCopyBuffer(commands, counts.buffer, countsReadback.buffer, 1, &countRegion);
    barrier(commands, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT);
  });
  const auto stop = std::chrono::steady_clock::now();

  RenderResult result;
  result.width = width;
  result.height = height;
  result.rgba.resize(pixels);
  std::memcpy(result.rgba.data(), colorReadback.mapped, pixels * sizeof(glm::vec4));
  if (request.queryCounts)
  {
    result.queryCounts.resize(pixels);
  }
  RenderStats& stats = result.stats;
  const auto* pixelCounts = static_cast<const gpu::PixelCounts*>(countsReadback.mapped);
  for (std::size_t i = 0; i < pixels; ++i)
  {
    const glm::uvec4 c = pixelCounts[i].counts;
    stats.rays += c.w & 1u;
    stats.lostRays += (c.w >> 1) & 1u;
    stats.queriesTotal += c.x;
    stats.queriesPerRayMax = std::max<std::uint64_t>(stats.queriesPerRayMax, c.x);
    stats.samplesTotal += c.y;
    stats.cellsCrossed += c.z;
    if (request.queryCounts)
    {
      result.queryCounts[i] = c.x;
    }
    glm::vec4& px = result.rgba[i];
    if (!std::isfinite(px.r) || !std::isfinite(px.g) || !std::isfinite(px.b) || !std::isfinite(px.a))
    {
      ++stats.nanPixels;
      px = glm::vec4(0.0f);
    }
  }
  finishRenderStats(stats, BackendKind::Vulkan, request, *geometry,
    std::chrono::duration<double>(stop - start).count(), buildSeconds, structureBytes);
  stats.device = info.name;
  return result;
}

VulkanBackend::VulkanBackend(const VulkanOptions& options)
  : impl_(std::make_unique<Impl>())
{
  impl_->create(options); // on a throw, ~Impl releases what was created
}

VulkanBackend::~VulkanBackend() = default;

void VulkanBackend::setGeometry(std::shared_ptr<const MeshGeometry> geometry)
{
  impl_->setGeometry(std::move(geometry));
  impl_->macrocellCache.geometryOrScalarsChanged();
  impl_->macrocellsDirty = true;
}

void VulkanBackend::setScalars(std::shared_ptr<const ScalarField> field)
{
  impl_->field = std::move(field);
  impl_->scalarsDirty = true;
  impl_->macrocellCache.geometryOrScalarsChanged();
  impl_->macrocellsDirty = true;
}

void VulkanBackend::setTransferFunction(const TransferFunction& transferFunction)
{
  impl_->transferFunction = transferFunction;
  impl_->hasTransferFunction = true;
  impl_->tableDirty = true;
  impl_->macrocellCache.transferFunctionChanged();
  impl_->macrocellsDirty = true;
  impl_->knotsDirty = true;
}

RenderResult VulkanBackend::render(const RenderRequest& request)
{
  return impl_->render(request);
}

void VulkanBackend::release()
{
  if (impl_)
  {
    impl_->releaseGeometry();
  }
}

std::vector<VulkanDeviceInfo> VulkanBackend::listDevices(std::string* error)
{
  std::vector<VulkanDeviceInfo> list;
  bool validation = false;
  std::string message;
  VkInstance instance = createInstance(false, validation, message);
  if (!instance)
  {
    if (error)
      *error = message;
    return list;
  }
  std::uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance, &count, devices.data());
  for (std::uint32_t i = 0; i < count; ++i)
  {
    list.push_back(describe(devices[i], static_cast<int>(i)));
  }
  vkDestroyInstance(instance, nullptr);
  return list;
}

const VulkanDeviceInfo& VulkanBackend::device() const
{
  return impl_->info;
}

VulkanQueryPath VulkanBackend::queryPath() const
{
  return impl_->path;
}

std::uint64_t VulkanBackend::validationMessages() const
{
  std::lock_guard<std::mutex> lock(impl_->messageMutex);
  return impl_->messages;
}

std::string VulkanBackend::lastValidationMessage() const
{
  std::lock_guard<std::mutex> lock(impl_->messageMutex);
  return impl_->lastMessage;
}

int VulkanBackend::scalarUploads() const
{
  return impl_->uploads;
}

int VulkanBackend::accelerationStructureBuilds() const
{
  return impl_->asBuilds;
}

} // namespace sq
