#include "ReferenceRenderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "CellGeometry.h"
#include "PreIntegration.h"

#include <atomic>
#include <thread>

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

  /// Every cell listed in a bin that the segment [t0, t1] of `ray` passes through (a 3D DDA
  /// over the bins, Amanatides and Woo 1987; each cell once, in no particular order). A cell
  /// the segment meets has a point of it in its bounding box, so in that point's bin.
  void cellsAlong(const Ray& ray, double t0, double t1, std::vector<std::int32_t>& cells,
    std::vector<std::uint32_t>& stamp, std::uint32_t mark) const
  {
    cells.clear();
    if (cellsOfBin_.empty() || !(t1 >= t0))
      return;
    int b[3], stepOf[3];
    double tNext[3], tDelta[3];
    binRange(ray.origin + t0 * ray.direction, b);
    for (int a = 0; a < 3; ++a)
    {
      const double d = ray.direction[a];
      const double side = 1.0 / binScale_[a];
      stepOf[a] = d > 0.0 ? 1 : d < 0.0 ? -1 : 0;
      if (stepOf[a] == 0)
      {
        tNext[a] = tDelta[a] = std::numeric_limits<double>::max();
        continue;
      }
      const double boundary = lower_[a] + (b[a] + (stepOf[a] > 0 ? 1 : 0)) * side;
      tNext[a] = (boundary - ray.origin[a]) / d;
      tDelta[a] = side / std::abs(d);
    }
    while (true)
    {
      for (std::int32_t c : cellsOfBin_[index(b[0], b[1], b[2])])
      {
        if (stamp[c] != mark)
        {
          stamp[c] = mark;
          cells.push_back(c);
        }
      }
      const int a = tNext[0] < tNext[1] ? (tNext[0] < tNext[2] ? 0 : 2) : (tNext[1] < tNext[2] ? 1 : 2);
      if (tNext[a] > t1)
        break;
      b[a] += stepOf[a];
      if (b[a] < 0 || b[a] >= bins_[a])
        break;
      tNext[a] += tDelta[a];
    }
  }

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

// The stretch [tEnter, tExit] of `ray` (from its origin to its far distance) inside the box
// [lower, upper], by slabs in double; false (tExit < tEnter) when it misses. The reference's own,
// not the traversal's clipRayToBox.
bool raySpanInBox(const Ray& ray, const glm::dvec3& lower, const glm::dvec3& upper, double& tEnter, double& tExit)
{
  tEnter = 0.0;
  tExit = ray.farDistance;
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
  return tEnter <= tExit;
}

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
      // The ray's stretch inside the cells' bounding box grown by the tolerance.
      double tEnter, tExit;
      raySpanInBox(ray, locator.lower() - tolerance, locator.upper() + tolerance, tEnter, tExit);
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

