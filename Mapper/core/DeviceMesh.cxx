#include "DeviceMesh.h"

#include <glm/geometric.hpp>

namespace sq
{

DeviceMesh deviceMesh(const MeshGeometry& g)
{
  const FaceSet& fs = g.faces;
  const Mesh& mesh = g.mesh;
  DeviceMesh d;
  d.points.resize(mesh.pointCount());
  for (std::size_t i = 0; i < mesh.pointCount(); ++i)
  {
    d.points[i] = glm::vec4(glm::vec3(mesh.points[i]), 1.0f);
  }
  d.triangles.resize(fs.triangles.size());
  for (std::size_t t = 0; t < fs.triangles.size(); ++t)
  {
    // The unit normal in float: the shaders' planes (the CPU computes them in double from the points).
    const auto triangle = static_cast<std::uint32_t>(t);
    d.triangles[t].normal = glm::vec4(glm::vec3(glm::normalize(g.triangleNormal(triangle))), 0.0f);
    d.triangles[t].face = glm::ivec4(static_cast<int>(fs.faceOfTriangle(triangle)), static_cast<int>(fs.triangles[t].x),
      static_cast<int>(fs.triangles[t].y), static_cast<int>(fs.triangles[t].z));
  }
  d.faces.resize(fs.faces.size());
  for (std::size_t f = 0; f < fs.faces.size(); ++f)
  {
    const Face& face = fs.faces[f];
    const IndexRange triangles = fs.triangleRange(static_cast<std::uint32_t>(f));
    d.faces[f].cells = glm::ivec4(face.innerCell, face.outerCell, static_cast<int>(triangles.begin),
      static_cast<int>(triangles.end - triangles.begin) | (fs.folded(static_cast<std::uint32_t>(f)) ? SQ_FACE_FOLDED : 0));
  }
  d.cells.resize(mesh.cellCount());
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    const auto shape = static_cast<std::uint32_t>(mesh.cellShapes[c]);
    const IndexRange entries = fs.cellFaceRange(c);
    d.cells[c] = glm::uvec4(static_cast<std::uint32_t>(mesh.cellOffsets[c]),
      shape | static_cast<std::uint32_t>(fs.cellForm[c]) << 8, entries.begin, entries.end - entries.begin);
    if (entries.end > entries.begin)
    {
      d.shapeMask |= 1u << shape;
    }
  }
  return d;
}

DevicePixelRays devicePixelRays(const Camera& camera)
{
  // Affine in the pixel centre: the unprojection's w does not depend on x, y for perspective
  // and parallel projections.
  const Ray r00 = camera.pixelRay(0, 0), r10 = camera.pixelRay(1, 0), r01 = camera.pixelRay(0, 1);
  auto farPoint = [](const Ray& r) { return r.origin + r.farDistance * r.direction; };
  const glm::dvec3 nearDx = r10.origin - r00.origin, nearDy = r01.origin - r00.origin;
  const glm::dvec3 farDx = farPoint(r10) - farPoint(r00), farDy = farPoint(r01) - farPoint(r00);
  DevicePixelRays rays;
  rays.nearCorner = glm::vec4(glm::vec3(r00.origin - 0.5 * (nearDx + nearDy)), 0.0f);
  rays.nearDx = glm::vec4(glm::vec3(nearDx), 0.0f);
  rays.nearDy = glm::vec4(glm::vec3(nearDy), 0.0f);
  rays.farCorner = glm::vec4(glm::vec3(farPoint(r00) - 0.5 * (farDx + farDy)), 0.0f);
  rays.farDx = glm::vec4(glm::vec3(farDx), 0.0f);
  rays.farDy = glm::vec4(glm::vec3(farDy), 0.0f);
  return rays;
}

} // namespace sq
