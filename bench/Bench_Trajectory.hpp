#pragma once
/// \file Bench_Trajectory.hpp
/// Timing evaluations as a real run makes them: along an RK4 trajectory from
/// the deck's initial state, so that the iterative solvers are warm-started
/// by their holds of the previous solutions (at a fixed state a zero-order
/// hold would converge in no iterations at all). The trajectory goes on from
/// segment to segment; each segment's wall time over its evaluations is one
/// sample.
#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

#include "Bench_Timing.hpp"
#include "Decks_Deck.hpp"
#include "Dynamics_Integrator.hpp"

namespace catena::bench {

constexpr double kTrajectoryStep = 1e-3;  ///< RK4 step [s]: four evaluations per step

class TrajectoryRun {
public:
  TrajectoryRun(const decks::Deck& d, dynamics::DynamicsEvaluator& e)
      : integrator_(d.model, e, options())
  {
    x_ = d.q0;
    x_.insert(x_.end(), d.v0.begin(), d.v0.end());
  }

  void advanceSteps(int steps) { integrator_.advance(t_, x_, t_ + steps * kTrajectoryStep); }
  long long evaluations() const { return integrator_.stats().evaluations; }
  double time() const { return t_; }

  /// The number of steps (a power of two in [minSteps, maxSteps]) whose wall
  /// time passes `seconds`; the trial segments advance the trajectory.
  int calibrateSteps(double seconds, int minSteps, int maxSteps)
  {
    int steps = minSteps;
    for (;;) {
      if (wallOf(steps) >= seconds || steps >= maxSteps) return steps;
      steps = std::min(2 * steps, maxSteps);
    }
  }

  /// Median and minimum over `segments` segments of `steps` steps of the
  /// wall time per evaluation.
  Timing timeSegments(int segments, int steps)
  {
    std::vector<double> ns;
    for (int s = 0; s < segments; ++s) {
      const long long e0 = evaluations();
      const double w = wallOf(steps);
      ns.push_back(1e9 * w / double(evaluations() - e0));
    }
    std::sort(ns.begin(), ns.end());
    return {ns[ns.size() / 2], ns.front()};
  }

private:
  static dynamics::IntegratorOptions options()
  {
    dynamics::IntegratorOptions o;
    o.method = dynamics::IntegratorOptions::Method::RungeKutta4;
    o.timeStep = kTrajectoryStep;
    return o;
  }
  double wallOf(int steps)
  {
    const auto t0 = std::chrono::steady_clock::now();
    advanceSteps(steps);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  dynamics::Integrator integrator_;
  std::vector<double> x_;
  double t_ = 0.0;
};

}  // namespace catena::bench
