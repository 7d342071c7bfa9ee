#include "MeshGenerator.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace sqapp
{

namespace
{

constexpr double Pi = 3.14159265358979323846;

// Corner c of a lattice cube in VTK hexahedron order, as offsets.
constexpr int CubeCorner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
  { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };

// Kuhn's six tetrahedra around the cube's diagonal 0-6, each wound to positive volume (the
// grading below keeps orientation): conforming between neighbouring cubes.
constexpr int KuhnTetrahedra[6][4] = { { 0, 1, 2, 6 }, { 0, 5, 1, 6 }, { 0, 2, 3, 6 }, { 0, 3, 7, 6 },
  { 0, 4, 5, 6 }, { 0, 7, 4, 6 } };

// Two wedges split along the diagonal 0-2 of the bottom face (4-6 on top), VTK's ordering
// ((0, 1, 2) with its normal away from (3, 4, 5)).
constexpr int CubeWedges[2][6] = { { 0, 2, 1, 4, 6, 5 }, { 0, 3, 2, 4, 7, 6 } };

// The radial grading: r -> g(r) with g' = 1 - 0.9 exp(-((r - R) / w)^2), so cells are ten
// times thinner (radially) across radius R than far from it; g(0) = 0 keeps the centre regular.
double graded(double r, double shock, double width)
{
  const double c = 0.9 * width * std::sqrt(Pi) / 2.0;
  return r - c * (std::erf((r - shock) / width) + std::erf(shock / width));
}

} // namespace

const char* generatedCellsName(GeneratedCells kind)
{
  return kind == GeneratedCells::Tetrahedra ? "tet" : "mixed";
}

bool parseGeneratedCells(const std::string& text, GeneratedCells& kind)
{
  if (text == "tet")
    kind = GeneratedCells::Tetrahedra;
  else if (text == "mixed")
    kind = GeneratedCells::Mixed;
  else
    return false;
  return true;
}

double shockAndJet(const glm::dvec3& p, double shockRadius)
{
  const double r = glm::length(p);
  const double jetWidth = shockRadius / 3.0;
  return 1.0 + std::tanh((shockRadius - r) / (shockRadius / 20.0)) +
    std::exp(-(p.y * p.y + p.z * p.z) / (jetWidth * jetWidth)) * (1.0 + p.x);
}

GeneratedMesh generateMesh(const GeneratedMeshRequest& request)
{
  if (request.cells < 6)
    throw std::invalid_argument("a generated mesh needs at least 6 cells");
  if (!(request.shockRadius > 0.0 && request.shockRadius < 0.5))
    throw std::invalid_argument("the shock radius must lie in (0, 0.5)");
  const double shock = request.shockRadius;
  const double width = shock / 4.0;
  // Which cells a cube becomes, from its centre's distance to the centre (lattice space).
  auto cellsOfCube = [&](const glm::dvec3& centre) {
    if (request.kind == GeneratedCells::Tetrahedra)
      return 6;
    const double r = glm::length(centre);
    return r > shock + 2.0 * width ? 1 : (r > shock - 2.0 * width ? 2 : 6);
  };
  auto countCells = [&](int n) {
    std::uint64_t count = 0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          count += cellsOfCube(glm::dvec3(i + 0.5, j + 0.5, k + 0.5) / double(n) - 0.5);
    return count;
  };
  // Cubes per axis: a first guess, corrected once by counting.
  int n = std::max(1, static_cast<int>(std::lround(std::cbrt(request.cells / (request.kind == GeneratedCells::Tetrahedra ? 6.0 : 2.0)))));
  if (request.kind == GeneratedCells::Mixed)
    n = std::max(1, static_cast<int>(std::lround(n * std::cbrt(double(request.cells) / double(countCells(n))))));
  const std::uint64_t points = std::uint64_t(n + 1) * (n + 1) * (n + 1);
  if (points >= (std::uint64_t(1) << 31))
    throw std::invalid_argument("a mesh of " + std::to_string(request.cells) +
      " cells needs more points than 32-bit ids hold");

  GeneratedMesh out;
  out.latticeCubes = n;
  std::vector<glm::dvec3> world(points);
  const double physicalShock = graded(shock, shock, width);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        const glm::dvec3 q = glm::dvec3(i, j, k) / double(n) - 0.5;
        const double r = glm::length(q);
        const glm::dvec3 p = r > 0.0 ? q * (graded(r, shock, width) / r) : q;
        world[(std::size_t(k) * (n + 1) + j) * (n + 1) + i] = p + 0.5;
      }
  out.mesh.setWorldPoints(world);
  std::vector<float> values(points);
  for (std::size_t i = 0; i < points; ++i)
    values[i] = static_cast<float>(shockAndJet(world[i] - 0.5, physicalShock));
  out.field.setValues(sq::ScalarCentering::Point, std::move(values));

  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        std::int32_t v[8];
        for (int c = 0; c < 8; ++c)
          v[c] = static_cast<std::int32_t>(
            (std::size_t(k + CubeCorner[c][2]) * (n + 1) + (j + CubeCorner[c][1])) * (n + 1) + (i + CubeCorner[c][0]));
        const int kind = cellsOfCube(glm::dvec3(i + 0.5, j + 0.5, k + 0.5) / double(n) - 0.5);
        if (kind == 1)
        {
          out.mesh.addCell(sq::CellShape::Hexahedron, v);
        }
        else if (kind == 2)
        {
          for (const auto& w : CubeWedges)
          {
            const std::int32_t ids[6] = { v[w[0]], v[w[1]], v[w[2]], v[w[3]], v[w[4]], v[w[5]] };
            out.mesh.addCell(sq::CellShape::Wedge, ids);
          }
        }
        else
        {
          for (const auto& t : KuhnTetrahedra)
          {
            const std::int32_t ids[4] = { v[t[0]], v[t[1]], v[t[2]], v[t[3]] };
            out.mesh.addCell(sq::CellShape::Tetrahedron, ids);
          }
        }
      }
  return out;
}

} // namespace sqapp
