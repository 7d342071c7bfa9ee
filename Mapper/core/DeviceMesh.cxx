#include "DeviceMesh.h"

#include <glm/geometric.hpp>

#include "SqTetrahedralLayout.h"

namespace sq
{

namespace
{

// Whether the face set fits the tetrahedral layout (SqTetrahedralLayout.h): every face one
// triangle, every cell with faces a tetrahedron with all four in VTK's order (a cell that lost a
// face to a non-manifold neighbour has three, shifted: the general layout takes it).
bool fitsTetrahedralLayout(const MeshGeometry& g)
{
  const FaceSet& fs = g.faces;
  if (!fs.faceTriangleOffsets.empty())
  {
    return false;
  }
  for (std::size_t c = 0; c < g.mesh.cellCount(); ++c)
  {
    const IndexRange entries = fs.cellFaceRange(c);
    const std::uint32_t count = entries.end - entries.begin;
    if (count != 0 && (count != 4 || g.mesh.cellShapes[c] != CellShape::Tetrahedron))
    {
      return false;
    }
  }
  return true;
}

// The outer cell a face record holds: SQ_OUTSIDE_HULL for a boundary face on the convex hull.
int deviceOuterCell(const MeshGeometry& g, std::size_t f)
{
  const int outer = g.faces.faces[f].outerCell;
  return outer < 0 && g.onHull(static_cast<std::uint32_t>(f)) ? SQ_OUTSIDE_HULL : outer;
}

void fillGeneralLayout(const MeshGeometry& g, DeviceMesh& d)
{
  const FaceSet& fs = g.faces;
  const Mesh& mesh = g.mesh;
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
    d.faces[f].cells = glm::ivec4(face.innerCell, deviceOuterCell(g, f), static_cast<int>(triangles.begin),
      static_cast<int>(triangles.end - triangles.begin) | (fs.folded(static_cast<std::uint32_t>(f)) ? SQ_FACE_FOLDED : 0));
  }
  d.cells.resize(mesh.cellCount());
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    const IndexRange entries = fs.cellFaceRange(c);
    d.cells[c] = glm::uvec4(static_cast<std::uint32_t>(mesh.cellOffsets[c]),
      static_cast<std::uint32_t>(mesh.cellShapes[c]) | static_cast<std::uint32_t>(fs.cellForm[c]) << 8, entries.begin,
      entries.end - entries.begin);
  }
}

// The tetrahedral layout; false (and `d` unchanged) where a face's triangle is not its inner
// cell's face as tetFaceTriangle makes it, which FaceSet's construction rules out.
bool fillTetrahedralLayout(const MeshGeometry& g, DeviceMesh& d)
{
  const FaceSet& fs = g.faces;
  const Mesh& mesh = g.mesh;
  const std::size_t cellCount = mesh.cellCount();
  // Whether VTK's faces wind into each cell, as FaceSet wound the triangles of the faces whose
  // inner cell it is: 0 out, 1 in, 2 not yet seen (the cell is no face's inner cell).
  std::vector<std::uint8_t> windsInward(cellCount, 2);
  std::vector<glm::uvec4> cells(cellCount, glm::uvec4(0u));
  for (std::size_t c = 0; c < cellCount; ++c)
  {
    if (fs.cellFaceRange(c).end > fs.cellFaceRange(c).begin)
    {
      const std::int32_t* v = mesh.cellVertices(c);
      cells[c] = glm::uvec4(std::uint32_t(v[0]), std::uint32_t(v[1]), std::uint32_t(v[2]), std::uint32_t(v[3]));
    }
  }
  std::vector<glm::uvec2> faces(fs.faces.size());
  for (std::size_t f = 0; f < fs.faces.size(); ++f)
  {
    const Face& face = fs.faces[f];
    const std::uint32_t begin = fs.cellFaceRange(static_cast<std::size_t>(face.innerCell)).begin;
    const glm::ivec4 entries(fs.cellFaces[begin], fs.cellFaces[begin + 1], fs.cellFaces[begin + 2], fs.cellFaces[begin + 3]);
    const int side = shared::tetSideOfFace(entries, static_cast<std::uint32_t>(f));
    const glm::uvec3 outward = shared::tetFaceTriangle(cells[face.innerCell], side);
    const glm::uvec3 t = fs.triangles[f];
    const std::uint8_t inward = t == outward ? 0 : (t == glm::uvec3(outward.z, outward.y, outward.x) ? 1 : 3);
    std::uint8_t& seen = windsInward[face.innerCell];
    if (inward == 3 || (seen != 2 && seen != inward))
    {
      return false;
    }
    seen = inward;
    faces[f] = glm::uvec2(static_cast<std::uint32_t>(face.innerCell) |
        (fs.folded(static_cast<std::uint32_t>(f)) ? SQ_TET_FACE_FOLDED : 0u),
      static_cast<std::uint32_t>(deviceOuterCell(g, f)));
  }
  for (std::size_t c = 0; c < cellCount; ++c)
  {
    cells[c] = shared::tetRecord(cells[c], windsInward[c] == 1, fs.cellForm[c]);
  }
  d.tetrahedralLayout = true;
  d.cells = std::move(cells);
  d.tetrahedralFaces = std::move(faces);
  if (!fs.cellFaceOffsets.empty())
  {
    d.tetrahedralCellFaces.assign(4 * cellCount, 0);
    for (std::size_t c = 0; c < cellCount; ++c)
    {
      const IndexRange entries = fs.cellFaceRange(c);
      std::copy(fs.cellFaces.begin() + entries.begin, fs.cellFaces.begin() + entries.end,
        d.tetrahedralCellFaces.begin() + static_cast<std::ptrdiff_t>(4 * c));
    }
  }
  return true;
}

} // namespace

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
  for (std::size_t c = 0; c < mesh.cellCount(); ++c)
  {
    if (fs.cellFaceRange(c).end > fs.cellFaceRange(c).begin)
    {
      d.shapeMask |= 1u << static_cast<std::uint32_t>(mesh.cellShapes[c]);
    }
  }
  if (!(fitsTetrahedralLayout(g) && fillTetrahedralLayout(g, d)))
  {
    fillGeneralLayout(g, d);
  }
  return d;
}

const BuildArray<std::int32_t>& DeviceMesh::cellFaceList(const FaceSet& faces) const
{
  return tetrahedralLayout && !tetrahedralCellFaces.empty() ? tetrahedralCellFaces : faces.cellFaces;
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
