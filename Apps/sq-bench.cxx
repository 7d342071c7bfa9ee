// sq-bench: what accuracy costs in time. Markdown tables on stdout, files into --out, progress
// on stderr.
//
//   sq-bench paper-table MESH... : the paper's Tables 1 and 2 (fps of segment and point query
//     with adaptive sampling at each minimum step, vertex- and cell-centred) and its Figure 3
//     images, per backend (PaperTable.h).
//
//   sq-bench effects MESH : each optional effect off and on (cell data, opaque geometry with and
//     without the depth read), showing that an effect the scene does not call for costs nothing.
//
//   sq-bench accuracy MESH... : every traversal method and step of ours, and VTK's three
//     unstructured-grid volume mappers, on one scene per mesh: render seconds and the error
//     against a double-precision reference (RMSE, largest absolute error, PSNR), as CSV,
//     markdown and a log-log PNG plot of error against time with the Pareto front marked.
//
// The reference is renderExactReference (ReferenceRenderer.h): every cell's segment found by
// clipping with the cell's face planes in double, integrated in closed form through the
// transfer function; no face set, ray-tracing structure or traversal of ours. Errors are
// measured on the window's 8-bit RGB over a black background, the only image all four mappers
// hand back alike; the alpha channel is in it through the compositing. Our mapper draws its
// image pixel for pixel (vtkSegmentQueryImageDisplay.h); VTK's ray cast mapper resamples its
// image by (W - 1) / W when drawing it (vtkRayCastImageDisplayHelper), which is part of what
// its users see and so part of its error here.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>

#include "MeshGeometry.h"
#include "PaperTable.h"
#include "ReferenceRenderer.h"
#include "SceneSetup.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkActor.h"
#include "vtkAxis.h"
#include "vtkCamera.h"
#include "vtkChartXY.h"
#include "vtkContextScene.h"
#include "vtkCubeSource.h"
#include "vtkContextView.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPen.h"
#include "vtkPlot.h"
#include "vtkPointData.h"
#include "vtkPointDataToCellData.h"
#include "vtkPolyDataMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <filesystem>

namespace
{

const char* Usage = R"(usage: sq-bench accuracy MESH... [--out DIR] [--size WxH] [--frames N]
                [--step-factors 1,0.5,0.25,0.125] [--azimuth DEG] [--elevation DEG]
                [--early-termination A]
       sq-bench paper-table MESH... [--out DIR] [--size WxH] [--frames N] [--backends embree,vulkan]
                [--min-steps 0.005,0.05,0.1,0.2,0.4,0.8,1.0] [--figure-step 0.1]
       sq-bench effects MESH [--out DIR] [--size WxH] [--frames N] [--azimuth DEG] [--elevation DEG]

accuracy: for each mesh, one scene (its first point array, sq-render's default transfer
function and camera), rendered by ours (Embree; segment and point query at each step factor x
the mean cell size with fixed steps, the same with adaptive sampling at that minimum step, and
exact integration) and by vtk-raycast, vtk-zsweep and vtk-projected; each against the exact
double-precision reference (per-cell segments integrated in closed form). Writes DIR/accuracy.csv,
DIR/accuracy.md and DIR/accuracy_<mesh>.png (error against time, log-log, Pareto front), and
the markdown to stdout. Time: the median of N frames (default 3) after one warm-up frame.
--early-termination: the opacity at which our rays stop (default 0.99, the mapper's; 1 never).

paper-table: the layout of the paper's Table 1 (vertex-centred: the mesh's point array) and
Table 2 (cell-centred: that array averaged to the cells): frames per second of segment and point
query with adaptive sampling at each minimum step (in mean cell sizes), their ratio, queries,
samples and cells per ray, and the highest speed-up, per mesh and backend (both methods in one
process). Figure 3: DIR/figure3_<mesh>_<backend>_{render,segment_queries,point_queries}.png at
--figure-step, both query images on one colour scale. The scene is PaperTable.h's (the same as
sq-core-bench --paper-table). Writes DIR/paper_table.md and the markdown to stdout.

