// sq-render: renders an unstructured grid with the segment-query volume mapper (or, for
// comparison, with one of VTK's own unstructured-grid volume mappers) into a PNG, and prints and
// writes the frame's statistics.
//
//   sq-render INPUT [options]     (sq-render --help lists them)
//
// Exit status: 0 rendered; 1 the renderer refused or failed; 2 bad arguments or unreadable input.

#include "SceneSetup.h"
#include "CoreMeshFile.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkCommand.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace
{

const char* Usage = R"(usage: sq-render INPUT [options]

Renders INPUT (.vtu, legacy .vtk, ExodusII .ex2/.exo/.e) as a volume and writes a PNG and
the frame's statistics.

  --array NAME               array to render (default: active point scalars, else the first
                             point array, else the first cell array; a mesh with no arrays
                             gets a generated DistanceToCenter point array); vectors by magnitude
  --association point|cell   where --array lives (default: either, point first)
  --method hybrid|segment|point
                             hybrid (default): segment query where needed, else walking from
                             cell to cell; segment query; point query
  --backend embree|vulkan|auto
                             ray-tracing core (default embree); auto: Vulkan on a GPU with
                             ray tracing, else Embree
  --vulkan-device D          Vulkan device: index or part of its name (default: the first GPU
                             with ray tracing, else lavapipe; also $SQ_VULKAN_DEVICE)
  --mapper ours|vtk-raycast|vtk-zsweep|vtk-projected
                             our mapper (default) or one of VTK's, same scene and camera
  --size WxH                 image size (default 512x512)
  --step S                   sampling distance in mesh units (default: half the mean cell size)
  --min-step F               adaptive sampling and empty-space skipping, with a minimum step of
                             F mean cell sizes (the mean cell size is the cube root of the
                             rendered cells' volume per cell); macrocells take 1, 2, 4 or 8
                             times it. Not with --step.
  --integration sampled|exact
                             point samples (default) or each cell's segment integrated in
                             closed form (needs --method segment or hybrid; no step)
  --no-jitter                sampled integration: every ray's samples at the same distances
                             (default: each pixel's shifted by its own fraction of the step, so
                             that slices of samples show no bands)
  --azimuth DEG, --elevation DEG, --zoom F
                             camera: VTK's ResetCamera view, then these (defaults 0, 0, 1)
  --opacity A                opacity at the top of the range (default 1; linear ramp from 0;
                             colours: matplotlib's Inferno over the range)
  --unit-distance U          scalar opacity unit distance (default: a ray across the mesh's box
                             through values of the mean's opacity gathers an optical depth of 4)
  --background R,G,B         background color (default 0,0,0)
  --frames N                 render N frames, report the last (default 2: the first builds)
  --out image.png            rendered image (default sq-render.png)
  --stats stats.json         statistics file (default: none; they are printed anyway)
  --query-image q.png        queries-per-pixel image (blue 0 to red max; ours only)
  --progress                 print the build's progress (the mapper's ProgressEvent) on stderr:
                             each tenth reached, with the seconds since the build began
  --export-core-mesh F       also write the mesh and array as the core sees them (the input
                             of sq-core-bench, which runs without VTK)
)";

struct Options
{
  std::string input;
  std::string array;
  std::string association;
  std::string method = "hybrid";
  std::string integration = "sampled";
  double minStep = 0.0;
  std::string backend = "embree";
  std::string vulkanDevice;
  std::string exportCoreMesh;
  std::string mapper = "ours";
  int width = 512;
  int height = 512;
  double step = 0.0;
  double azimuth = 0.0;
  double elevation = 0.0;
  double zoom = 1.0;
  double opacity = 1.0;
  double unitDistance = 0.0;
  double background[3] = { 0.0, 0.0, 0.0 };
  int frames = 2;
  std::string out = "sq-render.png";
  std::string stats;
  std::string queryImage;
  bool progress = false;
  bool jitter = true;
};

// --progress: one line per tenth of the build reached, timed from the build's first report.
struct ProgressPrinter
{
  vtkNew<vtkTimerLog> Clock;
  int NextTenth = 0;
  void Print(vtkObject* caller, unsigned long, void* data)
  {
    const char* text = vtkAlgorithm::SafeDownCast(caller)->GetProgressText();
    if (!text)
    {
      return; // the mapper's own pipeline pass (0 and 1 around its RequestData), not a build
    }
    const double fraction = *static_cast<double*>(data);
    if (fraction == 0.0)
    {
      this->Clock->StartTimer();
      this->NextTenth = 0;
    }
    if (fraction * 10.0 + 1e-9 < this->NextTenth)
    {
      return;
    }
    this->Clock->StopTimer();
    std::fprintf(stderr, "sq-render: %s: %3.0f%% at %.3f s\n", text,
      100.0 * fraction, this->Clock->GetElapsedTime());
    this->NextTenth = static_cast<int>(fraction * 10.0 + 1e-9) + 1;
  }
};

[[noreturn]] void badArguments(const std::string& message)
{
  std::cerr << "sq-render: " << message << "\n(sq-render --help lists the options)\n";
  std::exit(1); // README: exit code 1 is a bad command line
}

double parseNumber(const std::string& flag, const std::string& text)
{
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
  {
    badArguments(flag + " needs a number, got '" + text + "'");
  }
  return value;
}

Options parseArguments(int argc, char* argv[])
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
      {
        badArguments(arg + " needs a value");
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h")
    {
      std::cout << Usage;
      std::exit(0);
    }
    else if (arg == "--array") o.array = value();
    else if (arg == "--association") o.association = value();
    else if (arg == "--method") o.method = value();
    else if (arg == "--backend") o.backend = value();
    else if (arg == "--vulkan-device") o.vulkanDevice = value();
    else if (arg == "--export-core-mesh") o.exportCoreMesh = value();
    else if (arg == "--mapper") o.mapper = value();
    else if (arg == "--size")
    {
      const std::string s = value();
      if (std::sscanf(s.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width <= 0 ||
        o.height <= 0 || o.width > 16384 || o.height > 16384)
      {
        badArguments("--size needs WxH with 1 <= W, H <= 16384, got '" + s + "'");
      }
    }
    else if (arg == "--step") o.step = parseNumber(arg, value());
    else if (arg == "--min-step") o.minStep = parseNumber(arg, value());
    else if (arg == "--integration") o.integration = value();
    else if (arg == "--azimuth") o.azimuth = parseNumber(arg, value());
    else if (arg == "--elevation") o.elevation = parseNumber(arg, value());
    else if (arg == "--zoom") o.zoom = parseNumber(arg, value());
    else if (arg == "--opacity") o.opacity = parseNumber(arg, value());
    else if (arg == "--unit-distance") o.unitDistance = parseNumber(arg, value());
    else if (arg == "--frames") o.frames = static_cast<int>(parseNumber(arg, value()));
    else if (arg == "--background")
    {
      const std::string s = value();
      if (std::sscanf(s.c_str(), "%lf,%lf,%lf", &o.background[0], &o.background[1], &o.background[2]) != 3)
      {
        badArguments("--background needs R,G,B, got '" + s + "'");
      }
    }
    else if (arg == "--out") o.out = value();
    else if (arg == "--stats") o.stats = value();
    else if (arg == "--query-image") o.queryImage = value();
    else if (arg == "--progress") o.progress = true;
    else if (arg == "--no-jitter") o.jitter = false;
    else if (!arg.empty() && arg[0] == '-') badArguments("unknown option " + arg);
    else if (o.input.empty()) o.input = arg;
    else badArguments("more than one input file: '" + o.input + "' and '" + arg + "'");
  }
  if (o.input.empty()) badArguments("no input file");
  if (o.method != "segment" && o.method != "point" && o.method != "hybrid")
    badArguments("--method must be segment, point or hybrid, got '" + o.method + "'");
  if (o.backend != "embree" && o.backend != "vulkan" && o.backend != "auto")
    badArguments("--backend must be embree, vulkan or auto, got '" + o.backend + "'");
  if (o.mapper != "ours" && o.mapper != "vtk-raycast" && o.mapper != "vtk-zsweep" &&
    o.mapper != "vtk-projected")
    badArguments("--mapper must be ours, vtk-raycast, vtk-zsweep or vtk-projected, got '" + o.mapper + "'");
  if (o.step < 0.0) badArguments("--step must be positive");
  if (o.minStep < 0.0) badArguments("--min-step must be positive");
  if (o.minStep > 0.0 && o.step > 0.0)
    badArguments("--min-step (adaptive, in mean cell sizes) and --step (fixed, in mesh units) exclude each other");
  if (o.integration != "sampled" && o.integration != "exact")
    badArguments("--integration must be sampled or exact, got '" + o.integration + "'");
  if (o.integration == "exact" && o.method == "point")
    badArguments("--integration exact needs --method segment or hybrid (a point query does not tell where a cell ends)");
  if (o.integration == "exact" && o.minStep > 0.0)
    badArguments("--integration exact takes every cell's whole segment; --min-step does not apply");
  if ((o.minStep > 0.0 || o.integration == "exact") && o.mapper != "ours")
    badArguments("--min-step and --integration need --mapper ours");
  if (!(o.zoom > 0.0)) badArguments("--zoom must be positive");
  if (!(o.opacity >= 0.0 && o.opacity <= 1.0)) badArguments("--opacity must be in [0, 1]");
  if (o.opacity == 0.0)
    badArguments("--opacity 0 makes the transfer function transparent everywhere: nothing would be visible");
  if (o.unitDistance < 0.0) badArguments("--unit-distance must be positive");
  if (o.frames < 1) badArguments("--frames must be at least 1");
  if (!o.queryImage.empty() && o.mapper != "ours")
    badArguments("--query-image needs --mapper ours");
  return o;
}

// Statistics of a frame rendered by one of VTK's mappers: only what can be known from outside.
std::string vtkMapperStatsJson(const Options& o, double frameSeconds, const std::string& renderer)
{
  std::ostringstream json;
  json.precision(9);
  json << "{\n  \"backend\": \"vtk\",\n  \"method\": null,\n  \"mapper\": \"" << o.mapper
       << "\",\n  \"opengl_renderer\": \"" << renderer << "\",\n  \"width\": " << o.width
       << ",\n  \"height\": " << o.height
       << ",\n  \"build_seconds\": null,\n  \"render_seconds\": " << frameSeconds
       << ",\n  \"frame_seconds\": " << frameSeconds
       << ",\n  \"rays\": null,\n  \"queries_total\": null,\n  \"queries_per_ray_mean\": null,"
          "\n  \"queries_per_ray_max\": null,\n  \"samples_total\": null,\n  \"cells_crossed\": null,"
          "\n  \"lost_rays\": null,\n  \"nan_pixels\": null\n}\n";
  return json.str();
}

// The OpenGL device that drew the frame, as VTK reports it ("OpenGL renderer string:  NAME"),
// with what JSON would need escaped dropped.
std::string openGLRenderer(vtkRenderWindow* window)
{
  const std::string report = window->ReportCapabilities();
  const std::string key = "OpenGL renderer string:";
  const std::size_t start = report.find(key);
  if (start == std::string::npos)
  {
    return "unknown";
  }
  std::string name;
  for (std::size_t i = start + key.size(); i < report.size() && report[i] != '\n'; ++i)
  {
    if (report[i] != '"' && report[i] != '\\' && static_cast<unsigned char>(report[i]) >= 0x20)
    {
      name += report[i];
    }
  }
  const std::size_t first = name.find_first_not_of(' ');
  return first == std::string::npos ? "unknown" : name.substr(first);
}

bool writePng(vtkImageData* image, const std::string& path)
{
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->Write();
  return writer->GetErrorCode() == 0;
}

} // namespace

int main(int argc, char* argv[])
{
  const Options o = parseArguments(argc, argv);

  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> grid = sqapp::ReadUnstructuredGrid(o.input, error);
  if (!grid)
  {
    std::cerr << "sq-render: " << error << "\n";
    return 2;
  }
  std::string arrayName = o.array, association = o.association;
  if (!sqapp::ChooseScalars(grid, arrayName, association, error))
  {
    if (!o.array.empty())
    {
      std::cerr << "sq-render: " << o.input << ": " << error << "\n";
      return 2;
    }
    // A mesh without data: render its shape with a generated field rather than refuse.
    sqapp::AddDistanceToCenterArray(grid);
    arrayName = "DistanceToCenter";
    association = "point";
    std::cerr << "sq-render: " << o.input
              << " has no data arrays; rendering the generated point array DistanceToCenter\n";
  }
  if (!o.exportCoreMesh.empty())
  {
    sq::Mesh coreMesh;
    sq::ScalarField coreField;
    if (!vtkSegmentQueryConversion::ConvertForCore(grid, arrayName, association == "cell", coreMesh,
          coreField, error) ||
      !sq::writeCoreMesh(o.exportCoreMesh, coreMesh, coreField, error))
    {
      std::cerr << "sq-render: --export-core-mesh: " << error << "\n";
      return 2;
    }
  }
  vtkSmartPointer<vtkVolumeProperty> property =
    sqapp::DefaultLook(grid, arrayName, association, o.opacity, o.unitDistance);

  vtkSmartPointer<vtkAbstractVolumeMapper> mapper;
  vtkNew<vtkSegmentQueryVolumeMapper> ours;
  ProgressPrinter progressPrinter;
  if (o.mapper == "ours")
  {
    ours->SetInputData(grid);
    ours->SetTraversalMethod(o.method == "point" ? vtkSegmentQueryVolumeMapper::POINT_QUERY
        : o.method == "hybrid"                   ? vtkSegmentQueryVolumeMapper::HYBRID
                                                 : vtkSegmentQueryVolumeMapper::SEGMENT_QUERY);
    ours->SetBackend(o.backend == "vulkan" ? vtkSegmentQueryVolumeMapper::BACKEND_VULKAN
        : o.backend == "auto"              ? vtkSegmentQueryVolumeMapper::BACKEND_AUTO
                                           : vtkSegmentQueryVolumeMapper::BACKEND_EMBREE);
    if (!o.vulkanDevice.empty())
      ours->SetVulkanDevice(o.vulkanDevice.c_str());
    ours->SetSampleDistance(o.step);
    if (o.minStep > 0.0)
    {
      ours->SetSamplingToAdaptive();
      ours->SetAutomaticSampleDistanceFactor(o.minStep);
    }
    if (o.integration == "exact")
      ours->SetIntegrationToExact();
    ours->SetUseJittering(o.jitter);
    ours->SetGenerateQueryCountImage(!o.queryImage.empty());
    if (o.progress)
      ours->AddObserver(vtkCommand::ProgressEvent, &progressPrinter, &ProgressPrinter::Print);
    mapper = ours;
  }
  else
  {
    mapper = sqapp::CreateVtkMapper(o.mapper);
    vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = sqapp::Tetrahedralize(grid);
    vtkUnstructuredGridVolumeMapper::SafeDownCast(mapper)->SetInputData(tetrahedra);
  }
  mapper->SetScalarMode(association == "cell" ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
                                              : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mapper->SelectScalarArray(arrayName.c_str());

  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(o.background[0], o.background[1], o.background[2]);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  // No multisampling, as sq-bench and the tests render: VTK's OpenGL window asks for 8 samples
  // by default, which made VTK's own mappers' frames here up to 3.6x slower than sq-bench's.
  window->SetMultiSamples(0);
  window->SetSize(o.width, o.height);
  window->AddRenderer(renderer);
  sqapp::FrameCamera(renderer, o.azimuth, o.elevation, o.zoom);

  double frameSeconds = 0.0;
  for (int frame = 0; frame < o.frames; ++frame)
  {
    vtkNew<vtkTimerLog> timer;
    timer->StartTimer();
    window->Render();
    // Until the OpenGL device has drawn the frame: VTK's mappers leave their draws queued
    // (llvmpipe and NVIDIA's driver run them later), ours reads its image back before it returns.
    window->WaitForCompletion();
    timer->StopTimer();
    frameSeconds = timer->GetElapsedTime();
    if (o.mapper == "ours" && ours->GetLastErrorMessage()[0] != '\0')
    {
      std::cerr << "sq-render: " << o.input << ": " << ours->GetLastErrorMessage() << "\n";
      return 2;
    }
  }

  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();
  if (!writePng(capture->GetOutput(), o.out))
  {
    std::cerr << "sq-render: cannot write '" << o.out << "'\n";
    return 1;
  }

  std::string json;
  if (o.mapper == "ours")
  {
    json = ours->GetLastRenderStatisticsJSON();
    // Add the wall-clock time of the whole frame (VTK's compositing included), comparable with
    // VTK's mappers' frame_seconds.
    const std::size_t close = json.rfind('}');
    std::ostringstream extra;
    extra.precision(9);
    extra << ",\n  \"frame_seconds\": " << frameSeconds << ",\n  \"array\": \"" << arrayName
          << "\",\n  \"association\": \"" << association << "\",\n  \"step\": "
          << ours->GetLastSampleDistance() << "\n}\n";
    const std::size_t lastValue = json.find_last_not_of(" \n", close - 1);
    json = json.substr(0, lastValue + 1) + extra.str();
    if (!o.queryImage.empty() && !writePng(ours->GetQueryCountImage(), o.queryImage))
    {
      std::cerr << "sq-render: cannot write '" << o.queryImage << "'\n";
      return 1;
    }
  }
  else
  {
    json = vtkMapperStatsJson(o, frameSeconds, openGLRenderer(window));
  }
  std::cout << json;
  if (!o.stats.empty())
  {
    std::ofstream file(o.stats);
    file << json;
    if (!file)
    {
      std::cerr << "sq-render: cannot write '" << o.stats << "'\n";
      return 1;
    }
  }
  return 0;
}
