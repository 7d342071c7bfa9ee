// The interface both cores implement (Documentation/ARCHITECTURE.md, "Layers and what each may
// include"). The traversal method is a parameter of the request, not a separate backend.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "BuildProgress.h"
#include "MeshGeometry.h"
#include "RenderTypes.h"
#include "TransferFunction.h"

namespace sq
{

enum class BackendKind
{
  Embree, ///< Embree on the CPU
  Vulkan, ///< Vulkan ray tracing on a GPU or on lavapipe
};

const char* backendKindName(BackendKind kind);
/// Parses "embree" or "vulkan"; false for anything else.
bool parseBackendKind(const std::string& text, BackendKind& kind);

class Backend
{
public:
  virtual ~Backend() = default;
  virtual BackendKind kind() const = 0;

  /// Builds the acceleration structure over the geometry's faces. Called only when the mesh's
  /// points or cells change. Reports to `progress`; when it says stop, throws BuildAborted and
  /// holds no geometry (as after release()).
  virtual void setGeometry(
    std::shared_ptr<const MeshGeometry> geometry, const BuildProgress& progress) = 0;
  void setGeometry(std::shared_ptr<const MeshGeometry> geometry)
  {
    setGeometry(std::move(geometry), BuildProgress());
  }
  /// New scalars on the same geometry (a time step): no rebuild of the acceleration structure.
  virtual void setScalars(std::shared_ptr<const ScalarField> field) = 0;
  virtual void setTransferFunction(const TransferFunction& transferFunction) = 0;

  /// Renders one frame. Throws std::invalid_argument naming the problem when the request or
  /// the state set before it is unusable, std::bad_alloc when the image cannot be allocated.
  virtual RenderResult render(const RenderRequest& request) = 0;

  /// Releases the acceleration structure and buffers; setGeometry must be called again.
  virtual void release() = 0;
};

/// What every backend checks before a frame: geometry, scalars and a transfer function were
/// given, and the request, the scalars and the transfer function are usable (a step giving more
/// than 1e7 samples along the mesh's diagonal is refused as a mistake of units). Throws
/// std::invalid_argument naming the first problem. A null pointer means "not given".
void checkRenderInputs(const RenderRequest& request, const MeshGeometry* geometry,
  const ScalarField* field, const TransferFunction* transferFunction);

/// Fills the statistics every backend reports alike from the per-ray sums already in `stats`:
/// backend and method names, size, timings, mean queries per ray, structure bytes, cell counts.
void finishRenderStats(RenderStats& stats, BackendKind kind, const RenderRequest& request,
  const MeshGeometry& geometry, double renderSeconds, double buildSeconds,
  std::uint64_t accelerationStructureBytes);

/// Calls kernel(centering, method, sampling, integration, shade) with std::integral_constant
/// tags for the combination `request` and the scalars' centering ask for: each combination is
/// its own compiled kernel that does only its work. Exact integration exists only with segment
/// query or the hybrid method and fixed sampling, shading only with point data and sampled
/// integration (RenderRequest::validate and checkRenderInputs refuse the rest).
template <class Kernel>
void dispatchKernel(const RenderRequest& request, ScalarCentering centering, Kernel&& kernel)
{
  using C = ScalarCentering;
  using M = TraversalMethod;
  using S = Sampling;
  using I = Integration;
  auto withCentering = [&](auto centeringTag) {
    if (request.integration == I::Exact)
    {
      auto exact = [&](auto methodTag) {
        kernel(centeringTag, methodTag, std::integral_constant<S, S::Fixed>{},
          std::integral_constant<I, I::Exact>{}, std::false_type{});
      };
      if (request.method == M::Hybrid)
        exact(std::integral_constant<M, M::Hybrid>{});
      else
        exact(std::integral_constant<M, M::Segment>{});
      return;
    }
    auto withShade = [&](auto methodTag, auto samplingTag) {
      if constexpr (decltype(centeringTag)::value == C::Point)
      {
        if (request.shading.enabled)
        {
          kernel(centeringTag, methodTag, samplingTag, std::integral_constant<I, I::Sampled>{}, std::true_type{});
          return;
        }
      }
      kernel(centeringTag, methodTag, samplingTag, std::integral_constant<I, I::Sampled>{}, std::false_type{});
    };
    auto withMethod = [&](auto methodTag) {
      if (request.sampling == S::Adaptive)
        withShade(methodTag, std::integral_constant<S, S::Adaptive>{});
      else
        withShade(methodTag, std::integral_constant<S, S::Fixed>{});
    };
    if (request.method == M::Segment)
      withMethod(std::integral_constant<M, M::Segment>{});
    else if (request.method == M::Hybrid)
      withMethod(std::integral_constant<M, M::Hybrid>{});
    else
      withMethod(std::integral_constant<M, M::Point>{});
  };
  if (centering == C::Point)
    withCentering(std::integral_constant<C, C::Point>{});
  else
    withCentering(std::integral_constant<C, C::Cell>{});
}

/// Creates a backend; throws std::runtime_error with the reason when it is not available
/// (Vulkan: not built in, no driver, no ray-tracing device; `vulkanDevice` as VulkanOptions).
std::unique_ptr<Backend> createBackend(BackendKind kind, const std::string& vulkanDevice = "");

/// The backend "auto" stands for: Vulkan on a GPU with ray tracing, else Embree. `why` says
/// why Vulkan was not taken (empty when it was).
std::unique_ptr<Backend> createAutomaticBackend(const std::string& vulkanDevice, std::string& why);

/// Empty where this machine has a GPU with Vulkan ray tracing, else why not (asked once per
/// process).
std::string whyNoVulkanGpu();

/// The backends worth timing here: Embree, and Vulkan where a GPU has ray tracing (lavapipe
/// runs on the CPU Embree already uses, far slower); `why` says why Vulkan is not among them.
std::vector<BackendKind> servingBackends(std::string& why);

/// What a backend runs on, for tables: "cpu (N threads)" for Embree; the Vulkan device's name,
/// query path and driver.
std::string backendDeviceName(const Backend& backend);

/// True when this build has the Vulkan core.
bool vulkanBuiltIn();

} // namespace sq