effects: the time of each optional effect off and on, by both methods (ours, Embree, default
step): cell data instead of point data (the point array averaged to cells); opaque geometry in
the scene (a box through the volume: the depth buffer is read and rays stop at it); the same
geometry with IntermixIntersectingGeometry off (no depth read: the volume's own cost must be
that of the empty scene); adaptive sampling with the default step as its minimum; exact
integration (segment query only); gradient shading. Writes DIR/effects.md and the markdown to stdout.
Exit 0 done, 1 bad arguments, 2 a mesh could not be read or rendered.
)";

struct Options
{
  std::string command;
  std::vector<std::string> meshes;
  std::string out = "sq-bench-out";
  int width = 256;
  int height = 256;
  int frames = 3;
  std::vector<double> stepFactors{ 1.0, 0.5, 0.25, 0.125 };
  double azimuth = 30.0;
  double elevation = 20.0;
  double earlyTermination = 0.99;
  std::vector<std::string> backends{ "embree", "vulkan" };
  std::vector<double> minSteps{ 0.005, 0.05, 0.1, 0.2, 0.4, 0.8, 1.0 };
  double figureStep = 0.1;
};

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
      else if (arg == "--min-steps")
        o.minSteps = parseFactors(value(), arg);
      else if (arg == "--figure-step")
        o.figureStep = parseFactors(value(), arg).at(0);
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
  return o;
}

// One volume in an offscreen window over black, with sq-render's view from the options.
struct BenchScene
{
  vtkNew<vtkVolume> volume;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;

  BenchScene(vtkAbstractVolumeMapper* mapper, vtkVolumeProperty* property, const Options& o)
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
};

struct Row
{
  std::string mesh, mapper, method;
  std::string mode = "-"; // ours: fixed, adaptive or exact
  double stepFactor = 0.0; // 0: the mapper's own sampling
  double seconds = 0.0;
  double rmse = 0.0, maxAbs = 0.0, psnr = 0.0;
  // Ours only: the mapper's float RGBA image (GetLastImage) against the reference's RGBA, the
  // accuracy of the integration itself, below the window's 8-bit steps. -1: not available.
  double rmseRgba = -1.0, maxAbsRgba = -1.0;
};

void measureRgba(vtkImageData* image, const sq::ReferenceImage& reference, Row& row)
{
  vtkDataArray* pixels = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!pixels || pixels->GetNumberOfTuples() != static_cast<vtkIdType>(reference.rgba.size()))
    return;
  double sum = 0.0, largest = 0.0;
  for (vtkIdType i = 0; i < pixels->GetNumberOfTuples(); ++i)
    for (int k = 0; k < 4; ++k)
    {
      const double e = std::abs(pixels->GetComponent(i, k) - reference.rgba[static_cast<std::size_t>(i)][k]);
      sum += e * e;
      largest = std::max(largest, e);
    }
  row.rmseRgba = std::sqrt(sum / (4.0 * static_cast<double>(reference.rgba.size())));
  row.maxAbsRgba = largest;
}

// The window's RGB as floats in [0, 1], bottom row first.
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

void measure(const std::vector<float>& rgb, const std::vector<double>& reference, Row& row)
{
  double sum = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < rgb.size(); ++i)
  {
    const double e = std::abs(double(rgb[i]) - reference[i]);
    sum += e * e;
    largest = std::max(largest, e);
  }
  row.rmse = std::sqrt(sum / double(rgb.size()));
  row.maxAbs = largest;
  row.psnr = row.rmse > 0.0 ? 20.0 * std::log10(1.0 / row.rmse) : 99.0;
}

double medianFrameSeconds(vtkRenderWindow* window, int frames)
{
  window->Render(); // warm-up: builds what is built once
  std::vector<double> seconds;
  for (int f = 0; f < frames; ++f)
  {
    const auto start = std::chrono::steady_clock::now();
    window->Render();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  return seconds[seconds.size() / 2];
}

// Rows not beaten by another row in both time and error.
std::vector<bool> paretoFront(const std::vector<Row>& rows)
{
  std::vector<bool> front(rows.size(), true);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows.size() && front[i]; ++j)
      front[i] = !(j != i && rows[j].seconds <= rows[i].seconds && rows[j].rmse <= rows[i].rmse &&
        (rows[j].seconds < rows[i].seconds || rows[j].rmse < rows[i].rmse));
  return front;
}

