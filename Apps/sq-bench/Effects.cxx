// sq-bench effects: each optional effect off and on, same scene, same process, by every method
// on each backend, showing that an effect the scene does not call for costs nothing. Each
// effect's frames alternate with the plainest scene's, block by block, so that the machine's
// drift from minute to minute does not show as a cost.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "BenchCommon.h"
#include "RenderTypes.h"
#include "SceneSetup.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCubeSource.h"
#include "vtkLight.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointDataToCellData.h"
#include "vtkPolyDataMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

namespace sqbench
{
namespace
{

// One row of the table: what differs from the plainest scene.
struct Setting
{
  const char* effect;
  const char* state;
  bool cellData = false, geometry = false, intermix = true, jitter = false;
  int sampling = vtkSegmentQueryVolumeMapper::FIXED_SAMPLING;
  int integration = vtkSegmentQueryVolumeMapper::SAMPLED_INTEGRATION;
  bool shade = false, sceneLights = false;
  int planes = 0; // 0 none, 1 one through the centre, 6 a box around the bounds cutting nothing
};

Setting with(const char* effect, const char* state, const std::function<void(Setting&)>& change)
{
  Setting s{ effect, state };
  change(s);
  return s;
}

std::vector<Setting> settings()
{
  return { { "none (point data, no geometry, fixed step, no jitter)", "-" },
    with("jittering (the mapper's default)", "on", [](Setting& s) { s.jitter = true; }),
    with("cell data", "on", [](Setting& s) { s.cellData = true; }),
    with("opaque geometry, depth read", "on", [](Setting& s) { s.geometry = true; }),
    with("opaque geometry, IntermixIntersectingGeometry off", "on, depth not read", [](Setting& s) {
      s.geometry = true;
      s.intermix = false;
    }),
    with("adaptive sampling (minimum step = the fixed step)", "on",
      [](Setting& s) { s.sampling = vtkSegmentQueryVolumeMapper::ADAPTIVE_SAMPLING; }),
    with("exact integration", "on", [](Setting& s) { s.integration = vtkSegmentQueryVolumeMapper::EXACT_INTEGRATION; }),
    with("shading, headlight", "on", [](Setting& s) { s.shade = true; }),
    with("shading, 3 scene lights", "on", [](Setting& s) {
      s.shade = true;
      s.sceneLights = true;
    }),
    with("3 scene lights, Shade off", "lights on, not shaded", [](Setting& s) { s.sceneLights = true; }),
    with("1 clipping plane through the centre", "on", [](Setting& s) { s.planes = 1; }),
    with("6 clipping planes around the bounds", "on, cut nothing", [](Setting& s) { s.planes = 6; }) };
}

// What the settings switch on: an opaque box a third of the bounds' size around their centre,
// three scene lights (white, green, blue), one clipping plane through the centre and the six
// planes of a box a tenth larger than the bounds.
struct Props
{
  vtkNew<vtkActor> box;
  std::vector<vtkSmartPointer<vtkLight>> lights;
  vtkNew<vtkPlaneCollection> halfPlane, boxPlanes;

