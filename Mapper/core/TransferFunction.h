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

/// How the components of a multi-component field make a sample's colour and opacity
/// (vtkVolumeProperty's IndependentComponents; the values are Shaders/SqShared.h's SQ_MIX_*).
enum class ComponentMix
{
  One = 0,          ///< one component through the function (or one value of several: VectorMode)
  Independent = 1,  ///< 2 to 4 components, each through its own function, mixed as clouds of
                    ///< particles: their attenuations (times the component weights) add, the colour is
                    ///< their attenuation-weighted mean (VTK's unstructured-grid ray integrators)
  ValueOpacity = 2, ///< dependent, 2 components: colour from component 0, opacity from component 1
  RgbOpacity = 3,   ///< dependent, 4 components: components 0-2 are the colour, opacity from component 3
};

struct TransferFunction
{
  /// Scalars at rangeMin map to table.front(), at rangeMax to table.back(); outside, clamped.
  double rangeMin = 0.0;
  double rangeMax = 1.0;
  /// rgb in [0, 1], a = scalar-opacity value in [0, 1].
  std::vector<glm::vec4> table;
  /// World distance over which the opacity value applies (vtkVolumeProperty's unit distance).
  double unitDistance = 1.0;

  /// Multi-component data (ComponentMix): `components[j]` maps component j (its own range,
  /// table and unit distance; a 2-entry transparent table where the mix reads no function of
  /// that component: ValueOpacity reads component 0's colours and component 1's opacities,
  /// RgbOpacity component 3's opacities). Empty for ComponentMix::One, which reads this function.
  ComponentMix mix = ComponentMix::One;
  std::vector<TransferFunction> components;
  /// Independent: each component's attenuation is scaled by its weight (vtkVolumeProperty's
  /// ComponentWeight, in [0, 1]).
  glm::vec4 weights{ 1.0f };
  /// RgbOpacity: the colour is components 0-2 times this, clamped to [0, 1] (1/255 for 8-bit
  /// colours).
  float colorScale = 1.0f;

  /// Empty string when usable, else what is wrong.
  std::string validate() const;

  /// Linear ramp helper for tests: color from `low` to `high`, opacity from opacityLow to
  /// opacityHigh, `size` entries.
  static TransferFunction ramp(double rangeMin, double rangeMax, const glm::vec3& low,
    const glm::vec3& high, float opacityLow, float opacityHigh, int size = 1024);
};

/// The tables of a multi-component transfer function (ComponentMix other than One) baked for
/// one step: rgb and the optical depth of one step for each component, one after the other (the
/// GPU's step table), each with its own range.
class ComponentStepTables
{
public:
  ComponentStepTables(const TransferFunction& tf, double step);

  /// rgb and step depth of component j's function at `value` (StepTable::lookup's rule).
  [[gnu::always_inline]] glm::vec4 lookup(int j, double value) const
  {
    const Range& r = ranges_[j];
    const double x = shared::tableCoordinate(value, r.rangeMin, r.scale, r.last);
    return shared::lookupStepTable(entries_.data(), x, static_cast<int>(r.last), static_cast<int>(r.first));
  }

  /// All components' entries, and per component: the scalar at its entry 0, entries per scalar
  /// unit, its last entry and its first entry in entries() (the GPU's FrameParams).
  const std::vector<glm::vec4>& entries() const { return entries_; }
  glm::vec4 range(int j) const
  {
    const Range& r = ranges_[j];
    return glm::vec4(static_cast<float>(r.rangeMin), static_cast<float>(r.scale), static_cast<float>(r.last),
      static_cast<float>(r.first));
  }

private:
  struct Range
  {
    double rangeMin = 0.0, scale = 0.0, last = 0.0;
    std::size_t first = 0;
  };
  std::vector<glm::vec4> entries_;
  Range ranges_[4];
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
    return shared::lookupStepTable(entries_.data(), x, size_ - 1, 0);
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
