#include "SceneSetup.h"

#include "vtkSegmentQueryConversion.h"

#include "vtkAppendFilter.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataSetReader.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkExodusIIReader.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

namespace sqapp
{

namespace
{

std::string lowerExtension(const std::string& path)
{
  const std::size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

vtkDataArray* findArray(vtkUnstructuredGrid* grid, const std::string& name, const std::string& association)
{
  if (association != "cell")
  {
    if (vtkDataArray* a = grid->GetPointData()->GetArray(name.c_str()))
    {
      return a;
    }
  }
  if (association != "point")
  {
    if (vtkDataArray* a = grid->GetCellData()->GetArray(name.c_str()))
    {
      return a;
    }
  }
  return nullptr;
}

} // namespace

vtkSmartPointer<vtkUnstructuredGrid> ReadUnstructuredGrid(const std::string& path, std::string& error)
{
  if (!std::ifstream(path).good())
  {
    error = "cannot open '" + path + "'";
    return nullptr;
  }
  const std::string ext = lowerExtension(path);
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (ext == "vtu")
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    if (!reader->CanReadFile(path.c_str()))
    {
      error = "'" + path + "' is not a VTK XML unstructured grid file";
      return nullptr;
    }
    reader->SetFileName(path.c_str());
    reader->Update();
    if (reader->GetErrorCode() != 0)
    {
      error = "could not read '" + path + "' (the file is damaged or truncated)";
      return nullptr;
    }
    grid = reader->GetOutput();
  }
  else if (ext == "vtk")
  {
    vtkNew<vtkDataSetReader> reader;
    reader->SetFileName(path.c_str());
    reader->ReadAllScalarsOn();
    reader->ReadAllVectorsOn();
    reader->ReadAllFieldsOn();
    reader->Update();
    vtkDataSet* data = reader->GetOutput();
    if (!data || reader->GetErrorCode() != 0)
    {
      error = "could not read '" + path + "' as a legacy VTK dataset";
      return nullptr;
    }
    grid = vtkUnstructuredGrid::SafeDownCast(data);
    if (!grid)
    {
      vtkNew<vtkAppendFilter> convert;
      convert->AddInputData(data);
      convert->Update();
      grid = convert->GetOutput();
    }
  }
  else if (ext == "ex2" || ext == "exo" || ext == "e" || ext == "g")
  {
    vtkNew<vtkExodusIIReader> reader;
    if (!reader->CanReadFile(path.c_str()))
    {
      error = "'" + path + "' is not an ExodusII file";
      return nullptr;
    }
    reader->SetFileName(path.c_str());
    reader->UpdateInformation();
    reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
    reader->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
    reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK_ATTRIB, 1);
    reader->Update();
    vtkCompositeDataSet* blocks = vtkCompositeDataSet::SafeDownCast(reader->GetOutputDataObject(0));
    if (!blocks)
    {
      error = "could not read '" + path + "' as ExodusII";
      return nullptr;
    }
    // Blocks share nodes: merge coincident points so that faces between blocks match.
    vtkNew<vtkAppendFilter> merge;
    merge->MergePointsOn();
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(blocks->NewIterator());
    int pieces = 0;
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (vtkDataSet* block = vtkDataSet::SafeDownCast(it->GetCurrentDataObject()))
      {
        merge->AddInputData(block);
        ++pieces;
      }
    }
    if (pieces == 0)
    {
      error = "'" + path + "' has no element blocks";
      return nullptr;
    }
    merge->Update();
    grid = merge->GetOutput();
  }
  else
  {
    error = "'" + path + "': unknown file type '." + ext +
      "' (expected .vtu, .vtk, .ex2, .exo, .e or .g)";
    return nullptr;
  }
  if (!grid || grid->GetNumberOfCells() == 0 || grid->GetNumberOfPoints() == 0)
  {
    error = "'" + path + "' holds no cells";
    return nullptr;
  }
  return grid;
}

bool ChooseScalars(vtkUnstructuredGrid* grid, std::string& name, std::string& association,
  std::string& error)
{
  if (!association.empty() && association != "point" && association != "cell")
  {
    error = "unknown association '" + association + "' (expected point or cell)";
    return false;
  }
  if (!name.empty())
  {
    vtkPointData* pd = grid->GetPointData();
    vtkCellData* cd = grid->GetCellData();
    if (association != "cell" && pd->GetArray(name.c_str()))
    {
      association = "point";
      return true;
    }
    if (association != "point" && cd->GetArray(name.c_str()))
    {
      association = "cell";
      return true;
    }
    error = "the mesh has no " + (association.empty() ? std::string() : association + " ") +
      "array named '" + name + "'";
    return false;
  }
  auto firstNumeric = [](vtkFieldData* data, vtkDataArray* active) -> vtkDataArray* {
    if (active && active->GetName())
    {
      return active;
    }
    for (int i = 0; i < data->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = data->GetArray(i);
      if (a && a->GetName() && a->GetNumberOfComponents() <= 9)
      {
        return a;
      }
    }
    return nullptr;
  };
  if (association != "cell")
  {
    if (vtkDataArray* a = firstNumeric(grid->GetPointData(), grid->GetPointData()->GetScalars()))
    {
      name = a->GetName();
      association = "point";
      return true;
    }
  }
  if (association != "point")
  {
    if (vtkDataArray* a = firstNumeric(grid->GetCellData(), grid->GetCellData()->GetScalars()))
    {
      name = a->GetName();
      association = "cell";
      return true;
    }
  }
  error = "the mesh has no named " + (association.empty() ? std::string() : association + " ") +
    "data array to render";
  return false;
}

