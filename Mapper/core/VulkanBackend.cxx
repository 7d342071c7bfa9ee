// The Vulkan core as a Backend: a device (vulkan/VulkanContext), the traversal's pipelines
// (vulkan/VulkanPipelines), what the GPU holds of the scene (vulkan/VulkanScene) and one frame
// (vulkan/VulkanFrame). Owning handles (vulkan/VulkanHandles.h) release everything in reverse
// order of creation.
#include "VulkanBackend.h"

#include <stdexcept>

#include <vector>

#include "vulkan/VulkanContext.h"
#include "vulkan/VulkanFrame.h"
#include "vulkan/VulkanPipelines.h"
#include "vulkan/VulkanScene.h"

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

struct VulkanBackend::Impl
{
  explicit Impl(const VulkanOptions& options)
    : context(options)
    , pipelines(context)
    , scene(context)
    , frame(context)
  {
  }
  ~Impl() { context.waitIdle(); }

  // Declared in the order of creation; destroyed in reverse, the device last.
  vulkan::Context context;
  vulkan::Pipelines pipelines;
  vulkan::Scene scene;
  vulkan::Frame frame;
};

VulkanBackend::VulkanBackend(const VulkanOptions& options)
  : impl_(std::make_unique<Impl>(options)) // on a throw, what was created is released
{
}

VulkanBackend::~VulkanBackend() = default;

void VulkanBackend::setGeometry(
  std::shared_ptr<const MeshGeometry> geometry, const BuildProgress& progress)
{
  impl_->scene.setGeometry(std::move(geometry), progress);
}

void VulkanBackend::setScalars(std::shared_ptr<const ScalarField> field)
{
  impl_->scene.setScalars(std::move(field));
}

void VulkanBackend::setTransferFunction(const TransferFunction& transferFunction)
{
  impl_->scene.setTransferFunction(transferFunction);
}

RenderResult VulkanBackend::render(const RenderRequest& request)
{
  vulkan::Scene& scene = impl_->scene;
  checkRenderInputs(request, scene.geometry(), scene.field(), scene.transferFunction());

  scene.prepare(request);
  return impl_->frame.render(request, scene, impl_->pipelines);
}

void VulkanBackend::release()
{
  if (impl_)
  {
    impl_->scene.releaseGeometry();
  }
}

std::vector<VulkanDeviceInfo> VulkanBackend::listDevices(std::string* error)
{
  std::vector<VulkanDeviceInfo> list;
  bool validation = false;
  std::string message;
  const vulkan::Instance instance = vulkan::createInstance(false, validation, message);
  if (!instance)
  {
    if (error)
      *error = message;
    return list;
  }
  std::uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance.get(), &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance.get(), &count, devices.data());
  for (std::uint32_t i = 0; i < count; ++i)
  {
    list.push_back(vulkan::describe(devices[i], static_cast<int>(i)));
  }
  return list;
}

const VulkanDeviceInfo& VulkanBackend::device() const
{
  return impl_->context.info();
}

VulkanQueryPath VulkanBackend::queryPath() const
{
  return impl_->context.path();
}

std::uint64_t VulkanBackend::validationMessages() const
{
  return impl_->context.validationMessages();
}

std::string VulkanBackend::lastValidationMessage() const
{
  return impl_->context.lastValidationMessage();
}

int VulkanBackend::scalarUploads() const
{
  return impl_->scene.uploads();
}

int VulkanBackend::accelerationStructureBuilds() const
{
  return impl_->scene.accelerationStructureBuilds();
}

VulkanMeshLayout VulkanBackend::meshLayout() const
{
  return impl_->scene.layout();
}

std::string VulkanBackend::pipelineStatistics() const
{
  return impl_->frame.lastPipelineStatistics();
}

} // namespace sq
