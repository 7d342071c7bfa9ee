// The scalar value at a point inside a known cell (Documentation/ARCHITECTURE.md, "The traversal
// methods and what they guarantee").
//
// Segment query takes many samples in one cell, so the sampler is set up once per cell (on the
// first value asked in it) and then evaluated per sample: a tetrahedron's linear field becomes
// value = f0 + g . (p - x0); a parallelepiped's or a straight prism's parametric point is linear
// in p; another hexahedron or wedge, or a pyramid, keeps its map in monomials and warm-starts
// Newton's iteration from the previous samples' parametric coordinates. On small meshes the
// tetrahedra's and the affine cells' setups are kept between frames (LinearTetrahedron,
// AffineCell) and a sampler copies them instead.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "CellGeometry.h"
#include "Mesh.h"
#include "SqInterpolation.h"

namespace sq
{

template <ScalarCentering Centering>
class CellSampler;

/// A tetrahedron's linear interpolant of point data, value = cornerValue + gradient . (p -
/// corner) clamped to low .. high: what a sampler sets up at each tetrahedron a ray enters.
/// Small meshes keep every tetrahedron's between frames (EmbreeBackend::setUpCellsAhead): rays
/// that sample a cell a step or two each spent a sixth of their time setting it up (post.vtk's
/// frame, perf), the same work for every ray through the cell.
struct LinearTetrahedron
{
  glm::dvec3 corner{ 0.0 };   ///< vertex 0
  glm::dvec3 gradient{ 0.0 };
  float cornerValue = 0.0f;   ///< vertex 0's value
  float low = 0.0f;           ///< the vertex values' least; NaN where one is not finite
  float high = 0.0f;          ///< the vertex values' greatest
};

/// The least and greatest of a cell's n vertex values; `low` NaN where one is not finite (the
/// cell's samples are then NaN, which the integrator skips).
template <class T>
inline void vertexValueRange(const T* values, int n, float& low, float& high)
{
  const bool finite = std::all_of(values, values + n, [](T x) { return std::isfinite(x); });
  low = finite ? static_cast<float>(*std::min_element(values, values + n)) : std::numeric_limits<float>::quiet_NaN();
  high = static_cast<float>(*std::max_element(values, values + n));
}

/// Tetrahedron `cell`'s interpolant of the point values `values`.
inline LinearTetrahedron linearTetrahedron(const Mesh& mesh, const float* values, std::size_t cell)
{
  const std::int32_t* ids = mesh.cellVertices(cell);
  glm::dvec3 vertices[4];
  double vertexValues[4];
  LinearTetrahedron t;
  for (int i = 0; i < 4; ++i)
  {
    vertices[i] = mesh.points[ids[i]];
    vertexValues[i] = values[ids[i]];
  }
  t.corner = vertices[0];
  t.cornerValue = values[ids[0]];
  t.gradient = shared::tetrahedronGradient(vertices, vertexValues);
  vertexValueRange(vertexValues, 4, t.low, t.high);
  return t;
}

/// A parallelepiped's or a straight prism's setup for point data (shared::affineMapInverse): its
/// parametric point is linear in p, from its vertex 0 and J^-1's rows, and the value interpolates
/// its vertex values there. Kept for small meshes as LinearTetrahedron is (hexa.vtk's sampled
/// frame spent a fifth of its time setting its cells up). `affine` false: another hexahedron or
/// wedge, which a sampler sets up itself (the map in monomials, for Newton).
struct AffineCell
{
  glm::dvec3 corner{ 0.0 }; ///< vertex 0
  glm::dvec3 inverseRows[3]{};
  float values[8]{};        ///< the vertex values
  float low = 0.0f;         ///< the vertex values' least; NaN where one is not finite
  float high = 0.0f;        ///< the vertex values' greatest
  bool affine = false;
};

/// Hexahedron or wedge `cell`'s AffineCell for the point values `values`.
inline AffineCell affineCell(const Mesh& mesh, const float* values, std::size_t cell)
{
  const CellShape shape = mesh.cellShapes[cell];
  const std::int32_t* ids = mesh.cellVertices(cell);
  const int n = vertexCount(shape);
  glm::dvec3 vertices[8];
  glm::dvec3 map[8];
  AffineCell a;
  for (int i = 0; i < n; ++i)
  {
    vertices[i] = mesh.points[ids[i]];
    a.values[i] = values[ids[i]];
  }
  a.corner = vertices[0];
  vertexValueRange(a.values, n, a.low, a.high);
  shared::cellMapCoefficients(static_cast<int>(shape), vertices, map);
  a.affine = shared::affineMapInverse(static_cast<int>(shape), map, 1e-9, a.inverseRows);
  return a;
}

/// Cell-centred data: constant over the cell.
template <>
class CellSampler<ScalarCentering::Cell>
{
public:
  CellSampler(const Mesh& mesh, const ScalarField& field)
    : values_(field.values.data())
    , components_(field.componentCount > 1 ? field.components.data() : nullptr)
  {
    (void)mesh;
  }
  void prepare(std::int32_t cell)
  {
    value_ = values_[cell];
    cell_ = cell;
  }
  float value(const glm::dvec3&) { return value_; }
  /// A multi-component field's components (ScalarField::components) in the cell.
  glm::vec4 components(const glm::dvec3&) const { return components_[cell_]; }
  glm::dvec3 componentGradient(int) const { return glm::dvec3(0.0); }
  /// Constant inside the cell: no gradient (shading needs point data).
  glm::dvec3 gradient() const { return glm::dvec3(0.0); }

private:
  const float* values_;
  const glm::vec4* components_;
  float value_ = 0.0f;
  std::int32_t cell_ = 0;
};

/// Vertex-centred data: barycentric in tetrahedra, inverse trilinear map (Newton) elsewhere.
/// Values are clamped to the range of the cell's vertex values, which every convex
/// combination of them already satisfies: exact fields are unchanged, and points slightly
/// outside the cell (rounding at faces) cannot extrapolate.
template <>
class CellSampler<ScalarCentering::Point>
{
public:
  CellSampler(const Mesh& mesh, const ScalarField& field)
    : mesh_(mesh)
    , values_(field.values.data())
    , components_(field.componentCount > 1 ? field.components.data() : nullptr)
    , componentCount_(field.componentCount)
  {
  }

