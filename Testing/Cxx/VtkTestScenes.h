// Helpers for the VTK-level tests: procedural meshes as vtkUnstructuredGrid, data files from
// Data/, a standard scene (renderer, window, volume) and image comparison.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include "Mesh.h"

class vtkAbstractVolumeMapper;
class vtkRenderWindow;
class vtkRenderer;
class vtkUnstructuredGrid;
class vtkVolume;
class vtkVolumeProperty;

namespace sqtest
{

/// The folder holding the bundled meshes (Data/), from the build.
std::string dataDirectory();

/// A core mesh as a vtkUnstructuredGrid (world coordinates), with a point array "field"
/// f(p) and a cell array "cellField" f(centroid).
vtkSmartPointer<vtkUnstructuredGrid> toVtkGrid(
  const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f);

/// Reads Data/<name>; fails the calling test (returns nullptr) when it cannot.
vtkSmartPointer<vtkUnstructuredGrid> readData(const std::string& name);

/// Reads Data/<name> and converts it as the mapper does (tessellating cells the cores do not take)
/// with sq-render's choice of array (a mesh without one gets DistanceToCenter); fails the calling
/// test (returns false) when it cannot.
bool readDataForCore(const std::string& name, sq::Mesh& mesh, sq::ScalarField& field);

/// A renderer + offscreen-capable window + volume with `mapper`, the default transfer function
/// of sq-render over the scalar range, and the camera reset then turned by azimuth/elevation.
struct VolumeScene
{
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkVolume> volume;
  vtkSmartPointer<vtkVolumeProperty> property;

  void setUp(vtkAbstractVolumeMapper* mapper, const double range[2], double unitDistance,
    int width, int height, double azimuth, double elevation);
  /// Renders and reads the window's RGB pixels (row-major, bottom row first).
  std::vector<unsigned char> renderPixels();
};

/// Mean and maximum absolute difference of two RGB images, in 1/255 units, and the fraction
/// of pixels differing by more than `threshold`.
struct ImageDifference
{
  double mean = 0.0;
  int maximum = 0;
  double fractionOver = 0.0;
};
ImageDifference compareImages(
  const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, int threshold);

} // namespace sqtest
