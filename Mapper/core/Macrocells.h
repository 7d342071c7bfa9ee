// Adaptive sampling and empty-space skipping over a coarse grid of macrocells (Morrical, Usher,
// Wald, Pascucci, "Efficient Space Skipping and Adaptive Sampling of Unstructured Volumes Using
// Hardware Accelerated Ray Tracing", IEEE VIS 2019 short papers): a uniform grid over the mesh's
// bounds keeps the scalar range of the cells overlapping each macrocell; the transfer function
// turns each range into a sampling stride, or into "empty" where no value of the range has any
// opacity.
//
// The stride rule (ours; the paper's is "finer where the transfer function's opacity varies"):
// the spread of the transfer function's opacity over a macrocell's scalar range, divided into
// the largest spread over all macrocells, rounded down to a power of two and clamped to
// [1, MaxStride], is the macrocell's stride in minimum steps. The macrocells where opacity
// changes the most are sampled at the minimum step, one with half that spread at twice it, and
// so on; where opacity is constant but not zero the stride is MaxStride. Strides are powers of
// two and samples stay at whole multiples of the minimum step from the ray origin, so coarse
// samples are a subset of the fine ones and a sample's weight is the distance to the next one.
//
// Scalars change -> ranges are rebuilt (MacrocellGrid::build); the transfer function or the
// minimum step change -> strides only (assignStrides); the face BVH is never rebuilt for either.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "MeshGeometry.h"
#include "TransferFunction.h"

namespace sq
{

struct MacrocellGrid
{
  /// Strides are 1, 2, 4 or 8 minimum steps.
  static constexpr int MaxStride = 8;
  /// strides[] value of a macrocell where every value in range is fully transparent.
  static constexpr std::uint8_t Empty = 0;

  glm::ivec3 dims{ 0 };
  glm::dvec3 lower{ 0.0 }; ///< local frame
  glm::dvec3 size{ 0.0 };  ///< of one macrocell
  /// Scalar (min, max) of the cells overlapping each macrocell, x fastest; min > max where no
  /// cell with a finite value overlaps it.
  std::vector<glm::vec2> ranges;
  /// Multi-component scalars (ScalarField::componentCount > 1): component k's (min, max) of
  /// macrocell m at componentRanges[m * 4 + k], as `ranges`; empty otherwise.
  std::vector<glm::vec2> componentRanges;
  /// Stride in minimum steps per macrocell, or Empty; filled by assignStrides.
  std::vector<std::uint8_t> strides;

  /// Macrocells about 4 mean cell sizes on a side (about 64 cells each), at most 128 per axis.
  static MacrocellGrid build(const MeshGeometry& geometry, const ScalarField& field);

  /// Strides from the transfer function (see the file comment).
  void assignStrides(const TransferFunction& transferFunction);

  std::size_t index(const glm::ivec3& c) const
  {
    return (static_cast<std::size_t>(c.z) * dims.y + c.y) * dims.x + c.x;
  }
  /// The macrocell holding local point p (clamped into the grid).
  glm::ivec3 cellOf(const glm::dvec3& p) const;

  /// How many macrocells are empty and how many have each stride (for tests and statistics).
  std::vector<std::size_t> strideHistogram() const;
};

} // namespace sq

namespace sq
{

/// The macrocells a backend keeps between frames: ranges are rebuilt only after the geometry or
/// the scalars changed, strides only after the transfer function changed.
class MacrocellCache
{
public:
  void geometryOrScalarsChanged() { rangesValid_ = stridesValid_ = false; }
  void transferFunctionChanged() { stridesValid_ = false; }

  const MacrocellGrid& update(
    const MeshGeometry& geometry, const ScalarField& field, const TransferFunction& tf);

  /// How often ranges and strides were built (tests check what a change rebuilds).
  int rangeBuilds() const { return rangeBuilds_; }
  int strideBuilds() const { return strideBuilds_; }

private:
  MacrocellGrid grid_;
  bool rangesValid_ = false;
  bool stridesValid_ = false;
  int rangeBuilds_ = 0;
  int strideBuilds_ = 0;
};

} // namespace sq