  /// The cell the next value() calls are in. Its setup (the vertices, the gradient or the map)
  /// waits for the first value(): exact integration along a walk takes a tetrahedron's values
  /// from its faces (Shaders/SqSegments.h, exitFaceValue) and never asks most cells for one.
  void prepare(std::int32_t cell)
  {
    cell_ = cell;
    prepared_ = false;
  }

  /// Cells set up ahead, indexed by cell: every tetrahedron's interpolant, every hexahedron's and
  /// wedge's affine map (null: each set up where a ray enters it). One-component fields only.
  void useCellsSetUpAhead(const LinearTetrahedron* tetrahedra, const AffineCell* affineCells)
  {
    tetrahedra_ = components_ ? nullptr : tetrahedra;
    affineCells_ = components_ ? nullptr : affineCells;
  }

  float value(const glm::dvec3& p)
  {
    if (!prepared_)
    {
      setUp();
    }
    if (!finite_)
    {
      return std::numeric_limits<float>::quiet_NaN();
    }
    double v;
    if (shape_ == CellShape::Tetrahedron)
    {
      v = vertexValues_[0] + glm::dot(gradient_, p - vertices_[0]);
    }
    else
    {
      locate(p);
      v = shared::interpolate(static_cast<int>(shape_), vertexValues_, pcoords_);
    }
    return static_cast<float>(v < low_ ? low_ : (v > high_ ? high_ : v));
  }

  /// A multi-component field's components at p (ScalarField::components), each interpolated as
  /// value() interpolates and clamped to its vertices' range; NaN in a component with a
  /// non-finite vertex value. gradient() is then the primary component's (ScalarField::values).
  glm::vec4 components(const glm::dvec3& p)
  {
    if (!prepared_)
    {
      setUp();
    }
    if (shape_ != CellShape::Tetrahedron)
    {
      locate(p);
    }
    glm::vec4 out(0.0f);
    for (int k = 0; k < componentCount_; ++k)
    {
      const ComponentValues& c = componentValues_[k];
      if (!(c.low <= c.high))
      {
        out[k] = std::numeric_limits<float>::quiet_NaN(); // a non-finite vertex value
        continue;
      }
      const double v = shape_ == CellShape::Tetrahedron
        ? c.values[0] + glm::dot(c.gradient, p - vertices_[0])
        : shared::interpolate(static_cast<int>(shape_), c.values, pcoords_);
      out[k] = static_cast<float>(v < c.low ? c.low : (v > c.high ? c.high : v));
    }
    return out;
  }

