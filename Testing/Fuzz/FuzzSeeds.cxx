// Writes the seed corpus of the mesh-ingest fuzz target into the folder given: small meshes of
// every shape, with point and cell data, a crack, an inverted and a zero-volume cell.
#include <cstdio>
#include <filesystem>
#include <string>

#include "CoreMeshFile.h"
#include "TestMeshes.h"

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: sq_fuzz_seeds FOLDER\n");
    return 1;
  }
  std::filesystem::create_directories(argv[1]);
  auto f = [](const glm::dvec3& p) { return p.x - 2.0 * p.y + p.z * p.z; };
  int written = 0, attempted = 0;
  auto write = [&](const std::string& name, const sq::Mesh& mesh, bool cellData) {
    ++attempted;
    sq::ScalarField field;
    if (cellData)
      field.setValues(sq::ScalarCentering::Cell, sqtest::cellField(mesh, f));
    else
      field.setValues(sq::ScalarCentering::Point, sqtest::pointField(mesh, f));
    std::string error;
    if (!sq::writeCoreMesh(std::string(argv[1]) + "/" + name + ".sqmesh", mesh, field, error))
    {
      std::fprintf(stderr, "sq_fuzz_seeds: %s\n", error.c_str());
      return;
    }
    ++written;
  };
  for (int s = 0; s < sq::CellShapeCount; ++s)
    write(std::string("single_") + sq::cellShapeName(static_cast<sq::CellShape>(s)),
      sqtest::singleCell(static_cast<sq::CellShape>(s)), s % 2 == 1);
  write("two_tetrahedra", sqtest::twoTetrahedra(), false);
  write("mixed", sqtest::mixedCells(1), true);
  write("cracked", sqtest::detachCells(sqtest::boxOfHexahedra(2, glm::dvec3(0), glm::dvec3(1)),
    [](std::size_t c) { return c % 2 == 0; }), false);
  write("inverted", sqtest::invertCells(sqtest::boxOfTetrahedra(1, glm::dvec3(0), glm::dvec3(1)),
    [](std::size_t c) { return c == 0; }), false);
  write("zero_volume", sqtest::withZeroVolumeCells(sqtest::boxOfHexahedra(1, glm::dvec3(0), glm::dvec3(1)), 1), false);
  std::printf("%d seeds written to %s\n", written, argv[1]);
  return written == attempted ? 0 : 1;
}
