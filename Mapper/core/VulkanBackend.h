// The GPU core: the face triangles in a Vulkan acceleration structure (one BLAS, one TLAS
// instance) and the traversal of Shaders/Traversal.glsl, run as a compute shader with ray
// queries (VK_KHR_ray_query) or, on drivers that offer ray-tracing pipelines but no ray
// queries, as a ray-generation shader (VK_KHR_ray_tracing_pipeline). Runs on GPUs and on Mesa's
// lavapipe (CPU). Same semantics and statistics as EmbreeBackend.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "Backend.h"

namespace sq
{

/// How a query ray is traced on the device.
enum class VulkanQueryPath
{
  Auto, ///< ray queries where the device has them, else a ray-tracing pipeline
  RayQuery, ///< compute shader with rayQueryEXT
  Pipeline, ///< ray-generation shader with traceRayEXT
};
const char* vulkanQueryPathName(VulkanQueryPath path);

/// A Vulkan device and what it offers for this renderer.
struct VulkanDeviceInfo
{
  int index = 0;
  std::string name;
  std::string type; ///< "discrete GPU", "integrated GPU", "virtual GPU", "CPU", "other"
  std::string driver; ///< driver name and version
  bool accelerationStructure = false;
  bool rayQuery = false;
  bool rayTracingPipeline = false;
  /// What one buffer may hold (Documentation/ARCHITECTURE.md, "Device limits"): the range one
  /// storage-buffer binding reaches, the largest allocation the driver promises, and the largest
  /// buffer where the device reports it (VK_KHR_maintenance4; 0 where it does not).
  std::uint64_t maxStorageBufferRange = 0;
  std::uint64_t maxMemoryAllocationSize = 0;
  std::uint64_t maxBufferSize = 0;
  bool usable() const { return accelerationStructure && (rayQuery || rayTracingPipeline); }
  bool isGpu() const { return type != "CPU"; }
};

struct VulkanOptions
{
  /// Device to use: its index, or part of its name; empty: $SQ_VULKAN_DEVICE, else the first
  /// usable GPU, else the first usable device (lavapipe).
  std::string device;
  /// Query path; Auto: $SQ_VULKAN_QUERY_PATH ("ray-query" or "pipeline") if set.
  VulkanQueryPath path = VulkanQueryPath::Auto;
  /// Enable the Khronos validation layer and count its messages (also $SQ_VULKAN_VALIDATION=1).
  bool validation = false;
  /// Only a GPU will do (BackendKind::Auto's test): throw when the chosen device is a CPU.
  bool requireGpu = false;
  /// For tests only: what one device buffer may hold, below the device's own limits, so that a
  /// small mesh takes the path of one past them (its arrays split into chunks, its triangles into
  /// several acceleration structures). 0: the device's limits.
  std::uint64_t bufferLimitForTesting = 0;
  /// Make each pipeline with its compiler's statistics (registers, spills, instructions) where
  /// the driver reports them (VK_KHR_pipeline_executable_properties); see pipelineStatistics().
  bool pipelineStatistics = false;
  /// Ray-tracing pipeline path: launch the pixels as 8 x 8 tiles, 64 consecutive invocations to a
  /// tile (SQ_SPEC_TILED_LAUNCH), instead of the image's rows and columns as the launch's; also
  /// $SQ_VULKAN_TILED_LAUNCH=1. The compute path's workgroups are 8 x 8 tiles either way.
  bool tiledLaunch = false;
  /// Build the acceleration structures for the fastest queries alone, without the driver's
  /// low-memory build; also $SQ_VULKAN_STRUCTURES=fast-trace. By default they are built with
  /// both hints (VK_BUILD_ACCELERATION_STRUCTURE_LOW_MEMORY_BIT_KHR and PREFER_FAST_TRACE): on
  /// an NVIDIA H200 that took 9.6% off the structures (202.8 -> 183.3 bytes per cell, 7.5% of
  /// the device's bytes) for 2% of point and segment query's frame rate and nothing of the
  /// hybrid method's, which queries about twice a ray (Bench/VULKAN_GPU.md).
  bool fastTraceStructures = false;
  /// Ray-tracing pipeline path, hybrid method, sampled frames: the split walk (a compute kernel
  /// walks each ray until it needs a query, a ray-tracing kernel answers the queries, in rounds;
  /// Shaders/Traversal.glsl). Off: one ray-tracing kernel does it all, as before; also
  /// $SQ_VULKAN_SPLIT_WALK=0.
  bool splitWalk = true;
  /// The split walk's rounds of queries before the ray-tracing kernel finishes the rays still
  /// waiting; also $SQ_VULKAN_SPLIT_ROUNDS. A ray of the hybrid method asks about two queries
  /// (its entry, and past its exit whether it enters again).
  int splitRounds = 3;
  /// The split walk also for meshes in the general layout (not all tetrahedra). Off by default:
  /// on an NVIDIA H200, 10M generated mixed cells at 1024x1024 ran at 2.35 fps split against
  /// 3.17 in one kernel (their walk reads triangle records and the finisher took half the frame;
  /// Bench/VULKAN_GPU.md); the tests turn it on to cover the split on every cell shape.
  bool splitGeneralLayout = false;
};

/// How the mesh lies in device memory (Documentation/ARCHITECTURE.md, "Device limits").
struct VulkanMeshLayout
{
  /// Bytes of one chunk of the mesh's arrays; 0 where each array is one buffer.
  std::uint64_t chunkBytes = 0;
  /// The most chunks of one array (1 where each array is one buffer).
  std::uint32_t mostChunks = 0;
  /// Bottom-level acceleration structures over the triangles (one TLAS instance each).
  std::uint32_t accelerationStructures = 0;
  /// What one buffer may hold here: the least of the device's limits (and the test's cap).
  std::uint64_t bufferLimit = 0;
};

class VulkanBackend final : public Backend
{
public:
  /// Creates the instance and device; throws std::runtime_error saying why when there is no
  /// Vulkan, no device with ray tracing, or the named device does not exist.
  explicit VulkanBackend(const VulkanOptions& options = {});
  ~VulkanBackend() override;
  VulkanBackend(const VulkanBackend&) = delete;
  VulkanBackend& operator=(const VulkanBackend&) = delete;

  BackendKind kind() const override { return BackendKind::Vulkan; }
  using Backend::setGeometry;
  void setGeometry(
    std::shared_ptr<const MeshGeometry> geometry, const BuildProgress& progress) override;
  void setScalars(std::shared_ptr<const ScalarField> field) override;
  void setTransferFunction(const TransferFunction& transferFunction) override;
  RenderResult render(const RenderRequest& request) override;
  void release() override;

  /// Every Vulkan device of this machine; empty when there is no Vulkan loader or driver.
  static std::vector<VulkanDeviceInfo> listDevices(std::string* error = nullptr);

  const VulkanDeviceInfo& device() const;
  VulkanQueryPath queryPath() const;
  /// Messages the validation layer reported (warnings and errors) since creation.
  std::uint64_t validationMessages() const;
  std::string lastValidationMessage() const;
  /// Times the scalars and the step table were uploaded (to test that only they are).
  int scalarUploads() const;
  int accelerationStructureBuilds() const;
  /// How the last setGeometry laid the mesh out (no chunks and no structures before one).
  VulkanMeshLayout meshLayout() const;
  /// The compiler's statistics of the traversal pipeline of the last frame, one line per
  /// executable (shader stage) as "NAME: statistic value, ..."; empty where they were not asked
  /// for (VulkanOptions::pipelineStatistics) or the driver has none.
  std::string pipelineStatistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace sq