void AddDistanceToCenterArray(vtkUnstructuredGrid* grid)
{
  double b[6];
  grid->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  vtkNew<vtkFloatArray> distance;
  distance->SetName("DistanceToCenter");
  distance->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double p[3];
    grid->GetPoint(i, p);
    distance->SetValue(i, static_cast<float>(std::sqrt((p[0] - c[0]) * (p[0] - c[0]) +
      (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]))));
  }
  grid->GetPointData()->AddArray(distance);
}

void ScalarRange(vtkUnstructuredGrid* grid, const std::string& name,
  const std::string& association, double range[2])
{
  range[0] = 0.0;
  range[1] = 1.0;
  if (vtkDataArray* a = findArray(grid, name, association))
  {
    a->GetRange(range, a->GetNumberOfComponents() > 1 ? -1 : 0);
  }
}

vtkSmartPointer<vtkVolumeProperty> DefaultLook(vtkUnstructuredGrid* grid, const std::string& name,
  const std::string& association, double maxOpacity, double unitDistance)
{
  double range[2] = { 0.0, 1.0 }, mean = 0.5, bounds[6];
  grid->GetBounds(bounds);
  if (vtkDataArray* a = findArray(grid, name, association))
  {
    vtkSegmentQueryConversion::SummarizeScalars(a, 0, 0, range, mean);
  }
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkSegmentQueryConversion::ApplyDefaultTransferFunction(property, range, mean, bounds, maxOpacity);
  if (unitDistance > 0.0)
  {
    property->SetScalarOpacityUnitDistance(unitDistance);
  }
  return property;
}

vtkSmartPointer<vtkVolumeProperty> DefaultProperty(
  const double range[2], double maxOpacity, double unitDistance)
{
  const double lo = range[0];
  const double hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
  vtkNew<vtkColorTransferFunction> color;
  color->SetColorSpaceToDiverging();
  color->AddRGBPoint(lo, 0.231373, 0.298039, 0.752941);
  color->AddRGBPoint(0.5 * (lo + hi), 0.865003, 0.865003, 0.865003);
  color->AddRGBPoint(hi, 0.705882, 0.0156863, 0.14902);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(lo, 0.0);
  opacity->AddPoint(hi, maxOpacity);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(unitDistance);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();
  return property;
}

double DefaultUnitDistance(vtkUnstructuredGrid* grid)
{
  return grid->GetLength() / 8.0; // GetLength: the bounding-box diagonal
}

double BoundingBoxCellSize(vtkUnstructuredGrid* grid)
{
  double b[6];
  grid->GetBounds(b);
  const double dx = b[1] - b[0], dy = b[3] - b[2], dz = b[5] - b[4];
  double volume = dx * dy * dz;
  if (!(volume > 0.0))
  {
    volume = std::pow(std::max({ dx, dy, dz }), 3.0);
  }
  const double cells = std::max<vtkIdType>(1, grid->GetNumberOfCells());
  return std::cbrt(volume / cells);
}

vtkSmartPointer<vtkAbstractVolumeMapper> CreateVtkMapper(const std::string& name)
{
  if (name == "vtk-raycast")
  {
    return vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
  }
  if (name == "vtk-zsweep")
  {
    return vtkSmartPointer<vtkUnstructuredGridVolumeZSweepMapper>::New();
  }
  if (name == "vtk-projected")
  {
    return vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
  }
  return nullptr;
}

vtkSmartPointer<vtkUnstructuredGrid> Tetrahedralize(vtkUnstructuredGrid* grid)
{
  vtkNew<vtkDataSetTriangleFilter> tetrahedralize;
  tetrahedralize->SetInputData(grid);
  tetrahedralize->TetrahedraOnlyOn();
  tetrahedralize->Update();
  return tetrahedralize->GetOutput();
}

void FrameCamera(vtkRenderer* renderer, double azimuth, double elevation, double zoom)
{
  renderer->ResetCamera();
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->Azimuth(azimuth);
  camera->Elevation(elevation);
  camera->OrthogonalizeViewUp();
  camera->Zoom(zoom);
  renderer->ResetCameraClippingRange();
}

} // namespace sqapp
