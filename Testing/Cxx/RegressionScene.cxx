#include "RegressionScene.h"

#include "SceneSetup.h"
#include "RenderTypes.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkProp.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cstdlib>
#include <iostream>

namespace sqtest
{

vtkSmartPointer<vtkUnstructuredGrid> ReadBundledMesh(const std::string& name)
{
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> grid =
    sqapp::ReadUnstructuredGrid(std::string(SQ_TEST_DATA_DIR) + "/" + name, error);
  if (!grid)
    std::cerr << name << ": " << error << "\n";
  return grid;
}

int RenderAndCompare(int argc, char* argv[], const RegressionScene& scene)
{
  if (!scene.grid)
    return EXIT_FAILURE;
  vtkDataSetAttributes* attributes = scene.cellData
    ? static_cast<vtkDataSetAttributes*>(scene.grid->GetCellData())
    : static_cast<vtkDataSetAttributes*>(scene.grid->GetPointData());
  vtkDataArray* scalars = scene.array.empty() ? attributes->GetArray(0)
                                              : attributes->GetArray(scene.array.c_str());
  if (!scalars)
  {
    std::cerr << "no array '" << scene.array << "' in the test mesh\n";
    return EXIT_FAILURE;
  }

  vtkNew<vtkSegmentQueryVolumeMapper> mapper;
  mapper->SetInputData(scene.grid);
  // The same images and baselines serve both cores: ctest runs each test once per backend.
  const char* backend = std::getenv("SQ_TEST_BACKEND");
  mapper->SetBackend(backend && std::string(backend) == "vulkan"
      ? vtkSegmentQueryVolumeMapper::BACKEND_VULKAN
      : vtkSegmentQueryVolumeMapper::BACKEND_EMBREE);
  mapper->SetScalarMode(scene.cellData ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
                                       : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mapper->SelectScalarArray(scalars->GetName());

  double range[2];
  sqapp::ScalarRange(scene.grid, scalars->GetName(), scene.cellData ? "cell" : "point", range);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  // sq-render's default transfer function and opacity unit distance (an eighth of the
  // bounding-box diagonal), so a failing image can be reproduced with sq-render.
  vtkSmartPointer<vtkVolumeProperty> property =
    sqapp::DefaultProperty(range, 1.0, sqapp::DefaultUnitDistance(scene.grid));
  property->SetShade(scene.shade ? 1 : 0);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  if (scene.opaqueProp)
    renderer->AddViewProp(scene.opaqueProp);
  renderer->SetBackground(0.1, 0.1, 0.1);
  vtkNew<vtkRenderWindow> window;
  window->SetMultiSamples(0);
  window->SetSize(scene.size, scene.size);
  window->AddRenderer(renderer);
  sqapp::FrameCamera(renderer, scene.azimuth, scene.elevation);
  window->Render();

  if (*mapper->GetLastErrorMessage())
  {
    std::cerr << "mapper error: " << mapper->GetLastErrorMessage() << "\n";
    return EXIT_FAILURE;
  }
  const sq::RenderStats& stats = mapper->GetLastRenderStatistics();
  std::cout << mapper->GetLastRenderStatisticsJSON() << "\n";
  if (stats.nanPixels != 0 || stats.lostRays != 0)
  {
    std::cerr << stats.nanPixels << " NaN pixels, " << stats.lostRays << " lost rays\n";
    return EXIT_FAILURE;
  }
  // VTK 9.1's image comparison sums per-pixel colour differences after a 1-pixel shift search;
  // 15 tolerates the 1/255 rounding and OpenGL blending differences between Mesa versions.
  const int result = vtkRegressionTestImageThreshold(window, 15);
  return result == vtkTesting::FAILED ? EXIT_FAILURE : EXIT_SUCCESS;
}

} // namespace sqtest
