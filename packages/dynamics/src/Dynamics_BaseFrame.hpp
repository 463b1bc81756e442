#pragma once
/// \file Dynamics_BaseFrame.hpp
/// A floating-base subchain swept in its base's own frame: axes of the base's
/// computational frame, origin at its mass center. What a process does for a
/// subchain whose proximal neighbour another process sweeps: the base's world
/// pose and twist come from there, so it forms first all that does not depend
/// on them, and the rest, O(1) per speed, once they arrive.
///
/// Of the base's state, only its angular velocity w_b (base-frame
/// components) enters the subchain's equations in this frame. In a frame
/// turning with w_b whose origin (the base's mass center) has no
/// acceleration (the floating base's own qdd stay out of A_t, eq. 31), a
/// body moving relative to it has
///     w = w_b + w_rel,  v = v_b + w_b x r + v_rel,
///     alpha = alpha_rel + w_b x w_rel,
///     a = a_rel + 2 w_b x v_rel + w_b x (w_b x r),
/// r its mass center relative to the base's, so its inertia force
/// -I alpha - w x I w, -m a (eqs. 10, 18) is quadratic in w_b and free of
/// v_b. Gravity, uniform, moves a free-floating subchain as a whole: its
/// joints' qdd and forces are those without it, and every body's
/// acceleration gains g, so it is left out here and added to the
/// accelerations the caller reads (A0 at the handles, A-bar). The force half
/// of the triangularization (eqs. 14-22) is linear in the forces, so each u
/// (eq. 24) is u_0 + C z with
///     z = [w_b; w_x^2, w_y^2, w_z^2, w_x w_y, w_x w_z, w_y w_z],
/// u_0 that of the relative motion with the joints' own forces, and C carried
/// tip to base beside it as 9 force columns.
///
///  1. sweepBaseFrame: poses, S, P, relative twists and accelerations, I-hat,
///     U, M_kk^-1, u_0 and C (the bulk of the sweep, none of it waiting);
///  2. completeBaseFrame: u = u_0 + C z for every speed.
///
/// Loads on the subchain's bodies do not enter here: gravity as above, the
/// others the caller applies at handles, as the cut loads (HybridDynamics).
/// qdd (eta) is the same in any frame; I-hat, U, P, A_t and A-bar are in the
/// base frame, and turn into world by the base's orientation.
#include <functional>
#include <vector>

#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

/// What stage 1 leaves for stage 2.
struct BaseFrameTerms {
  /// the entries of z, padded with zeros to 12: columns of 12 are three
  /// whole AVX registers, columns of 9 went by pairs
  static constexpr int kTerms = 12;
  /// a force [torque; force] per term as the rows of one matrix, so that
  /// each operation of the recursion is one on columns of terms
  using Forces = Eigen::Matrix<double, kTerms, 6>;
  using Coefficients = Eigen::Matrix<double, kTerms, 1>;
  std::vector<Forces> F;        ///< per local body: the composite force per term
  std::vector<Coefficients> C;  ///< per local speed: u's coefficients, C
  std::vector<double> u0;       ///< per local speed: u of the relative motion, u_0
};

/// Stage 1. \param tau the joints' own generalized forces (model-indexed);
/// \param[out] rel base-frame poses of the subchain's bodies and their twists
///   relative to the base (model-indexed); \param after called for each body
///   within the triangularization (Dynamics_Triangularize.hpp).
void sweepBaseFrame(const Model& m, double t, const double* q, const double* v, const double* tau, SubchainData& d,
                    BodyKinematics& rel, BaseFrameTerms& terms, const std::function<void(int)>& after = {});

/// Stage 2: d.u for the base's angular velocity wb (base-frame components),
/// without gravity. \pre sweepBaseFrame() for this state.
void completeBaseFrame(const Vec3& wb, const BaseFrameTerms& terms, SubchainData& d);

/// A_t of local body j in base-frame components (after stage 1), for the
/// base's angular velocity wb (A_t of the base itself is zero), gravity left out.
Vec6 baseFrameAcceleration(int j, const SubchainData& d, const BodyKinematics& rel, const Vec3& wb);

/// World pose and twist of model body k, the base frame being at world
/// position comb with orientation Rb and the base's twist (wb, vb) in
/// base-frame components.
void baseFrameToWorld(int k, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb, const Vec3& wb,
                      const Vec3& vb, BodyKinematics& world);

/// A 6x6 block (compliance, inertia) from the base frame to world: X B X^T
/// with X = diag(Rb, Rb).
Mat6 rotateBlock(const Mat3& Rb, const Mat6& B);
/// A 6-vector [angular; linear] turned by Rb.
inline Vec6 rotateVector(const Mat3& Rb, const Vec6& x)
{
  Vec6 y;
  y.head<3>() = Rb * x.head<3>();
  y.tail<3>() = Rb * x.tail<3>();
  return y;
}

}  // namespace catena::dynamics
