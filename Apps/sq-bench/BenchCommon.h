// What sq-bench's commands share: the command line, one volume in an offscreen window, and
// the timing of frames. The commands: Accuracy.cxx (sq-bench accuracy), Effects.cxx (sq-bench
// effects), PaperTableCommand.cxx (sq-bench paper-table); main.cxx dispatches.
#pragma once

#include <string>
#include <vector>

#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"

class vtkAbstractVolumeMapper;
class vtkVolumeProperty;

namespace sqbench
{

struct Options
{
  std::string command;
  std::vector<std::string> meshes;
  std::string out = "sq-bench-out";
  int width = 256;
  int height = 256;
  int frames = 3;
  // From coarse steps, whose error may still be below a VTK mapper's, to fine ones.
  std::vector<double> stepFactors{ 4.0, 2.0, 1.0, 0.5, 0.25, 0.125 };
  double azimuth = 30.0;
  double elevation = 20.0;
  double earlyTermination = 0.99;
  /// Our backends to time; from the command line, else those that serve here
  /// (sq::servingBackends: Vulkan only where a GPU has ray tracing), parse() saying which.
  std::vector<std::string> backends;
  std::vector<std::string> vtkMappers{ "vtk-raycast", "vtk-zsweep", "vtk-projected" };
  std::vector<double> minSteps{ 0.005, 0.05, 0.1, 0.2, 0.4, 0.8, 1.0 };
  double figureStep = 0.1;
  double warmUpSeconds = 1.0; ///< accuracy and paper-table: each setting's least warm-up (0: one frame)
};

/// The command line; prints the usage and exits 1 when it is wrong.
Options parse(int argc, char** argv);

// One volume in an offscreen window over black, with sq-render's view from the options.
struct BenchScene
{
  vtkNew<vtkVolume> volume;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;

  BenchScene(vtkAbstractVolumeMapper* mapper, vtkVolumeProperty* property, const Options& o);
};

/// The median of `values` (the upper one of an even count).
double median(std::vector<double> values);

/// The median of `frames` frames, after one warm-up frame that builds what is built once and
/// more for at least `warmUpSeconds` in all.
double medianFrameSeconds(vtkRenderWindow* window, int frames, double warmUpSeconds = 0.0);

/// vtkSegmentQueryVolumeMapper's BACKEND_* for a backend named on the command line ("vulkan",
/// else Embree) and its traversal method for "segment", "point" or "hybrid".
int mapperBackend(const std::string& name);
int mapperMethod(const std::string& name);

/// The window's RGB as floats in [0, 1], bottom row first.
std::vector<float> readRgb(vtkRenderWindow* window);

int accuracy(const Options& o);
int effects(const Options& o);
int paperTable(const Options& o);

} // namespace sqbench
