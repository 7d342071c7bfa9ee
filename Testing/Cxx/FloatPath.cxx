// The traversal written once (Shaders/Sq*.h), compiled in float into sq::traversal_float
// (SqLanguage.h): this file includes no other traversal, and defines the scene's accessors before
// the shared headers, as Traversal.glsl does.
#define SQ_TRAVERSAL_IN_FLOAT 1
#include "SqTraversalTypes.h"

#include "FloatPath.h"

#include "DeviceMesh.h"
#include "SqTetrahedralLayout.h"

namespace sq::traversal_float
{

/// The GPU's view of the mesh, on the host: the records it receives (DeviceMesh), the frame's
/// bounds in float, Embree's query; the kernel's constants as the specialization constants are.
template <int TheMethod, int TheCellData>
struct FloatScene
{
  static constexpr int Method = TheMethod;
  static constexpr int CellData = TheCellData;
  static constexpr int Adaptive = 0;
  static constexpr int Shade = 0;
  static constexpr int TetrahedralLayout = 0; // the general code for either layout's records
  const DeviceMesh& device;
  const MeshGeometry& geometry; // its connectivity and cell-face list, which go to the GPU as they are (general layout)
  const EmbreeBackend& embree;
  vec3 lower, upper;
};

// clang-format off
// ---- the mesh, decoded as Shaders/Bindings.glsl decodes the records of either layout ----
template <class S> bool tetLayout(const S& s) { return s.device.tetrahedralLayout; }
template <class S> const glm::uvec4& cellRecord(const S& s, int cell) { return s.device.cells[std::size_t(cell)]; }
template <class S> int cellFaceEntry(const S& s, uint k) { return s.device.cellFaceList(s.geometry.faces)[k]; }
template <class S> glm::ivec4 tetCellFaceEntries(const S& s, uint c) { return glm::ivec4(cellFaceEntry(s, 4 * c), cellFaceEntry(s, 4 * c + 1), cellFaceEntry(s, 4 * c + 2), cellFaceEntry(s, 4 * c + 3)); }
template <class S> vec3 meshPoint(const S& s, uint id) { return vec3(s.device.points[id]); }
template <class S> uvec3 triangleVertices(const S& s, uint t)
{
  if (tetLayout(s))
  {
    const uint inner = s.device.tetrahedralFaces[t].x & SQ_TET_ID_BITS;
    return shared::tetFaceTriangle(cellRecord(s, int(inner)), shared::tetSideOfFace(tetCellFaceEntries(s, inner), t));
  }
  const glm::ivec4 r = s.device.triangles[t].face;
  return uvec3(r.y, r.z, r.w);
}
template <class S> vec3 triangleNormal(const S& s, uint t)
{
  if (tetLayout(s))
  {
    const uvec3 v = triangleVertices(s, t);
    const vec3 a = meshPoint(s, v.x);
    return glm::cross(meshPoint(s, v.y) - a, meshPoint(s, v.z) - a);
  }
  return vec3(s.device.triangles[t].normal);
}
template <class S> uint triangleFace(const S& s, uint t) { return tetLayout(s) ? t : uint(s.device.triangles[t].face.x); }
template <class S> ivec2 faceCells(const S& s, uint f)
{
  if (tetLayout(s))
    return ivec2(int(s.device.tetrahedralFaces[f].x & SQ_TET_ID_BITS), max(int(s.device.tetrahedralFaces[f].y), -1));
  return max(ivec2(s.device.faces[f].cells), ivec2(-1)); // SQ_OUTSIDE_HULL is outside
}
template <class S> bool faceOnHull(const S& s, uint f)
{
  return (tetLayout(s) ? int(s.device.tetrahedralFaces[f].y) : s.device.faces[f].cells.y) == SQ_OUTSIDE_HULL;
}
template <class S> uvec2 faceTriangles(const S& s, uint f)
{
  if (tetLayout(s))
    return uvec2(f, f + 1);
  const glm::ivec4 r = s.device.faces[f].cells;
  return uvec2(r.z, r.z + (r.w & ~SQ_FACE_FOLDED));
}
template <class S> bool faceFolded(const S& s, uint f)
{
  if (tetLayout(s))
    return (s.device.tetrahedralFaces[f].x & SQ_TET_FACE_FOLDED) != 0;
  return (s.device.faces[f].cells.w & SQ_FACE_FOLDED) != 0;
}
template <class S> uvec2 cellFaceEntries(const S& s, int cell)
{
  if (tetLayout(s))
    return uvec2(4 * cell, 4 * cell + 4);
  const glm::uvec4 r = cellRecord(s, cell);
  return uvec2(r.z, r.z + r.w);
}
template <class S> uint cellFaceAt(const S& s, uint k) { const int code = cellFaceEntry(s, k); return uint(code >= 0 ? code : -code - 1); }
template <class S> float cellFaceOutward(const S& s, uint k) { return cellFaceEntry(s, k) >= 0 ? 1.0f : -1.0f; }
template <class S> int cellForm(const S& s, int cell) { return tetLayout(s) ? shared::tetForm(cellRecord(s, cell)) : int((cellRecord(s, cell).y >> 8) & 0x7u); }
template <class S> int cellShape(const S& s, int cell) { return s.device.shapeMask == 1u ? SQ_SHAPE_TETRAHEDRON : int(cellRecord(s, cell).y & 0xFFu); }
template <class S> int cellVertex(const S& s, int cell, int i)
{
  if (tetLayout(s))
    return int(shared::tetVertex(cellRecord(s, cell), i));
  return s.geometry.mesh.connectivity[cellRecord(s, cell).x + uint(i)];
}
template <class S> float scalarAt(const S&, uint) { return 0.0f; }
template <class S> vec3 boundsLower(const S& s) { return s.lower; }
template <class S> vec3 boundsUpper(const S& s) { return s.upper; }

// ---- the query; a sampler and tables that take no part in the counts ----
template <class S> QueryHit closestFace(const S& s, vec3 origin, vec3 d) { QueryHit h; h.hit = s.embree.closestFace(glm::dvec3(origin), d, h.distance, h.triangle); return h; }
template <class S> void samplerPrepare(const S&, int) {}
template <class S> float samplerValue(const S&, vec3) { return 0.0f; }
template <class S> vec3 samplerGradient(const S&) { return vec3(0.0f); }
template <class S> vec4 stepTableEntry(const S&, float) { return vec4(0.0f); }
template <class S> vec4 samplerComponents(const S&, vec3) { return vec4(0.0f); }
template <class S> vec3 samplerComponentGradient(const S&, int) { return vec3(0.0f); }
template <class S> int componentMix(const S&) { return SQ_MIX_ONE; }
template <class S> int componentCount(const S&) { return 1; }
template <class S> vec4 componentTableEntry(const S&, int, float) { return vec4(0.0f); }
template <class S> vec4 componentWeights(const S&) { return vec4(1.0f); }
template <class S> void integrateComponents(const S&, vec4, vec4, float, vec4&) {}
template <class S> float componentColorScale(const S&) { return 1.0f; }
template <class S> vec3 shadeColor(const S&, vec3 rgb, vec3, vec3) { return rgb; }
template <class S> void integrateSegment(const S&, float, float, float, vec4&) {}
template <class S> int clipPlaneCount(const S&) { return 0; }
template <class S> vec3 clipPlaneNormal(const S&, int) { return vec3(0.0f); }
template <class S> float clipPlaneOffset(const S&, int) { return 0.0f; }
template <class S> vec3 macrocellLower(const S&) { return vec3(0.0f); }
template <class S> vec3 macrocellSize(const S&) { return vec3(1.0f); }
template <class S> vec3 macrocellDims(const S&) { return vec3(1.0f); }
template <class S> int macrocellStride(const S&, uint) { return 1; }
// clang-format on

} // namespace sq::traversal_float

