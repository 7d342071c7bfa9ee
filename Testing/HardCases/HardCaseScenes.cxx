#include "HardCaseScenes.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "TestMeshes.h"

namespace sqtest
{

sq::Camera CameraSpec::build(const glm::dvec3& shift) const
{
  return sq::Camera::lookAt(eye + shift, center + shift, up, viewAngleDegrees, parallelHeight,
    nearPlane, farPlane, width, height);
}

CameraSpec orbitCamera(const sq::Mesh& mesh, const glm::dvec3& from, int size)
{
  glm::dvec3 lower, upper;
  mesh.bounds(lower, upper);
  const glm::dvec3 centre = 0.5 * (lower + upper);
  const double radius = 0.5 * glm::length(upper - lower);
  CameraSpec camera;
  camera.eye = centre + 2.2 * radius * glm::normalize(from);
  camera.center = centre;
  camera.up = std::abs(glm::normalize(from).z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  camera.nearPlane = 0.1 * radius;
  camera.farPlane = 10.0 * radius;
  camera.width = camera.height = size;
  return camera;
}

namespace
{

// A smooth field with structure in every direction (world coordinates).
double waves(const glm::dvec3& p)
{
  return std::sin(3.0 * p.x) + p.y * p.z + 0.5 * std::cos(2.0 * p.z);
}

sq::ScalarField pointScalars(const sq::Mesh& mesh)
{
  sq::ScalarField field;
  field.setValues(sq::ScalarCentering::Point, pointField(mesh, waves));
  return field;
}

sq::ScalarField cellScalars(const sq::Mesh& mesh)
{
  sq::ScalarField field;
  field.setValues(sq::ScalarCentering::Cell, cellField(mesh, waves));
  return field;
}

double meanSpacing(const sq::Mesh& mesh)
{
  glm::dvec3 lower, upper;
  mesh.bounds(lower, upper);
  const glm::dvec3 size = upper - lower;
  return std::cbrt(size.x * size.y * size.z / static_cast<double>(mesh.cellCount()));
}

// A case on `mesh` seen from `from`, point data, step a quarter of the mean spacing.
HardCase basicCase(const std::string& name, sq::Mesh mesh, const glm::dvec3& from, int size = 40)
{
  HardCase c;
  c.name = name;
  c.field = pointScalars(mesh);
  c.camera = orbitCamera(mesh, from, size);
  c.step = 0.25 * meanSpacing(mesh);
  c.mesh = std::move(mesh);
  return c;
}

// The box [0,1]^3 (local frame [-0.5, 0.5]^3) seen along -z by a parallel projection of 17x17
// pixels of size 1/16: every 4th pixel's ray runs exactly along a lattice line of a 4^3 grid
// (through vertices, along edges), every 4th row and column lies in a face plane, the outer
// rows and columns lie in the boundary faces, and the step 1/16 puts every 4th sample exactly
// on a face (ray origins on the near plane z = 1.5 are a whole number of steps from each face).
CameraSpec alignedCamera()
{
  CameraSpec camera;
  camera.eye = glm::dvec3(0, 0, 2);
  camera.center = glm::dvec3(0, 0, 0);
  camera.up = glm::dvec3(0, 1, 0);
  camera.viewAngleDegrees = 0.0;
  camera.parallelHeight = 17.0 / 16.0;
  camera.nearPlane = 0.5;
  camera.farPlane = 4.0;
  camera.width = camera.height = 17;
  return camera;
}

// A 4^3 box seen by alignedCamera() with the step 1/16 that puts every 4th sample on a face.
HardCase alignedCase(const std::string& name, sq::Mesh box)
{
  HardCase c = basicCase(name, std::move(box), { 0, 0, 1 });
  c.camera = alignedCamera();
  c.step = 1.0 / 16.0;
  c.lostRaysAllowed = 4 * 16; // the rays in the four side faces x, y = +-0.5
  return c;
}

using Factory = std::function<HardCase()>;

const std::vector<std::pair<std::string, Factory>>& factories()
{
  static const std::vector<std::pair<std::string, Factory>> all = {
    { "aligned_hexahedra",
      [] { return alignedCase("aligned_hexahedra", boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1))); } },
    { "aligned_tetrahedra",
      [] { return alignedCase("aligned_tetrahedra", boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1))); } },
    { "diagonal_through_vertices",
      [] {
        // Kuhn tetrahedra share each cube's main diagonal: the central pixel's ray runs along
        // the edges of the line x = y = z, through five vertices, and the step (a quarter of
        // the vertex spacing, with the near plane a whole number of steps from the centre)
        // puts samples on them.
        HardCase c = basicCase("diagonal_through_vertices", boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1)), { 1, 1, 1 }, 17);
        c.camera.eye = glm::dvec3(1.5);
        c.camera.center = glm::dvec3(0.0);
        c.camera.nearPlane = 0.5 * std::sqrt(3.0);
        c.step = std::sqrt(3.0) / 16.0;
        return c;
      } },
    { "sliver_1e-4_degrees",
      [] {
        // The sliver's smallest dihedral angle is about 115 * lift degrees (measured with
        // smallestDihedralDegrees); lift 8e-7 gives 0.92e-4 degrees.
        sq::Mesh mesh = sliverDoublePyramid(8e-7);
        HardCase c = basicCase("sliver_1e-4_degrees", std::move(mesh), { 0.3, -1.0, 0.4 });
        c.step = 0.02;
        return c;
      } },
    { "zero_volume_cells",
      [] {
        const sq::Mesh box = boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1));
        HardCase c = basicCase("zero_volume_cells", withZeroVolumeCells(box, 1), { 1.2, -2.1, 1.4 });
        // The dropped cells leave the face set as it is: the same image, bit for bit.
        c.clean = box;
        c.cleanTolerance = 0.0;
        return c;
      } },
    { "inverted_cells",
      [] {
        const sq::Mesh mixed = mixedCells(2);
        HardCase c = basicCase("inverted_cells",
          invertCells(mixed, [](std::size_t cell) { return cell % 2 == 1; }), { 1.2, -2.1, 1.4 });
        c.clean = mixed;
        return c;
      } },
    { "cracks_hexahedra",
      [] {
        const sq::Mesh box = boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1));
        HardCase c = basicCase("cracks_hexahedra",
          detachCells(box, [](std::size_t cell) { return cell % 2 == 1; }), { 1.2, -2.1, 1.4 });
        c.clean = box;
        return c;
      } },
    { "cracks_tetrahedra",
      [] {
        const sq::Mesh box = boxOfTetrahedra(3, glm::dvec3(0), glm::dvec3(1));
        HardCase c = basicCase("cracks_tetrahedra",
          detachCells(box, [](std::size_t cell) { return cell % 3 == 0; }), { 0.7, -1.1, 1.9 });
        c.clean = box;
        return c;
      } },
    { "non_planar_hexahedra",
      [] {
        // Inner points moved by up to 15% of the spacing: every inner quad face is warped.
        // The reference's hexahedron is the trilinear map's image, the backends' is bounded by
        // the faces' triangles; a sample between the two surfaces takes the neighbouring cell's
        // trilinear interpolant, which agrees with this cell's at the face's vertices only.
        // Measured up to 4.3e-4 per channel; 1e-3 allows about twice that.
        HardCase c = basicCase("non_planar_hexahedra",
          jitterPoints(boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1)), 0.25, 0.15, 11), { 1.2, -2.1, 1.4 });
        c.referenceTolerance = 1e-3;
        return c;
      } },
    { "translated_1e6",
      [] {
        const sq::Mesh mixed = mixedCells(2);
        HardCase c = basicCase("translated_1e6", transformed(mixed, 1.0, glm::dvec3(1e6, -2e6, 3e6)), { 1.2, -2.1, 1.4 });
        c.field = pointScalars(mixed); // the field of the original points
        c.clean = mixed;
        return c;
      } },
    { "scaled_1e-6",
      [] {
        const sq::Mesh mixed = mixedCells(2);
        HardCase c = basicCase("scaled_1e-6", transformed(mixed, 1e-6, glm::dvec3(0.0)), { 1.2, -2.1, 1.4 });
        c.field = pointScalars(mixed);
        c.clean = mixed;
        return c;
      } },
    { "scaled_1e6",
      [] {
        const sq::Mesh mixed = mixedCells(2);
        HardCase c = basicCase("scaled_1e6", transformed(mixed, 1e6, glm::dvec3(0.0)), { 1.2, -2.1, 1.4 });
        c.field = pointScalars(mixed);
        c.clean = mixed;
        return c;
      } },
    { "non_convex_u_shape",
      [] {
        // Seen from above the notch: rays leave one arm and re-enter the other.
        return basicCase("non_convex_u_shape", uShape(2), { 0.1, 1.0, 0.35 });
      } },
    { "non_convex_hole",
      [] { return basicCase("non_convex_hole", boxWithHole(6), { 0.15, -0.2, 1.0 }); } },
    { "non_convex_two_pieces",
      [] { return basicCase("non_convex_two_pieces", twoPieces(4), { 1.0, -0.3, 0.25 }); } },
    { "camera_inside_mesh",
      [] {
        HardCase c = basicCase("camera_inside_mesh", boxOfTetrahedra(4, glm::dvec3(0), glm::dvec3(1)), { 1, 0, 0 });
        c.camera.eye = glm::dvec3(0.013, -0.021, 0.034); // near the centre, off the lattice
        c.camera.center = c.camera.eye + glm::dvec3(1.0, 0.3, 0.2);
        c.camera.viewAngleDegrees = 70.0;
        c.camera.nearPlane = 1e-3;
        return c;
      } },
    { "camera_inside_one_cell",
      [] {
        HardCase c = basicCase("camera_inside_one_cell", singleCell(sq::CellShape::Tetrahedron, 1.0), { 1, 0, 0 });
        // The local frame's origin is the bounding-box centre (0.5, 0.5, 0.5); the centroid
        // (0.25, 0.25, 0.25) is inside.
        c.camera.eye = glm::dvec3(-0.25);
        c.camera.center = glm::dvec3(0.5, 0.0, 0.0) - glm::dvec3(0.5);
        c.camera.viewAngleDegrees = 90.0;
        c.camera.nearPlane = 1e-4;
        c.step = 0.01;
        return c;
      } },
    { "grazing_rays",
      [] {
        // The eye 1e-3 above the plane of the top face, looking along it: the middle rows
        // skim the face at angles down to 1e-3 radians.
        HardCase c = basicCase("grazing_rays", boxOfHexahedra(4, glm::dvec3(0), glm::dvec3(1)), { 0, -1, 0 });
        c.camera.eye = glm::dvec3(0.0, -2.0, 0.5 + 1e-3);
        c.camera.center = glm::dvec3(0.0, 0.0, 0.5);
        c.camera.viewAngleDegrees = 20.0;
        return c;
      } },
    { "cell_data_mixed",
      [] {
        const sq::Mesh mixed = mixedCells(2);
        HardCase c = basicCase("cell_data_mixed", mixed, { 1.2, -2.1, 1.4 });
        c.field = cellScalars(mixed);
        return c;
      } },
  };
  return all;
}

} // namespace

