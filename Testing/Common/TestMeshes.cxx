#include "TestMeshes.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace sqtest
{

namespace
{

// Builds meshes on a lattice of points, created on first use (so shared points are shared).
class LatticeBuilder
{
public:
  explicit LatticeBuilder(double spacing)
    : spacing_(spacing)
  {
  }

  /// Id of the lattice point (i, j, k) / 2: half-integer indices allow cube centres.
  std::int32_t point(int i2, int j2, int k2)
  {
    const auto key = std::make_tuple(i2, j2, k2);
    auto it = ids_.find(key);
    if (it != ids_.end())
    {
      return it->second;
    }
    const std::int32_t id = static_cast<std::int32_t>(world_.size());
    world_.emplace_back(0.5 * spacing_ * i2, 0.5 * spacing_ * j2, 0.5 * spacing_ * k2);
    ids_.emplace(key, id);
    return id;
  }

  /// Corner c (0..7, VTK hexahedron order) of the cube with lower corner (i, j, k).
  std::int32_t corner(int i, int j, int k, int c)
  {
    static const int offsets[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 },
      { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
    return point(2 * (i + offsets[c][0]), 2 * (j + offsets[c][1]), 2 * (k + offsets[c][2]));
  }

  void hexahedron(int i, int j, int k)
  {
    std::int32_t v[8];
    for (int c = 0; c < 8; ++c)
    {
      v[c] = corner(i, j, k, c);
    }
    cells_.push_back({ sq::CellShape::Hexahedron, { v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7] } });
  }

  // Two wedges split along the diagonal 0-2 of the cube's bottom face (and 4-6 on top).
  void wedges(int i, int j, int k)
  {
    std::int32_t v[8];
    for (int c = 0; c < 8; ++c)
    {
      v[c] = corner(i, j, k, c);
    }
    // VTK's wedge: (0, 1, 2) has its normal pointing away from (3, 4, 5).
    cells_.push_back({ sq::CellShape::Wedge, { v[0], v[2], v[1], v[4], v[6], v[5] } });
    cells_.push_back({ sq::CellShape::Wedge, { v[0], v[3], v[2], v[4], v[7], v[6] } });
  }

  // Six pyramids, one per face of the cube, apex at the cube's centre.
  void pyramids(int i, int j, int k)
  {
    std::int32_t v[8];
    for (int c = 0; c < 8; ++c)
    {
      v[c] = corner(i, j, k, c);
    }
    const std::int32_t apex = point(2 * i + 1, 2 * j + 1, 2 * k + 1);
    // Bases wound so that their normal points at the apex (VTK's convention).
    const int bases[6][4] = { { 0, 1, 2, 3 }, { 4, 7, 6, 5 }, { 0, 4, 5, 1 }, { 3, 2, 6, 7 },
      { 0, 3, 7, 4 }, { 1, 5, 6, 2 } };
    for (const auto& b : bases)
    {
      cells_.push_back({ sq::CellShape::Pyramid, { v[b[0]], v[b[1]], v[b[2]], v[b[3]], apex } });
    }
  }

  // Kuhn's six tetrahedra around the diagonal 0-6: one per path 0 -> 6 along the axes.
  void tetrahedra(int i, int j, int k)
  {
    std::int32_t v[8];
    for (int c = 0; c < 8; ++c)
    {
      v[c] = corner(i, j, k, c);
    }
    const int paths[6][4] = { { 0, 1, 2, 6 }, { 0, 1, 5, 6 }, { 0, 3, 2, 6 }, { 0, 3, 7, 6 },
      { 0, 4, 5, 6 }, { 0, 4, 7, 6 } };
    static const int offsets[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 },
      { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
    for (const auto& p : paths)
    {
      // Keep VTK's positive orientation: det(x1 - x0, x2 - x0, x3 - x0) > 0.
      auto at = [&](int c) { return glm::dvec3(offsets[c][0], offsets[c][1], offsets[c][2]); };
      const glm::dvec3 a = at(p[1]) - at(p[0]), b = at(p[2]) - at(p[0]), c = at(p[3]) - at(p[0]);
      const double det = a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) +
        a.z * (b.x * c.y - b.y * c.x);
      if (det > 0)
        cells_.push_back({ sq::CellShape::Tetrahedron, { v[p[0]], v[p[1]], v[p[2]], v[p[3]] } });
      else
        cells_.push_back({ sq::CellShape::Tetrahedron, { v[p[0]], v[p[2]], v[p[1]], v[p[3]] } });
    }
  }

  sq::Mesh finish(const glm::dvec3& lower = glm::dvec3(0.0))
  {
    sq::Mesh mesh;
    std::vector<glm::dvec3> world = world_;
    for (glm::dvec3& p : world)
    {
      p += lower;
    }
    mesh.setWorldPoints(world);
    for (const Cell& c : cells_)
    {
      mesh.addCell(c.shape, c.ids.data());
    }
    return mesh;
  }

  void scaleAxes(const glm::dvec3& scale)
  {
    for (glm::dvec3& p : world_)
    {
      p *= scale;
    }
  }

private:
  struct Cell
  {
    sq::CellShape shape;
    std::array<std::int32_t, 8> ids;
  };
  double spacing_;
  std::map<std::tuple<int, int, int>, std::int32_t> ids_;
  std::vector<glm::dvec3> world_;
  std::vector<Cell> cells_;
};

} // namespace

sq::Mesh singleCell(sq::CellShape shape, double size)
{
  std::vector<glm::dvec3> points;
  switch (shape)
  {
    case sq::CellShape::Tetrahedron:
      points = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
      break;
    case sq::CellShape::Hexahedron:
      points = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
        { 1, 1, 1 }, { 0, 1, 1 } };
      break;
    case sq::CellShape::Wedge:
      points = { { 0, 0, 0 }, { 0, 1, 0 }, { 1, 0, 0 }, { 0, 0, 1 }, { 0, 1, 1 }, { 1, 0, 1 } };
      break;
    case sq::CellShape::Pyramid:
      points = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 0.5, 1 } };
      break;
  }
  for (glm::dvec3& p : points)
  {
    p *= size;
  }
  sq::Mesh mesh;
  mesh.setWorldPoints(points);
  std::int32_t ids[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  mesh.addCell(shape, ids);
  return mesh;
}

