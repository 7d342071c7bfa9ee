// Shared set-up of the regression-image tests (one Test*.cxx per image, VTK style): a bundled
// or generated mesh rendered by vtkSegmentQueryVolumeMapper with sq-render's default transfer
// function, compared by vtkRegressionTestImage with the baseline in Testing/Data/Baseline.
#pragma once

#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h" // for vtkSmartPointer<vtkUnstructuredGrid>

#include <string>

class vtkProp;

namespace sqtest
{

struct RegressionScene
{
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  std::string array;         ///< scalars to render; empty: the grid's first point/cell array
  bool cellData = false;     ///< take `array` from the cell data
  double azimuth = 30.0;     ///< degrees, after ResetCamera, as sq-render
  double elevation = 20.0;
  int size = 300;            ///< square image
  vtkProp* opaqueProp = nullptr; ///< opaque geometry intermixed with the volume
  bool shade = false;        ///< vtkVolumeProperty's Shade, with its default coefficients
};

/// Renders the scene and runs VTK's regression test on it: returns 0 on pass (a ctest exit code).
int RenderAndCompare(int argc, char* argv[], const RegressionScene& scene);

/// Reads Data/<name> or returns nullptr after printing why.
vtkSmartPointer<vtkUnstructuredGrid> ReadBundledMesh(const std::string& name);

} // namespace sqtest