namespace
{

// Where the ray is inside cell `c`, by clipping with the planes of its faces (a quad's plane:
// Newell's normal through its centroid), oriented outward by the cell's signed volume.
bool clipToCell(const Mesh& mesh, std::int32_t c, const Ray& ray, double& t0, double& t1)
{
  const CellShape shape = mesh.cellShapes[c];
  glm::dvec3 v[8];
  const std::int32_t* ids = mesh.cellVertices(c);
  for (int k = 0; k < vertexCount(shape); ++k)
    v[k] = mesh.points[ids[k]];
  const double orientation = signedCellVolume(shape, v) > 0.0 ? 1.0 : -1.0;
  const CellFaceTable& table = cellFaceTable(shape);
  t0 = -std::numeric_limits<double>::max();
  t1 = std::numeric_limits<double>::max();
  for (int f = 0; f < table.faceCount; ++f)
  {
    const int n = table.faceSize[f];
    glm::dvec3 normal(0.0), centroid(0.0);
    for (int k = 0; k < n; ++k)
    {
      const glm::dvec3& a = v[table.faces[f][k]];
      const glm::dvec3& b = v[table.faces[f][(k + 1) % n]];
      normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
      centroid += a / static_cast<double>(n);
    }
    normal *= orientation;
    const double along = glm::dot(normal, ray.direction);
    const double offset = glm::dot(normal, ray.origin - centroid); // > 0: outside this plane
    if (along == 0.0)
    {
      if (offset > 0.0)
        return false;
      continue;
    }
    const double t = -offset / along;
    if (along > 0.0)
      t1 = std::min(t1, t);
    else
      t0 = std::max(t0, t);
  }
  return t0 < t1;
}

// The cell's scalar at p in double: barycentric in tetrahedra, the inverse map elsewhere.
double scalarInCell(const Mesh& mesh, const ScalarField& field, std::int32_t c, const glm::dvec3& p)
{
  if (field.centering == ScalarCentering::Cell)
    return field.values[c];
  const CellShape shape = mesh.cellShapes[c];
  glm::dvec3 v[8];
  const std::int32_t* ids = mesh.cellVertices(c);
  for (int k = 0; k < vertexCount(shape); ++k)
    v[k] = mesh.points[ids[k]];
  double w[8];
  if (shape == CellShape::Tetrahedron)
  {
    const glm::dvec3 rst = glm::inverse(glm::dmat3(v[1] - v[0], v[2] - v[0], v[3] - v[0])) * (p - v[0]);
    w[0] = 1.0 - rst.x - rst.y - rst.z;
    w[1] = rst.x;
    w[2] = rst.y;
    w[3] = rst.z;
  }
  else
  {
    shapeFunctions(shape, parametricCoordinates(shape, v, p, parametricCenter(shape)).pcoords, w);
  }
  double value = 0.0;
  for (int k = 0; k < vertexCount(shape); ++k)
    value += w[k] * static_cast<double>(field.values[ids[k]]);
  return value;
}

// Composites, front to back in double, the stretch of length `length` along which the scalar
// goes linearly from s0 to s1: one linear piece per table interval crossed.
void integrateLinearStretch(const TransferFunction& tf, double s0, double s1, double length, glm::dvec4& color)
{
  const int last = static_cast<int>(tf.table.size()) - 1;
  const double span = tf.rangeMax - tf.rangeMin;
  const double scale = span > 0.0 ? last / span : 0.0;
  const double x0 = std::clamp((s0 - tf.rangeMin) * scale, 0.0, static_cast<double>(last));
  const double x1 = std::clamp((s1 - tf.rangeMin) * scale, 0.0, static_cast<double>(last));
  auto at = [&](double x) {
    const int i = std::min(static_cast<int>(x), last - 1);
    const glm::dvec4 a(tf.table[i]), b(tf.table[i + 1]);
    const glm::dvec4 e = a + (x - i) * (b - a);
    return glm::dvec4(glm::dvec3(e), e.a / tf.unitDistance);
  };
  auto piece = [&](double xa, double xb, double l) {
    const glm::dvec4 va = at(xa), vb = at(xb);
    const double a = va.w * l, b = vb.w * l;
    const double transparency = std::exp(-0.5 * (a + b));
    const glm::dvec3 emission =
      glm::dvec3(va) - glm::dvec3(vb) * transparency + (glm::dvec3(vb) - glm::dvec3(va)) * preIntegralM(a, b);
    const double remaining = 1.0 - color.a;
    color += glm::dvec4(remaining * emission, remaining * (1.0 - transparency));
  };
  if (x0 == x1)
  {
    piece(x0, x1, length);
    return;
  }
  // Breakpoints: the whole table coordinates strictly between x0 and x1.
  const double step = x1 > x0 ? 1.0 : -1.0;
  double xa = x0;
  double next = x1 > x0 ? std::floor(x0) + 1.0 : std::ceil(x0) - 1.0;
  while (true)
  {
    const bool final = x1 > x0 ? next >= x1 : next <= x1;
    const double xb = final ? x1 : next;
    piece(xa, xb, length * (xb - xa) / (x1 - x0));
    if (final)
      return;
    xa = xb;
    next += step;
  }
}

} // namespace

