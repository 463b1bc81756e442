#pragma once
/// \file Dynamics_Evaluator.hpp
/// The common face of the forward-dynamics formulations, so the driver, the
/// integrator and the tests can swap them.
#include <vector>

#include "Dynamics_BodyKinematics.hpp"

namespace catena::dynamics {

class DynamicsEvaluator {
public:
  virtual ~DynamicsEvaluator() = default;

  /// Generalized accelerations qdd (nv) at time t and state (q (nq), v (nv)).
  /// Speeds of joints with specified motion get their specified acceleration;
  /// their q, v entries must already hold the specified values.
  virtual void accelerations(double t, const double* q, const double* v, double* qdd) = 0;

  /// World kinematics of the last accelerations() call.
  virtual const BodyKinematics& kinematics() const = 0;

  /// Generalized forces the specified-motion joints need to follow their
  /// motion in the last call (nv entries, zero for free joints): the paper's
  /// D-term loads.
  virtual const std::vector<double>& drivingForces() const = 0;

  /// Loads from outside the model added at every later evaluation (null:
  /// none). Not copied: `loads` must stay alive, and its vectors must be
  /// empty or of size nbody (body) and nv (joint), while it is set.
  void setExternalLoads(const ExternalLoads* loads) { external_ = loads; }
  const ExternalLoads* externalLoads() const { return external_; }

protected:
  const ExternalLoads* external_ = nullptr;
};

}  // namespace catena::dynamics
