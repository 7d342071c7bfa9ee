// Fuzz target of the mesh ingest: bytes are read as a core mesh file (CoreMeshFile.h), validated,
// turned into faces and a ray-tracing structure, and rendered (8x8, both traversal methods,
// Embree). Whatever the bytes, the outcome is an error message or an image without NaN: never a
// crash, an out-of-bounds access, a leak or undefined behaviour (the sanitizers tell).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "CoreMeshFile.h"
#include "EmbreeBackend.h"
#include "MeshGeometry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  sq::Mesh mesh;
  auto field = std::make_shared<sq::ScalarField>();
  std::string error;
  if (!sq::readCoreMesh(in, "input", mesh, *field, error))
    return 0;
  // Large meshes say nothing new and slow the search down.
  if (mesh.cellCount() > 4096 || mesh.pointCount() > 16384)
    return 0;
  std::shared_ptr<const sq::MeshGeometry> geometry;
  try
  {
    geometry = sq::MeshGeometry::build(std::move(mesh));
  }
  catch (const std::invalid_argument&)
  {
    return 0; // invalid mesh or no renderable cell: a message, as intended
  }
  static sq::EmbreeBackend backend; // one Embree device for the whole run
  backend.setGeometry(geometry);
  backend.setScalars(field);
  const double diagonal = glm::length(geometry->boundsUpper - geometry->boundsLower);
  sq::TransferFunction tf = sq::TransferFunction::ramp(field->rangeMin, field->rangeMax,
    glm::vec3(0.1f), glm::vec3(0.9f), 0.1f, 1.0f, 16);
  tf.unitDistance = diagonal > 0.0 && std::isfinite(diagonal) ? diagonal / 8.0 : 1.0;
  backend.setTransferFunction(tf);
  sq::RenderRequest request;
  const glm::dvec3 centre = 0.5 * (geometry->boundsLower + geometry->boundsUpper);
  request.camera = sq::Camera::lookAt(centre + diagonal * glm::dvec3(1.1, -1.7, 0.9), centre,
    glm::dvec3(0, 0, 1), 40.0, 0.0, 0.01 * diagonal, 10.0 * diagonal, 8, 8);
  request.step = 0.5 * geometry->meanCellSize;
  request.threads = 1;
  for (const sq::TraversalMethod method : { sq::TraversalMethod::Segment, sq::TraversalMethod::Point })
  {
    request.method = method;
    sq::RenderResult result;
    try
    {
      result = backend.render(request);
    }
    catch (const std::invalid_argument&)
    {
      return 0; // an unusable request for this mesh (a step too small for it): a message
    }
    for (const glm::vec4& c : result.rgba)
    {
      if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) || !std::isfinite(c.a))
        std::abort(); // a NaN reached the image
    }
  }
  return 0;
}
