#pragma once
/// \file Dynamics_Triangularize.hpp
/// The tip-to-base sweep of eqs. (14-22) with a hook: after(j) runs for each
/// body j once its U = I-hat P, M_kk^-1 and u are formed, before its I-hat
/// and F-hat pass to the parent. What rides along (the handles' V and
/// Lambda) then overlaps the sweep's own chain of dependent updates instead
/// of following it in a pass of its own.
/// Included by the translation units that run sweeps; callers mark the
/// function that calls it CATENA_FLATTEN.
#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"

namespace catena::dynamics {

/// Which halves of the sweep run: the inertia half (I-hat, U, M_kk^-1)
/// needs only the poses and the geometry (P, S, each body's own I-hat); the
/// force half (F-hat, u) needs the motion too, and the inertia half's U and
/// M_kk^-1. Both at once is the plain sweep; a subchain whose base's motion
/// is not yet known runs the inertia half meanwhile (Dynamics_RelativePoses.hpp).
enum TriangularHalf : unsigned { kInertiaHalf = 1, kForceHalf = 2, kBothHalves = 3 };

/// triangularizeTipToBase() (Dynamics_Recursive.hpp) calling after(j): of
/// the inertia half, after U and M_kk^-1; of the force half, after u.
template <unsigned kHalves = kBothHalves, class AfterBody>
inline void triangularizeTipToBase(const Model& m, double t, const Vec6* R, const double* tau0, SubchainData& d,
                                   AfterBody&& after)
{
  constexpr bool kInertia = kHalves & kInertiaHalf, kForce = kHalves & kForceHalf;
  using Mat6x = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
  using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  for (int j = d.nbody - 1; j >= 0; --j) {
    const int k = d.body[j];
    const int nu = d.vNum[j], a = d.vAdr[j];
    const int jp = d.parent[j];
    const Mat6& I = d.Ihat[j];
    Vec6& F = d.Fhat[j];
    if (kForce && R) F += R[k];  // completes F of eq. (10) (eq. 19)
    // a floating base has no joint forces of its own: the cut joint's act as loads
    static const double kNoForces[6] = {0, 0, 0, 0, 0, 0};
    const double* tau = (j == 0 && d.floatingBase) ? kNoForces : tau0 + m.vAdr(k);

    Mat6 Ia;  // what body j passes to its parent: T^{ik} I-hat (S^{ik})^T before the shift
    Vec6 Fa;
    if (d.specified[j]) {
      // a specified joint transmits everything; its known qdd loads the parent
      if constexpr (kInertia) {
        Ia = I;
        for (int i = 0; i < nu; ++i) d.U[a + i] = I * d.P[a + i];
      }
      if constexpr (kForce) {
        Fa = F;
        for (int i = 0; i < nu; ++i) {
          d.u[a + i] = tau[i] + d.P[a + i].dot(F);
          Fa -= d.U[a + i] * m.prescribed()[k].coordinate[i].acceleration(t);
        }
      }
    } else if (nu == 1) {
      const Vec6& P = d.P[a];
      Vec6 U;
      double Dinv, u = 0.0;
      if constexpr (kInertia) {
        // I-hat P with the columns summed in pairs: a shorter dependency chain
        U = (I.col(0) * P[0] + I.col(1) * P[1]) + (I.col(2) * P[2] + I.col(3) * P[3]) +
            (I.col(4) * P[4] + I.col(5) * P[5]);
        Dinv = 1.0 / P.dot(U);  // 1 / M_kk
        d.U[a] = U;
        d.Dinv[d.dAdr[j]] = Dinv;
      } else {
        U = d.U[a];
        Dinv = d.Dinv[d.dAdr[j]];
      }
      if constexpr (kForce) {
        u = tau[0] + P.dot(F);
        d.u[a] = u;
      }
      after(j);
      if (jp < 0) continue;
      // T = S (U - I-hat P P^T / M_kk) (eq. 22) applied to I-hat and F-hat:
      // the parent gets S (I-hat - U U^T / M_kk) S^T and S (F-hat - U u / M_kk)
      const Shift& S = d.S[j];
      if constexpr (kInertia) S.addShiftedInertia(I, d.Ihat[jp], U, Dinv);
      if constexpr (kForce) d.Fhat[jp] += S.shiftForce(F - (Dinv * u) * U);
      continue;
    } else if (nu > 1) {
      Eigen::Map<const Mat6x> P(d.P[a].data(), 6, nu);
      Eigen::Map<Mat6x> U(d.U[a].data(), 6, nu);
      Eigen::Map<MatX> Dinv(d.Dinv.data() + d.dAdr[j], nu, nu);
      if constexpr (kInertia) {
        U.noalias() = I * P;
        const MatX D = P.transpose() * U;  // M_kk
        Dinv = D.inverse();
      }
      Eigen::Map<VecX> u(d.u.data() + a, nu);
      if constexpr (kForce) {
        u = P.transpose() * F;
        for (int i = 0; i < nu; ++i) u[i] += tau[i];
      }
      after(j);
      if (jp < 0) continue;
      const Mat6x UD = U * Dinv;
      if constexpr (kInertia) Ia.noalias() = I - UD * U.transpose();
      if constexpr (kForce) Fa.noalias() = F - UD * u;
    } else {  // weld: nothing to eliminate
      Ia = I;
      Fa = F;
    }
    if (nu == 0 || d.specified[j]) after(j);
    if (jp < 0) continue;
    // accumulate into the parent (eqs. 14-15)
    if constexpr (kInertia) d.S[j].addShiftedInertia(Ia, d.Ihat[jp]);
    if constexpr (kForce) d.Fhat[jp] += d.S[j].shiftForce(Fa);
  }
}

}  // namespace catena::dynamics