void plot(const std::vector<Row>& rows, const std::string& title, const std::string& path)
{
  vtkNew<vtkContextView> view;
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(800, 560);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title);
  chart->SetShowLegend(true);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("render seconds per frame");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("RMSE against the reference (RGB)");
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  const std::vector<bool> front = paretoFront(rows);
  struct Series
  {
    std::string name;
    unsigned char color[3];
  };
  const Series series[] = { { "ours, segment query", { 200, 40, 40 } }, { "ours, point query", { 40, 90, 200 } },
    { "ours, segment query, adaptive", { 240, 140, 30 } }, { "ours, point query, adaptive", { 130, 60, 200 } },
    { "ours, exact integration", { 0, 170, 170 } }, { "VTK mappers", { 40, 150, 40 } }, { "Pareto front", { 0, 0, 0 } } };
  constexpr int SeriesCount = 7;
  for (int s = 0; s < SeriesCount; ++s)
  {
    vtkNew<vtkTable> table;
    vtkNew<vtkFloatArray> x, y;
    x->SetName("seconds");
    y->SetName(series[s].name.c_str());
    table->AddColumn(x);
    table->AddColumn(y);
    std::vector<std::pair<double, double>> points;
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      const Row& r = rows[i];
      const bool ours = r.mapper == "ours";
      const bool in = s == 0 ? (ours && r.method == "segment" && r.mode == "fixed")
        : s == 1             ? (ours && r.method == "point" && r.mode == "fixed")
        : s == 2             ? (ours && r.method == "segment" && r.mode == "adaptive")
        : s == 3             ? (ours && r.method == "point" && r.mode == "adaptive")
        : s == 4             ? (ours && r.mode == "exact")
        : s == 5             ? !ours
                             : static_cast<bool>(front[i]);
      if (in && rows[i].rmse > 0.0)
        points.emplace_back(rows[i].seconds, rows[i].rmse);
    }
    std::sort(points.begin(), points.end());
    if (points.empty())
      continue;
    table->SetNumberOfRows(static_cast<vtkIdType>(points.size()));
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      table->SetValue(static_cast<vtkIdType>(i), 0, points[i].first);
      table->SetValue(static_cast<vtkIdType>(i), 1, points[i].second);
    }
    vtkPlot* p = chart->AddPlot(s == SeriesCount - 1 ? vtkChart::LINE : vtkChart::POINTS);
    p->SetInputData(table, 0, 1);
    p->SetColor(series[s].color[0], series[s].color[1], series[s].color[2], 255);
    p->SetWidth(s == SeriesCount - 1 ? 1.5f : 4.0f);
  }
  view->GetRenderWindow()->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(view->GetRenderWindow());
  capture->ReadFrontBufferOff();
  capture->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputConnection(capture->GetOutputPort());
  writer->Write();
}

