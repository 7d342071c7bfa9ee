// sq-bench's command line, scene and frame timing (BenchCommon.h).
#include "BenchCommon.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "Backend.h"
#include "SceneSetup.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolumeProperty.h"

namespace sqbench
{
namespace
{

const char* Usage = R"(usage: sq-bench accuracy MESH... [--out DIR] [--size WxH] [--frames N] [--backends embree,vulkan]
                [--step-factors 4,2,1,0.5,0.25,0.125] [--azimuth DEG] [--elevation DEG]
                [--early-termination A] [--vtk-mappers vtk-raycast,vtk-zsweep,vtk-projected] [--warm-up 1]
       sq-bench paper-table MESH... [--out DIR] [--size WxH] [--frames N] [--backends embree,vulkan]
                [--min-steps 0.005,0.05,0.1,0.2,0.4,0.8,1.0] [--figure-step 0.1] [--warm-up 1]
       sq-bench effects MESH [--out DIR] [--size WxH] [--frames N] [--backends embree,vulkan]
                [--azimuth DEG] [--elevation DEG]

accuracy: for each mesh, one scene (its first point array, sq-render's default look and
camera), rendered by ours on each backend (segment query, point query and the hybrid method at
each step factor x the mean cell size with fixed steps, jittered, and the hybrid method without
jittering; the same with adaptive sampling at that minimum step; exact integration by segment
query and by hybrid) and by vtk-raycast, vtk-zsweep and vtk-projected (--vtk-mappers: a subset,
e.g. without vtk-zsweep, whose frames take minutes on millions of cells); each against the exact
double-precision reference (per-cell segments integrated in closed form): RMSE of the window's
RGB, the same after a 7x7 box filter (low-passed: bands and rings, which jittering turns into
grain), largest difference, PSNR. Writes DIR/accuracy.csv, DIR/accuracy.md and
DIR/accuracy_<mesh>.png (error against time, log-log, Pareto front), and the markdown to
stdout. Time: the median of N frames (default 3) after at least --warm-up seconds of frames
(default 1; 0: one frame), ours and VTK's alike.
--early-termination: the opacity at which our rays stop (default 0.99, the mapper's; 1 never).
--backends (accuracy, paper-table): ours to time; default those that serve here, Embree and,
where a GPU has Vulkan ray tracing, Vulkan (lavapipe, on the CPU, is named to be timed).

paper-table: the layout of the paper's Table 1 (vertex-centred: the mesh's point array) and
Table 2 (cell-centred: that array averaged to the cells): frames per second of segment and point
query with adaptive sampling at each minimum step (in mean cell sizes), their ratio, queries,
samples and cells per ray, and the highest speed-up, per mesh and backend (both methods in one
process). Figure 3: DIR/figure3_<mesh>_<backend>_{render,segment_queries,point_queries}.png at
--figure-step, both query images on one colour scale. The scene is PaperTable.h's (the same as
sq-core-bench --paper-table). Writes DIR/paper_table.md and the markdown to stdout. Time: the
median of N frames after at least --warm-up seconds of frames (default 1; 0: one frame), the
time a GPU's clocks take to rise after the host's work.

effects: the time of each optional effect off and on, by segment query, point query and the
hybrid method on each backend (--backends; default step): against the plainest scene (point
data, no geometry, fixed step, no jittering), jittering (the mapper's default); cell data (the
point array averaged to cells); opaque geometry in the scene (a box through the volume: the
depth buffer is read and rays stop at it); the same geometry with IntermixIntersectingGeometry
off (no depth read: the volume's own cost must be that of the empty scene); adaptive sampling
with the default step as its minimum; exact integration (not point query); gradient shading by
the headlight and by 3 scene lights; the 3 lights with Shade off (nothing to light: no cost);
one clipping plane through the centre; six planes around the bounds that cut nothing. Each
effect's frames alternate with the plainest scene's in 3 blocks of N frames (a warm-up frame
first), the ratio is of their medians; the plainest scene's own row is the noise. Writes
DIR/effects.md and the markdown to stdout.
Exit 0 done, 1 bad arguments, 2 a mesh could not be read or rendered.
)";

std::vector<double> parseFactors(const std::string& text, const std::string& option)
{
  std::vector<double> factors;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');)
  {
    const double f = std::stod(item);
    if (!(f > 0.0))
      throw std::invalid_argument(option);
    factors.push_back(f);
  }
  return factors;
}

[[noreturn]] void bad(const std::string& message)
{
  std::cerr << "sq-bench: " << message << "\n" << Usage;
  std::exit(1);
}

} // namespace

