// sq-generate-mesh: writes a large benchmark mesh (MeshGenerator.h) as .vtu (VTK XML, for
// sq-render, ParaView and VTK's mappers) or .sqmesh (the core's file, for sq-core-bench), and
// prints what it made as JSON on stdout.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "CoreMeshFile.h"
#include "MeshGenerator.h"

#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLUnstructuredGridWriter.h"

namespace
{

const char* Usage = R"(usage: sq-generate-mesh OUTPUT.vtu|OUTPUT.sqmesh [--cells N] [--kind tet|mixed] [--shock-radius R]

A box graded towards a spherical shock front (cells ten times thinner across it), as
tetrahedra (--kind tet, default) or hexahedra outside the shock, wedges across it and
tetrahedra inside (--kind mixed), with the point array "ShockJet" (a jump across the shock plus
a jet along x). --cells: about this many cells (default 1000000). Exit 0 written, 1 bad
arguments, 2 the file could not be written.
)";

bool writeVtu(const std::string& path, const sqapp::GeneratedMesh& generated, std::string& error)
{
  const sq::Mesh& mesh = generated.mesh;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.pointCount()));
  for (std::size_t i = 0; i < mesh.pointCount(); ++i)
  {
    const glm::dvec3 p = mesh.points[i] + mesh.origin;
    points->SetPoint(static_cast<vtkIdType>(i), p.x, p.y, p.z);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->Allocate(static_cast<vtkIdType>(mesh.cellCount()));
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    static const int vtkTypes[sq::CellShapeCount] = { VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID };
    const sq::CellShape shape = mesh.cellShapes[c];
    vtkIdType ids[8];
    for (int k = 0; k < sq::vertexCount(shape); ++k)
      ids[k] = mesh.cellVertices(c)[k];
    grid->InsertNextCell(vtkTypes[static_cast<int>(shape)], sq::vertexCount(shape), ids);
  }
  vtkNew<vtkFloatArray> field;
  field->SetName("ShockJet");
  field->SetNumberOfTuples(static_cast<vtkIdType>(generated.field.values.size()));
  std::copy(generated.field.values.begin(), generated.field.values.end(), field->GetPointer(0));
  grid->GetPointData()->SetScalars(field);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToNone(); // large files read faster uncompressed
  if (writer->Write() != 1)
  {
    error = "could not write '" + path + "'";
    return false;
  }
  return true;
}

} // namespace

int main(int argc, char** argv)
{
  if (argc < 2 || std::string(argv[1]) == "--help")
  {
    std::cerr << Usage;
    return argc < 2 ? 1 : 0;
  }
  const std::string output = argv[1];
  sqapp::GeneratedMeshRequest request;
  for (int i = 2; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (i + 1 >= argc)
    {
      std::cerr << "sq-generate-mesh: " << arg << " needs a value\n" << Usage;
      return 1;
    }
    const std::string value = argv[++i];
    try
    {
      if (arg == "--cells")
        request.cells = std::stoull(value);
      else if (arg == "--shock-radius")
        request.shockRadius = std::stod(value);
      else if (arg == "--kind")
      {
        if (!sqapp::parseGeneratedCells(value, request.kind))
          throw std::invalid_argument("--kind is tet or mixed");
      }
      else
        throw std::invalid_argument("unknown option " + arg);
    }
    catch (const std::exception& e)
    {
      std::cerr << "sq-generate-mesh: " << arg << " " << value << ": " << e.what() << "\n" << Usage;
      return 1;
    }
  }
  const bool vtu = output.size() > 4 && output.compare(output.size() - 4, 4, ".vtu") == 0;
  const bool core = output.size() > 7 && output.compare(output.size() - 7, 7, ".sqmesh") == 0;
  if (!vtu && !core)
  {
    std::cerr << "sq-generate-mesh: the output must end in .vtu or .sqmesh\n";
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  sqapp::GeneratedMesh generated;
  try
  {
    generated = sqapp::generateMesh(request);
  }
  catch (const std::exception& e)
  {
    std::cerr << "sq-generate-mesh: " << e.what() << "\n";
    return 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string error;
  if (!(vtu ? writeVtu(output, generated, error) : sq::writeCoreMesh(output, generated.mesh, generated.field, error)))
  {
    std::cerr << "sq-generate-mesh: " << error << "\n";
    return 2;
  }
  std::size_t shapes[sq::CellShapeCount] = {};
  for (sq::CellShape s : generated.mesh.cellShapes)
    ++shapes[static_cast<int>(s)];
  std::printf("{\"output\": \"%s\", \"kind\": \"%s\", \"cells\": %zu, \"points\": %zu, \"tetrahedra\": %zu, "
              "\"hexahedra\": %zu, \"wedges\": %zu, \"lattice_cubes\": %d, \"generate_seconds\": %.3f}\n",
    output.c_str(), sqapp::generatedCellsName(request.kind), generated.mesh.cellCount(),
    generated.mesh.pointCount(), shapes[0], shapes[1], shapes[2], generated.latticeCubes, seconds);
  return 0;
}
