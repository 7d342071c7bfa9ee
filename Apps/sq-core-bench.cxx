// sq-core-bench: frames per second of the core's backends and traversal methods on meshes
// exported by `sq-render --export-core-mesh`, without VTK (so it runs on GPU hosts that have
// no VTK). Both methods and every backend run in one process, so their ratios hold.
//
//   sq-core-bench MESH.sqmesh... [--size WxH] [--frames N] [--backends embree,vulkan]
//                 [--step-factors 0.5,0.125] [--vulkan-device D] [--image unorm8|float]
//                 (--image: the image a frame hands back; unorm8, the mapper's default, or
//                 float, as with GenerateFloatImage: on a GPU four times the colour read back)
//                 Each setting's frames (median) come after at least --warm-up S seconds of frames
//                 (default 1; 0: one frame): a GPU's clocks rise slowly after the host's work.
//   sq-core-bench --paper-table MESH.sqmesh... [--size WxH] [--frames N] [--backends ...]
//                 [--min-steps 0.005,...,1.0] [--figure-step 0.1] [--out DIR]
//                 (sq-bench paper-table's tables, PaperTable.h; Figure 3 as PPM into DIR)
//   A mesh may be generate:tet:CELLS or generate:mixed:CELLS: sq-generate-mesh's benchmark mesh,
//   made in this process (hosts without VTK need no mesh file).
//   sq-core-bench --scale MESH... [--size WxH] [--frames N] [--backends ...]
//                 one row per mesh and backend: build seconds (face set, acceleration structure),
//                 bytes per cell, peak resident memory of the process, frame seconds of the
//                 default method (hybrid); Bench/scale.sh runs one process per mesh size, so that
//                 each peak is that mesh's.
//   sq-core-bench --packets MESH... [--size WxH] [--frames N]
//                 Embree: frames with each ray's first query alone against the first queries of a
//                 tile row as one packet (RenderRequest::queryPackets), segment query and hybrid,
//                 sampled at the default step and exact; frames alternate, medians and ratio
//   sq-core-bench MESH... --passes [--size WxH] [--frames N] [--step-factors ...]
//                 the Vulkan rows, each followed by the GPU time of the frame's passes (device
//                 timestamps: traversal, finishing pass, copies; medians) and the compiler's
//                 statistics of its traversal pipeline (VK_KHR_pipeline_executable_properties:
//                 registers, spills, instructions, where the driver reports them)
//   sq-core-bench --list-devices     (the Vulkan devices, their ray-tracing extensions and buffer limits)
// Exit status: 0 done, 1 bad arguments, 2 a mesh could not be read or built, 3 a backend could
// not be set up (each named on stderr, out of memory included).
//
// The camera looks at the mesh's centre from the direction (0.9, -1.3, 0.8), 30 degree view
// angle, the whole mesh in view; the transfer function is sq-render's default ramp; the step
// is a factor times the mesh's mean cell size. Markdown table to stdout.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>

#include <glm/geometric.hpp>

#include "Backend.h"
#include "CoreMeshFile.h"
#include "MeshGenerator.h"
#include "MeshGeometry.h"
#include "PaperTable.h"
#ifdef SQ_HAVE_VULKAN
#include "VulkanBackend.h"
#endif

namespace
{

std::vector<std::string> split(const std::string& text)
{
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ','))
    parts.push_back(part);
  return parts;
}