sq::Mesh twoTetrahedra()
{
  sq::Mesh mesh;
  mesh.setWorldPoints({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 1 } });
  const std::int32_t a[4] = { 0, 1, 2, 3 };
  // b shares face (1, 2, 3) with a, on the other side; both positively oriented.
  const std::int32_t b[4] = { 1, 2, 3, 4 };
  mesh.addCell(sq::CellShape::Tetrahedron, a);
  mesh.addCell(sq::CellShape::Tetrahedron, b);
  return mesh;
}

sq::Mesh boxOfHexahedra(int n, const glm::dvec3& lower, const glm::dvec3& upper)
{
  LatticeBuilder lattice(1.0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        lattice.hexahedron(i, j, k);
  lattice.scaleAxes((upper - lower) / static_cast<double>(n));
  return lattice.finish(lower);
}

sq::Mesh boxOfTetrahedra(int n, const glm::dvec3& lower, const glm::dvec3& upper)
{
  LatticeBuilder lattice(1.0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        lattice.tetrahedra(i, j, k);
  lattice.scaleAxes((upper - lower) / static_cast<double>(n));
  return lattice.finish(lower);
}

sq::Mesh mixedCells(int n)
{
  LatticeBuilder lattice(1.0 / n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < 3 * n; ++i)
      {
        if (i < n)
          lattice.hexahedron(i, j, k);
        else if (i < 2 * n)
          lattice.wedges(i, j, k);
        else
          lattice.pyramids(i, j, k);
      }
  for (int k = n; k < 2 * n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = n; i < 2 * n; ++i)
        lattice.tetrahedra(i, j, k);
  return lattice.finish();
}

sq::Mesh uShape(int n)
{
  LatticeBuilder lattice(1.0 / n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < 3 * n; ++j)
      for (int i = 0; i < 3 * n; ++i)
      {
        const bool notch = i >= n && i < 2 * n && j >= n;
        if (!notch)
          lattice.hexahedron(i, j, k);
      }
  return lattice.finish();
}

sq::Mesh boxWithHole(int n)
{
  LatticeBuilder lattice(1.0 / n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const bool hole = 3 * i >= n && 3 * i < 2 * n && 3 * j >= n && 3 * j < 2 * n;
        if (!hole)
          lattice.hexahedron(i, j, k);
      }
  return lattice.finish();
}

sq::Mesh twoPieces(int n)
{
  LatticeBuilder lattice(1.0 / n);
  // The second box starts at x = 1.5: lattice index 1.5 n (n even keeps it on the lattice).
  const int gap = (3 * n) / 2;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        lattice.hexahedron(i, j, k);
        lattice.hexahedron(gap + i, j, k);
      }
  return lattice.finish();
}

namespace
{
double signedTetVolume(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d)
{
  return glm::dot(b - a, glm::cross(c - a, d - a)) / 6.0;
}

void addPositiveTet(sq::Mesh& mesh, std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d)
{
  const auto& p = mesh.points;
  const std::int32_t ids[4] = { a, b, c, d };
  const std::int32_t swapped[4] = { a, c, b, d };
  mesh.addCell(sq::CellShape::Tetrahedron,
    signedTetVolume(p[a], p[b], p[c], p[d]) > 0.0 ? ids : swapped);
}
} // namespace

sq::Mesh sliverDoublePyramid(double lift)
{
  sq::Mesh mesh;
  // 0, 1: one diagonal of the unit square at z = 0; 2, 3: the other one, lifted. 4, 5: apexes.
  mesh.setWorldPoints({ { 0, 0, 0 }, { 1, 1, 0 }, { 1, 0, lift }, { 0, 1, lift },
    { 0.5, 0.5, 1.0 }, { 0.5, 0.5, -1.0 } });
  addPositiveTet(mesh, 0, 1, 2, 3); // the sliver
  // Above the sliver's upper faces (the two holding the lifted edge 2-3), and below its lower
  // faces (the two holding edge 0-1).
  addPositiveTet(mesh, 2, 3, 0, 4);
  addPositiveTet(mesh, 2, 3, 1, 4);
  addPositiveTet(mesh, 0, 1, 2, 5);
  addPositiveTet(mesh, 0, 1, 3, 5);
  return mesh;
}

double smallestDihedralDegrees(const sq::Mesh& mesh, std::size_t cell)
{
  const std::int32_t* ids = mesh.cellVertices(cell);
  double smallest = 180.0;
  const int edges[6][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 3, 1, 2 }, { 1, 2, 0, 3 },
    { 1, 3, 0, 2 }, { 2, 3, 0, 1 } };
  for (const auto& e : edges)
  {
    const glm::dvec3 a = mesh.points[ids[e[0]]], b = mesh.points[ids[e[1]]];
    const glm::dvec3 axis = glm::normalize(b - a);
    glm::dvec3 u = mesh.points[ids[e[2]]] - a, v = mesh.points[ids[e[3]]] - a;
    u -= glm::dot(u, axis) * axis;
    v -= glm::dot(v, axis) * axis;
    // atan2 of |u x v| and u . v keeps the precision of tiny angles (acos does not).
    const double angle = std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
    smallest = std::min(smallest, angle * 180.0 / 3.14159265358979323846);
  }
  return smallest;
}

