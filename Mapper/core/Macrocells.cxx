#include "Macrocells.h"

#include "SqCompositing.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sq
{

MacrocellGrid MacrocellGrid::build(const MeshGeometry& geometry, const ScalarField& field)
{
  MacrocellGrid grid;
  const glm::dvec3 extent = geometry.boundsUpper - geometry.boundsLower;
  const double side = 4.0 * geometry.meanCellSize;
  for (int axis = 0; axis < 3; ++axis)
  {
    const double n = side > 0.0 ? std::ceil(extent[axis] / side) : 1.0;
    grid.dims[axis] = static_cast<int>(std::clamp(n, 1.0, 128.0));
    grid.size[axis] = extent[axis] > 0.0 ? extent[axis] / grid.dims[axis] : 1.0;
  }
  grid.lower = geometry.boundsLower;
  const std::size_t count = static_cast<std::size_t>(grid.dims.x) * grid.dims.y * grid.dims.z;
  const float inf = std::numeric_limits<float>::infinity();
  grid.ranges.assign(count, glm::vec2(inf, -inf));

  const Mesh& mesh = geometry.mesh;
  const double tolerance = geometry.faceTolerance();
  const bool pointData = field.centering == ScalarCentering::Point;
  for (std::size_t cell = 0; cell < mesh.cellCount(); ++cell)
  {
    if (!geometry.faces.cellRendered[cell])
    {
      continue;
    }
    const std::int32_t* ids = mesh.cellVertices(cell);
    const int n = static_cast<int>(mesh.cellOffsets[cell + 1] - mesh.cellOffsets[cell]);
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    float vmin = inf, vmax = -inf;
    for (int i = 0; i < n; ++i)
    {
      lo = glm::min(lo, mesh.points[ids[i]]);
      hi = glm::max(hi, mesh.points[ids[i]]);
      const float v = pointData ? field.values[ids[i]] : field.values[cell];
      if (std::isfinite(v)) // NaN scalars are transparent
      {
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
    }
    if (!(vmin <= vmax))
    {
      continue;
    }
    // Every value inside the cell is a convex combination of its vertex values (barycentric,
    // trilinear), so [vmin, vmax] bounds the cell; the cell's box bounds where it lies. The box
    // shrunk by the face tolerance: a cell that only touches a macrocell with a face lends it
    // no range (a sample on that face takes the same value from the cell on the other side).
    const glm::dvec3 inset = glm::min(glm::dvec3(tolerance), 0.5 * (hi - lo));
    const glm::ivec3 a = grid.cellOf(lo + inset);
    const glm::ivec3 b = grid.cellOf(hi - inset);
    for (int z = a.z; z <= b.z; ++z)
      for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x)
        {
          glm::vec2& r = grid.ranges[grid.index({ x, y, z })];
          r.x = std::min(r.x, vmin);
          r.y = std::max(r.y, vmax);
        }
  }
  return grid;
}

glm::ivec3 MacrocellGrid::cellOf(const glm::dvec3& p) const
{
  // Shaders/SqCompositing.h, shared with the shaders.
  return glm::ivec3(shared::macrocellOf(p, lower, size, glm::dvec3(dims)));
}

void MacrocellGrid::assignStrides(const TransferFunction& tf)
{
  if (tf.mix != ComponentMix::One)
  {
    // Multi-component scalars: the ranges are of one component, which cannot say where the
    // others are transparent. Every macrocell is sampled at the minimum step, none skipped.
    strides.assign(ranges.size(), 1);
    return;
  }
  const int last = static_cast<int>(tf.table.size()) - 1;
  const double span = tf.rangeMax - tf.rangeMin;
  const double scale = span > 0.0 ? last / span : 0.0;
  // The table entries a scalar range can interpolate between: StepTable::lookup clamps to the
  // table and blends entries floor(x) and floor(x) + 1.
  auto entryRange = [&](float lo, float hi, int& i0, int& i1) {
    const double x0 = std::clamp((lo - tf.rangeMin) * scale, 0.0, static_cast<double>(last));
    const double x1 = std::clamp((hi - tf.rangeMin) * scale, 0.0, static_cast<double>(last));
    i0 = static_cast<int>(std::floor(x0));
    i1 = std::min(last, static_cast<int>(std::ceil(x1)));
  };
  std::vector<float> spread(ranges.size(), -1.0f); // -1: empty
  float largest = 0.0f;
  for (std::size_t m = 0; m < ranges.size(); ++m)
  {
    const glm::vec2 r = ranges[m];
    if (!(r.x <= r.y))
    {
      continue;
    }
    int i0, i1;
    entryRange(r.x, r.y, i0, i1);
    float amin = tf.table[i0].a, amax = amin;
    for (int i = i0 + 1; i <= i1; ++i)
    {
      amin = std::min(amin, tf.table[i].a);
      amax = std::max(amax, tf.table[i].a);
    }
    if (amax > 0.0f)
    {
      spread[m] = amax - amin;
      largest = std::max(largest, spread[m]);
    }
  }
  strides.assign(ranges.size(), Empty);
  for (std::size_t m = 0; m < ranges.size(); ++m)
  {
    if (spread[m] < 0.0f)
    {
      continue;
    }
    int stride = 1;
    while (stride < MaxStride && 2.0f * stride * spread[m] <= largest)
    {
      stride *= 2;
    }
    strides[m] = static_cast<std::uint8_t>(stride);
  }
}

std::vector<std::size_t> MacrocellGrid::strideHistogram() const
{
  std::vector<std::size_t> histogram(MaxStride + 1, 0);
  for (std::uint8_t s : strides)
  {
    ++histogram[s];
  }
  return histogram;
}

} // namespace sq

namespace sq
{

const MacrocellGrid& MacrocellCache::update(
  const MeshGeometry& geometry, const ScalarField& field, const TransferFunction& tf)
{
  if (!rangesValid_)
  {
    grid_ = MacrocellGrid::build(geometry, field);
    rangesValid_ = true;
    stridesValid_ = false;
    ++rangeBuilds_;
  }
  if (!stridesValid_)
  {
    grid_.assignStrides(tf);
    stridesValid_ = true;
    ++strideBuilds_;
  }
  return grid_;
}

} // namespace sq