  explicit Props(const double bounds[6])
  {
    const double centre[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
      0.5 * (bounds[4] + bounds[5]) };
    const double size = std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    vtkNew<vtkCubeSource> cube;
    cube->SetCenter(centre);
    cube->SetXLength((bounds[1] - bounds[0]) / 3.0);
    cube->SetYLength((bounds[3] - bounds[2]) / 3.0);
    cube->SetZLength((bounds[5] - bounds[4]) / 3.0);
    vtkNew<vtkPolyDataMapper> cubeMapper;
    cubeMapper->SetInputConnection(cube->GetOutputPort());
    box->SetMapper(cubeMapper);

    const double offsets[3][3] = { { 2, 1, 1 }, { -1, 2, 0.5 }, { 0.5, -1, 2 } };
    const double colours[3][3] = { { 1, 1, 1 }, { 0.3, 0.8, 0.3 }, { 0.3, 0.4, 1.0 } };
    for (int i = 0; i < 3; ++i)
    {
      vtkNew<vtkLight> light;
      light->SetLightTypeToSceneLight();
      light->SetFocalPoint(centre);
      light->SetPosition(centre[0] + size * offsets[i][0], centre[1] + size * offsets[i][1],
        centre[2] + size * offsets[i][2]);
      light->SetColor(colours[i][0], colours[i][1], colours[i][2]);
      lights.emplace_back(light);
    }

    vtkNew<vtkPlane> plane;
    plane->SetOrigin(centre);
    plane->SetNormal(1.0, 0.3, 0.2);
    halfPlane->AddItem(plane);
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side)
      {
        vtkNew<vtkPlane> face;
        double origin[3] = { centre[0], centre[1], centre[2] }, normal[3] = { 0, 0, 0 };
        origin[axis] = bounds[2 * axis + side] + (side ? 0.1 : -0.1) * size;
        normal[axis] = side ? -1.0 : 1.0; // VTK keeps the side the normal points to
        face->SetOrigin(origin);
        face->SetNormal(normal);
        boxPlanes->AddItem(face);
      }
  }
};

void apply(const Setting& s, vtkSegmentQueryVolumeMapper* ours, BenchScene& scene, Props& props)
{
  ours->SetSampling(s.sampling);
  ours->SetIntegration(s.integration);
  ours->SetUseJittering(s.jitter);
  ours->SetScalarMode(s.cellData ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  ours->SetIntermixIntersectingGeometry(s.intermix);
  ours->SetClippingPlanes(s.planes == 1 ? props.halfPlane.Get() : s.planes == 6 ? props.boxPlanes.Get() : nullptr);
  scene.volume->GetProperty()->SetShade(s.shade ? 1 : 0);
  scene.renderer->RemoveAllLights(); // none: the renderer makes its headlight again
  if (s.sceneLights)
    for (vtkLight* light : props.lights)
      scene.renderer->AddLight(light);
  scene.renderer->RemoveActor(props.box);
  if (s.geometry)
    scene.renderer->AddActor(props.box);
}

} // namespace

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
  double range[2], bounds[6];
  sqapp::ScalarRange(grid, array, "point", range);
  grid->GetBounds(bounds);

  vtkNew<vtkSegmentQueryVolumeMapper> ours;
  ours->SetInputData(both);
  ours->SelectScalarArray(array.c_str());
  BenchScene scene(ours, sqapp::DefaultProperty(range, 1.0, sqapp::DefaultUnitDistance(grid)), o);
  Props props(bounds);
  const std::vector<Setting> all = settings();
  // Three blocks of the plainest scene and of the setting, alternating; each block the median
  // of --frames frames after a warm-up frame (which takes what a switch builds).
  constexpr int Blocks = 3;

  std::ostringstream md;
  md << "| mesh | backend | effect | state | method | mapper seconds (last frame) | frame seconds (median) | "
        "queries per ray | frame ratio to none |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  const std::string name = std::filesystem::path(path).stem().string();
  for (const std::string& backend : o.backends)
  {
    ours->SetBackend(mapperBackend(backend));
    for (const char* method : { "segment", "point", "hybrid" })
    {
      ours->SetTraversalMethod(mapperMethod(method));
      for (const Setting& s : all)
      {
        if (s.integration == vtkSegmentQueryVolumeMapper::EXACT_INTEGRATION && std::string(method) == "point")
          continue; // exact integration is segment query's and the hybrid method's
        std::cerr << "sq-bench: " << name << ": " << backend << ", " << method << ", " << s.effect << "\n";
        std::vector<double> plain, changed;
        for (int b = 0; b < Blocks; ++b)
        {
          apply(all.front(), ours, scene, props);
          plain.push_back(medianFrameSeconds(scene.window, o.frames));
          apply(s, ours, scene, props);
          changed.push_back(medianFrameSeconds(scene.window, o.frames));
        }
        if (ours->GetLastErrorMessage()[0] != '\0')
        {
          std::cerr << "sq-bench: " << path << ": " << ours->GetLastErrorMessage() << "\n";
          return 2;
        }
        const sq::RenderStats& stats = ours->GetLastRenderStatistics();
        const double frame = median(changed), baseline = median(plain);
        char line[512];
        std::snprintf(line, sizeof line, "| %s | %s | %s | %s | %s | %.4f | %.4f | %.1f | %.2f |\n", name.c_str(),
          backend.c_str(), s.effect, s.state, method, stats.renderSeconds, frame, stats.queriesPerRayMean,
          baseline > 0.0 ? frame / baseline : 0.0);
        md << line;
      }
    }
  }
  std::ofstream(o.out + "/effects.md") << md.str();
  std::cout << md.str();
  return 0;
}

} // namespace sqbench
