#include "PreIntegration.h"

#include "SqCompositing.h"
#include "SqPreIntegration.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace sq
{

double preIntegralM(double a, double b)
{
  // Phi(v) = a v + (b - a) v^2 / 2 is the optical depth from the segment's front to v; it
  // grows on [0, 1] (a, b >= 0). Beyond Phi = 40, exp(-Phi) < 5e-18: the integral stops there.
  const double k = b - a;
  auto phi = [&](double v) { return a * v + 0.5 * k * v * v; };
  double end = 1.0;
  if (phi(1.0) > 40.0)
  {
    end = std::abs(k) < 1e-12 * std::max(a, 1.0) ? 40.0 / a
                                                : (-a + std::sqrt(a * a + 80.0 * k)) / k;
    end = std::clamp(end, 0.0, 1.0);
  }
  // Pieces of depth at most 1/4: four-point Gauss-Legendre on exp over a unit of depth errs by
  // about 5e-10 of the piece (the rule's remainder term with the 8th derivative), over a
  // quarter unit by 4^-8 of that.
  const double rate = std::max(a, a + k * end);
  const int pieces = std::clamp(static_cast<int>(std::ceil(4.0 * rate * end)), 1, 400000);
  static const double nodes[4] = { -0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
    0.8611363115940526 };
  static const double weights[4] = { 0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
    0.3478548451374538 };
  const double h = end / pieces;
  double sum = 0.0;
  for (int i = 0; i < pieces; ++i)
  {
    const double mid = (i + 0.5) * h;
    for (int q = 0; q < 4; ++q)
    {
      sum += weights[q] * std::exp(-phi(mid + 0.5 * h * nodes[q]));
    }
  }
  return 0.5 * h * sum;
}

namespace
{
double depthOfGamma(double gamma)
{
  return gamma / (1.0 - gamma);
}
} // namespace

PreIntegrationTable::PreIntegrationTable()
  : values_(static_cast<std::size_t>(Size) * Size)
{
  for (int j = 0; j < Size; ++j)
  {
    for (int i = 0; i < Size; ++i)
    {
      // The last entry stands for gamma = 1 (infinite depth), where M is 0.
      const double ga = static_cast<double>(i) / (Size - 1);
      const double gb = static_cast<double>(j) / (Size - 1);
      values_[static_cast<std::size_t>(j) * Size + i] = i == Size - 1 || j == Size - 1
        ? 0.0f
        : static_cast<float>(preIntegralM(depthOfGamma(ga), depthOfGamma(gb)));
    }
  }
}

const PreIntegrationTable& PreIntegrationTable::instance()
{
  static const PreIntegrationTable table;
  return table;
}

float PreIntegrationTable::lookup(float a, float b) const
{
  return shared::lookupPreIntegral(values_.data(), a, b);
}

PiecewiseLinearTransfer::PiecewiseLinearTransfer(const TransferFunction& tf)
  : preIntegration_(PreIntegrationTable::instance().values().data())
{
  const int size = static_cast<int>(tf.table.size());
  last_ = static_cast<float>(size - 1);
  rangeMin_ = tf.rangeMin;
  const double span = tf.rangeMax - tf.rangeMin;
  scale_ = span > 0.0 ? (size - 1) / span : 0.0;
  auto value = [&](int i) {
    const glm::vec4& e = tf.table[i];
    return glm::vec4(e.r, e.g, e.b, static_cast<float>(e.a / tf.unitDistance));
  };
  // Greedy merge: extend a piece while every entry inside stays within 1e-5 of the straight
  // line between the piece's ends (in rgb and in the opacity value, both in [0, 1]).
  constexpr float Tolerance = 1e-5f;
  int start = 0;
  auto addKnot = [&](int entry) {
    knots_.push_back(gpu::TransferKnot{ value(entry), glm::vec4(static_cast<float>(entry), 0.0f, 0.0f, 0.0f) });
  };
  addKnot(0);
  while (start < size - 1)
  {
    int end = start + 1;
    while (end + 1 < size)
    {
      const int candidate = end + 1;
      bool linear = true;
      for (int i = start + 1; i < candidate && linear; ++i)
      {
        const float f = static_cast<float>(i - start) / (candidate - start);
        const glm::vec4 line = tf.table[start] + f * (tf.table[candidate] - tf.table[start]);
        const glm::vec4 d = glm::abs(line - tf.table[i]);
        linear = std::max(std::max(d.r, d.g), std::max(d.b, d.a)) <= Tolerance;
      }
      if (!linear)
      {
        break;
      }
      end = candidate;
    }
    addKnot(end);
    start = end;
  }
  // Each interval's inverse width, so that a value inside it takes a product, not a division
  // (transferValueAt); 0 at the last knot, which starts none.
  for (std::size_t k = 0; k + 1 < knots_.size(); ++k)
  {
    const float width = knots_[k + 1].position.x - knots_[k].position.x;
    knots_[k].position.y = width > 0.0f ? 1.0f / width : 0.0f;
  }
  intervalOfEntry_.resize(size);
  int interval = 0;
  for (int i = 0; i < size; ++i)
  {
    while (interval + 2 < static_cast<int>(knots_.size()) && knots_[interval + 1].position.x <= i)
    {
      ++interval;
    }
    intervalOfEntry_[i] = interval;
  }
}

void PiecewiseLinearTransfer::integrate(float s0, float s1, float length, glm::vec4& color) const
{
  // Table coordinates of the ends, clamped: outside the range the transfer function is its end
  // value, so the clamped coordinate is still piecewise linear along the segment. The walk
  // over the knots is Shaders/SqPreIntegration.h, shared with the shaders.
  const auto coordinate = [&](float s) {
    return static_cast<float>(shared::tableCoordinate<double>(s, rangeMin_, scale_, last_));
  };
  const float x0 = coordinate(s0), x1 = coordinate(s1);
  color = shared::integrateLinearSegment(preIntegration_, knots_.data(), intervalOfEntry_.data(), x0, x1, length, color);
}

ComponentTransfers::ComponentTransfers(const TransferFunction& tf)
  : mix_(static_cast<int>(tf.mix))
  , count_(static_cast<int>(tf.components.size()))
  , weights_(tf.weights)
  , colorScale_(tf.colorScale)
{
  for (int j = 0; j < count_ && j < 4; ++j)
  {
    const PiecewiseLinearTransfer transfer(tf.components[j]);
    knotFirst_[j] = static_cast<int>(knots_.size());
    entryFirst_[j] = static_cast<int>(intervals_.size());
    knots_.insert(knots_.end(), transfer.knots().begin(), transfer.knots().end());
    intervals_.insert(intervals_.end(), transfer.intervalOfEntry().begin(), transfer.intervalOfEntry().end());
    rangeMin_[j] = transfer.rangeMin();
    scale_[j] = transfer.scale();
    last_[j] = transfer.last();
  }
}

void ComponentTransfers::integrate(const glm::vec4& s0, const glm::vec4& s1, float length, glm::vec4& color) const
{
  glm::vec4 x0(0.0f), x1(0.0f);
  for (int j = 0; j < count_; ++j)
  {
    x0[j] = static_cast<float>(shared::tableCoordinate<double>(s0[j], rangeMin_[j], scale_[j], last_[j]));
    x1[j] = static_cast<float>(shared::tableCoordinate<double>(s1[j], rangeMin_[j], scale_[j], last_[j]));
  }
  const glm::vec3 rgb0 = glm::clamp(glm::vec3(s0) * colorScale_, 0.0f, 1.0f);
  const glm::vec3 rgb1 = glm::clamp(glm::vec3(s1) * colorScale_, 0.0f, 1.0f);
  color = shared::integrateComponentSegment(PreIntegrationTable::instance().values().data(), knots_.data(),
    intervals_.data(), mix_, count_, weights_, x0, x1, knotFirst_, entryFirst_, rgb0, rgb1, length, color);
}

} // namespace sq
