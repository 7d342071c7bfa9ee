#include "TransferFunction.h"

#include <cmath>
#include <sstream>
#include <string>

#include <glm/vector_relational.hpp>

namespace sq
{

std::string TransferFunction::validate() const
{
  std::ostringstream why;
  if (table.size() < 2)
  {
    why << "the transfer function table has " << table.size() << " entries, at least 2 needed";
  }
  else if (!std::isfinite(rangeMin) || !std::isfinite(rangeMax) || !(rangeMax >= rangeMin))
  {
    why << "the transfer function range [" << rangeMin << ", " << rangeMax << "] is not valid";
  }
  else if (!(unitDistance > 0.0) || !std::isfinite(unitDistance))
  {
    why << "the scalar opacity unit distance is " << unitDistance << ", it must be positive";
  }
  else if (mix != ComponentMix::One &&
    (components.size() < 2 || components.size() > 4 || (mix == ComponentMix::ValueOpacity && components.size() != 2) ||
      (mix == ComponentMix::RgbOpacity && components.size() != 4)))
  {
    why << "a multi-component transfer function has " << components.size()
        << " component functions (independent: 2 to 4, value and opacity: 2, RGB and opacity: 4)";
  }
  else if (mix != ComponentMix::One &&
    (!(glm::all(glm::greaterThanEqual(weights, glm::vec4(0.0f))) && glm::all(glm::lessThanEqual(weights, glm::vec4(1e30f)))) ||
      !(colorScale > 0.0f) || !std::isfinite(colorScale)))
  {
    why << "the component weights (" << weights.x << ", " << weights.y << ", " << weights.z << ", " << weights.w
        << ") must be finite and not negative, the colour scale (" << colorScale << ") positive";
  }
  else
  {
    for (std::size_t j = 0; j < components.size() && why.tellp() == 0; ++j)
    {
      const std::string problem = components[j].validate();
      if (!problem.empty())
      {
        why << "component " << j << ": " << problem;
      }
    }
    for (const glm::vec4& e : table)
    {
      if (!std::isfinite(e.r) || !std::isfinite(e.g) || !std::isfinite(e.b) || !std::isfinite(e.a))
      {
        why << "the transfer function table holds a non-finite value";
        break;
      }
    }
  }
  return why.str();
}

TransferFunction TransferFunction::ramp(double rangeMin, double rangeMax, const glm::vec3& low,
  const glm::vec3& high, float opacityLow, float opacityHigh, int size)
{
  TransferFunction tf;
  tf.rangeMin = rangeMin;
  tf.rangeMax = rangeMax;
  tf.table.resize(size);
  for (int i = 0; i < size; ++i)
  {
    const float f = size > 1 ? static_cast<float>(i) / (size - 1) : 0.0f;
    tf.table[i] = glm::vec4(low + f * (high - low), opacityLow + f * (opacityHigh - opacityLow));
  }
  return tf;
}

ComponentStepTables::ComponentStepTables(const TransferFunction& tf, double step)
{
  for (std::size_t j = 0; j < tf.components.size() && j < 4; ++j)
  {
    const StepTable table(tf.components[j], step, StepTable::Stores::OpticalDepth);
    Range& r = ranges_[j];
    r.rangeMin = table.rangeMin();
    r.scale = table.scale();
    r.last = static_cast<double>(table.entries().size() - 1);
    r.first = entries_.size();
    entries_.insert(entries_.end(), table.entries().begin(), table.entries().end());
  }
}

StepTable::StepTable(const TransferFunction& tf, double step, Stores stores)
{
  size_ = static_cast<int>(tf.table.size());
  entries_.resize(size_);
  const double tauScale = step / tf.unitDistance;
  for (int i = 0; i < size_; ++i)
  {
    const glm::vec4& e = tf.table[i];
    const double depth = static_cast<double>(e.a) * tauScale;
    const float alpha =
      static_cast<float>(stores == Stores::Opacity ? -std::expm1(-depth) : depth);
    entries_[i] = glm::vec4(e.r, e.g, e.b, alpha);
    fullyTransparent_ = fullyTransparent_ && !(alpha > 0.0f);
  }
  rangeMin_ = tf.rangeMin;
  const double span = tf.rangeMax - tf.rangeMin;
  scale_ = span > 0.0 ? (size_ - 1) / span : 0.0;
  last_ = size_ - 1;
}

} // namespace sq
