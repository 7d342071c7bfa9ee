#include "Mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace sq
{

const char* cellShapeName(CellShape shape)
{
  switch (shape)
  {
    case CellShape::Tetrahedron: return "tetrahedron";
    case CellShape::Hexahedron: return "hexahedron";
    case CellShape::Wedge: return "wedge";
    case CellShape::Pyramid: return "pyramid";
  }
  return "unknown";
}

void Mesh::addCell(CellShape shape, const std::int32_t* ids)
{
  cellShapes.push_back(shape);
  connectivity.insert(connectivity.end(), ids, ids + vertexCount(shape));
  cellOffsets.push_back(static_cast<std::int64_t>(connectivity.size()));
}

void Mesh::bounds(glm::dvec3& lower, glm::dvec3& upper) const
{
  lower = glm::dvec3(std::numeric_limits<double>::max());
  upper = glm::dvec3(-std::numeric_limits<double>::max());
  for (const glm::dvec3& p : points)
  {
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
  }
  if (points.empty())
  {
    lower = upper = glm::dvec3(0.0);
  }
}

double Mesh::diagonal() const
{
  glm::dvec3 lower, upper;
  bounds(lower, upper);
  return glm::length(upper - lower);
}

std::string Mesh::validate() const
{
  std::ostringstream why;
  if (cellOffsets.size() != cellShapes.size() + 1 || cellOffsets.front() != 0 ||
    cellOffsets.back() != static_cast<std::int64_t>(connectivity.size()))
  {
    why << "cell offsets do not match the connectivity (" << cellOffsets.size() << " offsets for "
        << cellShapes.size() << " cells and " << connectivity.size() << " ids)";
    return why.str();
  }
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const glm::dvec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    {
      why << "point " << i << " has a non-finite coordinate";
      return why.str();
    }
  }
  for (std::size_t c = 0; c < cellShapes.size(); ++c)
  {
    if (cellOffsets[c] < 0 || cellOffsets[c + 1] < cellOffsets[c] ||
      cellOffsets[c + 1] > static_cast<std::int64_t>(connectivity.size()))
    {
      why << "cell " << c << " has offsets " << cellOffsets[c] << ".." << cellOffsets[c + 1]
          << " outside its connectivity of " << connectivity.size() << " ids";
      return why.str();
    }
    const std::int64_t count = cellOffsets[c + 1] - cellOffsets[c];
    if (count != vertexCount(cellShapes[c]))
    {
      why << "cell " << c << " (" << cellShapeName(cellShapes[c]) << ") has " << count
          << " point ids, expected " << vertexCount(cellShapes[c]);
      return why.str();
    }
    const std::int32_t* ids = cellVertices(c);
    for (std::int64_t k = 0; k < count; ++k)
    {
      if (ids[k] < 0 || static_cast<std::size_t>(ids[k]) >= points.size())
      {
        why << "cell " << c << " refers to point id " << ids[k] << ", but the mesh has "
            << points.size() << " points";
        return why.str();
      }
    }
  }
  return {};
}

void Mesh::setWorldPoints(const std::vector<glm::dvec3>& worldPoints)
{
  glm::dvec3 lower(std::numeric_limits<double>::max());
  glm::dvec3 upper(-std::numeric_limits<double>::max());
  for (const glm::dvec3& p : worldPoints)
  {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
    {
      lower = glm::min(lower, p);
      upper = glm::max(upper, p);
    }
  }
  origin = (lower.x <= upper.x) ? 0.5 * (lower + upper) : glm::dvec3(0.0);
  points.resize(worldPoints.size());
  for (std::size_t i = 0; i < worldPoints.size(); ++i)
  {
    points[i] = worldPoints[i] - origin;
  }
}

void ScalarField::setValues(ScalarCentering c, std::vector<float> v)
{
  centering = c;
  values = std::move(v);
  components.clear();
  componentCount = 1;
  double lo = std::numeric_limits<double>::max();
  double hi = -std::numeric_limits<double>::max();
  nonFiniteCount = 0;
  for (float x : values)
  {
    if (std::isfinite(x))
    {
      lo = std::min(lo, static_cast<double>(x));
      hi = std::max(hi, static_cast<double>(x));
    }
    else
    {
      ++nonFiniteCount;
    }
  }
  if (lo > hi)
  {
    lo = 0.0;
    hi = 1.0;
  }
  rangeMin = lo;
  rangeMax = hi;
}

void ScalarField::setComponents(ScalarCentering c, std::vector<glm::vec4> tuples, int count, int primary)
{
  std::vector<float> primaryValues(tuples.size());
  for (std::size_t i = 0; i < tuples.size(); ++i)
  {
    primaryValues[i] = tuples[i][primary];
  }
  setValues(c, std::move(primaryValues));
  components = std::move(tuples);
  componentCount = count;
}

std::string ScalarField::validate(const Mesh& mesh) const
{
  if (componentCount > 1 && (componentCount > 4 || components.size() != values.size()))
  {
    std::ostringstream why;
    why << "a field of " << componentCount << " components has " << components.size() << " tuples for "
        << values.size() << " values (2 to 4 components, one tuple per value)";
    return why.str();
  }
  const std::size_t expected =
    centering == ScalarCentering::Point ? mesh.pointCount() : mesh.cellCount();
  if (values.size() != expected)
  {
    std::ostringstream why;
    why << (centering == ScalarCentering::Point ? "point" : "cell") << " scalars have "
        << values.size() << " values, the mesh has " << expected
        << (centering == ScalarCentering::Point ? " points" : " cells");
    return why.str();
  }
  return {};
}

} // namespace sq
