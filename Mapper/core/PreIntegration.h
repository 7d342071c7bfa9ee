// Exact integration of a cell's whole segment (RenderRequest's Integration::Exact).
//
// Along a segment where the scalar is linear (tetrahedra with point data; any cell with cell
// data) and through a transfer function that is piecewise linear in the scalar, the extinction
// tau and the color c are piecewise linear along the segment. On one linear piece of length l,
// emission-absorption has the closed form (integrating tau exp(-Phi) by parts)
//
//   transparency  T = exp(-(tau0 + tau1) l / 2)
//   emission      E = c0 - c1 T + (c1 - c0) M(tau0 l, tau1 l),
//   M(a, b)       = integral over v in [0, 1] of exp(-(a v + (b - a) v^2 / 2)),
//
// which is the partial pre-integration of Moreland and Angel ("A Fast High Accuracy Volume
// Renderer for Unstructured Data", VolVis 2004; VTK's vtkUnstructuredGridPartialPreIntegration):
// M depends on the two optical depths alone, not on the transfer function, so one table of it
// serves every transfer function and segment length. The table is indexed by
// gamma = depth / (depth + 1) in [0, 1), as in the paper.
//
// Hexahedra, wedges and pyramids with point data are not linear along a segment; their segment
// is cut in halves until the midpoint value is within 1e-3 of the transfer function's scalar
// range of the linear interpolation of the ends (at most 16 pieces): the scalar is then
// piecewise linear to that bound (exact for quadratic variation, which the midpoint rule measures).
#pragma once

#include <cmath>
#include <vector>

#include <glm/vec4.hpp>

#include "SqShared.h"
#include "TransferFunction.h"

namespace sq
{

/// M(a, b) in double by Gauss-Legendre quadrature on pieces of optical depth at most 1 (for
/// the table and the reference; relative error below 1e-9).
double preIntegralM(double a, double b);

class PreIntegrationTable
{
public:
  static constexpr int Size = 256; ///< entries per axis

  /// The process's table, computed on first use (about 20 ms).
  static const PreIntegrationTable& instance();

  /// Bilinear lookup of M(a, b), a and b >= 0.
  float lookup(float a, float b) const;

  /// Size x Size values, a's gamma fastest (for the GPU's copy).
  const std::vector<float>& values() const { return values_; }

private:
  PreIntegrationTable();
  std::vector<float> values_;
};

/// The transfer function as linear pieces: the table's entries, with runs that are linear to
/// within 1e-5 (in color and in opacity value) merged into one piece, and tau = opacity value /
/// unit distance.
class PiecewiseLinearTransfer
{
public:
  explicit PiecewiseLinearTransfer(const TransferFunction& tf);

  /// Composites, front to back into premultiplied `color`, the segment of length `length` along
  /// which the scalar goes linearly from s0 to s1.
  void integrate(float s0, float s1, float length, glm::vec4& color) const;

  /// Knots in table coordinates (0 .. table size - 1) and the values there: rgb, tau, in the
  /// layout the GPU reads (Shaders/SqShared.h).
  const std::vector<gpu::TransferKnot>& knots() const { return knots_; }
  /// The knot interval holding each table entry (for an O(1) start of the walk).
  const std::vector<int>& intervalOfEntry() const { return intervalOfEntry_; }
  double rangeMin() const { return rangeMin_; }
  double scale() const { return scale_; }
  float last() const { return last_; }
  /// 1e-3 of the scalar range: how far a curved cell's scalar may stray from piecewise linear.
  double scalarTolerance() const { return scale_ > 0.0 ? 1e-3 * last_ / scale_ : 0.0; }

private:
  const float* preIntegration_; ///< PreIntegrationTable::instance()'s values
  std::vector<gpu::TransferKnot> knots_;
  std::vector<int> intervalOfEntry_;
  double rangeMin_ = 0.0;
  double scale_ = 0.0;
  float last_ = 0.0f;
};

/// A multi-component transfer function (TransferFunction::mix other than One) as linear pieces:
/// each component's PiecewiseLinearTransfer, their knots and intervals one after the other (the
/// GPU's buffers), for exact integration (Shaders/SqPreIntegration.h integrateComponentSegment).
class ComponentTransfers
{
public:
  explicit ComponentTransfers(const TransferFunction& tf);

  /// Composites, front to back into premultiplied `color`, the segment of length `length` along
  /// which every component goes linearly from s0 to s1.
  void integrate(const glm::vec4& s0, const glm::vec4& s1, float length, glm::vec4& color) const;

  const std::vector<gpu::TransferKnot>& knots() const { return knots_; }
  const std::vector<int>& intervals() const { return intervals_; }
  /// Component j's first knot in knots() (its intervals start where its step table does:
  /// ComponentStepTables::range(j).w, the tables being the same size).
  glm::ivec4 knotFirst() const { return knotFirst_; }

private:
  std::vector<gpu::TransferKnot> knots_;
  std::vector<int> intervals_;
  glm::ivec4 knotFirst_{ 0 }, entryFirst_{ 0 };
  double rangeMin_[4] = {}, scale_[4] = {};
  float last_[4] = {};
  int mix_ = 0, count_ = 0;
  glm::vec4 weights_{ 1.0f };
  float colorScale_ = 1.0f;
};

} // namespace sq
