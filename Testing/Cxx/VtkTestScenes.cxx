#include "VtkTestScenes.h"

#include "vtkSegmentQueryConversion.h"

#include "SceneSetup.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkFloatArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace sqtest
{

std::string dataDirectory()
{
  return SQ_TEST_DATA_DIR;
}

vtkSmartPointer<vtkUnstructuredGrid> toVtkGrid(
  const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> field;
  field->SetName("field");
  for (const glm::dvec3& local : mesh.points)
  {
    const glm::dvec3 p = local + mesh.origin;
    points->InsertNextPoint(p.x, p.y, p.z);
    field->InsertNextValue(static_cast<float>(f(p)));
  }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(field);
  vtkNew<vtkFloatArray> cellField;
  cellField->SetName("cellField");
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    static const int types[] = { VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID };
    const int n = sq::vertexCount(mesh.cellShapes[c]);
    vtkIdType ids[8];
    glm::dvec3 centroid(0.0);
    for (int k = 0; k < n; ++k)
    {
      ids[k] = mesh.cellVertices(c)[k];
      centroid += mesh.points[ids[k]] + mesh.origin;
    }
    grid->InsertNextCell(types[static_cast<int>(mesh.cellShapes[c])], n, ids);
    cellField->InsertNextValue(static_cast<float>(f(centroid / double(n))));
  }
  grid->GetCellData()->AddArray(cellField);
  return grid;
}

vtkSmartPointer<vtkUnstructuredGrid> readData(const std::string& name)
{
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> grid =
    sqapp::ReadUnstructuredGrid(dataDirectory() + "/" + name, error);
  EXPECT_TRUE(grid) << error;
  return grid;
}

bool readDataForCore(const std::string& name, sq::Mesh& mesh, sq::ScalarField& field)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = readData(name);
  if (!grid)
    return false;
  std::string array, association, error;
  if (!sqapp::ChooseScalars(grid, array, association, error))
  {
    sqapp::AddDistanceToCenterArray(grid);
    array = "DistanceToCenter";
    association = "point";
  }
  const bool converted =
    vtkSegmentQueryConversion::ConvertForCore(grid, array, association == "cell", mesh, field, error);
  EXPECT_TRUE(converted) << name << ": " << error;
  return converted;
}

void VolumeScene::setUp(vtkAbstractVolumeMapper* mapper, const double range[2],
  double unitDistance, int width, int height, double azimuth, double elevation)
{
  property = sqapp::DefaultProperty(range, 1.0, unitDistance);
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  renderer->SetBackground(0.0, 0.0, 0.0);
  window->SetSize(width, height);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);
  sqapp::FrameCamera(renderer, azimuth, elevation);
}

std::vector<unsigned char> VolumeScene::renderPixels()
{
  window->Render();
  const int* size = window->GetSize();
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, size[0] - 1, size[1] - 1, 0, pixels);
  return std::vector<unsigned char>(pixels->GetPointer(0),
    pixels->GetPointer(0) + static_cast<std::size_t>(size[0]) * size[1] * 3);
}

ImageDifference compareImages(
  const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, int threshold)
{
  ImageDifference d;
  if (a.size() != b.size() || a.empty())
  {
    d.maximum = 255;
    d.fractionOver = 1.0;
    return d;
  }
  std::size_t over = 0;
  double sum = 0.0;
  for (std::size_t pixel = 0; pixel < a.size() / 3; ++pixel)
  {
    int largest = 0;
    for (int k = 0; k < 3; ++k)
    {
      const int diff = std::abs(int(a[3 * pixel + k]) - int(b[3 * pixel + k]));
      largest = std::max(largest, diff);
      sum += diff;
    }
    d.maximum = std::max(d.maximum, largest);
    over += largest > threshold ? 1 : 0;
  }
  d.mean = sum / double(a.size());
  d.fractionOver = double(over) / double(a.size() / 3);
  return d;
}

} // namespace sqtest
