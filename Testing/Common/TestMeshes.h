// Procedural meshes with known geometry for the tests (core types, no VTK).
#pragma once

#include <functional>

#include <glm/vec3.hpp>

#include "Mesh.h"

namespace sqtest
{

/// A single cell of the given shape with VTK's reference vertex positions (scaled by `size`).
sq::Mesh singleCell(sq::CellShape shape, double size = 1.0);

/// Two tetrahedra sharing one face.
sq::Mesh twoTetrahedra();

/// The box [lower, upper] split into n x n x n hexahedra.
sq::Mesh boxOfHexahedra(int n, const glm::dvec3& lower, const glm::dvec3& upper);

/// The box [lower, upper] split into n^3 cubes, each into the 6 tetrahedra that share its main
/// diagonal (Kuhn's subdivision, conforming between neighbouring cubes).
sq::Mesh boxOfTetrahedra(int n, const glm::dvec3& lower, const glm::dvec3& upper);

/// A conforming mix of all four shapes in [0, 3] x [0, 1] x [0, 2], n cubes per unit: in the
/// lower layer (z < 1) hexahedra for x < 1, wedges (each cube split along its xy diagonal) for
/// 1 <= x < 2, pyramids (6 per cube, apex at its centre) for x >= 2; in the upper layer, above
/// the wedges only, Kuhn tetrahedra whose bottom triangles match the wedges' tops.
sq::Mesh mixedCells(int n);

/// A U shape of hexahedra in the xy plane, n cubes per unit, thickness 1: the squares
/// [0,3]x[0,1], [0,1]x[1,3] and [2,3]x[1,3] (the notch [1,2]x[1,3] is empty).
sq::Mesh uShape(int n);

/// `mesh` with the points of the cells for which `detach(cell)` is true duplicated, so those
/// cells touch the others without sharing their faces: a crack of coincident faces, as in
/// meshes written without merging points.
sq::Mesh detachCells(const sq::Mesh& mesh, const std::function<bool(std::size_t cell)>& detach);

/// Point scalars f(p) for every point (world coordinates: local + origin).
std::vector<float> pointField(const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f);

/// Cell scalars f(centroid) for every cell.
std::vector<float> cellField(const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f);

} // namespace sqtest
