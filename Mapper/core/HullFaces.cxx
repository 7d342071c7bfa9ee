#include "HullFaces.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "Parallel.h"

namespace sq
{
namespace
{

// A bounding volume hierarchy of points: each node's box and its points' range; a node with no
// children is a leaf of at most LeafPoints points.
struct PointNode
{
  glm::dvec3 lower, upper;
  std::uint32_t begin, end;
  std::uint32_t children; // index of the first of two children; 0 for a leaf
};

constexpr std::uint32_t LeafPoints = 8;

class PointHierarchy
{
public:
  explicit PointHierarchy(std::vector<glm::dvec3> points)
    : points_(std::move(points))
  {
    nodes_.reserve(2 * (points_.size() / LeafPoints + 1));
    nodes_.push_back(PointNode{});
    split(0, 0, static_cast<std::uint32_t>(points_.size()));
  }

  /// Whether a point lies beyond the plane normal . p = limit (normal . p > limit).
  bool anyBeyond(const glm::dvec3& normal, double limit) const
  {
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
      const PointNode& node = nodes_[stack[--top]];
      if (!(support(node, normal) > limit))
        continue;
      if (node.children == 0)
      {
        for (std::uint32_t i = node.begin; i < node.end; ++i)
          if (glm::dot(normal, points_[i]) > limit)
            return true;
        continue;
      }
      // The child reaching further along the normal is taken first: a point beyond is found
      // soonest there.
      const std::uint32_t a = node.children, b = node.children + 1;
      const bool aFirst = support(nodes_[a], normal) >= support(nodes_[b], normal);
      stack[top++] = aFirst ? b : a;
      stack[top++] = aFirst ? a : b;
    }
    return false;
  }

private:
  // The largest normal . p over a node's box.
  static double support(const PointNode& node, const glm::dvec3& normal)
  {
    const glm::dvec3 far = glm::max(normal * node.lower, normal * node.upper);
    return far.x + far.y + far.z;
  }

  // Node `index` over points [begin, end): its box, then its two halves at the median of its
  // longest axis (depth about log2(points / LeafPoints), far below the stack's 64).
  void split(std::uint32_t index, std::uint32_t begin, std::uint32_t end)
  {
    glm::dvec3 lower(points_[begin]), upper(points_[begin]);
    for (std::uint32_t i = begin + 1; i < end; ++i)
    {
      lower = glm::min(lower, points_[i]);
      upper = glm::max(upper, points_[i]);
    }
    nodes_[index] = PointNode{ lower, upper, begin, end, 0 };
    if (end - begin <= LeafPoints)
      return;
    const glm::dvec3 extent = upper - lower;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(points_.begin() + begin, points_.begin() + middle, points_.begin() + end,
      [axis](const glm::dvec3& p, const glm::dvec3& q) { return p[axis] < q[axis]; });
    const auto children = static_cast<std::uint32_t>(nodes_.size());
    nodes_[index].children = children;
    nodes_.push_back(PointNode{});
    nodes_.push_back(PointNode{});
    split(children, begin, middle);
    split(children + 1, middle, end);
  }

  std::vector<glm::dvec3> points_;
  std::vector<PointNode> nodes_;
};

// The boundary's vertices, each once.
std::vector<glm::dvec3> boundaryVertices(const Mesh& mesh, const FaceSet& faces)
{
  std::vector<std::uint8_t> onBoundary(mesh.pointCount(), 0);
  for (std::size_t f = 0; f < faces.faces.size(); ++f)
  {
    if (faces.faces[f].outerCell >= 0)
      continue;
    const IndexRange range = faces.triangleRange(static_cast<std::uint32_t>(f));
    for (std::uint32_t t = range.begin; t < range.end; ++t)
      for (int k = 0; k < 3; ++k)
        onBoundary[faces.triangles[t][k]] = 1;
  }
  std::vector<glm::dvec3> vertices;
  for (std::size_t p = 0; p < onBoundary.size(); ++p)
    if (onBoundary[p])
      vertices.push_back(mesh.points[p]);
  return vertices;
}

} // namespace

BuildArray<std::uint64_t> findHullFaces(
  const Mesh& mesh, const FaceSet& faces, double tolerance, const BuildProgress& progress)
{
  BuildArray<std::uint64_t> bits;
  if (faces.statistics.nonManifoldFaces > 0 || faces.statistics.boundaryFaces == 0)
    return bits;
  const PointHierarchy hierarchy(boundaryVertices(mesh, faces));
  const std::size_t count = faces.faces.size();
  bits.resize((count + 63) / 64);
  std::fill(bits.begin(), bits.end(), 0u);
  std::atomic<std::size_t> onHull{ 0 };
  // Chunks of whole 64-bit words: each word is written by one chunk.
  forEachChunk(count, 64 * 256, progress, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::size_t found = 0;
    for (std::size_t f = begin; f < end; ++f)
    {
      if (faces.faces[f].outerCell >= 0)
        continue;
      bool hull = true;
      const IndexRange range = faces.triangleRange(static_cast<std::uint32_t>(f));
      for (std::uint32_t t = range.begin; t < range.end && hull; ++t)
      {
        const glm::dvec3 normal = triangleNormal(mesh, faces.triangles[t]);
        const double length = glm::length(normal);
        // A triangle of no area has no plane to decide by.
        if (!(length > 0.0) || !std::isfinite(length))
        {
          hull = false;
          break;
        }
        const glm::dvec3 unit = normal / length;
        hull = !hierarchy.anyBeyond(unit, glm::dot(unit, mesh.points[faces.triangles[t].x]) + tolerance);
      }
      if (hull)
      {
        bits[f >> 6] |= std::uint64_t(1) << (f & 63u);
        ++found;
      }
    }
    onHull += found;
  });
  if (onHull == 0)
    bits.clear();
  return bits;
}

} // namespace sq
