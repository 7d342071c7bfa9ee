#include "ReferenceRenderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "CellGeometry.h"

namespace sq
{

namespace
{

// Point location by brute force over a bin grid: each cell is listed in every bin its bounding
// box overlaps, so the cell holding a point is among the cells of the point's bin.
class CellLocator
{
public:
  explicit CellLocator(const Mesh& mesh)
    : mesh_(mesh)
  {
    lower_ = glm::dvec3(std::numeric_limits<double>::max());
    upper_ = -lower_;
    std::vector<std::size_t> kept;
    for (std::size_t c = 0; c < mesh.cellCount(); ++c)
    {
      glm::dvec3 v[8];
      vertices(c, v);
      const CellShape shape = mesh.cellShapes[c];
      const double length = cellLengthScale(shape, v);
      // Zero volume to double precision (the backends' threshold is 1e-12 L^3, FaceSet.cxx):
      // such a cell holds no point of its own.
      if (!(std::abs(signedCellVolume(shape, v)) > 1e-12 * length * length * length))
      {
        continue;
      }
      kept.push_back(c);
      for (int k = 0; k < vertexCount(shape); ++k)
      {
        lower_ = glm::min(lower_, v[k]);
        upper_ = glm::max(upper_, v[k]);
      }
    }
    if (kept.empty())
    {
      lower_ = upper_ = glm::dvec3(0.0);
      return;
    }
    const glm::dvec3 size = glm::max(upper_ - lower_, glm::dvec3(1e-300));
    const double binSize = std::cbrt(size.x * size.y * size.z / static_cast<double>(kept.size()));
    for (int a = 0; a < 3; ++a)
    {
      bins_[a] = std::clamp(static_cast<int>(size[a] / std::max(binSize, 1e-300)), 1, 160);
      binScale_[a] = bins_[a] / size[a];
    }
    cellsOfBin_.assign(static_cast<std::size_t>(bins_[0]) * bins_[1] * bins_[2], {});
    // The backends' definition of "on a face" (MeshGeometry::faceTolerance): within 1e-6 of
    // the bounding-box diagonal. A point that close to a cell belongs to it (closed cells).
    tolerance_ = 1e-6 * glm::length(upper_ - lower_);
    const double slack = 2.0 * tolerance_;
    for (std::size_t c : kept)
    {
      glm::dvec3 v[8];
      vertices(c, v);
      glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
      for (int k = 0; k < vertexCount(mesh.cellShapes[c]); ++k)
      {
        lo = glm::min(lo, v[k]);
        hi = glm::max(hi, v[k]);
      }
      int b0[3], b1[3];
      binRange(lo - slack, b0);
      binRange(hi + slack, b1);
      for (int k = b0[2]; k <= b1[2]; ++k)
        for (int j = b0[1]; j <= b1[1]; ++j)
          for (int i = b0[0]; i <= b1[0]; ++i)
            cellsOfBin_[index(i, j, k)].push_back(static_cast<std::int32_t>(c));
    }
  }

  const glm::dvec3& lower() const { return lower_; }
  const glm::dvec3& upper() const { return upper_; }
  double tolerance() const { return tolerance_; }

  /// The cell holding `p` (the one `p` lies deepest in where several touch it) and the
  /// interpolation weights at `p`; -1 outside every cell.
  std::int32_t locate(const glm::dvec3& p, double* weights, double* deepest = nullptr) const
  {
    if (deepest)
      *deepest = -std::numeric_limits<double>::max();
    if (cellsOfBin_.empty() || glm::any(glm::lessThan(p, lower_ - tolerance_)) ||
      glm::any(glm::greaterThan(p, upper_ + tolerance_)))
    {
      return -1;
    }
    int b[3];
    binRange(p, b);
    std::int32_t best = -1;
    double bestDepth = -std::numeric_limits<double>::max();
    double w[8];
    for (std::int32_t c : cellsOfBin_[index(b[0], b[1], b[2])])
    {
      double depth;
      if (contains(c, p, w, depth) && depth > bestDepth)
      {
        best = c;
        bestDepth = depth;
        std::copy(w, w + 8, weights);
      }
    }
    if (deepest)
      *deepest = bestDepth;
    return best;
  }

private:
  void vertices(std::size_t c, glm::dvec3* v) const
  {
    const std::int32_t* ids = mesh_.cellVertices(c);
    for (int k = 0; k < vertexCount(mesh_.cellShapes[c]); ++k)
      v[k] = mesh_.points[ids[k]];
  }

  void binRange(const glm::dvec3& p, int* b) const
  {
    for (int a = 0; a < 3; ++a)
      b[a] = std::clamp(static_cast<int>((p[a] - lower_[a]) * binScale_[a]), 0, bins_[a] - 1);
  }

  std::size_t index(int i, int j, int k) const
  {
    return (static_cast<std::size_t>(k) * bins_[1] + j) * bins_[0] + i;
  }