std::vector<std::string> hardCaseNames()
{
  std::vector<std::string> names;
  for (const auto& f : factories())
    names.push_back(f.first);
  return names;
}

HardCase makeHardCase(const std::string& name)
{
  for (const auto& f : factories())
  {
    if (f.first == name)
    {
      HardCase c = f.second();
      if (c.clean)
      {
        if (!c.cleanField)
          c.cleanField = c.clean->pointCount() == c.mesh.pointCount() &&
              c.field.centering == sq::ScalarCentering::Point
            ? c.field
            : pointScalars(*c.clean);
        // The clean scene is framed as the case's own mesh is, in its own units: scaled meshes get
        // the camera and step of the original (Documentation/ARCHITECTURE.md, "Numerics": defaults
        // are relative to the mesh's size).
        const double scale = c.clean->diagonal() / c.mesh.diagonal();
        c.cleanCamera = c.camera;
        c.cleanCamera.eye *= scale;
        c.cleanCamera.center *= scale;
        c.cleanCamera.nearPlane *= scale;
        c.cleanCamera.farPlane *= scale;
        c.cleanCamera.parallelHeight *= scale;
        c.cleanStep = c.step * scale;
      }
      return c;
    }
  }
  throw std::invalid_argument("no hard case called '" + name + "'");
}

} // namespace sqtest
