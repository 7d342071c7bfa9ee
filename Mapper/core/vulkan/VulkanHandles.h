// Owning Vulkan handles: each frees what it holds when it goes out of scope, so that no class of
// the Vulkan core needs a destroy ladder and an exception halfway through a build leaks nothing.
// Members are destroyed in the reverse order of their declaration: declare what depends on a
// handle after it.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace sq::vulkan
{

/// Throws std::runtime_error naming the call when `result` is not VK_SUCCESS (with "out of
/// memory" for the two out-of-memory results).
void check(VkResult result, const char* what);

/// vkDestroy* / vkFree* of an object owned by a device.
template <class Handle>
using DeviceDestroy = void(VKAPI_PTR*)(VkDevice, Handle, const VkAllocationCallbacks*);

/// One object of a device, destroyed with `destroy` when this goes away.
template <class Handle>
class DeviceObject
{
public:
  DeviceObject() = default;
  DeviceObject(VkDevice device, Handle handle, DeviceDestroy<Handle> destroy)
    : device_(device)
    , handle_(handle)
    , destroy_(destroy)
  {
  }
  ~DeviceObject() { reset(); }
  DeviceObject(DeviceObject&& other) noexcept { *this = std::move(other); }
  DeviceObject& operator=(DeviceObject&& other) noexcept
  {
    if (this != &other)
    {
      reset();
      device_ = std::exchange(other.device_, VK_NULL_HANDLE);
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
      destroy_ = std::exchange(other.destroy_, nullptr);
    }
    return *this;
  }
  DeviceObject(const DeviceObject&) = delete;
  DeviceObject& operator=(const DeviceObject&) = delete;

  Handle get() const { return handle_; }
  const Handle* address() const { return &handle_; }
  explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }
  void reset()
  {
    if (handle_ != VK_NULL_HANDLE && destroy_)
    {
      destroy_(device_, handle_, nullptr);
    }
    handle_ = VK_NULL_HANDLE;
  }

private:
  VkDevice device_ = VK_NULL_HANDLE;
  Handle handle_ = VK_NULL_HANDLE;
  DeviceDestroy<Handle> destroy_ = nullptr;
};

/// The instance (with the debug messenger when validation is on).
class Instance
{
public:
  Instance() = default;
  explicit Instance(VkInstance instance)
    : instance_(instance)
  {
  }
  ~Instance() { reset(); }
  Instance(Instance&& other) noexcept { *this = std::move(other); }
  Instance& operator=(Instance&& other) noexcept
  {
    if (this != &other)
    {
      reset();
      instance_ = std::exchange(other.instance_, VK_NULL_HANDLE);
      messenger_ = std::exchange(other.messenger_, VK_NULL_HANDLE);
    }
    return *this;
  }
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance get() const { return instance_; }
  explicit operator bool() const { return instance_ != VK_NULL_HANDLE; }
  /// Reports validation messages of severity warning and above to `callback`.
  void addMessenger(PFN_vkDebugUtilsMessengerCallbackEXT callback, void* user);
  void reset();

private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
};

/// Waits for the device to be idle, then destroys it.
struct DeviceDeleter
{
  void operator()(VkDevice device) const
  {
    vkDeviceWaitIdle(device);
    vkDestroyDevice(device, nullptr);
  }
};
/// The logical device; everything created from it must be gone before it is.
using Device = std::unique_ptr<std::remove_pointer_t<VkDevice>, DeviceDeleter>;

/// A buffer with its own memory, mapped when host-visible, with its device address.
struct Buffer
{
  DeviceObject<VkDeviceMemory> memory; // freed after the buffer is destroyed (declared first)
  DeviceObject<VkBuffer> buffer;
  VkDeviceSize size = 0;
  void* mapped = nullptr;
  VkDeviceAddress address = 0;

  VkBuffer get() const { return buffer.get(); }
  explicit operator bool() const { return static_cast<bool>(buffer); }
};

} // namespace sq::vulkan
