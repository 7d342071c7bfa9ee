#include "Backend.h"

#include <stdexcept>

#include <glm/geometric.hpp>
#include <vector>

#include "EmbreeBackend.h"
#include "Parallel.h"
#ifdef SQ_HAVE_VULKAN
#include "VulkanBackend.h"
#endif

namespace sq
{

const char* backendKindName(BackendKind kind)
{
  switch (kind)
  {
    case BackendKind::Embree: return "embree";
    case BackendKind::Vulkan: return "vulkan";
  }
  return "unknown";
}

bool parseBackendKind(const std::string& text, BackendKind& kind)
{
  if (text == "embree")
  {
    kind = BackendKind::Embree;
    return true;
  }
  if (text == "vulkan")
  {
    kind = BackendKind::Vulkan;
    return true;
  }
  return false;
}

void checkRenderInputs(const RenderRequest& request, const MeshGeometry* geometry,
  const ScalarField* field, const TransferFunction* transferFunction)
{
  if (!geometry)
  {
    throw std::invalid_argument("no mesh was given to the renderer");
  }
  if (!field)
  {
    throw std::invalid_argument("no scalars were given to the renderer");
  }
  if (!transferFunction)
  {
    throw std::invalid_argument("no transfer function was given to the renderer");
  }
  std::string problem = request.validate();
  if (problem.empty())
  {
    problem = field->validate(geometry->mesh);
  }
  if (problem.empty())
  {
    problem = transferFunction->validate();
  }
  if (problem.empty() && transferFunction->mix != ComponentMix::One &&
    field->componentCount != static_cast<int>(transferFunction->components.size()))
  {
    problem = "the transfer function mixes " + std::to_string(transferFunction->components.size()) +
      " components, the scalars have " + std::to_string(field->componentCount);
  }
  if (problem.empty() && request.shading.enabled && field->centering == ScalarCentering::Cell)
  {
    problem = "shading needs point data (a cell's value has no gradient inside the cell)";
  }
  // More than 1e7 samples along the mesh's diagonal is a mistake (a step in the wrong units),
  // not a render anybody waits for.
  const double diagonal = glm::length(geometry->boundsUpper - geometry->boundsLower);
  if (problem.empty() && diagonal / request.step > 1e7)
  {
    problem = "the sampling step " + std::to_string(request.step) +
      " is too small for a mesh of diagonal " + std::to_string(diagonal) +
      " (more than 1e7 samples per ray)";
  }
  if (!problem.empty())
  {
    throw std::invalid_argument(problem);
  }
}

void finishRenderStats(RenderStats& stats, BackendKind kind, const RenderRequest& request,
  const MeshGeometry& geometry, double renderSeconds, double buildSeconds,
  std::uint64_t accelerationStructureBytes)
{
  stats.backend = backendKindName(kind);
  stats.method = traversalMethodName(request.method);
  stats.sampling = samplingName(request.sampling);
  stats.integration = integrationName(request.integration);
  stats.shaded = request.shading.enabled;
  stats.jittered = request.jittersSamples();
  stats.width = request.camera.width;
  stats.height = request.camera.height;
  stats.renderSeconds = renderSeconds;
  stats.buildSeconds = buildSeconds;
  stats.queriesPerRayMean = stats.rays ? static_cast<double>(stats.queriesTotal) / stats.rays : 0.0;
  stats.accelerationStructureBytes = accelerationStructureBytes;
  const FaceSetStatistics& faceStats = geometry.faces.statistics;
  stats.faceSetBytes = faceStats.bytes + geometry.hullFaceBits.size() * sizeof(std::uint64_t);
  stats.deviceBytes = kind == BackendKind::Vulkan ? accelerationStructureBytes : 0;
  stats.renderedCells = faceStats.inputCells - faceStats.degenerateCellsDropped;
  stats.degenerateCellsDropped = faceStats.degenerateCellsDropped;
  stats.invertedCellsReoriented = faceStats.invertedCellsReoriented;
  stats.boundaryFaces = faceStats.boundaryFaces;
  stats.hullFaces = faceStats.hullFaces;
}

bool vulkanBuiltIn()
{
#ifdef SQ_HAVE_VULKAN
  return true;
#else
  return false;
#endif
}

std::unique_ptr<Backend> createBackend(BackendKind kind, const std::string& vulkanDevice)
{
  switch (kind)
  {
    case BackendKind::Embree: return std::make_unique<EmbreeBackend>();
    case BackendKind::Vulkan:
#ifdef SQ_HAVE_VULKAN
    {
      VulkanOptions options;
      options.device = vulkanDevice;
      return std::make_unique<VulkanBackend>(options);
    }
#else
      (void)vulkanDevice;
      throw std::runtime_error("this build has no Vulkan core (configure with -DSQ_ENABLE_VULKAN=ON)");
#endif
  }
  throw std::runtime_error("unknown backend");
}

std::string whyNoVulkanGpu()
{
#ifdef SQ_HAVE_VULKAN
  // Asked once per process: every probe loads all the Vulkan drivers installed, which a mapper
  // created per frame or per test should not pay for again.
  static const std::string noGpu = []() -> std::string {
    std::string error;
    const std::vector<VulkanDeviceInfo> devices = VulkanBackend::listDevices(&error);
    for (const VulkanDeviceInfo& d : devices)
    {
      if (d.usable() && d.isGpu())
      {
        return "";
      }
    }
    if (!error.empty())
    {
      return error;
    }
    return devices.empty() ? "no Vulkan device" : "no GPU with Vulkan ray tracing (only CPU devices such as '" + devices.front().name + "')";
  }();
  return noGpu;
#else
  return "this build has no Vulkan core";
#endif
}

std::unique_ptr<Backend> createAutomaticBackend(const std::string& vulkanDevice, std::string& why)
{
  why.clear();
#ifdef SQ_HAVE_VULKAN
  const std::string noGpu = whyNoVulkanGpu();
  if (!noGpu.empty() && vulkanDevice.empty())
  {
    why = noGpu;
    return std::make_unique<EmbreeBackend>();
  }
  try
  {
    VulkanOptions options;
    options.device = vulkanDevice;
    options.requireGpu = true; // lavapipe works, but on a CPU Embree is the faster core
    return std::make_unique<VulkanBackend>(options);
  }
  catch (const std::exception& e)
  {
    why = e.what();
  }
#else
  (void)vulkanDevice;
  why = whyNoVulkanGpu();
#endif
  return std::make_unique<EmbreeBackend>();
}

std::vector<BackendKind> servingBackends(std::string& why)
{
  why = whyNoVulkanGpu();
  if (why.empty())
    return { BackendKind::Embree, BackendKind::Vulkan };
  return { BackendKind::Embree };
}

std::string backendDeviceName(const Backend& backend)
{
#ifdef SQ_HAVE_VULKAN
  if (const auto* vulkan = dynamic_cast<const VulkanBackend*>(&backend))
  {
    return vulkan->device().name + " (" + vulkanQueryPathName(vulkan->queryPath()) + ", " +
      vulkan->device().driver + ")";
  }
#endif
  (void)backend;
  return "cpu (" + std::to_string(availableThreads()) + " threads)";
}

} // namespace sq
