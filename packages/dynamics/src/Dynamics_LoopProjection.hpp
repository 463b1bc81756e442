#pragma once
/// \file Dynamics_LoopProjection.hpp
/// Puts a state back on the constraints of the loop-closing joints: the
/// coordinates by Gauss-Newton steps on the pose violations, then the speeds
/// onto C v = 0, both as minimum-norm corrections (so redundant constraints,
/// as in a planar four-bar closed by a spatial joint, need no special care).
/// Used to assemble a deck's initial state and, optionally, after every
/// integration step against drift.
///
/// C is the Jacobian of the stacked loop violations chi V_rel with respect to
/// the generalized speeds, formed column by column from the kinematics at unit
/// speeds: O(n) per speed that moves a loop body. Fine for the loops of
/// mechanisms; for huge systems with loops prefer Baumgarte alone.
#include <vector>

#include <Eigen/Core>

#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

struct LoopViolation {
  double position = 0.0;  ///< largest |chi e| over the loop joints [rad, m]
  double velocity = 0.0;  ///< largest |chi V_rel| [rad/s, m/s]
};

class LoopProjector {
public:
  explicit LoopProjector(const Model& m);

  LoopViolation violation(const double* q, const double* v);

  /// Projects (q, v) in place until both violations are below `tolerance`
  /// (or `maxIterations` Gauss-Newton steps). Joints with specified motion
  /// are left alone. Returns the violations left.
  LoopViolation project(double* q, double* v, double tolerance, int maxIterations = 25);

  /// C(q): rows of all loop joints stacked (chi V_rel per unit speed), nv columns.
  const Eigen::MatrixXd& jacobian(const double* q);

private:
  void kinematics(const double* q, const double* v);
  /// Stacked chi e (positions) or chi V_rel (velocities) at the current kinematics.
  Eigen::VectorXd stacked(bool positions) const;
  const Model& model_;
  BodyKinematics kin_;
  std::vector<SubchainData> data_;
  std::vector<int> movers_;  ///< speeds that move some loop joint's bodies (and are not specified)
  int rows_ = 0;
  Eigen::MatrixXd C_;
};

}  // namespace catena::dynamics
