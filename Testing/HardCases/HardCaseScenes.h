// The generated hard cases of Testing/HARD_CASES.md: a mesh, its scalars, a camera and what the
// images of both backends must show. Seeded and deterministic.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "Camera.h"
#include "Mesh.h"

namespace sqtest
{

/// A camera given by where it stands, so that it can be moved (jittered) and rebuilt.
struct CameraSpec
{
  glm::dvec3 eye{ 0.0 };
  glm::dvec3 center{ 0.0 };
  glm::dvec3 up{ 0, 0, 1 };
  double viewAngleDegrees = 30.0; ///< 0: parallel projection of height parallelHeight
  double parallelHeight = 0.0;
  double nearPlane = 0.1;
  double farPlane = 10.0;
  int width = 40;
  int height = 40;

  sq::Camera build(const glm::dvec3& shift = glm::dvec3(0.0)) const;
};

struct HardCase
{
  std::string name;
  sq::Mesh mesh;
  sq::ScalarField field;
  CameraSpec camera;
  /// Sampling step in the mesh's units.
  double step = 0.0;
  /// Largest difference per RGBA channel allowed against the double-precision reference, and
  /// how many pixels may exceed it (non-zero only where the reference and the backends define
  /// a cell differently; HARD_CASES.md says where).
  double referenceTolerance = 1e-4;
  std::size_t referencePixelsAllowed = 0;
  /// Rays allowed to be lost (and recovered): rays lying in a boundary face of the mesh, whose
  /// query rays run in that face and may slip past the faces they meet at its edges.
  std::uint64_t lostRaysAllowed = 0;
  /// The same scene without the defect, when there is one: the images must agree to
  /// cleanTolerance (0: bit for bit).
  std::optional<sq::Mesh> clean;
  std::optional<sq::ScalarField> cleanField;
  CameraSpec cleanCamera;
  double cleanStep = 0.0;
  double cleanTolerance = 1e-4;
};

/// Names of every generated case, in the order of HARD_CASES.md.
std::vector<std::string> hardCaseNames();

/// Builds the case called `name` (one of hardCaseNames()).
HardCase makeHardCase(const std::string& name);

/// The camera that frames a mesh's bounds from the direction `from` (perspective, 30 degrees).
CameraSpec orbitCamera(const sq::Mesh& mesh, const glm::dvec3& from, int size);

} // namespace sqtest
