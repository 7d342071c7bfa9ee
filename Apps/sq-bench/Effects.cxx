// sq-bench effects: each optional effect off and on, same scene, same process, showing that an
// effect the scene does not call for costs nothing.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "BenchCommon.h"
#include "RenderTypes.h"
#include "SceneSetup.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCubeSource.h"
#include "vtkPointDataToCellData.h"
#include "vtkPolyDataMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

namespace sqbench
{

int effects(const Options& o)
{
  const std::string& path = o.meshes.front();
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> grid = sqapp::ReadUnstructuredGrid(path, error);
  std::string array, association = "point";
  if (!grid || !sqapp::ChooseScalars(grid, array, association, error))
  {
    std::cerr << "sq-bench: " << path << ": " << error << "\n";
    return 2;
  }
  // The cell-data twin of the point array.
  vtkNew<vtkPointDataToCellData> toCells;
  toCells->SetInputData(grid);
  toCells->PassPointDataOn();
  toCells->Update();
  vtkSmartPointer<vtkUnstructuredGrid> both = vtkUnstructuredGrid::SafeDownCast(toCells->GetOutput());
  double range[2];
  sqapp::ScalarRange(grid, array, "point", range);

  vtkNew<vtkSegmentQueryVolumeMapper> ours;
  ours->SetInputData(both);
  ours->SetBackendToEmbree();
  ours->SelectScalarArray(array.c_str());
  BenchScene scene(ours, sqapp::DefaultProperty(range, 1.0, sqapp::DefaultUnitDistance(grid)), o);
  vtkRenderer* renderer = scene.renderer;
  vtkRenderWindow* window = scene.window;

  // The opaque box: a third of the bounds' size around their centre.
  double bounds[6];
  grid->GetBounds(bounds);
  vtkNew<vtkCubeSource> cube;
  cube->SetCenter(0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5]));
  cube->SetXLength((bounds[1] - bounds[0]) / 3.0);
  cube->SetYLength((bounds[3] - bounds[2]) / 3.0);
  cube->SetZLength((bounds[5] - bounds[4]) / 3.0);
  vtkNew<vtkPolyDataMapper> cubeMapper;
  cubeMapper->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkActor> box;
  box->SetMapper(cubeMapper);

  struct Setting
  {
    const char* effect;
    const char* state;
    bool cellData, geometry, intermix;
    int sampling = vtkSegmentQueryVolumeMapper::FIXED_SAMPLING;
    int integration = vtkSegmentQueryVolumeMapper::SAMPLED_INTEGRATION;
    bool shade = false;
  };
  const Setting settings[] = { { "none (point data, no geometry, fixed step)", "-", false, false, true },
    { "cell data", "on", true, false, true },
    { "opaque geometry, depth read", "on", false, true, true },
    { "opaque geometry, IntermixIntersectingGeometry off", "on, depth not read", false, true, false },
    { "adaptive sampling (minimum step = the fixed step)", "on", false, false, true,
      vtkSegmentQueryVolumeMapper::ADAPTIVE_SAMPLING },
    { "exact integration", "on", false, false, true, vtkSegmentQueryVolumeMapper::FIXED_SAMPLING,
      vtkSegmentQueryVolumeMapper::EXACT_INTEGRATION },
    { "shading (vtkVolumeProperty Shade)", "on", false, false, true, vtkSegmentQueryVolumeMapper::FIXED_SAMPLING,
      vtkSegmentQueryVolumeMapper::SAMPLED_INTEGRATION, true } };
  std::ostringstream md;
  md << "| mesh | effect | state | method | mapper seconds (last frame) | frame seconds (median) | queries per ray | frame ratio to none |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  const std::string name = std::filesystem::path(path).stem().string();
  for (const char* method : { "segment", "point" })
  {
    ours->SetTraversalMethod(std::string(method) == "point" ? vtkSegmentQueryVolumeMapper::POINT_QUERY
                                                            : vtkSegmentQueryVolumeMapper::SEGMENT_QUERY);
    double baseline = 0.0;
    for (const Setting& s : settings)
    {
      if (s.integration == vtkSegmentQueryVolumeMapper::EXACT_INTEGRATION && std::string(method) == "point")
        continue; // exact integration is segment query's
      ours->SetSampling(s.sampling);
      ours->SetIntegration(s.integration);
      scene.volume->GetProperty()->SetShade(s.shade ? 1 : 0);
      std::cerr << "sq-bench: " << name << ": " << method << " query, " << s.effect << "\n";
      ours->SetScalarMode(s.cellData ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
      ours->SetIntermixIntersectingGeometry(s.intermix);
      renderer->RemoveActor(box);
      if (s.geometry)
        renderer->AddActor(box);
      const double frame = medianFrameSeconds(window, o.frames);
      if (ours->GetLastErrorMessage()[0] != '\0')
      {
        std::cerr << "sq-bench: " << path << ": " << ours->GetLastErrorMessage() << "\n";
        return 2;
      }
      const sq::RenderStats& stats = ours->GetLastRenderStatistics();
      if (baseline == 0.0)
        baseline = frame; // medians: the last frame's own figure is too noisy to divide by
      char line[512];
      std::snprintf(line, sizeof line, "| %s | %s | %s | %s | %.4f | %.4f | %.1f | %.2f |\n", name.c_str(),
        s.effect, s.state, method, stats.renderSeconds, frame, stats.queriesPerRayMean,
        baseline > 0.0 ? frame / baseline : 0.0);
      md << line;
    }
  }
  std::ofstream(o.out + "/effects.md") << md.str();
  std::cout << md.str();
  return 0;
}

} // namespace sqbench