sq::Mesh withZeroVolumeCells(const sq::Mesh& mesh, int every)
{
  sq::Mesh out = mesh;
  for (std::size_t c = 0; c < mesh.cellCount(); c += every)
  {
    const std::int32_t* v = mesh.cellVertices(c);
    const std::int32_t repeated[4] = { v[0], v[1], v[2], v[0] };
    out.addCell(sq::CellShape::Tetrahedron, repeated);
    if (mesh.cellShapes[c] == sq::CellShape::Hexahedron)
    {
      const std::int32_t flat[4] = { v[0], v[1], v[2], v[3] };
      out.addCell(sq::CellShape::Tetrahedron, flat);
      const std::int32_t collapsed[8] = { v[0], v[1], v[2], v[3], v[0], v[1], v[2], v[3] };
      out.addCell(sq::CellShape::Hexahedron, collapsed);
    }
  }
  return out;
}

sq::Mesh invertCells(const sq::Mesh& mesh, const std::function<bool(std::size_t cell)>& invert)
{
  sq::Mesh out = mesh;
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    if (!invert(c))
      continue;
    const std::int32_t* v = mesh.cellVertices(c);
    std::int32_t* w = out.connectivity.data() + out.cellOffsets[c];
    switch (mesh.cellShapes[c])
    {
      case sq::CellShape::Tetrahedron: // swap two vertices
        w[1] = v[2];
        w[2] = v[1];
        break;
      case sq::CellShape::Hexahedron: // top face first, then the bottom one
      case sq::CellShape::Wedge:
      {
        const int half = sq::vertexCount(mesh.cellShapes[c]) / 2;
        for (int k = 0; k < half; ++k)
        {
          w[k] = v[k + half];
          w[k + half] = v[k];
        }
        break;
      }
      case sq::CellShape::Pyramid: // the base wound the other way
        w[1] = v[3];
        w[3] = v[1];
        break;
    }
  }
  return out;
}

