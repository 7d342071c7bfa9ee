#include "CellGeometry.h"

#include "SqCellShapes.h"
#include "SqInterpolation.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace sq
{

static_assert(static_cast<int>(CellShape::Tetrahedron) == SQ_SHAPE_TETRAHEDRON &&
    static_cast<int>(CellShape::Hexahedron) == SQ_SHAPE_HEXAHEDRON &&
    static_cast<int>(CellShape::Wedge) == SQ_SHAPE_WEDGE && static_cast<int>(CellShape::Pyramid) == SQ_SHAPE_PYRAMID,
  "CellShape and the shared shape ids agree");

namespace
{

// VTK's face orderings (vtkTetra::GetFaceArray and siblings), outward for positive cells.
const CellFaceTable TetrahedronFaces = { 4, { 3, 3, 3, 3, 0, 0 },
  { { { 0, 1, 3, -1 }, { 1, 2, 3, -1 }, { 2, 0, 3, -1 }, { 0, 2, 1, -1 } } } };
const CellFaceTable HexahedronFaces = { 6, { 4, 4, 4, 4, 4, 4 },
  { { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 }, { 0, 3, 2, 1 },
    { 4, 5, 6, 7 } } } };
const CellFaceTable WedgeFaces = { 5, { 3, 3, 4, 4, 4, 0 },
  { { { 0, 1, 2, -1 }, { 3, 5, 4, -1 }, { 0, 3, 4, 1 }, { 1, 4, 5, 2 }, { 2, 5, 3, 0 } } } };
const CellFaceTable PyramidFaces = { 5, { 4, 3, 3, 3, 3, 0 },
  { { { 0, 3, 2, 1 }, { 0, 1, 4, -1 }, { 1, 2, 4, -1 }, { 2, 3, 4, -1 }, { 3, 0, 4, -1 } } } };

} // namespace

// Derivatives of the shape functions with respect to (r, s, t): derivatives[i] = dN_i/d(r,s,t)
// (Shaders/SqCellShapes.h, shared with the shaders).
void shapeDerivatives(CellShape shape, const glm::dvec3& pc, glm::dvec3* derivatives)
{
  glm::dvec3 all[8];
  shared::shapeDerivatives(static_cast<int>(shape), pc, all);
  std::copy_n(all, vertexCount(shape), derivatives);
}

const CellFaceTable& cellFaceTable(CellShape shape)
{
  switch (shape)
  {
    case CellShape::Tetrahedron: return TetrahedronFaces;
    case CellShape::Hexahedron: return HexahedronFaces;
    case CellShape::Wedge: return WedgeFaces;
    case CellShape::Pyramid: return PyramidFaces;
  }
  return TetrahedronFaces;
}

double signedCellVolume(CellShape shape, const glm::dvec3* v)
{
  const int n = vertexCount(shape);
  glm::dvec3 centroid(0.0);
  for (int i = 0; i < n; ++i)
  {
    centroid += v[i];
  }
  centroid /= static_cast<double>(n);
  const CellFaceTable& table = cellFaceTable(shape);
  double sixVolume = 0.0;
  for (int f = 0; f < table.faceCount; ++f)
  {
    const auto& face = table.faces[f];
    for (int k = 1; k + 1 < table.faceSize[f]; ++k)
    {
      const glm::dvec3 a = v[face[0]] - centroid;
      const glm::dvec3 b = v[face[k]] - centroid;
      const glm::dvec3 c = v[face[k + 1]] - centroid;
      sixVolume += glm::dot(a, glm::cross(b, c));
    }
  }
  return sixVolume / 6.0;
}

bool cornersAgree(CellShape shape, const glm::dvec3* v, double threshold)
{
  // Each corner as (vertex, three neighbours) in the order that gives a positive determinant in
  // VTK's vertex order (checked on the unit reference cells of Testing/Common/TestMeshes).
  static constexpr int Hexahedron[8][4] = { { 0, 1, 3, 4 }, { 1, 2, 0, 5 }, { 2, 3, 1, 6 }, { 3, 0, 2, 7 },
    { 4, 7, 5, 0 }, { 5, 4, 6, 1 }, { 6, 5, 7, 2 }, { 7, 6, 4, 3 } };
  static constexpr int Wedge[6][4] = { { 0, 2, 1, 3 }, { 1, 0, 2, 4 }, { 2, 1, 0, 5 }, { 3, 4, 5, 0 },
    { 4, 5, 3, 1 }, { 5, 3, 4, 2 } };
  static constexpr int Pyramid[4][4] = { { 0, 1, 3, 4 }, { 1, 2, 0, 4 }, { 2, 3, 1, 4 }, { 3, 0, 2, 4 } };
  static constexpr int Tetrahedron[1][4] = { { 0, 1, 2, 3 } };
  const int(*corners)[4] = shape == CellShape::Hexahedron ? Hexahedron
    : shape == CellShape::Wedge                           ? Wedge
    : shape == CellShape::Pyramid                         ? Pyramid
                                                          : Tetrahedron;
  const int count = shape == CellShape::Hexahedron ? 8 : shape == CellShape::Wedge ? 6 : shape == CellShape::Pyramid ? 4 : 1;
  int positive = 0, negative = 0;
  for (int i = 0; i < count; ++i)
  {
    const glm::dvec3 a = v[corners[i][1]] - v[corners[i][0]], b = v[corners[i][2]] - v[corners[i][0]],
                     c = v[corners[i][3]] - v[corners[i][0]];
    const double scaled = glm::dot(a, glm::cross(b, c)) / (glm::length(a) * glm::length(b) * glm::length(c));
    positive += scaled > threshold ? 1 : 0;
    negative += scaled < -threshold ? 1 : 0;
  }
  return positive == count || negative == count;
}

double cellLengthScale(CellShape shape, const glm::dvec3* v)
{
  const int n = vertexCount(shape);
  double longest = 0.0;
  for (int i = 0; i < n; ++i)
  {
    for (int j = i + 1; j < n; ++j)
    {
      longest = std::max(longest, glm::length(v[i] - v[j]));
    }
  }
  return longest;
}

void shapeFunctions(CellShape shape, const glm::dvec3& pc, double* w)
{
  double all[8];
  shared::shapeFunctions(static_cast<int>(shape), pc, all);
  std::copy_n(all, vertexCount(shape), w);
}

glm::dvec3 parametricCenter(CellShape shape)
{
  return shared::parametricCenter<double>(static_cast<int>(shape));
}

glm::dvec3 clampToParametricDomain(CellShape shape, const glm::dvec3& pc)
{
  return shared::clampToParametricDomain(static_cast<int>(shape), pc);
}

ParametricResult parametricCoordinates(
  CellShape shape, const glm::dvec3* v, const glm::dvec3& p, const glm::dvec3& start)
{
  glm::dvec3 map[8];
  shared::cellMapCoefficients(static_cast<int>(shape), v, map);
  return parametricCoordinatesFromMap(shape, map, p, start);
}

ParametricResult parametricCoordinatesFromMap(
  CellShape shape, const glm::dvec3* mapCoefficients, const glm::dvec3& p, const glm::dvec3& start)
{
  // Shaders/SqInterpolation.h, shared with the shaders; double's tolerances: updates under
  // 1e-10 parametric units, singular below 1e-14 of the columns' lengths, 20 steps.
  ParametricResult result;
  result.pcoords = shared::invertCellMapCoefficients(
    static_cast<int>(shape), mapCoefficients, p, start, 1e-10, 1e-14, 20, true, result.iterations, result.converged);
  return result;
}

} // namespace sq
