#pragma once
/// \file Dynamics_Recursive.hpp
/// The state-space O(n) recursion of Anderson & Duan (section II.B, eqs.
/// 3-26) over one subchain, and the evaluator that runs it over a model.
///
/// Three sweeps per evaluation:
///   computeKinematics           poses, S (eq. 6), P (eq. 9), velocities, A_t (eq. 4),
///                               each body's own I-hat and inertia force (eqs. 10, 18-19)
///   triangularizeTipToBase      F (eq. 10), I-hat, F-hat, T (eqs. 14-22)
///   solveBaseToTip              eta, eta-bar (eqs. 23-26): qdd
#include <vector>

#include "Dynamics_Evaluator.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

/// Positions, velocities, partial velocities and the qdd-free accelerations
/// A_t of the subchain's bodies, base to tip. Also starts I-hat with each
/// body's own central inertia and F-hat with its inertia force -I A_t - w x I w
/// (the applied loads come in triangularizeTipToBase).
/// \param[in,out] kin world kinematics, model-indexed: parents outside the
///   subchain are read from it, the subchain's bodies are written to it.
/// \param bodies how many of the subchain's bodies, from its base (-1: all);
///   1 gives a floating base's cut joint geometry (Pcut, kappa) alone.
/// \param first the first body swept (the earlier ones are read from d and kin).
///
/// The sweep's parts, a mask: kFormPoses forms the poses from q (without it
/// they are read from kin: given, or relative to a base, Dynamics_RelativePoses.hpp),
/// kTwists the twists, kGeometry P, S and the start of I-hat, kMotion A_t,
/// the start of F-hat and a floating base's cut-joint geometry (Pcut,
/// kappa). The inertia half of the triangularization needs only the poses
/// and the geometry, which lets a floating-base subchain start on it before
/// its base's motion is known. The sweeps (others throw std::invalid_argument):
///   kAllKinematics                     everything (the default)
///   kTwists | kGeometry | kMotion      the rest, from poses kin already holds
///   kGeometry, kTwists | kMotion       those two halves of it, in either order
///   kFormPoses | kTwists | kMotion     without P, S and I-hat (bodies = 1: a
///                                      floating base's world motion and cut joint)
///   kFormPoses | kTwists               world poses and twists only, about half
///                                      the cost: a proximal subchain's, for the
///                                      motion of a process's own bases
enum KinematicsPart : unsigned { kFormPoses = 1, kTwists = 2, kGeometry = 4, kMotion = 8 };
constexpr unsigned kAllKinematics = kFormPoses | kTwists | kGeometry | kMotion;
void computeKinematics(const Model& m, const double* q, const double* v, SubchainData& d, BodyKinematics& kin,
                       unsigned parts = kAllKinematics, int bodies = -1, int first = 0);

/// The sines and cosines of d's joints at q (d.sinq, d.cosq), the part of
/// the kinematics that needs no parent's state: a process forms them while
/// it waits for its base's. The next computeKinematics() on d that forms
/// poses takes them instead of forming them again (it must be of the same
/// q), and forms its own from then on.
void formJointSines(const Model& m, const double* q, SubchainData& d);

/// Adds the applied loads to F (eq. 10), then forms the composite inertia and
/// force of every body and the triangularization of eq. (22), tip to base.
/// \pre computeKinematics() for this state, and no
///   triangularizeTipToBase() since (it accumulates into I-hat and F-hat).
void triangularizeTipToBase(const Model& m, double t, const AppliedLoads& loads,
                            const BodyKinematics& kin, SubchainData& d);

/// The same with the body loads R (null: none) and the joint forces tau as
/// model-indexed arrays; Dynamics_Triangularize.hpp has it with a per-body hook.
void triangularizeTipToBase(const Model& m, double t, const Vec6* R, const double* tau, SubchainData& d);

/// eta and eta-bar (eqs. 24-26), base to tip: d.eta holds qdd when no
/// cut-joint loads act. Specified joints take their specified qdd and get
/// their driving force in d.drive.
/// \pre triangularizeTipToBase().
void solveBaseToTip(const Model& m, double t, SubchainData& d);

/// The sequential O(n) method: the whole tree as one subchain.
class RecursiveDynamics : public DynamicsEvaluator {
public:
  explicit RecursiveDynamics(const Model& m);

  void accelerations(double t, const double* q, const double* v, double* qdd) override;
  const BodyKinematics& kinematics() const override { return kin_; }
  const std::vector<double>& drivingForces() const override { return drive_; }

  const std::vector<SubchainData>& subchainData() const { return data_; }
  /// Every body's world pose and twist at (q, v), without the dynamics (for
  /// the output of a run whose processes evaluated only their shares).
  const BodyKinematics& kinematicsAt(const double* q, const double* v);

private:
  const Model& model_;
  BodyKinematics kin_;
  AppliedLoads loads_;
  std::vector<SubchainData> data_;
  std::vector<std::vector<int>> speed_;  ///< per subchain: model index of each local speed (nv)
  std::vector<double> drive_;
};

}  // namespace catena::dynamics