sq::Mesh jitterPoints(const sq::Mesh& mesh, double spacing, double fraction, unsigned seed)
{
  sq::Mesh out = mesh;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  glm::dvec3 lower, upper;
  mesh.bounds(lower, upper);
  for (glm::dvec3& p : out.points)
  {
    if (glm::any(glm::equal(p, lower)) || glm::any(glm::equal(p, upper)))
      continue;
    glm::dvec3 d;
    do
    {
      d = glm::dvec3(unit(rng), unit(rng), unit(rng));
    } while (glm::dot(d, d) > 1.0);
    p += fraction * spacing * d;
  }
  return out;
}

sq::Mesh transformed(const sq::Mesh& mesh, double scale, const glm::dvec3& translation)
{
  std::vector<glm::dvec3> world(mesh.points.size());
  for (std::size_t i = 0; i < world.size(); ++i)
    world[i] = scale * (mesh.points[i] + mesh.origin) + translation;
  sq::Mesh out = mesh;
  out.setWorldPoints(world);
  return out;
}

std::vector<float> pointField(const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f)
{
  std::vector<float> values(mesh.pointCount());
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    values[i] = static_cast<float>(f(mesh.points[i] + mesh.origin));
  }
  return values;
}

std::vector<float> cellField(const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f)
{
  std::vector<float> values(mesh.cellCount());
  for (std::size_t c = 0; c < values.size(); ++c)
  {
    glm::dvec3 centroid(0.0);
    const int n = sq::vertexCount(mesh.cellShapes[c]);
    for (int k = 0; k < n; ++k)
    {
      centroid += mesh.points[mesh.cellVertices(c)[k]];
    }
    values[c] = static_cast<float>(f(centroid / static_cast<double>(n) + mesh.origin));
  }
  return values;
}

sq::Mesh detachCells(const sq::Mesh& mesh, const std::function<bool(std::size_t cell)>& detach)
{
  sq::Mesh out = mesh;
  std::vector<std::int32_t> copyOf(mesh.points.size(), -1);
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    if (!detach(c))
    {
      continue;
    }
    for (std::int64_t k = mesh.cellOffsets[c]; k < mesh.cellOffsets[c + 1]; ++k)
    {
      std::int32_t& id = out.connectivity[k];
      if (copyOf[id] < 0)
      {
        copyOf[id] = static_cast<std::int32_t>(out.points.size());
        out.points.push_back(mesh.points[id]);
      }
      id = copyOf[id];
    }
  }
  return out;
}

double chord(const sq::Ray& ray, const glm::dvec3& lower, const glm::dvec3& upper)
{
  double t0 = -1e300, t1 = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    if (std::abs(ray.direction[a]) < 1e-300)
    {
      if (ray.origin[a] < lower[a] || ray.origin[a] > upper[a])
        return 0.0;
      continue;
    }
    const double u = (lower[a] - ray.origin[a]) / ray.direction[a];
    const double v = (upper[a] - ray.origin[a]) / ray.direction[a];
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  return std::max(0.0, t1 - std::max(t0, 0.0));
}

double largestDifference(const sq::RenderResult& a, const sq::RenderResult& b)
{
  double largest = 0.0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    for (int k = 0; k < 4; ++k)
      largest = std::max(largest, double(std::abs(a.rgba[i][k] - b.rgba[i][k])));
  return largest;
}

std::vector<sq::BackendKind> backendsHere()
{
  std::vector<sq::BackendKind> kinds = { sq::BackendKind::Embree };
  if (sq::vulkanBuiltIn())
  {
    kinds.push_back(sq::BackendKind::Vulkan);
  }
  return kinds;
}

#ifdef SQ_HAVE_VULKAN
std::unique_ptr<sq::VulkanBackend> vulkanBackend(sq::VulkanOptions options)
{
  try
  {
    return std::make_unique<sq::VulkanBackend>(options);
  }
  catch (const std::runtime_error& e)
  {
    if (!options.validation || std::string(e.what()).find("validation layer") == std::string::npos)
      throw;
    std::cout << "without validation: " << e.what() << "\n";
    options.validation = false;
    return std::make_unique<sq::VulkanBackend>(options);
  }
}
#endif

} // namespace sqtest