// The median of `values`.
double medianOf(std::vector<double> values)
{
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

// The process's peak resident memory so far, in MiB (Linux reports kilobytes).
double peakResidentMiB()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// One row of --scale: what the build cost and what a frame of the default method costs.
void printScaleRow(const std::string& mesh, const std::string& backendName, sq::Backend& backend,
  const sq::MeshGeometry& geometry, const sq::RenderRequest& request, int frames, double warmUpSeconds,
  std::size_t meshBytes)
{
  sqapp::warmUp(backend, request, warmUpSeconds);
  std::vector<double> seconds;
  sq::RenderStats stats;
  for (int f = 0; f < frames; ++f)
  {
    const sq::RenderResult result = backend.render(request);
    seconds.push_back(result.stats.renderSeconds);
    stats = result.stats;
  }
  const double cells = static_cast<double>(geometry.faces.statistics.inputCells);
  // Embree: its BVH beside the face set in host memory; Vulkan: everything on the device.
  const double faceSetBytes = static_cast<double>(stats.faceSetBytes);
  const double structureBytes = stats.deviceBytes > 0 ? static_cast<double>(stats.deviceBytes)
                                                      : static_cast<double>(stats.accelerationStructureBytes) - faceSetBytes;
  std::cout << "| " << mesh << " | " << geometry.faces.statistics.inputCells << " | " << backendName << " | "
            << geometry.faceSetSeconds << " | " << stats.buildSeconds - geometry.faceSetSeconds << " | "
            << stats.buildSeconds / (cells / 1e6) << " | " << faceSetBytes / cells << " | "
            << structureBytes / cells << " | "
            << (stats.deviceLayout.empty() ? std::string("-")
                                            : std::to_string(static_cast<double>(stats.deviceMeshBytes) / cells) + " (" +
                  stats.deviceLayout + ")")
            << " | " << (faceSetBytes + structureBytes) / cells << " | "
            << static_cast<double>(meshBytes) / cells << " | " << peakResidentMiB() << " | "
            << medianOf(seconds) << " |\n";
  std::cout.flush();
}

// One row of --packets per traversal and integration: median seconds of frames whose first
// queries are traced one ray at a time and as packets (RenderRequest::queryPackets), the frames
// alternating so that both see the same machine, and whether the images are the same.
void printPacketRows(const std::string& mesh, sq::Backend& backend, sq::RenderRequest request, int frames)
{
  for (sq::TraversalMethod method : { sq::TraversalMethod::Segment, sq::TraversalMethod::Hybrid })
  {
    for (sq::Integration integration : { sq::Integration::Sampled, sq::Integration::Exact })
    {
      request.method = method;
      request.integration = integration;
      std::vector<double> seconds[2];
      sq::RenderResult last[2];
      for (int f = 0; f <= frames; ++f) // frame 0 warms both up
      {
        for (int packets = 0; packets < 2; ++packets)
        {
          request.queryPackets = packets == 1;
          last[packets] = backend.render(request);
          if (f > 0)
            seconds[packets].push_back(last[packets].stats.renderSeconds);
        }
      }
      double median[2];
      for (int k = 0; k < 2; ++k)
      {
        median[k] = medianOf(seconds[k]);
      }
      const sq::RenderStats& stats = last[1].stats;
      std::cout << "| " << mesh << " | " << sq::traversalMethodName(method) << " | "
                << sq::integrationName(integration) << " | " << stats.queriesPerRayMean << " | "
                << (stats.rays ? double(stats.tieRuleQueries) / stats.rays : 0.0) << " | " << median[0] << " | "
                << median[1] << " | " << (median[1] > 0.0 ? median[0] / median[1] : 0.0) << " | "
                << (last[0].rgba8 == last[1].rgba8 && last[0].rgba == last[1].rgba ? "yes" : "NO") << " |\n";
      std::cout.flush();
    }
  }
}

// What went wrong, in words: std::bad_alloc's own what() is only its class name.
std::string failure(const std::exception& e)
{
  return dynamic_cast<const std::bad_alloc*>(&e) ? "out of memory (" + std::string(e.what()) + ")" : e.what();
}

int usage(const std::string& why)
{
  std::cerr << "sq-core-bench: " << why
            << "\nusage: sq-core-bench MESH.sqmesh... [--size WxH] [--frames N] "
               "[--backends embree,vulkan] [--step-factors 0.5,0.125] [--vulkan-device D] [--image unorm8|float] [--passes] [--warm-up S]\n"
               "       sq-core-bench --paper-table MESH.sqmesh... [--min-steps 0.005,...] [--figure-step F] [--out DIR]\n";
  return 1;
}

// --passes: where a Vulkan frame's time goes, and what the compiler made of the traversal.
void printPasses(const sq::Backend& backend, const std::vector<double>& traversal,
  const std::vector<double>& finish, const std::vector<double>& copies, double frameSeconds, double queryTickShare,
  const sq::RenderStats& last)
{
  const double t = medianOf(traversal), f = medianOf(finish), c = medianOf(copies);
  std::string split;
  if (last.deviceSplitRounds > 0)
  {
    const double walk = last.deviceSplitWalkSeconds, query = last.deviceSplitQuerySeconds;
    split = " (the split walk, " + std::to_string(last.deviceSplitRounds) + " rounds of queries; the last frame's " +
      std::to_string(1e3 * last.deviceTraversalSeconds) + " ms: walker " + std::to_string(1e3 * walk) +
      " ms, query passes " + std::to_string(1e3 * query) + " ms, finisher " +
      std::to_string(1e3 * (last.deviceTraversalSeconds - walk - query)) + " ms)";
  }
  std::cout << "  passes (GPU timestamps, medians): traversal " << 1e3 * t << " ms" << split << ", finishing " << 1e3 * f
            << " ms, copies " << 1e3 * c << " ms; frame " << 1e3 * frameSeconds << " ms, of which outside the passes "
            << 1e3 * (frameSeconds - t - f - c) << " ms\n";
  if (queryTickShare >= 0.0) // the SQ_PHASE_CLOCKS build
    std::cout << "  traversal's shader-clock ticks (the last frame, all pixels): queries " << 100.0 * queryTickShare
              << "%, walking, sampling and compositing " << 100.0 * (1.0 - queryTickShare) << "%\n";
#ifdef SQ_HAVE_VULKAN
  if (const auto* vulkan = dynamic_cast<const sq::VulkanBackend*>(&backend))
  {
    std::stringstream lines(vulkan->pipelineStatistics());
    std::string line;
    bool any = false;
    while (std::getline(lines, line))
    {
      std::cout << "  pipeline " << line << "\n";
      any = true;
    }
    if (!any)
      std::cout << "  pipeline: the driver reports no statistics (VK_KHR_pipeline_executable_properties)\n";
  }
#endif
}

} // namespace

