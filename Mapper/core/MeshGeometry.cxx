#include "MeshGeometry.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <glm/common.hpp>

#include "HullFaces.h"

namespace sq
{

std::shared_ptr<const MeshGeometry> MeshGeometry::build(Mesh mesh, const BuildProgress& progress)
{
  const std::string problem = mesh.validate();
  if (!problem.empty())
  {
    throw std::invalid_argument("invalid mesh: " + problem);
  }
  if (mesh.cellCount() == 0)
  {
    throw std::invalid_argument("invalid mesh: it has no 3D cells to render");
  }
  // The cores trace rays in single precision in the local frame: coordinates beyond 1e18 would
  // overflow float products (1e36 of 3.4e38), and below 1e-18 they lose their bits to float's
  // subnormals. A mesh outside that range must be rescaled.
  constexpr double LargestExtent = 1e18, SmallestExtent = 1e-18;
  const double extent = mesh.diagonal();
  if (!(extent <= LargestExtent))
  {
    std::ostringstream why;
    why << "invalid mesh: its points span " << extent << " (bounding-box diagonal), more than the "
        << LargestExtent << " single-precision ray tracing can hold; rescale it";
    throw std::invalid_argument(why.str());
  }
  const auto start = std::chrono::steady_clock::now();
  auto geometry = std::make_shared<MeshGeometry>();
  geometry->faces = FaceSet::build(mesh, progress);
  const auto stop = std::chrono::steady_clock::now();
  geometry->faceSetSeconds = std::chrono::duration<double>(stop - start).count();

  const std::size_t rendered =
    geometry->faces.statistics.inputCells - geometry->faces.statistics.degenerateCellsDropped;
  if (rendered == 0)
  {
    throw std::invalid_argument(
      "invalid mesh: all " + std::to_string(mesh.cellCount()) + " cells have zero volume");
  }
  glm::dvec3 lower(std::numeric_limits<double>::max());
  glm::dvec3 upper(-std::numeric_limits<double>::max());
  for (const glm::u32vec3& t : geometry->faces.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      lower = glm::min(lower, mesh.points[t[k]]);
      upper = glm::max(upper, mesh.points[t[k]]);
    }
  }
  if (!(glm::length(upper - lower) >= SmallestExtent))
  {
    std::ostringstream why;
    why << "invalid mesh: its cells span " << glm::length(upper - lower)
        << " (bounding-box diagonal), less than the " << SmallestExtent
        << " single-precision ray tracing resolves; rescale it";
    throw std::invalid_argument(why.str());
  }
  geometry->boundsLower = lower;
  geometry->boundsUpper = upper;
  geometry->meanCellSize =
    std::cbrt(geometry->faces.statistics.renderedVolume / static_cast<double>(rendered));
  geometry->hullFaceBits = findHullFaces(mesh, geometry->faces, geometry->faceTolerance());
  for (const std::uint64_t word : geometry->hullFaceBits)
    geometry->faces.statistics.hullFaces += static_cast<std::size_t>(__builtin_popcountll(word));
  geometry->mesh = std::move(mesh);
  return geometry;
}

} // namespace sq
