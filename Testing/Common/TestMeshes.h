// Procedural meshes with known geometry for the tests (core types, no VTK).
#pragma once

#include <functional>
#include <memory>

#include <glm/vec3.hpp>

#include "Backend.h"
#include "Camera.h"
#include "Mesh.h"
#ifdef SQ_HAVE_VULKAN
#include "VulkanBackend.h"
#endif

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

// Hard cases (Testing/HARD_CASES.md).

/// A box [0,1]^3 of n^3 hexahedra with the column [1/3, 2/3]^2 x [0, 1] removed (n a multiple
/// of 3): a hole through the middle along z.
sq::Mesh boxWithHole(int n);

/// Two boxes of n^3 hexahedra, [0,1]^3 and [1.5,2.5] x [0,1]^2: two disconnected pieces.
sq::Mesh twoPieces(int n);

/// A double pyramid around a sliver tetrahedron: the sliver's four points sit near the corners of
/// the unit square, alternately lifted by `lift`; two tetrahedra above it (apex (0.5, 0.5, 1))
/// and two below (apex (0.5, 0.5, -1)) fill the rest of a convex double pyramid. Cell 0 is the
/// sliver; its smallest dihedral angle shrinks in proportion to `lift`.
sq::Mesh sliverDoublePyramid(double lift);

/// The smallest dihedral angle of tetrahedron `cell`, in degrees.
double smallestDihedralDegrees(const sq::Mesh& mesh, std::size_t cell);

/// `mesh` with zero-volume cells appended, made of its own points: for every `every`-th cell a
/// tetrahedron that repeats one of the cell's vertices and, for hexahedra, a flat tetrahedron
/// of the four (coplanar) vertices of the bottom face and a hexahedron collapsed onto that
/// face. Their faces coincide with faces of real cells; the rendered cells stay the same.
sq::Mesh withZeroVolumeCells(const sq::Mesh& mesh, int every);

/// `mesh` with the cells for which `invert(cell)` is true given in mirrored vertex order
/// (negative volume), as meshes written with the other handedness have them.
sq::Mesh invertCells(const sq::Mesh& mesh, const std::function<bool(std::size_t cell)>& invert);

/// `mesh` with every point off its bounding box's surface moved by up to `fraction` of `spacing`
/// in a random direction (seeded): hexahedra get non-planar inner faces, while the boundary of a
/// box stays flat.
sq::Mesh jitterPoints(const sq::Mesh& mesh, double spacing, double fraction, unsigned seed);

/// `mesh` with world coordinates p -> scale * p + translation.
sq::Mesh transformed(const sq::Mesh& mesh, double scale, const glm::dvec3& translation);

/// Point scalars f(p) for every point (world coordinates: local + origin).
std::vector<float> pointField(const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f);

/// Cell scalars f(centroid) for every cell.
std::vector<float> cellField(const sq::Mesh& mesh, const std::function<double(const glm::dvec3&)>& f);

/// Length of `ray` inside the box [lower, upper] (Kay-Kajiya slabs, written here again so the
/// tests do not reuse the renderer's own clipping); 0 when it misses.
double chord(const sq::Ray& ray, const glm::dvec3& lower, const glm::dvec3& upper);

/// The largest difference over RGBA of two float images of one size.
double largestDifference(const sq::RenderResult& a, const sq::RenderResult& b);

/// The backends this build has: Embree, and Vulkan where it is built in.
std::vector<sq::BackendKind> backendsHere();

#ifdef SQ_HAVE_VULKAN
/// A Vulkan backend with `options`; where they ask for the validation layer and it is not
/// installed (a bare GPU host: the project's install script installs it), without it, saying so.
std::unique_ptr<sq::VulkanBackend> vulkanBackend(sq::VulkanOptions options);
#endif

} // namespace sqtest