// One mesh: the scene, the reference, every mapper. False with a message when it cannot.
bool accuracyOf(const Options& o, const std::string& path, std::vector<Row>& rows)
{
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> grid = sqapp::ReadUnstructuredGrid(path, error);
  std::string array, association;
  if (!grid || !sqapp::ChooseScalars(grid, array, association, error))
  {
    std::cerr << "sq-bench: " << path << ": " << error << "\n";
    return false;
  }
  const std::string name = std::filesystem::path(path).stem().string();
  double range[2];
  sqapp::ScalarRange(grid, array, association, range);
  vtkSmartPointer<vtkVolumeProperty> property =
    sqapp::DefaultProperty(range, 1.0, sqapp::DefaultUnitDistance(grid));

  vtkNew<vtkSegmentQueryVolumeMapper> ours;
  ours->SetInputData(grid);
  ours->SetBackendToEmbree();
  ours->SetEarlyRayTerminationOpacity(o.earlyTermination);
  ours->SetScalarMode(association == "cell" ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  ours->SelectScalarArray(array.c_str());
  BenchScene scene(ours, property, o);
  vtkVolume* volume = scene.volume;
  vtkRenderer* renderer = scene.renderer;
  vtkRenderWindow* window = scene.window;
  window->Render();
  if (ours->GetLastErrorMessage()[0] != '\0')
  {
    std::cerr << "sq-bench: " << path << ": " << ours->GetLastErrorMessage() << "\n";
    return false;
  }

  // The reference, through the camera and transfer function the mapper used.
  std::cerr << "sq-bench: " << name << ": reference\n";
  sq::Mesh mesh;
  sq::ScalarField field;
  if (!vtkSegmentQueryConversion::ConvertForCore(grid, array, association == "cell", mesh, field, error))
  {
    std::cerr << "sq-bench: " << path << ": " << error << "\n";
    return false;
  }
  const auto geometry = sq::MeshGeometry::build(sq::Mesh(mesh));
  vtkCamera* camera = renderer->GetActiveCamera();
  const glm::dmat4 worldToNdc = vtkSegmentQueryConversion::ToGlm(
    camera->GetCompositeProjectionTransformMatrix(renderer->GetTiledAspectRatio(), -1.0, 1.0));
  sq::RenderRequest request;
  request.camera = sq::Camera::fromLocalToNdc(worldToNdc * glm::translate(glm::dmat4(1.0), mesh.origin), o.width, o.height);
  request.step = geometry->meanCellSize; // not used: the exact reference takes whole segments
  const double fieldRange[2] = { field.rangeMin, field.rangeMax };
  const sq::ReferenceImage reference = sq::renderExactReference(geometry->mesh, field,
    vtkSegmentQueryConversion::ConvertTransferFunction(property, fieldRange), request);
  std::vector<double> referenceRgb(reference.rgba.size() * 3);
  for (std::size_t i = 0; i < reference.rgba.size(); ++i)
    for (int k = 0; k < 3; ++k)
      referenceRgb[3 * i + k] = std::clamp(reference.rgba[i][k], 0.0, 1.0);

  auto measureOurs = [&](const char* method, const char* mode, double factor) {
    std::cerr << "sq-bench: " << name << ": ours, " << method << " query, " << mode << ", step " << factor << "\n";
    ours->SetTraversalMethod(std::string(method) == "point" ? vtkSegmentQueryVolumeMapper::POINT_QUERY
                                                            : vtkSegmentQueryVolumeMapper::SEGMENT_QUERY);
    ours->SetSampling(std::string(mode) == "adaptive" ? vtkSegmentQueryVolumeMapper::ADAPTIVE_SAMPLING
                                                      : vtkSegmentQueryVolumeMapper::FIXED_SAMPLING);
    ours->SetIntegration(std::string(mode) == "exact" ? vtkSegmentQueryVolumeMapper::EXACT_INTEGRATION
                                                      : vtkSegmentQueryVolumeMapper::SAMPLED_INTEGRATION);
    ours->SetAutomaticSampleDistanceFactor(factor);
    Row row{ name, "ours", method, mode, factor };
    row.seconds = medianFrameSeconds(window, o.frames);
    measure(readRgb(window), referenceRgb, row);
    measureRgba(ours->GetLastImage(), reference, row);
    rows.push_back(row);
  };
  for (const char* mode : { "fixed", "adaptive" })
    for (const double factor : o.stepFactors)
      for (const char* method : { "segment", "point" })
        measureOurs(method, mode, factor);
  measureOurs("segment", "exact", 1.0);
  ours->SetIntegrationToSampled();
  ours->SetSamplingToFixed();
  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = sqapp::Tetrahedralize(grid);
  for (const char* vtkName : { "vtk-raycast", "vtk-zsweep", "vtk-projected" })
  {
    std::cerr << "sq-bench: " << name << ": " << vtkName << "\n";
    vtkSmartPointer<vtkAbstractVolumeMapper> mapper = sqapp::CreateVtkMapper(vtkName);
    vtkUnstructuredGridVolumeMapper::SafeDownCast(mapper)->SetInputData(tetrahedra);
    mapper->SetScalarMode(ours->GetScalarMode());
    mapper->SelectScalarArray(array.c_str());
    volume->SetMapper(mapper);
    Row row{ name, vtkName, "-", "-", 0.0 };
    row.seconds = medianFrameSeconds(window, o.frames);
    measure(readRgb(window), referenceRgb, row);
    rows.push_back(row);
  }
  return true;
}

// sq-bench effects: each optional effect off and on, same scene, same process.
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

bool writeRgbPng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb)
{
  // PaperFigure's rows run top to bottom; VTK images bottom to top.
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* pixels = static_cast<std::uint8_t*>(image->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(rgb.data() + (height - 1 - y) * row, row, pixels + y * row);
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->Write();
  return writer->GetErrorCode() == 0;
}

// sq-bench paper-table: Tables 1 and 2 and Figure 3 of the paper, per backend.
int paperTable(const Options& o)
{
  sqapp::PaperTableOptions options;
  options.width = o.width;
  options.height = o.height;
  options.frames = o.frames;
  options.minSteps = o.minSteps;
  options.figureMinStep = o.figureStep;
  std::vector<sqapp::PaperTableRow> rows;
  int status = 0;
  for (const std::string& path : o.meshes)
  {
    std::string error, array, association;
    vtkSmartPointer<vtkUnstructuredGrid> grid = sqapp::ReadUnstructuredGrid(path, error);
    auto pointField = std::make_shared<sq::ScalarField>();
    sq::Mesh mesh;
    if (!grid || !sqapp::ChooseScalars(grid, array, association, error) ||
      !vtkSegmentQueryConversion::ConvertForCore(grid, array, association == "cell", mesh, *pointField, error))
    {
      std::cerr << "sq-bench: " << path << ": " << error << "\n";
      status = 2;
      continue;
    }
    const std::string name = std::filesystem::path(path).stem().string();
    std::shared_ptr<const sq::ScalarField> cellField =
      pointField->centering == sq::ScalarCentering::Point ? sqapp::averageToCells(mesh, *pointField) : nullptr;
    std::shared_ptr<const sq::MeshGeometry> geometry;
    try
    {
      geometry = sq::MeshGeometry::build(std::move(mesh));
    }
    catch (const std::exception& e)
    {
      std::cerr << "sq-bench: " << path << ": " << e.what() << "\n";
      status = 2;
      continue;
    }
    for (const std::string& backendName : o.backends)
    {
      sq::BackendKind kind;
      sq::parseBackendKind(backendName, kind);
      try
      {
        std::unique_ptr<sq::Backend> backend = sq::createBackend(kind);
        const std::string device = sq::backendDeviceName(*backend);
        sqapp::PaperFigure figure;
        std::vector<sqapp::PaperTableRow> table =
          sqapp::runPaperTable(*backend, device, name, geometry, pointField, options, &figure, std::cerr);
        rows.insert(rows.end(), table.begin(), table.end());
        const std::string stem = o.out + "/figure3_" + name + "_" + backendName;
        if (!writeRgbPng(stem + "_render.png", figure.width, figure.height, figure.render) ||
          !writeRgbPng(stem + "_segment_queries.png", figure.width, figure.height, figure.segmentQueries) ||
          !writeRgbPng(stem + "_point_queries.png", figure.width, figure.height, figure.pointQueries))
        {
          std::cerr << "sq-bench: cannot write " << stem << "_*.png\n";
          status = 2;
        }
        if (cellField)
        {
          table = sqapp::runPaperTable(*backend, device, name, geometry, cellField, options, nullptr, std::cerr);
          rows.insert(rows.end(), table.begin(), table.end());
        }
      }
      catch (const std::exception& e)
      {
        std::cerr << "sq-bench: " << name << ", " << backendName << ": " << e.what() << "\n";
        status = 2;
      }
    }
  }
  // Table 1 (vertex-centred) first, then Table 2 (cell-centred).
  std::stable_sort(rows.begin(), rows.end(),
    [](const sqapp::PaperTableRow& a, const sqapp::PaperTableRow& b) { return a.centering > b.centering; });
  const std::string md = sqapp::paperTableMarkdown(rows);
  std::ofstream(o.out + "/paper_table.md") << md;
  std::cout << md;
  return status;
}

} // namespace

