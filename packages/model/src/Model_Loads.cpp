#include "Model_Loads.hpp"

#include <algorithm>
#include <cmath>

namespace catena::model {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

double TimeFunction::value(double t) const
{
  double v = 0.0, tp = 1.0;
  for (double c : polynomial) {
    v += c * tp;
    tp *= t;
  }
  return v + amplitude * std::sin(kTwoPi * frequency * t + phase);
}

double TimeFunction::rate(double t) const
{
  double v = 0.0, tp = 1.0;
  for (std::size_t j = 1; j < polynomial.size(); ++j) {
    v += static_cast<double>(j) * polynomial[j] * tp;
    tp *= t;
  }
  const double w = kTwoPi * frequency;
  return v + amplitude * w * std::cos(w * t + phase);
}

double TimeFunction::acceleration(double t) const
{
  double v = 0.0, tp = 1.0;
  for (std::size_t j = 2; j < polynomial.size(); ++j) {
    v += static_cast<double>(j * (j - 1)) * polynomial[j] * tp;
    tp *= t;
  }
  const double w = kTwoPi * frequency;
  return v - amplitude * w * w * std::sin(w * t + phase);
}

void TimeTable::addInterpolated(double t, double* out) const
{
  if (times.empty()) return;
  const std::size_t n = values.front().size();
  if (t <= times.front()) {
    for (std::size_t i = 0; i < n; ++i) out[i] += values.front()[i];
    return;
  }
  if (t >= times.back()) {
    for (std::size_t i = 0; i < n; ++i) out[i] += values.back()[i];
    return;
  }
  const auto hi = std::upper_bound(times.begin(), times.end(), t) - times.begin();
  const auto lo = hi - 1;
  const double s = (t - times[lo]) / (times[hi] - times[lo]);
  for (std::size_t i = 0; i < n; ++i)
    out[i] += (1.0 - s) * values[lo][i] + s * values[hi][i];
}

bool TimeTable::crossesBreakpoint(double t, double t2) const
{
  const double a = std::min(t, t2), b = std::max(t, t2);
  return std::any_of(times.begin(), times.end(), [&](double tb) { return tb > a && tb < b; });
}

}  // namespace catena::model
