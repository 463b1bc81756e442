#pragma once
/// \file CutJoint_WarmStart.hpp
/// The initial guess for F_c: the last solutions extrapolated in time by a
/// zero-, first- or second-order hold (paper section III.B and its ref. 46).
#include <deque>
#include <vector>

namespace catena::cutjoint {

class HoldExtrapolator {
public:
  /// \param order 0 (the last F_c), 1 (linear through the last two) or 2 (quadratic through three).
  explicit HoldExtrapolator(int order = 0);

  /// Records the solution found at time t. Solutions at a time already
  /// recorded replace it (a rejected step, or a stage at the same time).
  void record(double t, const std::vector<double>& x);
  /// Writes the extrapolated guess for time t into x; leaves x alone while
  /// no solution is recorded.
  void predict(double t, std::vector<double>& x) const;
  /// Forgets all but the last solution: after a discontinuity in the
  /// applied loads, older solutions predict nothing.
  void reset();

  int order() const { return order_; }
  int size() const { return static_cast<int>(history_.size()); }

private:
  int order_;
  std::deque<std::pair<double, std::vector<double>>> history_;  ///< newest first
};

}  // namespace catena::cutjoint
