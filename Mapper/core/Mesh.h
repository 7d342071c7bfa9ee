// The VTK-free description of an unstructured grid that the cores render.
//
// Points are stored in a local frame centred on the mesh (double precision), so that meshes far
// from the origin keep their float precision once they reach the ray-tracing structure
// (Documentation/ARCHITECTURE.md, "Numerics"). Everything downstream of Mesh works in that local
// frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "BuildArray.h"

namespace sq
{

/// The linear cell shapes the cores render. Vertex orderings are VTK's (vtkTetra, vtkHexahedron,
/// vtkWedge, vtkPyramid); a vtkVoxel is reordered into a hexahedron on the way in.
enum class CellShape : std::uint8_t
{
  Tetrahedron = 0,
  Hexahedron = 1,
  Wedge = 2,
  Pyramid = 3,
};

constexpr int CellShapeCount = 4;

constexpr int vertexCount(CellShape shape)
{
  switch (shape)
  {
    case CellShape::Tetrahedron: return 4;
    case CellShape::Hexahedron: return 8;
    case CellShape::Wedge: return 6;
    case CellShape::Pyramid: return 5;
  }
  return 0;
}

const char* cellShapeName(CellShape shape);

/// Where the scalar values live.
enum class ScalarCentering : std::uint8_t
{
  Point = 0,
  Cell = 1,
};

/// Its arrays are BuildArrays (filled in parallel, on huge pages where the kernel gives them).
struct Mesh
{
  /// World position of the local frame's origin (the centre of the bounding box).
  glm::dvec3 origin{ 0.0 };
  /// Point coordinates relative to `origin`.
  BuildArray<glm::dvec3> points;
  /// One entry per cell.
  BuildArray<CellShape> cellShapes;
  /// cellOffsets[c] .. cellOffsets[c+1] index `connectivity` for cell c; size cells + 1.
  BuildArray<std::int64_t> cellOffsets{ 0 };
  BuildArray<std::int32_t> connectivity;

  std::size_t cellCount() const { return cellShapes.size(); }
  std::size_t pointCount() const { return points.size(); }
  const std::int32_t* cellVertices(std::size_t cell) const
  {
    return connectivity.data() + cellOffsets[cell];
  }

  /// Memory held by the arrays, in bytes.
  std::size_t bytes() const
  {
    return points.size() * sizeof(glm::dvec3) + cellShapes.size() * sizeof(CellShape) +
      cellOffsets.size() * sizeof(std::int64_t) + connectivity.size() * sizeof(std::int32_t);
  }

  /// Appends a cell given by point ids (no validation; see validate()).
  void addCell(CellShape shape, const std::int32_t* ids);

  /// Local-frame bounds of all points.
  void bounds(glm::dvec3& lower, glm::dvec3& upper) const;
  /// Length of the bounding box diagonal (0 for an empty mesh).
  double diagonal() const;

  /// Checks sizes, finite coordinates and in-range connectivity. Returns an empty string when the
  /// mesh is valid, else a message naming the first problem found.
  std::string validate() const;

  /// Sets points from world coordinates: chooses `origin` as their bounding-box centre.
  void setWorldPoints(const std::vector<glm::dvec3>& worldPoints);
};

/// Scalar values that are mapped through the transfer function.
struct ScalarField
{
  ScalarCentering centering = ScalarCentering::Point;
  std::vector<float> values;
  /// Range used to index the transfer function (VTK's volume mappers use the array's range).
  double rangeMin = 0.0;
  double rangeMax = 1.0;
  /// Values that are NaN or infinite (rendered transparent).
  std::size_t nonFiniteCount = 0;
  /// Multi-component data (TransferFunction::mix other than One): each tuple's components, 2 to
  /// 4, unused lanes 0; `values` then holds the component whose gradient shades (the first of
  /// independent components, the opacity component of dependent ones: vtkVolumeProperty's rule).
  std::vector<glm::vec4> components;
  int componentCount = 1;

  /// Sets the tuples of a multi-component field, `primary` the component copied into `values`.
  void setComponents(ScalarCentering c, std::vector<glm::vec4> tuples, int count, int primary);

  /// Sets values and computes the range and nonFiniteCount from them.
  void setValues(ScalarCentering c, std::vector<float> v);

  /// Empty string when the field fits `mesh`, else a message naming the problem.
  std::string validate(const Mesh& mesh) const;
};

} // namespace sq
