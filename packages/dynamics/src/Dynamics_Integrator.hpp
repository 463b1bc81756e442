#pragma once
/// \file Dynamics_Integrator.hpp
/// Time integration of x = [q; v] with Boost.Odeint: fixed-step RK4 or
/// adaptive Dormand-Prince 5(4). Quaternion coordinates are renormalized after
/// every accepted step; joints with specified motion follow their functions.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "Dynamics_Evaluator.hpp"
#include "Dynamics_StatePartition.hpp"

namespace catena::dynamics {

struct IntegratorOptions {
  enum class Method { RungeKutta4, DormandPrince5 };
  Method method = Method::DormandPrince5;
  double timeStep = 1e-3;   ///< RK4: the step; Dormand-Prince: the first trial step [s]
  double absTol = 1e-8;     ///< Dormand-Prince absolute tolerance
  double relTol = 1e-8;     ///< Dormand-Prince relative tolerance
  double maxStep = 0.0;     ///< Dormand-Prince largest step, 0 = unlimited [s]
};

IntegratorOptions::Method integrationMethodFromName(const std::string& name);

/// Counters since construction.
struct IntegratorStats {
  std::int64_t steps = 0;        ///< accepted steps
  std::int64_t rejected = 0;     ///< rejected trial steps (adaptive only)
  std::int64_t evaluations = 0;  ///< calls of the dynamics
  double lastStep = 0.0;         ///< size of the last accepted step [s]
};

/// Integrates one model with one dynamics evaluator. The state vector layout
/// is [q (nq); v (nv)], model order, so a subchain owns contiguous slices of
/// each half; or, with a StatePartition, one process's share of it, the
/// dynamics being evaluated by all processes together (HybridDynamics with a
/// distributed state). Every process then takes the same steps: Dormand-
/// Prince's error norm is the largest over the processes.
class Integrator {
public:
  Integrator(const Model& m, DynamicsEvaluator& dynamics, const IntegratorOptions& options);
  /// \param maxOverProcesses the largest of a value over all processes
  ///   (collective; every process calls it with its own)
  Integrator(const Model& m, DynamicsEvaluator& dynamics, const IntegratorOptions& options, StatePartition share,
             std::function<double(double)> maxOverProcesses);
  ~Integrator();

  /// Advances (t, x) to exactly tEnd; x is the share (share().size()).
  void advance(double& t, std::vector<double>& x, double tEnd);

  /// dx/dt at (t, x): the right-hand side handed to Odeint.
  void derivative(const std::vector<double>& x, std::vector<double>& dxdt, double t);

  /// Overwrites the share's coordinates and speeds of specified joints with their values at t.
  void applyPrescribed(double t, std::vector<double>& x) const;

  const StatePartition& share() const { return share_; }

  /// Called after every accepted step with the new (t, x), e.g. to project
  /// the state onto loop constraints.
  void setStepHook(std::function<void(double, std::vector<double>&)> hook) { hook_ = std::move(hook); }

  const IntegratorStats& stats() const { return stats_; }
  /// Takes up the counters of an earlier run that this one continues (a
  /// restart), and its last step as Dormand-Prince's next trial step.
  void restore(const IntegratorStats& stats)
  {
    stats_ = stats;
    if (stats.lastStep > 0.0) trialStep_ = stats.lastStep;
  }

private:
  struct Steppers;
  const Model& model_;
  DynamicsEvaluator& dynamics_;
  IntegratorOptions options_;
  StatePartition share_;
  IntegratorStats stats_;
  /// the share's specified joints at t (x's copy), and the share in the
  /// model's layout with its accelerations (a share short of the whole)
  std::vector<double> scratch_, q_, v_, qdd_;
  double trialStep_;
  bool hasQuaternions_ = false, hasPrescribed_ = false;
  Steppers* steppers_;
  std::function<void(double, std::vector<double>&)> hook_;
};

}  // namespace catena::dynamics
