#include "Macrocells.h"

#include "SqCompositing.h"
#include "SqShared.h"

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
  const int components = field.componentCount > 1 ? field.componentCount : 0;
  grid.componentRanges.assign(count * (components > 0 ? 4 : 0), glm::vec2(inf, -inf));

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
    glm::vec4 cmin(inf), cmax(-inf);
    for (int i = 0; i < n; ++i)
    {
      lo = glm::min(lo, mesh.points[ids[i]]);
      hi = glm::max(hi, mesh.points[ids[i]]);
      const std::size_t tuple = pointData ? static_cast<std::size_t>(ids[i]) : cell;
      const float v = field.values[tuple];
      if (std::isfinite(v)) // NaN scalars are transparent
      {
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
      for (int k = 0; k < components; ++k)
      {
        const float c = field.components[tuple][k];
        if (std::isfinite(c))
        {
          cmin[k] = std::min(cmin[k], c);
          cmax[k] = std::max(cmax[k], c);
        }
      }
    }
    if (!(vmin <= vmax) && components == 0)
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
          const std::size_t m = grid.index({ x, y, z });
          glm::vec2& r = grid.ranges[m];
          r.x = std::min(r.x, vmin);
          r.y = std::max(r.y, vmax);
          for (int k = 0; k < components; ++k)
          {
            glm::vec2& c = grid.componentRanges[m * 4 + k];
            c.x = std::min(c.x, cmin[k]);
            c.y = std::max(c.y, cmax[k]);
          }
        }
  }
  return grid;
}

glm::ivec3 MacrocellGrid::cellOf(const glm::dvec3& p) const
{
  // Shaders/SqCompositing.h, shared with the shaders.
  return glm::ivec3(shared::macrocellOf(p, lower, size, glm::dvec3(dims)));
}

namespace
{
// The least and the largest opacity value `tf` takes over the scalars [lo, hi]: over the table
// entries that range can interpolate between (StepTable::lookup clamps to the table and blends
// entries floor(x) and floor(x) + 1).
glm::vec2 opacityBounds(const TransferFunction& tf, float lo, float hi)
{
  const int last = static_cast<int>(tf.table.size()) - 1;
  const double span = tf.rangeMax - tf.rangeMin;
  const double scale = span > 0.0 ? last / span : 0.0;
  const double x0 = std::clamp((lo - tf.rangeMin) * scale, 0.0, static_cast<double>(last));
  const double x1 = std::clamp((hi - tf.rangeMin) * scale, 0.0, static_cast<double>(last));
  const int i0 = static_cast<int>(std::floor(x0));
  const int i1 = std::min(last, static_cast<int>(std::ceil(x1)));
  glm::vec2 bounds(tf.table[i0].a);
  for (int i = i0 + 1; i <= i1; ++i)
  {
    bounds.x = std::min(bounds.x, tf.table[i].a);
    bounds.y = std::max(bounds.y, tf.table[i].a);
  }
  return bounds;
}
} // namespace

void MacrocellGrid::assignStrides(const TransferFunction& tf)
{
  const bool multi = tf.mix != ComponentMix::One;
  if (multi && componentRanges.size() != 4 * ranges.size())
  {
    // Ranges of one component, which cannot say where the others are transparent: every
    // macrocell at the minimum step.
    strides.assign(ranges.size(), 1);
    return;
  }
  std::vector<float> spread(ranges.size(), -1.0f); // -1: empty
  float largest = 0.0f;
  for (std::size_t m = 0; m < ranges.size(); ++m)
  {
    // One component: the spread of its opacity over the range. Multi-component scalars: the
    // spread of the attenuation the mix adds up (mixComponentValues), bounded by the sum of the
    // components' spreads of attenuation, weighted, over their ranges; empty where none of the
    // components the mix reads opacity from has any.
    float amax = 0.0f, total = 0.0f;
    for (int k = 0; k < (multi ? 4 : 1); ++k)
    {
      // Dependent components read their opacity from the primary one (SQ_MIX_PRIMARY).
      const bool reads = !multi || (k < static_cast<int>(tf.components.size()) &&
        (tf.mix == ComponentMix::Independent ? tf.weights[k] > 0.0f : k == SQ_MIX_PRIMARY(static_cast<int>(tf.mix))));
      const glm::vec2 r = multi ? componentRanges[m * 4 + k] : ranges[m];
      if (!reads || !(r.x <= r.y))
      {
        continue;
      }
      const TransferFunction& f = multi ? tf.components[k] : tf;
      const float scale = multi ? (tf.mix == ComponentMix::Independent ? tf.weights[k] : 1.0f) / float(f.unitDistance) : 1.0f;
      const glm::vec2 bounds = opacityBounds(f, r.x, r.y) * scale;
      amax = std::max(amax, bounds.y);
      total += bounds.y - bounds.x;
    }
    if (amax > 0.0f)
    {
      spread[m] = total;
      largest = std::max(largest, total);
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