Options parse(int argc, char** argv)
{
  if (argc < 2 ||
    (std::string(argv[1]) != "accuracy" && std::string(argv[1]) != "effects" && std::string(argv[1]) != "paper-table"))
    bad(argc < 2 ? "no command" : std::string("unknown command '") + argv[1] + "'");
  Options o;
  o.command = argv[1];
  for (int i = 2; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
        bad(arg + " needs a value");
      return argv[++i];
    };
    try
    {
      if (arg == "--out")
        o.out = value();
      else if (arg == "--size")
      {
        const std::string s = value();
        if (std::sscanf(s.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 8 || o.height < 8 ||
          o.width > 4096 || o.height > 4096)
          bad("--size needs WxH with 8 <= W, H <= 4096, got '" + s + "'");
      }
      else if (arg == "--frames")
        o.frames = std::max(1, std::stoi(value()));
      else if (arg == "--azimuth")
        o.azimuth = std::stod(value());
      else if (arg == "--elevation")
        o.elevation = std::stod(value());
      else if (arg == "--early-termination")
      {
        o.earlyTermination = std::stod(value());
        if (!(o.earlyTermination > 0.0 && o.earlyTermination <= 1.0))
          bad("--early-termination must lie in (0, 1]");
      }
      else if (arg == "--step-factors")
        o.stepFactors = parseFactors(value(), arg);
      else if (arg == "--vtk-mappers")
      {
        o.vtkMappers.clear();
        std::stringstream list(value());
        for (std::string item; std::getline(list, item, ',');)
        {
          if (item != "vtk-raycast" && item != "vtk-zsweep" && item != "vtk-projected")
            bad("--vtk-mappers takes vtk-raycast, vtk-zsweep and vtk-projected, got '" + item + "'");
          o.vtkMappers.push_back(item);
        }
      }
      else if (arg == "--min-steps")
        o.minSteps = parseFactors(value(), arg);
      else if (arg == "--figure-step")
        o.figureStep = parseFactors(value(), arg).at(0);
      else if (arg == "--warm-up")
      {
        o.warmUpSeconds = std::stod(value());
        if (!(o.warmUpSeconds >= 0.0))
          bad("--warm-up needs seconds, 0 or more");
      }
      else if (arg == "--backends")
      {
        o.backends.clear();
        std::stringstream list(value());
        for (std::string item; std::getline(list, item, ',');)
        {
          sq::BackendKind kind;
          if (!sq::parseBackendKind(item, kind))
            bad("--backends takes embree and/or vulkan, got '" + item + "'");
          o.backends.push_back(item);
        }
      }
      else if (!arg.empty() && arg[0] == '-')
        bad("unknown option " + arg);
      else
        o.meshes.push_back(arg);
    }
    catch (const std::exception&)
    {
      bad(arg + " needs positive numbers");
    }
  }
  if (o.meshes.empty())
    bad("no mesh given");
  if (o.command == "effects" && o.meshes.size() != 1)
    bad("effects takes one mesh");
  if (o.backends.empty())
  {
    std::string why;
    for (const sq::BackendKind kind : sq::servingBackends(why))
      o.backends.push_back(sq::backendKindName(kind));
    if (o.command != "effects")
      std::cerr << "sq-bench: backends: " << (why.empty() ? "embree and vulkan"
          : "embree (vulkan left out: " + why + "; --backends embree,vulkan times it)") << "\n";
  }
  return o;
}

BenchScene::BenchScene(vtkAbstractVolumeMapper* mapper, vtkVolumeProperty* property, const Options& o)
{
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  renderer->SetBackground(0.0, 0.0, 0.0);
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(o.width, o.height);
  window->AddRenderer(renderer);
  sqapp::FrameCamera(renderer, o.azimuth, o.elevation);
}

double medianFrameSeconds(vtkRenderWindow* window, int frames, double warmUpSeconds)
{
  // Warm-up: the first frame builds what is built once; frames for warmUpSeconds more let the
  // machine's clocks and caches settle (sqapp::warmUp's rule, for a VTK window).
  const auto warmUpStart = std::chrono::steady_clock::now();
  do
  {
    window->Render();
  } while (std::chrono::duration<double>(std::chrono::steady_clock::now() - warmUpStart).count() < warmUpSeconds);
  std::vector<double> seconds;
  for (int f = 0; f < frames; ++f)
  {
    const auto start = std::chrono::steady_clock::now();
    window->Render();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return median(seconds);
}

double median(std::vector<double> values)
{
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

int mapperBackend(const std::string& name)
{
  return name == "vulkan" ? vtkSegmentQueryVolumeMapper::BACKEND_VULKAN : vtkSegmentQueryVolumeMapper::BACKEND_EMBREE;
}

int mapperMethod(const std::string& name)
{
  return name == "point" ? vtkSegmentQueryVolumeMapper::POINT_QUERY
    : name == "hybrid"   ? vtkSegmentQueryVolumeMapper::HYBRID
                         : vtkSegmentQueryVolumeMapper::SEGMENT_QUERY;
}

std::vector<float> readRgb(vtkRenderWindow* window)
{
  const int* size = window->GetSize();
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, size[0] - 1, size[1] - 1, 0, pixels);
  std::vector<float> rgb(static_cast<std::size_t>(size[0]) * size[1] * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i)
    rgb[i] = pixels->GetValue(static_cast<vtkIdType>(i)) / 255.0f;
  return rgb;
}

} // namespace sqbench
