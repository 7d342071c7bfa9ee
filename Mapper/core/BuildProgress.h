// Progress and abort of a geometry build (conversion, face set, acceleration structure): the
// core's side of VTK's ProgressEvent and AbortExecute (Documentation/ARCHITECTURE.md, "Progress
// and abort of a build").
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <utility>

namespace sq
{

/// Thrown out of a build whose progress callback asked it to stop; nothing of the build is kept.
class BuildAborted : public std::runtime_error
{
public:
  BuildAborted()
    : std::runtime_error("the geometry build was aborted")
  {
  }
};

/// Where a build reports how far it is and learns whether to go on. A build made of steps hands
/// each step `part(begin, end)`: the step reports its own fraction in [0, 1], which lands in
/// [begin, end] of the whole. The callback is called only on the thread that runs the build
/// (a VTK observer is not thread-safe), with fractions that never decrease.
class BuildProgress
{
public:
  /// Receives the fraction done of the whole build; returns false to stop it.
  using Callback = std::function<bool(double fraction)>;

  BuildProgress() = default; ///< reports nowhere, never stops
  explicit BuildProgress(Callback callback)
    : callback_(std::make_shared<const Callback>(std::move(callback)))
  {
  }

  /// The step that covers [begin, end] of this one (both in this step's own [0, 1]).
  BuildProgress part(double begin, double end) const
  {
    BuildProgress step = *this;
    step.begin_ = at(begin);
    step.end_ = at(end);
    return step;
  }

  /// Reports `fraction` of this step done; throws BuildAborted when the callback says stop.
  void report(double fraction) const
  {
    if (callback_ && *callback_ && !(*callback_)(at(fraction)))
    {
      throw BuildAborted();
    }
  }

  /// In a loop over `total` items: reports every 2^16 items (a few hundred reports over a
  /// 10M-cell mesh, each far below a percent of the loop's time).
  void item(std::size_t done, std::size_t total) const
  {
    if ((done & 0xFFFF) == 0 && total > 0)
    {
      report(static_cast<double>(done) / static_cast<double>(total));
    }
  }

  bool reports() const { return callback_ != nullptr; }

private:
  // Exactly begin_ at 0 and end_ at 1, so that one step's end is the next one's start.
  double at(double fraction) const { return (1.0 - fraction) * begin_ + fraction * end_; }

  std::shared_ptr<const Callback> callback_;
  double begin_ = 0.0, end_ = 1.0;
};

} // namespace sq