ReferenceImage renderExactReference(const Mesh& mesh, const ScalarField& field,
  const TransferFunction& transferFunction, const RenderRequest& request)
{
  ReferenceImage image;
  image.width = request.camera.width;
  image.height = request.camera.height;
  image.rgba.assign(static_cast<std::size_t>(image.width) * image.height, glm::dvec4(0.0));
  image.ambiguity.assign(image.rgba.size(), 0.0);
  const CellLocator locator(mesh);
  constexpr int CurvedPieces = 32;
  std::atomic<int> nextRow{ 0 };
  std::atomic<std::uint64_t> segments{ 0 };
  auto work = [&]() {
    std::vector<std::int32_t> candidates;
    std::vector<std::uint32_t> stamp(mesh.cellCount(), 0);
    std::uint32_t mark = 0;
    struct Stretch
    {
      double t0, t1;
      std::int32_t cell;
    };
    std::vector<Stretch> stretches;
    std::uint64_t count = 0;
    for (int y = nextRow++; y < image.height; y = nextRow++)
    {
      for (int x = 0; x < image.width; ++x)
      {
        const Ray ray = request.camera.pixelRay(x, y);
        double tEnter, tExit;
        if (!raySpanInBox(ray, locator.lower(), locator.upper(), tEnter, tExit))
          continue;
        locator.cellsAlong(ray, tEnter, tExit, candidates, stamp, ++mark);
        stretches.clear();
        for (std::int32_t c : candidates)
        {
          double t0, t1;
          if (clipToCell(mesh, c, ray, t0, t1))
          {
            t0 = std::max(t0, tEnter);
            t1 = std::min(t1, tExit);
            if (t1 > t0)
              stretches.push_back({ t0, t1, c });
          }
        }
        std::sort(stretches.begin(), stretches.end(), [](const Stretch& a, const Stretch& b) { return a.t0 < b.t0; });
        glm::dvec4 color(0.0);
        double reached = tEnter; // overlapping cells (folds) are counted once
        for (const Stretch& s : stretches)
        {
          const double from = std::max(s.t0, reached);
          if (!(s.t1 > from))
            continue;
          ++count;
          const int pieces = field.centering == ScalarCentering::Point && mesh.cellShapes[s.cell] != CellShape::Tetrahedron
            ? CurvedPieces : 1;
          double ta = from;
          double va = scalarInCell(mesh, field, s.cell, ray.origin + ta * ray.direction);
          for (int i = 1; i <= pieces; ++i)
          {
            const double tb = from + (s.t1 - from) * i / pieces;
            const double vb = scalarInCell(mesh, field, s.cell, ray.origin + tb * ray.direction);
            if (std::isfinite(va) && std::isfinite(vb)) // NaN scalars are transparent
              integrateLinearStretch(transferFunction, va, vb, tb - ta, color);
            ta = tb;
            va = vb;
          }
          reached = s.t1;
        }
        image.rgba[static_cast<std::size_t>(y) * image.width + x] = color;
      }
    }
    segments += count;
  };
  std::vector<std::thread> workers;
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 1; i < threads; ++i)
    workers.emplace_back(work);
  work();
  for (std::thread& t : workers)
    t.join();
  image.samples = segments;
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

double lowPassRmse(const std::vector<double>& error, int width, int height, int channels, int radius)
{
  // Separable box: rows, then columns, each a running sum over the pixels inside the image.
  const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  const std::size_t c = static_cast<std::size_t>(channels);
  if (error.size() != w * h * c || error.empty())
    return 0.0;
  auto boxAlong = [&](const std::vector<double>& in, std::size_t count, std::size_t lines, std::size_t stride,
                    std::size_t lineStride) {
    std::vector<double> out(in.size(), 0.0);
    for (std::size_t line = 0; line < lines; ++line)
      for (std::size_t k = 0; k < c; ++k)
        for (std::size_t i = 0; i < count; ++i)
        {
          const std::size_t from = i >= std::size_t(radius) ? i - radius : 0;
          const std::size_t to = std::min(count - 1, i + radius);
          double sum = 0.0;
          for (std::size_t j = from; j <= to; ++j)
            sum += in[line * lineStride + j * stride + k];
          out[line * lineStride + i * stride + k] = sum / double(to - from + 1);
        }
    return out;
  };
  const std::vector<double> rows = boxAlong(error, w, h, c, w * c);
  const std::vector<double> both = boxAlong(rows, h, w, w * c, c);
  double sum = 0.0;
  for (double e : both)
    sum += e * e;
  return std::sqrt(sum / double(both.size()));
}

std::vector<double> rgbaError(const std::vector<glm::vec4>& image, const std::vector<glm::dvec4>& reference)
{
  std::vector<double> error(4 * std::min(image.size(), reference.size()));
  for (std::size_t i = 0; i < error.size() / 4; ++i)
    for (int k = 0; k < 4; ++k)
      error[4 * i + k] = double(image[i][k]) - reference[i][k];
  return error;
}

} // namespace sq