  // True when p is in cell c or within the tolerance of it. `depth` is how far inside (a
  // distance for tetrahedra, parametric units otherwise), for choosing between cells that
  // share a face.
  bool contains(std::int32_t c, const glm::dvec3& p, double* w, double& depth) const
  {
    glm::dvec3 v[8];
    vertices(c, v);
    const CellShape shape = mesh_.cellShapes[c];
    if (shape == CellShape::Tetrahedron)
    {
      // Barycentric coordinates in double; the orientation does not matter. Barycentric
      // coordinate i over the length of its gradient is the signed distance to face i.
      const glm::dmat3 toBarycentric = glm::transpose(glm::inverse(glm::dmat3(v[1] - v[0], v[2] - v[0], v[3] - v[0])));
      const glm::dvec3 rst = glm::transpose(toBarycentric) * (p - v[0]);
      w[0] = 1.0 - rst.x - rst.y - rst.z;
      w[1] = rst.x;
      w[2] = rst.y;
      w[3] = rst.z;
      const glm::dvec3 gradients[4] = { -(toBarycentric[0] + toBarycentric[1] + toBarycentric[2]),
        toBarycentric[0], toBarycentric[1], toBarycentric[2] };
      depth = std::numeric_limits<double>::max();
      for (int k = 0; k < 4; ++k)
        depth = std::min(depth, w[k] / glm::length(gradients[k]));
      return depth >= -tolerance_;
    }
    // Other shapes: invert the cell's map; the clamped parametric point maps back onto p only
    // when p is inside.
    const ParametricResult inverse =
      parametricCoordinates(shape, v, p, parametricCenter(shape));
    shapeFunctions(shape, inverse.pcoords, w);
    glm::dvec3 mapped(0.0);
    for (int k = 0; k < vertexCount(shape); ++k)
      mapped += w[k] * v[k];
    if (glm::length(mapped - p) > tolerance_)
    {
      return false;
    }
    const glm::dvec3& r = inverse.pcoords;
    depth = std::min({ r.x, r.y, r.z, 1.0 - r.z });
    depth = shape == CellShape::Wedge ? std::min(depth, 1.0 - r.x - r.y)
                                          : std::min({ depth, 1.0 - r.x, 1.0 - r.y });
    return true;
  }

  const Mesh& mesh_;
  glm::dvec3 lower_, upper_;
  double tolerance_ = 0.0;
  int bins_[3] = { 1, 1, 1 };
  double binScale_[3] = { 1, 1, 1 };
  std::vector<std::vector<std::int32_t>> cellsOfBin_;
};

// The per-step table of TransferFunction.h in double: each entry's opacity becomes the opacity
// of one step, 1 - exp(-a step / unitDistance), and entries are interpolated linearly.
struct ReferenceTable
{
  ReferenceTable(const TransferFunction& tf, double step)
    : rangeMin(tf.rangeMin)
  {
    for (const glm::vec4& e : tf.table)
      entries.emplace_back(e.r, e.g, e.b, 1.0 - std::exp(-static_cast<double>(e.a) * step / tf.unitDistance));
    const double span = tf.rangeMax - tf.rangeMin;
    scale = span > 0.0 ? (entries.size() - 1) / span : 0.0;
  }

  glm::dvec4 lookup(double value) const
  {
    const double last = static_cast<double>(entries.size() - 1);
    const double x = std::clamp((value - rangeMin) * scale, 0.0, last);
    const std::size_t i = static_cast<std::size_t>(x);
    const std::size_t j = std::min(i + 1, entries.size() - 1);
    return entries[i] + (x - static_cast<double>(i)) * (entries[j] - entries[i]);
  }

