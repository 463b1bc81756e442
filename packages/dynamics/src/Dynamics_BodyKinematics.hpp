#pragma once
/// \file Dynamics_BodyKinematics.hpp
/// World-frame pose and motion of every body, indexed by model body. Written
/// by the kinematics sweep of whichever formulation runs; read by the applied
/// load evaluation, energies and output.
#include <vector>

#include "Model_Model.hpp"

namespace catena::dynamics {

using model::Model;
using spatial::Mat3;
using spatial::Mat6;
using spatial::Vec3;
using spatial::Vec6;

struct BodyKinematics {
  explicit BodyKinematics(int nbody = 0)
      : R(nbody), o(nbody), com(nbody), V(nbody) {}
  std::vector<Mat3> R;    ///< orientation of the body's computational frame (its Jc) in the world  (nbody)
  std::vector<Vec3> o;    ///< origin of the computational frame, world [m]                        (nbody)
  std::vector<Vec3> com;  ///< mass center, world [m]                                                (nbody)
  std::vector<Vec6> V;    ///< [angular velocity; mass-center velocity], world                      (nbody)

  /// World position of a point given in body k's body frame.
  Vec3 pointPosition(const Model& m, int k, const Vec3& p_body) const;
  /// World velocity of the body-fixed point at world position x.
  Vec3 pointVelocity(int k, const Vec3& x) const;
  /// Orientation of body k's own body frame in the world.
  Mat3 bodyRotation(const Model& m, int k) const;

  /// Body k's state as kStateSize doubles (R column by column, o, com, V),
  /// as it travels between processes.
  static constexpr int kStateSize = 21;
  void getState(int k, double* state) const;
  void setState(int k, const double* state);
};

/// Applied loads at one instant, in the paper's terms.
struct AppliedLoads {
  explicit AppliedLoads(int nbody = 0, int nv = 0) : R(nbody), tau(nv) {}
  /// R^{ik} of eq. (11): resultant applied moment and force on body k about
  /// its mass center, world components, gravity included                   (nbody)
  std::vector<Vec6> R;
  /// generalized forces along each joint's own speeds (springs, dampers,
  /// constant and tabulated joint forces)                                      (nv)
  std::vector<double> tau;
};

/// Loads a caller sets from outside the model before an evaluation (the
/// hook a coupled code uses); either vector may be empty (no such loads).
struct ExternalLoads {
  /// [torque; force] on each body, the force acting at its mass center, world frame   (nbody)
  std::vector<Vec6> body;
  /// generalized forces along each speed, model order, added to the joints' own      (nv)
  std::vector<double> joint;
};

/// Evaluates gravity, body loads, point-to-point elements and joint loads,
/// and adds the external loads `external` (may be null).
/// \param[in] kin world kinematics of all bodies at (q, v)
/// \param bodies the bodies whose R and joint forces tau are wanted (null:
///   all; tau is zero at the others' speeds, whose q and v are not read);
///   they must include those of every body load and point-to-point element.
void evaluateAppliedLoads(const Model& m, double t, const double* q, const double* v,
                          const BodyKinematics& kin, AppliedLoads& out, const std::vector<int>* bodies = nullptr,
                          const ExternalLoads* external = nullptr);

/// Adds joint k's spring, damper, constant and tabulated forces at (t, q, v)
/// to tau (nv, model order).
void addJointLoad(const Model& m, int k, double t, const double* q, const double* v, double* tau);

/// Tension [N] and length [m] of a point-to-point element (positive tension pulls the ends together).
struct ElementState {
  double length = 0.0, rate = 0.0, tension = 0.0;
  Vec3 xA = Vec3::Zero(), xB = Vec3::Zero();
};
ElementState evaluateElement(const Model& m, const model::PointToPointElement& e,
                             const BodyKinematics& kin);

/// Kinetic and potential energy (gravity, joint springs, point-to-point springs
/// and constant tensions) [J].
struct Energy {
  double kinetic = 0.0, potential = 0.0;
  double total() const { return kinetic + potential; }
};
Energy computeEnergy(const Model& m, const double* q, const BodyKinematics& kin);

/// Linear momentum and angular momentum about the world origin.
struct Momentum {
  Vec3 linear = Vec3::Zero(), angular = Vec3::Zero();
};
Momentum computeMomentum(const Model& m, const BodyKinematics& kin);

}  // namespace catena::dynamics