  /// The interpolant's gradient at the point of the last value() call: constant in a
  /// tetrahedron; elsewhere at the parametric point Newton found (zero at a pyramid's apex).
  /// Asked before any value() in the cell prepared, it sets the cell up first (a tetrahedron's
  /// gradient is then exact; another cell's is taken at its parametric centre), so it never
  /// answers with the previous cell's.
  glm::dvec3 gradient()
  {
    if (!prepared_)
    {
      setUp();
    }
    if (shape_ == CellShape::Tetrahedron)
    {
      return gradient_;
    }
    if (!verticesLoaded_)
    {
      loadVertices(mesh_.cellVertices(cell_), vertexCount(shape_)); // an AffineCell holds vertex 0
    }
    return shared::interpolantGradient(static_cast<int>(shape_), vertices_, vertexValues_, pcoords_);
  }

  /// Component k's gradient at the point of the last components() call (gradient()'s rule).
  glm::dvec3 componentGradient(int k)
  {
    if (!prepared_)
    {
      setUp();
    }
    const ComponentValues& c = componentValues_[k];
    if (shape_ == CellShape::Tetrahedron)
    {
      return c.gradient;
    }
    return shared::interpolantGradient(static_cast<int>(shape_), vertices_, c.values, pcoords_);
  }

private:
  /// The parametric point of p in a cell other than a tetrahedron.
  void locate(const glm::dvec3& p)
  {
    if (affine_)
    {
      pcoords_ = shared::affineParametricPoint(static_cast<int>(shape_), inverseRows_, vertices_[0], p);
    }
    else
    {
      pcoords_ = parametricCoordinatesFromMap(shape_, map_, p, newtonStart(p)).pcoords;
    }
  }

  /// A multi-component field's vertex values of one component, their range and, in a
  /// tetrahedron, their gradient.
  void setUpComponents(const std::int32_t* ids, int n)
  {
    for (int k = 0; k < componentCount_; ++k)
    {
      ComponentValues& c = componentValues_[k];
      for (int i = 0; i < n; ++i)
      {
        c.values[i] = components_[ids[i]][k];
      }
      c.low = *std::min_element(c.values, c.values + n);
      c.high = *std::max_element(c.values, c.values + n);
      if (!std::all_of(c.values, c.values + n, [](double x) { return std::isfinite(x); }))
      {
        c.low = c.high = std::numeric_limits<double>::quiet_NaN();
      }
      if (shape_ == CellShape::Tetrahedron)
      {
        c.gradient = shared::tetrahedronGradient(vertices_, c.values);
      }
    }
  }

  void setUp()
  {
    prepared_ = true;
    const std::int32_t cell = cell_;
    shape_ = mesh_.cellShapes[cell];
    if (shape_ == CellShape::Tetrahedron && !components_)
    {
      const LinearTetrahedron t = tetrahedra_ ? tetrahedra_[cell] : linearTetrahedron(mesh_, values_, std::size_t(cell));
      vertices_[0] = t.corner;
      vertexValues_[0] = t.cornerValue;
      gradient_ = t.gradient;
      finite_ = !std::isnan(t.low);
      low_ = t.low;
      high_ = t.high;
      return;
    }
    if (affineCells_ && affineCells_[cell].affine)
    {
      setUpAffine(affineCells_[cell]);
      return;
    }
    const std::int32_t* ids = mesh_.cellVertices(cell);
    const int n = vertexCount(shape_);
    loadVertices(ids, n);
    for (int i = 0; i < n; ++i)
    {
      vertexValues_[i] = values_[ids[i]];
    }
    float low, high;
    vertexValueRange(vertexValues_, n, low, high);
    finite_ = !std::isnan(low);
    low_ = low;
    high_ = high;
    if (shape_ == CellShape::Tetrahedron)
    {
      gradient_ = shared::tetrahedronGradient(vertices_, vertexValues_);
    }
    else
    {
      // A parallelepiped's or a straight prism's parametric point is linear in p (to 1e-9 of
      // the cell in double); any other cell's map is inverted by Newton from its monomials.
      shared::cellMapCoefficients(static_cast<int>(shape_), vertices_, map_);
      affine_ = shared::affineMapInverse(static_cast<int>(shape_), map_, 1e-9, inverseRows_);
    }
    pcoords_ = parametricCenter(shape_);
    samplesInCell_ = 0;
    if (components_)
    {
      setUpComponents(ids, n);
    }
  }

