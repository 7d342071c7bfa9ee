// sq-bench accuracy: every traversal method and step of ours and VTK's three unstructured-grid
// volume mappers on one scene per mesh, each timed and measured against the exact reference
// (ReferenceRenderer.h); CSV, markdown, and a log-log plot of error against time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/ext/matrix_transform.hpp>

#include "BenchCommon.h"
#include "MeshGeometry.h"
#include "ReferenceRenderer.h"
#include "SceneSetup.h"
#include "vtkSegmentQueryConversion.h"
#include "vtkSegmentQueryVolumeMapper.h"

#include "vtkAxis.h"
#include "vtkCamera.h"
#include "vtkChartLegend.h"
#include "vtkChartXY.h"
#include "vtkContextScene.h"
#include "vtkContextView.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkPNGWriter.h"
#include "vtkPen.h"
#include "vtkPlot.h"
#include "vtkPlotPoints.h"
#include "vtkPointData.h"
#include "vtkTable.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeMapper.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

namespace sqbench
{
namespace
{

struct Row
{
  std::string mesh, mapper, method;
  std::string mode = "-"; // ours: fixed, adaptive or exact
  double stepFactor = 0.0; // 0: the mapper's own sampling
  std::string backend = "-"; // ours: embree or vulkan
  std::string jitter = "-"; // ours, sampled: on or off
  double seconds = 0.0;
  double rmse = 0.0, maxAbs = 0.0, psnr = 0.0;
  // The RMSE after a 7 x 7 box filter (sq::lowPassRmse): the error seen as bands and rings,
  // which jittering turns into grain.
  double lowPass = 0.0;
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

void measure(const std::vector<float>& rgb, const std::vector<double>& reference, const Options& o, Row& row)
{
  std::vector<double> error(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i)
    error[i] = double(rgb[i]) - reference[i];
  row.rmse = sq::lowPassRmse(error, o.width, o.height, 3, 0);
  row.lowPass = sq::lowPassRmse(error, o.width, o.height, 3, 3);
  row.maxAbs = 0.0;
  for (const double e : error)
    row.maxAbs = std::max(row.maxAbs, std::abs(e));
  row.psnr = row.rmse > 0.0 ? 20.0 * std::log10(1.0 / row.rmse) : 99.0;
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
  view->GetRenderWindow()->SetSize(1100, 600);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title);
  chart->SetShowLegend(true);
  // The legend beside the plot, not over it: the slow, coarse mappers sit in the top right.
  chart->GetLegend()->SetInline(false);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("render seconds per frame");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("RMSE against the reference (RGB)");
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  const std::vector<bool> front = paretoFront(rows);
  // One series per configuration of ours (backend, method and sampling, or exact integration;
  // without jittering named so) and per VTK mapper, each named in the legend; the Pareto front
  // last, as a line.
  std::vector<std::string> names;
  auto seriesOf = [](const Row& r) {
    if (r.mapper != "ours")
      return r.mapper;
    const std::string ours = "ours (" + r.backend + "), " + r.method + ", ";
    return r.mode == "exact" ? ours + "exact integration"
                             : ours + r.mode + (r.jitter == "off" ? ", no jitter" : "");
  };
  for (const Row& r : rows)
    if (std::find(names.begin(), names.end(), seriesOf(r)) == names.end())
      names.push_back(seriesOf(r));
  names.push_back("Pareto front");
  const unsigned char palette[][3] = { { 200, 40, 40 }, { 40, 90, 200 }, { 240, 140, 30 },
    { 130, 60, 200 }, { 0, 170, 170 }, { 40, 150, 40 }, { 150, 100, 40 }, { 220, 80, 160 },
    { 90, 90, 90 }, { 120, 180, 40 }, { 40, 40, 120 }, { 200, 170, 0 }, { 120, 20, 60 },
    { 100, 200, 230 } };
  constexpr int PaletteSize = sizeof(palette) / sizeof(palette[0]);
  const int seriesCount = static_cast<int>(names.size());
  for (int s = 0; s < seriesCount; ++s)
  {
    const bool isFront = s == seriesCount - 1;
    vtkNew<vtkTable> table;
    vtkNew<vtkFloatArray> x, y;
    x->SetName("seconds");
    y->SetName(names[s].c_str());
    table->AddColumn(x);
    table->AddColumn(y);
    std::vector<std::pair<double, double>> points;
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      const bool in = isFront ? static_cast<bool>(front[i]) : seriesOf(rows[i]) == names[s];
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
    vtkPlot* p = chart->AddPlot(isFront ? vtkChart::LINE : vtkChart::POINTS);
    p->SetInputData(table, 0, 1);
    // Markers tell the families apart where the palette repeats: VTK's mappers squares, ours
    // circles (Embree) or diamonds (Vulkan), ours without jittering crosses.
    if (auto* marks = vtkPlotPoints::SafeDownCast(p))
    {
      const std::string& n = names[s];
      marks->SetMarkerStyle(n.rfind("ours", 0) != 0      ? vtkPlotPoints::SQUARE
          : n.find("no jitter") != std::string::npos     ? vtkPlotPoints::CROSS
          : n.find("(vulkan)") != std::string::npos      ? vtkPlotPoints::DIAMOND
                                                         : vtkPlotPoints::CIRCLE);
      marks->SetMarkerSize(9.0f);
    }
    const unsigned char black[3] = { 0, 0, 0 };
    const unsigned char* color = isFront ? black : palette[s % PaletteSize];
    p->SetColor(color[0], color[1], color[2], 255);
    p->SetWidth(isFront ? 1.5f : 2.0f);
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
  vtkSmartPointer<vtkVolumeProperty> property = sqapp::DefaultLook(grid, array, association, 1.0, 0.0);

  vtkNew<vtkSegmentQueryVolumeMapper> ours;
  ours->SetInputData(grid);
  ours->SetBackend(mapperBackend(o.backends.front()));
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

  auto measureOurs = [&](const std::string& backend, const char* method, const char* mode, double factor, bool jitter) {
    std::cerr << "sq-bench: " << name << ": ours (" << backend << "), " << method << ", " << mode << ", step "
              << factor << (jitter ? "" : ", no jitter") << "\n";
    ours->SetTraversalMethod(mapperMethod(method));
    ours->SetSampling(std::string(mode) == "adaptive" ? vtkSegmentQueryVolumeMapper::ADAPTIVE_SAMPLING
                                                      : vtkSegmentQueryVolumeMapper::FIXED_SAMPLING);
    const bool exact = std::string(mode) == "exact";
    ours->SetIntegration(exact ? vtkSegmentQueryVolumeMapper::EXACT_INTEGRATION
                               : vtkSegmentQueryVolumeMapper::SAMPLED_INTEGRATION);
    ours->SetUseJittering(jitter);
    ours->SetAutomaticSampleDistanceFactor(factor);
    ours->GenerateFloatImageOn(); // for measureRgba; the window's image is the same to 8 bits
    Row row{ name, "ours", method, mode, factor, backend, exact ? "-" : jitter ? "on" : "off" };
    row.seconds = medianFrameSeconds(window, o.frames, o.warmUpSeconds);
    measure(readRgb(window), referenceRgb, o, row);
    measureRgba(ours->GetLastImage(), reference, row);
    rows.push_back(row);
  };
  // Every method jittered (the default); the hybrid method also without, which says what
  // jittering does to the error at each step (the methods take the same samples).
  for (const std::string& backend : o.backends)
  {
    ours->SetBackend(mapperBackend(backend));
    for (const char* mode : { "fixed", "adaptive" })
      for (const double factor : o.stepFactors)
      {
        for (const char* method : { "segment", "point", "hybrid" })
          measureOurs(backend, method, mode, factor, true);
        measureOurs(backend, "hybrid", mode, factor, false);
      }
    measureOurs(backend, "segment", "exact", 1.0, true);
    measureOurs(backend, "hybrid", "exact", 1.0, true);
  }
  ours->SetIntegrationToSampled();
  ours->SetSamplingToFixed();
  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = sqapp::Tetrahedralize(grid);
  for (const std::string& mapperName : o.vtkMappers)
  {
    const char* vtkName = mapperName.c_str();
    std::cerr << "sq-bench: " << name << ": " << vtkName << "\n";
    vtkSmartPointer<vtkAbstractVolumeMapper> mapper = sqapp::CreateVtkMapper(vtkName);
    vtkUnstructuredGridVolumeMapper::SafeDownCast(mapper)->SetInputData(tetrahedra);
    mapper->SetScalarMode(ours->GetScalarMode());
    mapper->SelectScalarArray(array.c_str());
    volume->SetMapper(mapper);
    Row row{ name, vtkName, "-", "-", 0.0 };
    row.seconds = medianFrameSeconds(window, o.frames, o.warmUpSeconds);
    measure(readRgb(window), referenceRgb, o, row);
    rows.push_back(row);
  }
  return true;
}

// Every row, per mesh: DIR/accuracy.csv, and the markdown table with the Pareto front marked.
std::string writeRows(const Options& o, const std::vector<Row>& all)
{
  std::ofstream csv(o.out + "/accuracy.csv");
  csv << "mesh,mapper,backend,method,sampling,jitter,step_factor,seconds,rmse,low_pass_rmse,max_abs,psnr_db,"
         "rmse_rgba_float,max_abs_rgba_float\n";
  std::ostringstream md;
  md << "| mesh | mapper | method | sampling | jitter | step / mean cell | seconds | RMSE | low-passed RMSE | max abs | "
        "PSNR dB | Pareto | RMSE, float RGBA | max abs, float RGBA |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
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
      const std::string mapper = r.mapper == "ours" ? "ours (" + r.backend + ")" : r.mapper;
      std::snprintf(line, sizeof line, "| %s | %s | %s | %s | %s | %s | %.4f | %.5f | %.5f | %.4f | %.2f | %s | %s |\n",
        r.mesh.c_str(), mapper.c_str(), r.method.c_str(), r.mode.c_str(), r.jitter.c_str(), step.c_str(), r.seconds,
        r.rmse, r.lowPass, r.maxAbs, r.psnr, front[i] ? "yes" : "", floatColumns);
      md << line;
      csv << r.mesh << "," << r.mapper << "," << r.backend << "," << r.method << "," << r.mode << "," << r.jitter << ","
          << r.stepFactor << "," << r.seconds << "," << r.rmse << "," << r.lowPass << "," << r.maxAbs << "," << r.psnr
          << "," << r.rmseRgba << "," << r.maxAbsRgba << "\n";
    }
  }
  return md.str();
}

// Ours against each of VTK's mappers at equal or lower error (window RGB RMSE, the measure all
// share): the fastest of our rows that is at least as accurate.
std::string equalErrorTable(const std::vector<Row>& all)
{
  std::ostringstream md;
  md << "| mesh | VTK mapper | its seconds | its RMSE | fastest of ours at equal or lower RMSE | our seconds | our RMSE | speed-up |\n"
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
      std::string which = best->backend + ", " + best->method + ", " + best->mode;
      if (best->mode != "exact")
        which += ", step " + std::to_string(best->stepFactor).substr(0, 5) + (best->jitter == "off" ? ", no jitter" : "");
      std::snprintf(line, sizeof line, "| %s | %s | %.4f | %.5f | %s | %.4f | %.5f | %.2fx |\n", v.mesh.c_str(),
        v.mapper.c_str(), v.seconds, v.rmse, which.c_str(), best->seconds, best->rmse,
        best->seconds > 0.0 ? v.seconds / best->seconds : 0.0);
    }
    else
      std::snprintf(line, sizeof line, "| %s | %s | %.4f | %.5f | none | | | |\n", v.mesh.c_str(), v.mapper.c_str(),
        v.seconds, v.rmse);
    md << line;
  }
  return md.str();
}

} // namespace

int accuracy(const Options& o)
{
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
  const std::string md = writeRows(o, all) + "\n" + equalErrorTable(all);
  std::ofstream(o.out + "/accuracy.md") << md;
  std::cout << md;
  return status;
}

} // namespace sqbench
