#pragma once
/// \file Dynamics_LoopJoint.hpp
/// The constraint of a loop-closing joint at the current state. A loop joint
/// adds no coordinates: its "coordinates" are fitted to the relative pose of
/// its two frames, and the constraint is that the child's motion relative to
/// the parent stays in the span of the joint's partial velocities P (eqs.
/// 31-33): chi (A_child - S^T A_parent - kappa) = 0. Where the state drifts
/// off the constraint (integration error), the violations chi e (pose) and
/// chi V_rel (velocity) measure by how much; they drive Baumgarte's
/// stabilization and the projection of the state back onto the constraints.
#include <vector>

#include "Dynamics_BodyKinematics.hpp"
#include "Spatial_Shift.hpp"

namespace catena::dynamics {

using spatial::Shift;

/// Geometry of one cut joint at the current state (eqs. 31-33), world
/// components about the child's mass center.
struct CutKinematics {
  int nu = 0, rows = 0;
  Mat6 P;        ///< partial velocities of the cut joint at the child's mass center, world (6 x nu)
  Mat6 chi;      ///< orthogonal complement, chi P = 0, orthonormal rows (rows x 6), eq. (32)
  Shift S;       ///< parent mass center to child mass center (eq. 6)
  Vec6 kappa;    ///< velocity-product part of the child's acceleration relative to the parent
  /// Loop joints only (zero for tree cuts, which cannot drift):
  Vec6 positionError = Vec6::Zero();  ///< chi e, e = [rotation; translation] of Jc off the joint's reach (rows) [rad, m]
  Vec6 velocityError = Vec6::Zero();  ///< chi V_rel: relative velocity off the span of P (rows) [rad/s, m/s]
};

/// Evaluates loop-closing joint l from the world kinematics of its bodies.
CutKinematics evaluateLoopJoint(const Model& m, int l, const BodyKinematics& kin);
/// The same, written over `out` (every field).
void evaluateLoopJoint(const Model& m, int l, const BodyKinematics& kin, CutKinematics& out);

/// Baumgarte's stabilization of the loop constraints: the constraint
/// acceleration is asked to obey C'' + 2 alpha C' + beta^2 C = 0 instead of
/// C'' = 0, so drift decays instead of growing. alpha = beta = 0: none.
struct BaumgarteGains {
  double alpha = 0.0;  ///< [1/s]
  double beta = 0.0;   ///< [1/s]
};

}  // namespace catena::dynamics