  /// An affine cell from its AffineCell: its vertices wait for a gradient (loadVertices).
  void setUpAffine(const AffineCell& a)
  {
    vertices_[0] = a.corner;
    verticesLoaded_ = false;
    for (int i = 0; i < vertexCount(shape_); ++i)
    {
      vertexValues_[i] = a.values[i];
    }
    finite_ = !std::isnan(a.low);
    low_ = a.low;
    high_ = a.high;
    affine_ = true;
    for (int k = 0; k < 3; ++k)
    {
      inverseRows_[k] = a.inverseRows[k];
    }
    pcoords_ = parametricCenter(shape_);
    samplesInCell_ = 0;
  }

  void loadVertices(const std::int32_t* ids, int n)
  {
    for (int i = 0; i < n; ++i)
    {
      vertices_[i] = mesh_.points[ids[i]];
    }
    verticesLoaded_ = true;
  }

  /// Where Newton's iteration for p starts: the previous sample's parametric point, or from the
  /// second sample in the cell on, the line through the last two extrapolated to p (a ray's
  /// samples in one cell lie on a line, and the cell's map is smooth: exact for an affine map,
  /// off by the map's curvature times the step squared otherwise, where the previous point is
  /// off by the step). Saves one to two of Newton's iterations per sample.
  glm::dvec3 newtonStart(const glm::dvec3& p)
  {
    glm::dvec3 start = pcoords_;
    if (samplesInCell_ >= 2)
    {
      const glm::dvec3 moved = lastPoint_ - previousPoint_;
      const double length2 = glm::dot(moved, moved);
      if (length2 > 0.0)
      {
        const double s = glm::dot(p - lastPoint_, moved) / length2;
        start = clampToParametricDomain(shape_, pcoords_ + s * (pcoords_ - previousPcoords_));
      }
    }
    previousPoint_ = lastPoint_;
    previousPcoords_ = pcoords_;
    lastPoint_ = p;
    ++samplesInCell_;
    return start;
  }

  const Mesh& mesh_;
  const float* values_;
  const glm::vec4* components_;
  const LinearTetrahedron* tetrahedra_ = nullptr;
  const AffineCell* affineCells_ = nullptr;
  int componentCount_ = 1;
  struct ComponentValues
  {
    double values[8];
    double low = 0.0, high = 0.0;
    glm::dvec3 gradient{ 0.0 };
  };
  ComponentValues componentValues_[4];
  std::int32_t cell_ = 0;
  bool prepared_ = false;
  CellShape shape_ = CellShape::Tetrahedron;
  glm::dvec3 vertices_[8];
  bool verticesLoaded_ = false; ///< all of vertices_ (an AffineCell's setup has vertex 0 alone)
  double vertexValues_[8];
  double low_ = 0.0, high_ = 0.0;
  bool finite_ = true;
  glm::dvec3 gradient_{ 0.0 };
  /// A hexahedron or wedge whose map is affine: J^-1's rows (shared::affineMapInverse).
  bool affine_ = false;
  glm::dvec3 inverseRows_[3];
  /// A hexahedron, wedge or pyramid: its map in monomials (the affine test's and Newton's).
  glm::dvec3 map_[8];
  glm::dvec3 pcoords_{ 0.0 };
  // The last two samples in the cell and the parametric point before the last (newtonStart).
  glm::dvec3 lastPoint_{ 0.0 }, previousPoint_{ 0.0 }, previousPcoords_{ 0.0 };
  int samplesInCell_ = 0;
};

} // namespace sq