int main(int argc, char* argv[])
{
  std::vector<std::string> meshes;
  int width = 1024, height = 1024, frames = 10;
  double warmUpSeconds = 1.0; // sqapp::warmUp
  std::vector<std::string> backends = { "embree" };
#ifdef SQ_HAVE_VULKAN
  backends.push_back("vulkan");
#endif
  std::vector<double> stepFactors = { 0.5, 0.125 };
  std::string vulkanDevice;
  bool paperTable = false, scale = false, packets = false, passes = false;
  bool failed = false; // a backend could not be set up: the exit status says so
  sqapp::PaperTableOptions paperOptions;
  std::vector<sqapp::PaperTableRow> paperRows;
  std::string out;
  sq::ImageFormat imageFormat = sq::ImageFormat::Unorm8;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (arg == "--size")
    {
      if (std::sscanf(value().c_str(), "%dx%d", &width, &height) != 2 || width < 1 || height < 1)
        return usage("--size takes WxH");
    }
    else if (arg == "--frames")
      frames = std::max(1, std::atoi(value().c_str()));
    else if (arg == "--warm-up")
      warmUpSeconds = std::max(0.0, std::atof(value().c_str()));
    else if (arg == "--backends")
      backends = split(value());
    else if (arg == "--step-factors")
    {
      stepFactors.clear();
      for (const std::string& f : split(value()))
        stepFactors.push_back(std::atof(f.c_str()));
    }
    else if (arg == "--vulkan-device")
      vulkanDevice = value();
    else if (arg == "--image")
    {
      const std::string format = value();
      if (format != "unorm8" && format != "float")
        return usage("--image takes unorm8 or float, got '" + format + "'");
      imageFormat = format == "float" ? sq::ImageFormat::Float : sq::ImageFormat::Unorm8;
    }
    else if (arg == "--paper-table")
      paperTable = true;
    else if (arg == "--scale")
      scale = true;
    else if (arg == "--packets")
      packets = true;
    else if (arg == "--passes")
      passes = true;
    else if (arg == "--min-steps")
    {
      paperOptions.minSteps.clear();
      for (const std::string& f : split(value()))
        paperOptions.minSteps.push_back(std::atof(f.c_str()));
    }
    else if (arg == "--figure-step")
      paperOptions.figureMinStep = std::atof(value().c_str());
    else if (arg == "--out")
      out = value();
    else if (arg == "--list-devices")
    {
#ifdef SQ_HAVE_VULKAN
      std::string error;
      const std::vector<sq::VulkanDeviceInfo> devices = sq::VulkanBackend::listDevices(&error);
      if (devices.empty())
        std::cout << "no Vulkan device" << (error.empty() ? "" : ": " + error) << "\n";
      for (const sq::VulkanDeviceInfo& d : devices)
        std::cout << d.index << ": " << d.name << " (" << d.type << ", " << d.driver
                  << "): VK_KHR_acceleration_structure " << d.accelerationStructure
                  << ", VK_KHR_ray_query " << d.rayQuery << ", VK_KHR_ray_tracing_pipeline "
                  << d.rayTracingPipeline << "; maxStorageBufferRange " << d.maxStorageBufferRange
                  << ", maxMemoryAllocationSize " << d.maxMemoryAllocationSize << ", maxBufferSize "
                  << d.maxBufferSize << "\n";
#else
      std::cout << "this build has no Vulkan core\n";
#endif
      return 0;
    }
    else if (!arg.empty() && arg[0] == '-')
      return usage("unknown option " + arg);
    else
      meshes.push_back(arg);
  }
  if (meshes.empty())
    return usage("no mesh given");
  for (double f : paperOptions.minSteps)
    if (!(f > 0.0))
      return usage("--min-steps must be positive");
  paperOptions.width = width;
  paperOptions.height = height;
  paperOptions.frames = frames;
  paperOptions.warmUpSeconds = warmUpSeconds;

  if (scale)
    std::cout << "| mesh | cells | backend | face set s | acceleration structure s | build s per 1M cells "
                 "| face set bytes/cell | acceleration structure bytes/cell (Embree: host, Vulkan: device) "
                 "| of which the device's mesh arrays (layout) | bytes/cell | mesh bytes/cell "
                 "| peak resident MiB | frame s (hybrid, " << width << "x" << height << ") |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  else if (packets)
    std::cout << "| mesh | method | integration | queries/ray | tie-rule queries/ray | s, single first queries "
                 "| s, packets | speed-up | same image |\n|---|---|---|---|---|---|---|---|---|\n";
  else if (!paperTable)
    std::cout << "| mesh | cells | backend | device | method | step / mean cell | image | build s | fps "
                 "| queries/ray | samples/ray | speed-up of segment |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& path : meshes)
  {
    sq::Mesh mesh;
    auto field = std::make_shared<sq::ScalarField>();
    std::string error;
    if (path.rfind("generate:", 0) == 0)
    {
      // generate:KIND:CELLS, the benchmark mesh of sq-generate-mesh made here (MeshGenerator.h).
      sqapp::GeneratedMeshRequest generate;
      const std::size_t colon = path.find(':', 9);
      if (colon == std::string::npos || !sqapp::parseGeneratedCells(path.substr(9, colon - 9), generate.kind))
        return usage("a generated mesh is generate:tet:CELLS or generate:mixed:CELLS, got " + path);
      generate.cells = std::strtoull(path.c_str() + colon + 1, nullptr, 10);
      try
      {
        sqapp::GeneratedMesh generated = sqapp::generateMesh(generate);
        mesh = std::move(generated.mesh);
        *field = std::move(generated.field);
      }
      catch (const std::exception& e)
      {
        std::cerr << "sq-core-bench: " << path << ": " << failure(e) << "\n";
        return 2;
      }
    }
    else if (!sq::readCoreMesh(path, mesh, *field, error))
    {
      std::cerr << "sq-core-bench: " << error << "\n";
      return 2;
    }
    const std::size_t cells = mesh.cellCount();
    const std::size_t meshBytes = mesh.bytes();
    std::shared_ptr<const sq::MeshGeometry> geometry;
    try
    {
      geometry = sq::MeshGeometry::build(std::move(mesh));
    }
    catch (const std::exception& e)
    {
      std::cerr << "sq-core-bench: " << path << ": " << failure(e) << "\n";
      return 2;
    }
    const glm::dvec3 lower = geometry->boundsLower, upper = geometry->boundsUpper;
    const glm::dvec3 centre = 0.5 * (lower + upper);
    const double diagonal = glm::length(upper - lower);
    sq::TransferFunction tf = sq::TransferFunction::ramp(field->rangeMin, field->rangeMax,
      glm::vec3(0.23f, 0.30f, 0.75f), glm::vec3(0.71f, 0.02f, 0.15f), 0.0f, 1.0f);
    tf.unitDistance = diagonal / 8.0;
    sq::RenderRequest request;
    request.imageFormat = imageFormat;
    // Distance 1.3 diagonals along (0.9, -1.3, 0.8)/|.|: the whole mesh fits a 30 degree view.
    const glm::dvec3 eye = centre + 1.3 * diagonal * glm::normalize(glm::dvec3(0.9, -1.3, 0.8));
    request.camera = sq::Camera::lookAt(
      eye, centre, glm::dvec3(0, 0, 1), 30.0, 0.0, 0.05 * diagonal, 5.0 * diagonal, width, height);

    for (const std::string& name : backends)
    {
      sq::BackendKind kind;
      if (!sq::parseBackendKind(name, kind))
        return usage("unknown backend " + name);
      std::unique_ptr<sq::Backend> backend;
      std::string device;
      try
      {
#ifdef SQ_HAVE_VULKAN
        if (passes && kind == sq::BackendKind::Vulkan)
        {
          sq::VulkanOptions options;
          options.device = vulkanDevice;
          options.pipelineStatistics = true;
          backend = std::make_unique<sq::VulkanBackend>(options);
        }
        else
#endif
          backend = sq::createBackend(kind, vulkanDevice);
        device = sq::backendDeviceName(*backend);
        if (paperTable)
        {
          sqapp::PaperFigure figure;
          const std::string meshName = path.substr(path.find_last_of('/') + 1);
          auto table = sqapp::runPaperTable(*backend, device, meshName, geometry, field, paperOptions, &figure, std::cerr);
          paperRows.insert(paperRows.end(), table.begin(), table.end());
          if (field->centering == sq::ScalarCentering::Point)
          {
            table = sqapp::runPaperTable(*backend, device, meshName, geometry,
              sqapp::averageToCells(geometry->mesh, *field), paperOptions, nullptr, std::cerr);
            paperRows.insert(paperRows.end(), table.begin(), table.end());
          }
          if (!out.empty())
          {
            const std::string stem = out + "/figure3_" + meshName + "_" + name;
            sqapp::writePpm(stem + "_render.ppm", figure.width, figure.height, figure.render);
            sqapp::writePpm(stem + "_segment_queries.ppm", figure.width, figure.height, figure.segmentQueries);
            sqapp::writePpm(stem + "_point_queries.ppm", figure.width, figure.height, figure.pointQueries);
          }
          continue;
        }
        backend->setGeometry(geometry);
        backend->setScalars(field);
        backend->setTransferFunction(tf);
#ifdef SQ_HAVE_VULKAN
        if (const auto* vulkan = dynamic_cast<const sq::VulkanBackend*>(backend.get()))
        {
          // How the mesh lies on the device (ARCHITECTURE.md, "Device limits").
          const sq::VulkanMeshLayout layout = vulkan->meshLayout();
          std::cerr << "sq-core-bench: " << path << " on " << device << ": " << layout.accelerationStructures
                    << " acceleration structure(s), the largest array in " << layout.mostChunks
                    << " chunk(s); a buffer holds at most " << layout.bufferLimit << " bytes\n";
        }
#endif
        if (scale)
        {
          request.step = 0.5 * geometry->meanCellSize; // the mapper's default step
          request.method = sq::TraversalMethod::Hybrid;
          printScaleRow(path.substr(path.find_last_of('/') + 1), name, *backend, *geometry, request, frames, warmUpSeconds, meshBytes);
          continue;
        }
        if (packets)
        {
          if (kind == sq::BackendKind::Embree)
          {
            request.step = 0.5 * geometry->meanCellSize;
            printPacketRows(path.substr(path.find_last_of('/') + 1), *backend, request, frames);
          }
          continue;
        }
      }
      catch (const std::exception& e)
      {
        std::cerr << "sq-core-bench: " << name << ": " << failure(e) << "\n";
        failed = true;
        continue;
      }
      for (double factor : stepFactors)
      {
        request.step = factor * geometry->meanCellSize;
        double fps[3] = { 0.0, 0.0, 0.0 };
        for (sq::TraversalMethod method :
          { sq::TraversalMethod::Point, sq::TraversalMethod::Segment, sq::TraversalMethod::Hybrid })
        {
          request.method = method;
          sqapp::warmUp(*backend, request, warmUpSeconds);
          std::vector<double> seconds, traversal, finish, copies;
          sq::RenderStats stats;
          for (int f = 0; f < frames; ++f)
          {
            const sq::RenderResult result = backend->render(request);
            seconds.push_back(result.stats.renderSeconds);
            traversal.push_back(result.stats.deviceTraversalSeconds);
            finish.push_back(result.stats.deviceFinishSeconds);
            copies.push_back(result.stats.deviceCopySeconds);
            stats = result.stats;
          }
          const double median = medianOf(seconds);
          const int m = method == sq::TraversalMethod::Point ? 0 : method == sq::TraversalMethod::Segment ? 1 : 2;
          fps[m] = median > 0.0 ? 1.0 / median : 0.0;
          std::cout << "| " << path.substr(path.find_last_of('/') + 1) << " | " << cells << " | " << name
                    << " | " << device << " | " << sq::traversalMethodName(method) << " | " << factor
                    << " | " << width << "x" << height << " | " << stats.buildSeconds << " | " << fps[m]
                    << " | " << stats.queriesPerRayMean << " | "
                    << (stats.rays ? double(stats.samplesTotal) / stats.rays : 0.0) << " | "
                    << (m >= 1 && fps[0] > 0.0 ? std::to_string(fps[m] / fps[0]) : std::string("")) << " |\n";
          if (passes && kind == sq::BackendKind::Vulkan)
            printPasses(*backend, traversal, finish, copies, median, stats.deviceQueryTickShare, stats);
          std::cout.flush();
        }
      }
    }
  }
  if (paperTable)
  {
    std::stable_sort(paperRows.begin(), paperRows.end(),
      [](const sqapp::PaperTableRow& a, const sqapp::PaperTableRow& b) { return a.centering > b.centering; });
    std::cout << sqapp::paperTableMarkdown(paperRows);
  }
  return failed ? 3 : 0;
}
