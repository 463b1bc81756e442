#pragma once
/// \file Dynamics_MassMatrix.hpp
/// The independent O(n^3) reference: joint-space mass matrix M by the
/// composite-rigid-body method, the bias Q by Newton-Euler, and a Cholesky
/// solve M qdd = Q (eq. 1b). Written in body-local Plucker coordinates
/// (Featherstone), a formulation deliberately different from the paper's
/// world-frame mass-center recursion, so the two check each other.
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "Dynamics_Evaluator.hpp"

namespace catena::dynamics {

class MassMatrixDynamics : public DynamicsEvaluator {
public:
  explicit MassMatrixDynamics(const Model& m);

  void accelerations(double t, const double* q, const double* v, double* qdd) override;
  const BodyKinematics& kinematics() const override { return kin_; }
  const std::vector<double>& drivingForces() const override { return drive_; }

  /// M(q) of the last call (nv x nv, symmetric positive definite).
  const Eigen::MatrixXd& massMatrix() const { return M_; }
  /// Q(t, q, v) of the last call: applied generalized forces minus the
  /// velocity-product terms, so that M qdd = Q (nv).
  const Eigen::VectorXd& bias() const { return Q_; }

  /// Inverse dynamics (Newton-Euler): the load each joint transmits at
  /// (t, q, v) with accelerations qdd (nv, any formulation's), from the
  /// parent onto the child's subtree: [torque about the joint's point on the
  /// child (kinematics().o); force], world frame (nbody). The joint's own
  /// generalized forces are its P^T of it. `extra` (null, or nbody): loads not
  /// in the model, [torque; force] about each body's mass center, world
  /// (loop joints' constraint loads, for instance).
  void jointLoads(double t, const double* q, const double* v, const double* qdd, const std::vector<Vec6>* extra,
                  std::vector<Vec6>& out);

private:
  using MotionSubspace = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;

  /// Forward sweep: joint transforms, local velocities and qdd = 0
  /// accelerations, and the world kinematics kin_.
  void sweepKinematics(const double* q, const double* v);
  /// Composite-rigid-body assembly of M_ from X_, S_.
  void assembleMassMatrix();
  /// Newton-Euler with qdd = 0 and the applied loads: Q_ = tau - C.
  void assembleBias();

  const Model& model_;
  BodyKinematics kin_;
  AppliedLoads loads_;
  std::vector<double> drive_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd Q_;

  // Featherstone quantities, all in body-local Plucker coordinates of each
  // body's computational frame (its child joint frame Jc), about its origin.
  std::vector<Mat6> inertia_;        ///< spatial inertia of the body (constant)      (nbody)
  std::vector<Mat6> X_;              ///< ^kX_parent: parent coordinates to body k    (nbody)
  std::vector<MotionSubspace> S_;    ///< motion subspace of joint k, 6 x nu          (nbody)
  std::vector<Vec6> vel_;            ///< spatial velocity                           (nbody)
  std::vector<Vec6> acc_;            ///< spatial acceleration with qdd = 0          (nbody)
  std::vector<Vec6> force_;          ///< Newton-Euler joint force                    (nbody)
  std::vector<Mat6> composite_;      ///< composite-rigid-body inertia                (nbody)
  std::vector<int> freeSpeeds_, prescribedSpeeds_;
  Eigen::VectorXd qdd_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace catena::dynamics
