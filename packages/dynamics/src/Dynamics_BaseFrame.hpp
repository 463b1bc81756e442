#pragma once
/// \file Dynamics_BaseFrame.hpp
/// A floating-base subchain swept in its base's own frame: axes of the base's
/// computational frame, origin at its mass center. What a process on its own
/// does for a subchain whose proximal neighbour another process sweeps: the
/// base's world pose and twist come from there, so it forms first what does
/// not depend on them, and the rest once they arrive.
///
///  1. sweepBaseFrameGeometry: with the base held still, the poses, S, P, the
///     bodies' inertias, the twists V_rel and accelerations A_rel relative to
///     the base, and the inertia half of the triangularization (I-hat, U,
///     M_kk^-1; eqs. 14, 22): the bulk of the work, none of it waiting.
///  2. sweepBaseFrameMotion: given the base's twist (w_b, v_b), every body's
///     twist and A_t follow from the relative ones in O(1) each, as in a
///     frame that turns with w_b and whose origin has no acceleration
///     (the floating base's own qdd stay out of A_t, eq. 31):
///       w = w_b + w_rel,  v = v_b + w_b x r + v_rel,
///       alpha = alpha_rel + w_b x w_rel,
///       a = a_rel + 2 w_b x v_rel + w_b x (w_b x r),
///     r the mass center relative to the base's; then F-hat and u (eqs. 10,
///     15, 19, 22) with the world loads turned into the base frame.
///
/// qdd (eta) is the same in any frame; I-hat, U, P, A_t and A-bar are in the
/// base frame, and turn into world by the base's orientation.
#include <vector>

#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

/// Stage 1. \param[out] rel base-frame kinematics of the subchain's bodies
///   (model-indexed; the twists relative to the base); \param[out] Ic each
///   body's central inertia in the base frame, per local body.
void sweepBaseFrameGeometry(const Model& m, const double* q, const double* v, SubchainData& d,
                            BodyKinematics& rel, std::vector<Mat3>& Ic);

/// Stage 2. \param Rb orientation of the base frame in the world,
///   \param Vb the base's world twist [w; v at its mass center], \param loads
///   the world applied loads. rel's twists become the bodies' absolute twists
///   (in base-frame components).
/// \pre sweepBaseFrameGeometry() for this state.
void sweepBaseFrameMotion(const Model& m, double t, const AppliedLoads& loads, const Mat3& Rb, const Vec6& Vb,
                          const std::vector<Mat3>& Ic, SubchainData& d, BodyKinematics& rel);

/// A body's absolute twist in base-frame components from its twist relative
/// to the base (stage 1), its mass center r relative to the base's, and the
/// base's twist (wb, vb) in base-frame components.
inline Vec6 absoluteTwist(const Vec6& Vrel, const Vec3& r, const Vec3& wb, const Vec3& vb)
{
  Vec6 V;
  V.head<3>() = wb + Vrel.head<3>();
  V.tail<3>() = vb + wb.cross(r) + Vrel.tail<3>();
  return V;
}

/// World pose and twist of model body k from its base-frame ones (after
/// stage 2, or after stage 1 for the pose alone), the base frame being at
/// world position comb with orientation Rb.
void baseFrameToWorld(int k, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb, BodyKinematics& world);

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
