#include "CutJoint_WarmStart.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace catena::cutjoint {

HoldExtrapolator::HoldExtrapolator(int order) : order_(order)
{
  if (order < 0 || order > 2)
    throw std::invalid_argument("'Hold Order' must be 0, 1 or 2 (got " + std::to_string(order) + ")");
}

void HoldExtrapolator::record(double t, const std::vector<double>& x)
{
  // keep the history ordered and free of near-duplicate times
  const double tiny = 1e-14 * std::max(1.0, std::abs(t));
  history_.erase(std::remove_if(history_.begin(), history_.end(),
                                [&](const auto& h) { return std::abs(h.first - t) <= tiny || h.first > t; }),
                 history_.end());
  history_.emplace_front(t, x);
  while (static_cast<int>(history_.size()) > order_ + 1) history_.pop_back();
}

void HoldExtrapolator::predict(double t, std::vector<double>& x) const
{
  if (history_.empty()) return;
  const int n = std::min(order_ + 1, size());
  // Lagrange weights of the last n solutions at time t
  std::vector<double> w(n, 1.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i) w[i] *= (t - history_[j].first) / (history_[i].first - history_[j].first);
  std::fill(x.begin(), x.end(), 0.0);
  for (int i = 0; i < n; ++i)
    for (std::size_t r = 0; r < x.size(); ++r) x[r] += w[i] * history_[i].second[r];
}

void HoldExtrapolator::reset()
{
  while (history_.size() > 1) history_.pop_back();
}

}  // namespace catena::cutjoint
