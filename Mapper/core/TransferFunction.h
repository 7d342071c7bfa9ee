// A transfer function sampled into a table over a scalar range, and the per-step table the
// integrator reads.
//
// Opacity follows VTK's unstructured-grid integrators (vtkUnstructuredGridHomogeneousRayIntegrator
// and siblings): the scalar-opacity value divided by the property's ScalarOpacityUnitDistance is
// an attenuation coefficient tau per unit length, and a segment of length L has opacity
// 1 - exp(-tau L). A constant-opacity slab therefore has the same opacity in our mapper and in
// vtkUnstructuredGridVolumeRayCastMapper.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "SqCompositing.h"

namespace sq
{

struct TransferFunction
{
  /// Scalars at rangeMin map to table.front(), at rangeMax to table.back(); outside, clamped.
  double rangeMin = 0.0;
  double rangeMax = 1.0;
  /// rgb in [0, 1], a = scalar-opacity value in [0, 1].
  std::vector<glm::vec4> table;
  /// World distance over which the opacity value applies (vtkVolumeProperty's unit distance).
  double unitDistance = 1.0;

  /// Empty string when usable, else what is wrong.
  std::string validate() const;

  /// Linear ramp helper for tests: color from `low` to `high`, opacity from opacityLow to
  /// opacityHigh, `size` entries.
  static TransferFunction ramp(double rangeMin, double rangeMax, const glm::vec3& low,
    const glm::vec3& high, float opacityLow, float opacityHigh, int size = 1024);
};

/// The transfer function baked for one sampling step: rgb and the opacity of one step,
/// alpha = 1 - exp(-opacity / unitDistance * step), or its optical depth
/// opacity / unitDistance * step (for adaptive sampling, whose samples weigh 1 to 8 steps).
class StepTable
{
public:
  enum class Stores
  {
    Opacity,
    OpticalDepth,
  };
  StepTable(const TransferFunction& tf, double step, Stores stores = Stores::Opacity);

  /// rgb (not premultiplied) and step opacity (or depth) for scalar `value`; linear interpolation between
  /// table entries. Always inlined: GCC kept it out of the sample loop, one call per sample (9% to
  /// 10% of a hybrid frame in `perf`, bluntfin_tet and post); inlined, frames are 3% to 7% faster
  /// with the same image (Bench/RESULTS.md).
  [[gnu::always_inline]] glm::vec4 lookup(double value) const
  {
    // Shaders/SqCompositing.h, shared with the shaders.
    const double x = shared::tableCoordinate(value, rangeMin_, scale_, last_);
    return shared::lookupStepTable(entries_.data(), x, size_ - 1);
  }

  /// The entries, the scalar at entry 0 and entries per scalar unit (for the GPU's copy).
  const std::vector<glm::vec4>& entries() const { return entries_; }
  double rangeMin() const { return rangeMin_; }
  double scale() const { return scale_; }

  /// True where every entry of the table has zero opacity.
  bool fullyTransparent() const { return fullyTransparent_; }

private:
  std::vector<glm::vec4> entries_;
  double rangeMin_ = 0.0;
  double scale_ = 0.0;
  double last_ = 0.0;
  int size_ = 0;
  bool fullyTransparent_ = true;
};

} // namespace sq
