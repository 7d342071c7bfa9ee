// Per-cell geometry of the linear cell shapes: face tables, signed volume, parametric
// coordinates and shape functions. Used by FaceSet (faces, volume) and CellSampler
// (interpolation); both backends share it.
#pragma once

#include <array>

#include <glm/vec3.hpp>

#include "Mesh.h"

namespace sq
{

/// Faces of a cell shape in local vertex ids. Each face is listed counter-clockwise seen from
/// outside for a cell of positive orientation in VTK's convention (the orderings of
/// vtkTetra/vtkHexahedron/vtkWedge/vtkPyramid::GetFaceArray).
struct CellFaceTable
{
  int faceCount;
  std::array<int, 6> faceSize;
  std::array<std::array<int, 4>, 6> faces;
};

const CellFaceTable& cellFaceTable(CellShape shape);

/// Signed volume of a cell from its faces' triangles (quads split along their 0-2 diagonal),
/// as the sum of tetrahedra formed with the vertex centroid. Positive for a cell whose vertex
/// order follows VTK's convention, negative for an inverted cell.
double signedCellVolume(CellShape shape, const glm::dvec3* vertices);

/// Every corner of the cell turns the same way: the scaled Jacobian at each vertex (the
/// determinant of its three edges to its neighbours, over the product of their lengths; the
/// quality measure of Knupp 2000 and the Verdict library) has one sign at all corners and
/// magnitude above `threshold`. False for a folded cell (a corner turned inside out), whose
/// faces may overlap its neighbours'; an inverted cell (all corners negative) agrees. A
/// pyramid's apex is not a corner of this kind and is left out; a tetrahedron has one sign.
bool cornersAgree(CellShape shape, const glm::dvec3* vertices, double threshold);

/// Longest distance between two vertices of the cell: the length scale used for relative
/// tolerances.
double cellLengthScale(CellShape shape, const glm::dvec3* vertices);

/// Interpolation weights (shape functions) at parametric coordinates, VTK's definitions
/// (vtkHexahedron/vtkWedge/vtkPyramid::InterpolationFunctions). `weights` has vertexCount(shape)
/// entries. Tetrahedra use barycentric weights (1 - r - s - t, r, s, t).
void shapeFunctions(CellShape shape, const glm::dvec3& pcoords, double* weights);

/// Derivatives of the shape functions with respect to (r, s, t): derivatives[i] = dN_i/d(r,s,t),
/// vertexCount(shape) entries (not for tetrahedra, whose gradient is constant).
void shapeDerivatives(CellShape shape, const glm::dvec3& pcoords, glm::dvec3* derivatives);

/// Parametric centre of the cell, the start of the Newton iteration.
glm::dvec3 parametricCenter(CellShape shape);

/// Clamps parametric coordinates into the cell's parametric domain.
glm::dvec3 clampToParametricDomain(CellShape shape, const glm::dvec3& pcoords);

struct ParametricResult
{
  glm::dvec3 pcoords{ 0.0 };
  int iterations = 0;
  bool converged = false;
};

/// Inverts the cell's map x(r, s, t) = sum_i N_i(r, s, t) x_i for the point `p` by Newton's method,
/// starting from `start`. The iteration stops when the parametric update falls under 1e-10
/// (parametric units, so the tolerance is relative to the cell size), or after 20 steps; the result
/// is clamped into the parametric domain so that interpolation stays bounded even for points just
/// outside the cell or cells with non-planar faces (Documentation/ARCHITECTURE.md, "Numerics").
ParametricResult parametricCoordinates(
  CellShape shape, const glm::dvec3* vertices, const glm::dvec3& p, const glm::dvec3& start);

/// parametricCoordinates for a cell given by its map's eight monomial coefficients
/// (shared::cellMapCoefficients of Shaders/SqInterpolation.h), for a caller that inverts many
/// points in one cell and computes them once (CellSampler).
ParametricResult parametricCoordinatesFromMap(
  CellShape shape, const glm::dvec3* mapCoefficients, const glm::dvec3& p, const glm::dvec3& start);

} // namespace sq