  std::vector<glm::dvec4> entries;
  double rangeMin;
  double scale;
};

template <class A, class B>
RgbaDifference difference(const std::vector<A>& image, const std::vector<B>& reference, double threshold,
  const std::vector<double>* ambiguity = nullptr)
{
  RgbaDifference d;
  double sumSquares = 0.0;
  const std::size_t n = std::min(image.size(), reference.size());
  for (std::size_t i = 0; i < n; ++i)
  {
    bool over = false;
    bool finite = true;
    for (int k = 0; k < 4; ++k)
    {
      const double a = image[i][k];
      finite = finite && std::isfinite(a);
      const double e = std::abs(a - static_cast<double>(reference[i][k]));
      d.maxAbs = std::max(d.maxAbs, std::isfinite(e) ? e : std::numeric_limits<double>::infinity());
      sumSquares += std::isfinite(e) ? e * e : 1.0;
      const double allowance = ambiguity ? (*ambiguity)[i] : 0.0;
      over = over || !(e <= threshold + allowance);
      d.maxBeyondAmbiguity = std::max(d.maxBeyondAmbiguity,
        std::isfinite(e) ? std::max(0.0, e - allowance) : std::numeric_limits<double>::infinity());
    }
    d.pixelsOver += over;
    d.nonFinite += !finite;
  }
  d.rmse = n ? std::sqrt(sumSquares / (4.0 * n)) : 0.0;
  if (image.size() != reference.size())
  {
    d.maxAbs = std::numeric_limits<double>::infinity();
  }
  return d;
}

} // namespace

ReferenceImage renderReference(const Mesh& mesh, const ScalarField& field,
  const TransferFunction& transferFunction, const RenderRequest& request)
{
  ReferenceImage image;
  image.width = request.camera.width;
  image.height = request.camera.height;
  image.rgba.assign(static_cast<std::size_t>(image.width) * image.height, glm::dvec4(0.0));
  image.ambiguity.assign(image.rgba.size(), 0.0);
  const CellLocator locator(mesh);
  const ReferenceTable table(transferFunction, request.step);
  const bool pointData = field.centering == ScalarCentering::Point;
  const double tolerance = locator.tolerance();
  // The scalar at p, NaN outside the mesh.
  auto valueAt = [&](const glm::dvec3& p, double* depth) {
    double w[8];
    const std::int32_t cell = locator.locate(p, w, depth);
    if (cell < 0)
      return std::numeric_limits<double>::quiet_NaN();
    if (!pointData)
      return static_cast<double>(field.values[cell]);
    double value = 0.0;
    const std::int32_t* ids = mesh.cellVertices(cell);
    for (int v = 0; v < vertexCount(mesh.cellShapes[cell]); ++v)
      value += w[v] * static_cast<double>(field.values[ids[v]]);
    return value;
  };
  // A jump: outside on one side only, or (cell data) values apart by more than 1e-3 of the
  // range, far above what point data changes over 3 tolerances.
  const double jump = 1e-3 * std::max(field.rangeMax - field.rangeMin, 1e-300);
  for (int y = 0; y < image.height; ++y)
  {
    for (int x = 0; x < image.width; ++x)
    {
      const Ray ray = request.camera.pixelRay(x, y);
      // The ray's stretch inside the cells' bounding box grown by the tolerance (a slab test).
      const glm::dvec3 lower = locator.lower() - tolerance, upper = locator.upper() + tolerance;
      double tEnter = 0.0, tExit = ray.farDistance;
      for (int a = 0; a < 3; ++a)
      {
        if (ray.direction[a] == 0.0)
        {
          if (ray.origin[a] < lower[a] || ray.origin[a] > upper[a])
            tExit = -1.0;
          continue;
        }
        double t0 = (lower[a] - ray.origin[a]) / ray.direction[a];
        double t1 = (upper[a] - ray.origin[a]) / ray.direction[a];
        if (t0 > t1)
          std::swap(t0, t1);
        tEnter = std::max(tEnter, t0);
        tExit = std::min(tExit, t1);
      }
      glm::dvec4 color(0.0);
      for (std::int64_t k = static_cast<std::int64_t>(std::ceil(tEnter / request.step));; ++k)
      {
        const double t = static_cast<double>(k) * request.step;
        if (!(t <= tExit))
          break;
        const glm::dvec3 p = ray.origin + t * ray.direction;
        double depth = 0.0;
        const double value = valueAt(p, &depth);
        if (std::isnan(value) && depth == -std::numeric_limits<double>::max())
          continue; // in no cell
        ++image.samples;
        if (depth < tolerance)
        {
          // Near a face: ambiguous when a point 2 tolerances away, along an axis, is outside or
          // takes another value.
          double opacity = std::isfinite(value) ? table.lookup(value).a : 0.0;
          bool ambiguous = false;
          for (int a = 0; a < 6; ++a)
          {
            glm::dvec3 q = p;
            q[a / 2] += (a % 2 ? 2.0 : -2.0) * tolerance;
            double unused;
            const double other = valueAt(q, &unused);
            if (std::isnan(other) != std::isnan(value) || std::abs(other - value) > jump)
            {
              ambiguous = true;
              if (std::isfinite(other))
                opacity = std::max(opacity, table.lookup(other).a);
            }
          }
          if (ambiguous)
          {
            ++image.ambiguousSamples;
            image.ambiguity[static_cast<std::size_t>(y) * image.width + x] += opacity;
          }
        }
        if (!std::isfinite(value))
          continue; // NaN scalars are transparent, as in the backends
        const glm::dvec4 entry = table.lookup(value);
        const double weight = (1.0 - color.a) * entry.a;
        color += glm::dvec4(weight * glm::dvec3(entry), weight);
        if (color.a >= request.earlyTerminationOpacity)
          break;
      }
      image.rgba[static_cast<std::size_t>(y) * image.width + x] = color;
    }
  }
  return image;
}

RgbaDifference compareRgba(
  const std::vector<glm::vec4>& image, const std::vector<glm::dvec4>& reference, double threshold)
{
  return difference(image, reference, threshold);
}

RgbaDifference compareRgba(
  const std::vector<glm::vec4>& image, const std::vector<glm::vec4>& other, double threshold)
{
  return difference(image, other, threshold);
}

RgbaDifference compareToReference(
  const std::vector<glm::vec4>& image, const ReferenceImage& reference, double threshold)
{
  return difference(image, reference.rgba, threshold, &reference.ambiguity);
}

} // namespace sq
