// Large unstructured meshes for benchmarks: a box graded towards a spherical shock front (cells
// ten times thinner across it than far from it, as an adapted simulation mesh is), split into
// tetrahedra or into a mix of hexahedra, wedges and tetrahedra, with an analytic field that
// jumps across the shock and carries a jet along x. VTK-free; sizes from 100k to beyond 10M
// cells.
#pragma once

#include <cstdint>
#include <string>

#include "Mesh.h"

namespace sqapp
{

enum class GeneratedCells
{
  Tetrahedra, ///< every lattice cube split into Kuhn's six tetrahedra (conforming)
  Mixed,      ///< hexahedra outside the shock, wedges across it, tetrahedra inside
};

struct GeneratedMeshRequest
{
  std::uint64_t cells = 1000000; ///< about this many cells (the lattice is rounded to a cube)
  GeneratedCells kind = GeneratedCells::Tetrahedra;
  /// The shock front: a sphere of this radius around the box's centre (box [0, 1]^3).
  double shockRadius = 0.3;
};

struct GeneratedMesh
{
  sq::Mesh mesh;
  sq::ScalarField field; ///< point data: shockAndJet at the points
  int latticeCubes = 0;  ///< lattice cubes per axis
};

/// The analytic field: 1 + tanh((R - r) / w) across the shock at radius R (w = R / 20), plus a
/// Gaussian jet exp(-(y^2 + z^2) / s^2) (1 + x) along x (s = R / 3), coordinates relative to the
/// box centre. Smooth, with gradients from 1 to about 20 per unit.
double shockAndJet(const glm::dvec3& p, double shockRadius);

/// Throws std::invalid_argument when `request` cannot be generated (fewer than 6 cells, or more
/// than the 32-bit point ids of the core allow).
GeneratedMesh generateMesh(const GeneratedMeshRequest& request);

const char* generatedCellsName(GeneratedCells kind);
bool parseGeneratedCells(const std::string& text, GeneratedCells& kind);

} // namespace sqapp