#include "SqRayLoops.h"

namespace sqtest
{

namespace
{

template <int Method>
void traceAll(const sq::EmbreeBackend& embree, const sq::MeshGeometry& geometry, const sq::RenderRequest& request,
  PixelCounters& counters)
{
  using namespace sq::traversal_float;
  const sq::DeviceMesh device = sq::deviceMesh(geometry);
  const FloatScene<Method, 0> scene{ device, geometry, embree, glm::vec3(geometry.boundsLower),
    glm::vec3(geometry.boundsUpper) };
  const sq::DevicePixelRays rays = sq::devicePixelRays(request.camera);
  RayConstants constants;
  constants.step = static_cast<float>(request.step);
  constants.faceTolerance = static_cast<float>(geometry.faceTolerance());
  constants.earlyTerminationOpacity = 2.0f; // never reached
  constants.curvedSegmentTolerance = 0.0f;
  const int width = request.camera.width, height = request.camera.height;
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      // tracePixel of Traversal.glsl: the ray from the corners, in float.
      const glm::vec2 centre = glm::vec2(float(x), float(y)) + 0.5f;
      const vec3 nearPoint = vec3(rays.nearCorner) + centre.x * vec3(rays.nearDx) + centre.y * vec3(rays.nearDy);
      const vec3 span = vec3(rays.farCorner) + centre.x * vec3(rays.farDx) + centre.y * vec3(rays.farDy) - nearPoint;
      const float farDistance = glm::length(span);
      const vec3 direction = farDistance > 0.0f ? span / farDistance : vec3(0.0f, 0.0f, -1.0f);
      const bool jitter = request.jitter && request.integration == sq::Integration::Sampled;
      const float back = jitter ? sampleJitter(std::uint32_t(x), std::uint32_t(y)) * constants.step : 0.0f;
      const vec3 origin = nearPoint - back * direction;
      RayOutcome outcome = noOutcome();
      float tEnter, tExit;
      if (clipRay(scene, origin, direction, back, farDistance + back, tEnter, tExit))
      {
        outcome = request.integration == sq::Integration::Exact
          ? traceSegments(scene, origin, direction, tEnter, tExit, constants)
          : traceSamples(scene, origin, direction, tEnter, tExit, constants);
      }
      const std::size_t pixel = static_cast<std::size_t>(y) * width + x;
      counters.queries[pixel] = outcome.queries;
      counters.samples[pixel] = outcome.samples;
      counters.walked[pixel] = std::min(outcome.walkedCells, 0xFFFFu); // the GPU's counter saturates
    }
  }
}

} // namespace

PixelCounters traceFloatPath(const sq::EmbreeBackend& embree, const sq::MeshGeometry& geometry,
  const sq::RenderRequest& request)
{
  const std::size_t pixels = static_cast<std::size_t>(request.camera.width) * request.camera.height;
  PixelCounters counters{ std::vector<std::uint32_t>(pixels), std::vector<std::uint32_t>(pixels),
    std::vector<std::uint32_t>(pixels) };
  switch (request.method)
  {
    case sq::TraversalMethod::Segment: traceAll<SQ_METHOD_SEGMENT>(embree, geometry, request, counters); break;
    case sq::TraversalMethod::Point: traceAll<SQ_METHOD_POINT>(embree, geometry, request, counters); break;
    case sq::TraversalMethod::Hybrid: traceAll<SQ_METHOD_HYBRID>(embree, geometry, request, counters); break;
  }
  return counters;
}

} // namespace sqtest
