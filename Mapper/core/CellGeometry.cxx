#include "CellGeometry.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace sq
{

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

// Derivatives of the shape functions with respect to (r, s, t): derivatives[i] = dN_i/d(r,s,t).
void shapeDerivatives(CellShape shape, const glm::dvec3& pc, glm::dvec3* derivatives)
{
  const double r = pc.x, s = pc.y, t = pc.z;
  const double rm = 1.0 - r, sm = 1.0 - s, tm = 1.0 - t;
  switch (shape)
  {
    case CellShape::Tetrahedron:
      derivatives[0] = { -1, -1, -1 };
      derivatives[1] = { 1, 0, 0 };
      derivatives[2] = { 0, 1, 0 };
      derivatives[3] = { 0, 0, 1 };
      break;
    case CellShape::Hexahedron:
      derivatives[0] = { -sm * tm, -rm * tm, -rm * sm };
      derivatives[1] = { sm * tm, -r * tm, -r * sm };
      derivatives[2] = { s * tm, r * tm, -r * s };
      derivatives[3] = { -s * tm, rm * tm, -rm * s };
      derivatives[4] = { -sm * t, -rm * t, rm * sm };
      derivatives[5] = { sm * t, -r * t, r * sm };
      derivatives[6] = { s * t, r * t, r * s };
      derivatives[7] = { -s * t, rm * t, rm * s };
      break;
    case CellShape::Wedge:
    {
      const double u = 1.0 - r - s;
      derivatives[0] = { -tm, -tm, -u };
      derivatives[1] = { tm, 0, -r };
      derivatives[2] = { 0, tm, -s };
      derivatives[3] = { -t, -t, u };
      derivatives[4] = { t, 0, r };
      derivatives[5] = { 0, t, s };
      break;
    }
    case CellShape::Pyramid:
      derivatives[0] = { -sm * tm, -rm * tm, -rm * sm };
      derivatives[1] = { sm * tm, -r * tm, -r * sm };
      derivatives[2] = { s * tm, r * tm, -r * s };
      derivatives[3] = { -s * tm, rm * tm, -rm * s };
      derivatives[4] = { 0, 0, 1 };
      break;
  }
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
  const double r = pc.x, s = pc.y, t = pc.z;
  const double rm = 1.0 - r, sm = 1.0 - s, tm = 1.0 - t;
  switch (shape)
  {
    case CellShape::Tetrahedron:
      w[0] = 1.0 - r - s - t;
      w[1] = r;
      w[2] = s;
      w[3] = t;
      break;
    case CellShape::Hexahedron:
      w[0] = rm * sm * tm;
      w[1] = r * sm * tm;
      w[2] = r * s * tm;
      w[3] = rm * s * tm;
      w[4] = rm * sm * t;
      w[5] = r * sm * t;
      w[6] = r * s * t;
      w[7] = rm * s * t;
      break;
    case CellShape::Wedge:
      w[0] = (1.0 - r - s) * tm;
      w[1] = r * tm;
      w[2] = s * tm;
      w[3] = (1.0 - r - s) * t;
      w[4] = r * t;
      w[5] = s * t;
      break;
    case CellShape::Pyramid:
      w[0] = rm * sm * tm;
      w[1] = r * sm * tm;
      w[2] = r * s * tm;
      w[3] = rm * s * tm;
      w[4] = t;
      break;
  }
}

glm::dvec3 parametricCenter(CellShape shape)
{
  switch (shape)
  {
    case CellShape::Tetrahedron: return glm::dvec3(0.25);
    case CellShape::Hexahedron: return glm::dvec3(0.5);
    case CellShape::Wedge: return glm::dvec3(1.0 / 3.0, 1.0 / 3.0, 0.5);
    case CellShape::Pyramid: return glm::dvec3(0.5, 0.5, 0.2);
  }
  return glm::dvec3(0.5);
}

glm::dvec3 clampToParametricDomain(CellShape shape, const glm::dvec3& pc)
{
  glm::dvec3 c = glm::clamp(pc, glm::dvec3(0.0), glm::dvec3(1.0));
  if (shape == CellShape::Tetrahedron || shape == CellShape::Wedge)
  {
    // Project back onto the simplex r + s (+ t) <= 1 by scaling towards the origin vertex.
    const double sum = shape == CellShape::Tetrahedron ? c.x + c.y + c.z : c.x + c.y;
    if (sum > 1.0)
    {
      c.x /= sum;
      c.y /= sum;
      if (shape == CellShape::Tetrahedron)
      {
        c.z /= sum;
      }
    }
  }
  return c;
}

ParametricResult parametricCoordinates(
  CellShape shape, const glm::dvec3* v, const glm::dvec3& p, const glm::dvec3& start)
{
  constexpr int MaxIterations = 20;
  constexpr double Tolerance = 1e-10;
  const int n = vertexCount(shape);
  ParametricResult result;
  glm::dvec3 pc = start;
  double weights[8];
  glm::dvec3 derivatives[8];
  for (int it = 0; it < MaxIterations; ++it)
  {
    shapeFunctions(shape, pc, weights);
    shapeDerivatives(shape, pc, derivatives);
    glm::dvec3 x(0.0);
    glm::dmat3 jacobian(0.0); // columns: dx/dr, dx/ds, dx/dt
    for (int i = 0; i < n; ++i)
    {
      x += weights[i] * v[i];
      jacobian[0] += derivatives[i].x * v[i];
      jacobian[1] += derivatives[i].y * v[i];
      jacobian[2] += derivatives[i].z * v[i];
    }
    result.iterations = it + 1;
    const double det = glm::determinant(jacobian);
    // A singular Jacobian (the apex of a pyramid, a collapsed cell): stop and keep the
    // clamped estimate, which still interpolates a bounded value.
    const double scale = glm::length(jacobian[0]) * glm::length(jacobian[1]) * glm::length(jacobian[2]);
    if (!(std::abs(det) > 1e-14 * scale))
    {
      break;
    }
    const glm::dvec3 update = glm::inverse(jacobian) * (p - x);
    pc += update;
    // Keep the iterate in a neighbourhood of the domain so that a poor start cannot diverge.
    pc = glm::clamp(pc, glm::dvec3(-0.5), glm::dvec3(1.5));
    if (std::max({ std::abs(update.x), std::abs(update.y), std::abs(update.z) }) < Tolerance)
    {
      result.converged = true;
      break;
    }
  }
  result.pcoords = clampToParametricDomain(shape, pc);
  return result;
}

} // namespace sq