int main(int argc, char** argv)
{
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.out);
  if (o.command == "effects")
    return effects(o);
  if (o.command == "paper-table")
    return paperTable(o);
  std::vector<Row> all;
  int status = 0;
  for (const std::string& path : o.meshes)
  {
    std::vector<Row> rows;
    if (!accuracyOf(o, path, rows))
    {
      status = 2;
      continue;
    }
    plot(rows, rows.front().mesh + ": error against time", o.out + "/accuracy_" + rows.front().mesh + ".png");
    all.insert(all.end(), rows.begin(), rows.end());
  }
  std::ofstream csv(o.out + "/accuracy.csv");
  csv << "mesh,mapper,method,sampling,step_factor,seconds,rmse,max_abs,psnr_db,rmse_rgba_float,max_abs_rgba_float\n";
  std::ostringstream md;
  md << "| mesh | mapper | method | sampling | step / mean cell | seconds | RMSE | max abs | PSNR dB | Pareto | "
        "RMSE, float RGBA | max abs, float RGBA |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& path : o.meshes)
  {
    std::vector<Row> rows;
    const std::string name = std::filesystem::path(path).stem().string();
    for (const Row& r : all)
      if (r.mesh == name)
        rows.push_back(r);
    const std::vector<bool> front = paretoFront(rows);
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      const Row& r = rows[i];
      char line[512];
      const std::string step = r.mode == "exact" ? "none"
        : r.stepFactor > 0.0                   ? std::to_string(r.stepFactor).substr(0, 5)
                                               : "own";
      char floatColumns[64] = "- | -";
      if (r.rmseRgba >= 0.0)
        std::snprintf(floatColumns, sizeof floatColumns, "%.2e | %.2e", r.rmseRgba, r.maxAbsRgba);
      std::snprintf(line, sizeof line, "| %s | %s | %s | %s | %s | %.4f | %.5f | %.4f | %.2f | %s | %s |\n", r.mesh.c_str(),
        r.mapper.c_str(), r.method.c_str(), r.mode.c_str(), step.c_str(),
        r.seconds, r.rmse, r.maxAbs, r.psnr, front[i] ? "yes" : "", floatColumns);
      md << line;
      csv << r.mesh << "," << r.mapper << "," << r.method << "," << r.mode << "," << r.stepFactor << "," << r.seconds << ","
          << r.rmse << "," << r.maxAbs << "," << r.psnr << "," << r.rmseRgba << "," << r.maxAbsRgba << "\n";
    }
  }
  // Ours against each of VTK's mappers at equal or lower error (window RGB RMSE, the measure
  // all share): the fastest of our rows that is at least as accurate.
  md << "\n| mesh | VTK mapper | its seconds | its RMSE | fastest of ours at equal or lower RMSE | our seconds | our RMSE | speed-up |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const Row& v : all)
  {
    if (v.mapper == "ours")
      continue;
    const Row* best = nullptr;
    for (const Row& r : all)
      if (r.mapper == "ours" && r.mesh == v.mesh && r.rmse <= v.rmse && (!best || r.seconds < best->seconds))
        best = &r;
    char line[512];
    if (best)
    {
      std::string which = best->method + ", " + best->mode;
      if (best->mode != "exact")
        which += ", step " + std::to_string(best->stepFactor).substr(0, 5);
      std::snprintf(line, sizeof line, "| %s | %s | %.4f | %.5f | %s | %.4f | %.5f | %.2fx |\n", v.mesh.c_str(),
        v.mapper.c_str(), v.seconds, v.rmse, which.c_str(), best->seconds, best->rmse,
        best->seconds > 0.0 ? v.seconds / best->seconds : 0.0);
    }
    else
      std::snprintf(line, sizeof line, "| %s | %s | %.4f | %.5f | none | | | |\n", v.mesh.c_str(), v.mapper.c_str(),
        v.seconds, v.rmse);
    md << line;
  }
  std::ofstream(o.out + "/accuracy.md") << md.str();
  std::cout << md.str();
  return status;
}
