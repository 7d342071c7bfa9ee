// sq-bench paper-table: the paper's Tables 1 and 2 and Figure 3, per backend (PaperTable.h,
// shared with sq-core-bench --paper-table).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "BenchCommon.h"
#include "MeshGeometry.h"
#include "PaperTable.h"
#include "SceneSetup.h"
#include "vtkSegmentQueryConversion.h"

#include "vtkImageData.h"
#include "vtkPNGWriter.h"
#include "vtkUnstructuredGrid.h"

namespace sqbench
{
namespace
{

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

} // namespace

int paperTable(const Options& o)
{
  sqapp::PaperTableOptions options;
  options.width = o.width;
  options.height = o.height;
  options.frames = o.frames;
  options.minSteps = o.minSteps;
  options.figureMinStep = o.figureStep;
  options.warmUpSeconds = o.warmUpSeconds;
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

} // namespace sqbench
