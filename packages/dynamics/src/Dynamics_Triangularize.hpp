#pragma once
/// \file Dynamics_Triangularize.hpp
/// The tip-to-base sweep of eqs. (14-22) with a hook: after(j) runs for each
/// body j once its U = I-hat P, M_kk^-1 and u are formed, before its I-hat
/// and F-hat pass to the parent. What rides along (the handles' V and
/// Lambda) then overlaps the sweep's own chain of dependent updates instead
/// of following it in a pass of its own.
/// Included by the translation units that run sweeps; callers mark the
/// function that calls it CATENA_FLATTEN.
#include <cmath>

#include "Dynamics_BodyKinematics.hpp"
#include "Dynamics_SubchainData.hpp"
#include "Spatial_SmallInverse.hpp"

namespace catena::dynamics {

/// Which halves of the sweep run: the inertia half (I-hat, U, M_kk^-1)
/// needs only the poses and the geometry (P, S, each body's own I-hat); the
/// force half (F-hat, u) needs the motion too, and the inertia half's U and
/// M_kk^-1. Both at once is the plain sweep; a subchain whose base's motion
/// is not yet known runs the inertia half meanwhile (Dynamics_RelativePoses.hpp).
enum TriangularHalf : unsigned { kInertiaHalf = 1, kForceHalf = 2, kBothHalves = 3 };

namespace detail {

/// The inverse of a symmetric positive definite 3 x 3 matrix (its lower
/// half read), by cofactors: false where it is not positive definite by
/// its leading minors.
inline bool invertSymmetricPositive3(const Mat3& A, Mat3& out)
{
  const double a = A(0, 0), b = A(1, 0), c = A(2, 0), e = A(1, 1), f = A(2, 1), i = A(2, 2);
  const double c00 = e * i - f * f, c01 = c * f - b * i, c02 = b * f - c * e;
  const double det = a * c00 + b * c01 + c * c02;
  if (!(a > 0.0) || !(a * e - b * b > 0.0) || !(det > 0.0)) return false;
  const double inv = 1.0 / det;
  out(0, 0) = c00 * inv;
  out(1, 0) = out(0, 1) = c01 * inv;
  out(2, 0) = out(0, 2) = c02 * inv;
  out(1, 1) = (a * i - c * c) * inv;
  out(2, 1) = out(1, 2) = (b * c - a * f) * inv;
  out(2, 2) = (a * e - b * b) * inv;
  return true;
}

/// M_kk^-1 of a floating base whose I-hat has no coupling of turning and
/// moving (a body alone: its rotational inertia and its mass), the two 3 x 3
/// halves inverted apart; false where I-hat couples them or a half is not
/// positive definite.
inline bool invertUncoupledInertia(const Mat6& I, double* out)
{
  for (int c = 0; c < 3; ++c)
    for (int r = 3; r < 6; ++r)
      if (I(r, c) != 0.0) return false;
  Mat3 Ai, Bi;
  if (!invertSymmetricPositive3(I.topLeftCorner<3, 3>(), Ai) ||
      !invertSymmetricPositive3(I.bottomRightCorner<3, 3>(), Bi))
    return false;
  Eigen::Map<Mat6> D(out);
  D.setZero();
  D.topLeftCorner<3, 3>() = Ai;
  D.bottomRightCorner<3, 3>() = Bi;
  return true;
}

}  // namespace detail

/// triangularizeTipToBase() (Dynamics_Recursive.hpp) calling after(j): of
/// the inertia half, after U and M_kk^-1; of the force half, after u.
template <unsigned kHalves = kBothHalves, class AfterBody>
inline void triangularizeTipToBase(const Model& m, double t, const Vec6* R, const double* tau0, SubchainData& d,
                                   AfterBody&& after)
{
  constexpr bool kInertia = kHalves & kInertiaHalf, kForce = kHalves & kForceHalf;
  using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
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
      // nu columns of fixed size 6 (at most 6 of them): a dynamic-size
      // product or inverse here went through Eigen's blocked kernels, whose
      // packing cost more than the arithmetic (a floating body: 8 000
      // instructions a body, most of the full descriptor's sweep)
      const Vec6* P = &d.P[a];
      Vec6* U = &d.U[a];
      double* Dinv = d.Dinv.data() + d.dAdr[j];  // nu x nu, column-major
      // a floating base's P is the identity: U = I-hat and M_kk = I-hat
      const bool unitP = j == 0 && d.floatingBase;
      if constexpr (kInertia) {
        if (unitP && nu == 6 && detail::invertUncoupledInertia(I, Dinv)) {
          // a body alone: its inertia's two halves inverted apart
          for (int r = 0; r < 6; ++r) U[r] = I.col(r);
        } else {
          double D[36];  // M_kk = P^T I-hat P, lower half, column-major with stride 6
          for (int r = 0; r < nu; ++r) {
            if (unitP) {
              U[r] = I.col(r);
              for (int r2 = 0; r2 <= r; ++r2) D[r + 6 * r2] = I(r2, r);
              continue;
            }
            const Vec6& Pr = P[r];
            U[r] = (I.col(0) * Pr[0] + I.col(1) * Pr[1]) + (I.col(2) * Pr[2] + I.col(3) * Pr[3]) +
                   (I.col(4) * Pr[4] + I.col(5) * Pr[5]);
            for (int r2 = 0; r2 <= r; ++r2) D[r + 6 * r2] = P[r2].dot(U[r]);
          }
          if (!spatial::invertSymmetricPositive(D, nu, Dinv)) {
            // not positive definite (a massless body): the general inverse, as before
            MatX full(nu, nu);
            for (int c = 0; c < nu; ++c)
              for (int r = c; r < nu; ++r) full(r, c) = full(c, r) = D[r + 6 * c];
            Eigen::Map<MatX>(Dinv, nu, nu) = full.inverse();
          }
        }
      }
      if constexpr (kForce)
        for (int r = 0; r < nu; ++r) d.u[a + r] = tau[r] + (unitP ? F[r] : P[r].dot(F));
      after(j);
      if (jp < 0) continue;
      // U M_kk^-1, column by column
      Vec6 UD[6];
      for (int r = 0; r < nu; ++r) {
        UD[r] = U[0] * Dinv[nu * r];
        for (int r2 = 1; r2 < nu; ++r2) UD[r] += U[r2] * Dinv[r2 + nu * r];
      }
      if constexpr (kInertia) {
        Ia = I;
        for (int r = 0; r < nu; ++r) Ia.noalias() -= UD[r] * U[r].transpose();
      }
      if constexpr (kForce) {
        Fa = F;
        for (int r = 0; r < nu; ++r) Fa -= UD[r] * d.u[a + r];
      }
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
