#pragma once
/// \file Dynamics_HybridHandles.hpp
/// What the hybrid method forms at each subchain's handles, and its
/// per-subchain steps as free functions over (model, subchain data, handles),
/// one job each, named by direction. Private to the dynamics package.
///
/// The paper's names (section II.C); a handle is any body a cut load acts on
/// (the paper has the terminal body and the base):
///   T-hat F_c (eq. 27)         Walk::Y = (W^h_k)^T: handle h's load carried to body k
///   B_T^{ik}, B_0^{ik} (29-30) M_kk^-1 V^h_k, V = P^T W, for h the terminal
///                              body or the base; their recursive term
///                              -I-hat S^T P B^{i(k-1)} is the base-to-tip pass
///   zeta^{ik} (eqs. 23, 28)    backSubstituteWithHandles(): u_k += sum_h V^h_k f_h, then that pass
///   A-bar at a handle (eq. 31) A0 (without cut loads) + sum_h' Lambda_{hh'} f_h'
#include <vector>

#include "Dynamics_CutSystem.hpp"
#include "Dynamics_LoopJoint.hpp"
#include "Dynamics_SubchainData.hpp"
#include "Dynamics_Triangularize.hpp"
#include "Model_CutSet.hpp"

namespace catena::dynamics {

using Mat6x = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
/// A 6-vector padded to 8 and a 6x6 matrix with its columns so padded: one
/// AVX-512 register (two AVX ones) per column, for the handle pass
using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat86 = Eigen::Matrix<double, 8, 6>;

using model::CutSet;

/// What one subchain forms at its handles.
struct SubchainHandles {
  std::vector<int> body;  ///< local body index of each handle                           (nh)
  struct Touch {
    int cut = -1;
    int handle = -1;
    bool child = false;  ///< the handle is the cut's child (for a tree cut: this subchain's base), else its parent
    Mat6 G;             ///< 6 x rows: load on the handle per unit load measure number
  };
  std::vector<Touch> touch;                ///< the cuts whose loads act on this subchain
  std::vector<std::vector<int>> through;   ///< per local body: handles whose base path passes it
  std::vector<std::vector<int>> path;      ///< per handle: the local bodies from it to the base, with speeds
  std::vector<Vec8> V;       ///< V^h_k = P_k^T W^h_k as one (padded) 6-vector per speed, [h * nv + speed]
  std::vector<Mat6> Lambda;  ///< handle compliance blocks, [h * nh + h']
  std::vector<Vec6> A0;      ///< handle accelerations without cut loads                (nh)
  std::vector<Vec8> f;       ///< handle loads of the solved F_c, padded                   (nh)
  /// per handle, its pass to the base so far (handleStep())
  struct Walk {
    Mat86 Y, L;  ///< (W^h_k)^T and the diagonal Lambda block, columns padded
    Vec8 A0;
  };
  std::vector<Walk> walk;
  std::vector<Mat6> blocks;  ///< addSubchainBlocks()' Lambda_ab G_b for handle a and touch b, [a * touches + b]
  int nv = 0;  ///< the subchain's speeds
  int nh() const { return static_cast<int>(body.size()); }
  /// V^h_k of handle i from local speed a on
  Vec8* Vat(int i, int a) { return V.data() + i * nv + a; }
  const Vec8* Vat(int i, int a) const { return V.data() + i * nv + a; }
};


/// Where the loads of the cuts touching subchain s act: its base for its
/// own cut (tree or loop child), the parent of each distal cut, the bodies
/// of its loop joints; for each body, the handles whose path passes it.
SubchainHandles layOutHandles(const Model& m, const CutSet& cuts, int s, const SubchainData& d);

/// One body of each handle's pass to the base (eqs. 27-30 at the handles).
template <unsigned kHalves>
void handleStep(const Model& m, double t, const SubchainData& d, SubchainHandles& h, int j);

/// The coupling blocks Lambda_{hh'} of handles whose base paths meet, from
/// the V that handleStep() kept.
void formHandleCouplings(const Model& m, const SubchainData& d, SubchainHandles& h);

/// Tip to base in world: the triangularization (eqs. 14-22) with the
/// handles' pass riding along, then their couplings. The kinematics
/// (d, kin) and applied loads are formed.
void sweepWithHandles(const Model& m, double t, const AppliedLoads& loads, SubchainData& d, SubchainHandles& h);

/// The subchain's blocks of Gamma and Psi (eq. 33): G, the load on a handle
/// per unit load measure number (chi^T on the child, -S chi^T on the
/// parent), then G^T Lambda G and chi kappa - G^T A0 (a loop joint's rows
/// with Baumgarte's terms), appended to `values`.
void addSubchainBlocks(const CutSet& cuts, const std::vector<CutKinematics>& cutKin, const BaumgarteGains& gains,
                       SubchainHandles& h, CutSystemValues& values);

/// Base to tip: the loads of the solved F_c (`lambda`) on the handles, in
/// the subchain's frame (`baseR`: its base's world rotation where it is
/// swept in its base's frame, else null), carried into each joint's equation
/// (zeta, eqs. 27-30) and qdd solved (eqs. 23-26) into d.eta.
void backSubstituteWithHandles(const Model& m, double t, const CutSet& cuts, const std::vector<CutKinematics>& cutKin,
                               const std::vector<double>& lambda, const Mat3* baseR, SubchainData& d,
                               SubchainHandles& h);

/// Tree cut c's geometry from its distal subchain's data (P and kappa of the
/// cut joint) and the world kinematics of its bodies: chi spanning the
/// complement of P (eq. 32) and the shift from the parent's mass center,
/// written over `ck`.
void treeCutKinematics(const model::CutJoint& cut, const SubchainData& distal, const BodyKinematics& kin,
                       CutKinematics& ck);

/// A cut joint's own spring, damper and forces as an equal and opposite pair
/// of loads along its free directions: F = P (P^T P)^-1 tau on the child.
void addCutJointLoad(const Model& m, const model::CutJoint& cut, const CutKinematics& ck, AppliedLoads& loads);

/// A tree cut joint's qdd from A_child - kappa = S^T A_parent + P qdd (eq.
/// 31), least squares, as the two sides' shares (the solution is linear in
/// the two sides, so the process of each side forms its own and the
/// receivers add them): the child's from its world acceleration, the
/// parent's from its own; a side given as null is left alone.
void cutJointShares(const CutKinematics& ck, const Vec6* childAcceleration, const Vec6* parentAcceleration,
                    Eigen::Matrix<double, 6, 1>& child, Eigen::Matrix<double, 6, 1>& parent);

template <unsigned kHalves>
void handleStep(const Model& m, double t, const SubchainData& d, SubchainHandles& h, int j)
{
  // one body of each handle's pass to the base: V^h_k, and with it the
  // diagonal compliance block and A0; W^h is carried as its transpose Y, so that
  // V = Y P, the update of eq. (22) and the shift are all column operations.
  // It runs inside the triangularization, just after body j's U, M_kk^-1 and
  // u: its chain of dependent updates of Y then overlaps the sweep's own.
  // V and Lambda belong to the triangularization's inertia half, A0 to its
  // force half (Dynamics_Triangularize.hpp).
  constexpr bool kInertia = kHalves & kInertiaHalf, kForce = kHalves & kForceHalf;
  const int nh = h.nh();
  const int k = d.body[j], nu = d.vNum[j], a = d.vAdr[j], jp = d.parent[j];
  const SubchainData::ConstBlock Dinv = d.jointDinv(j);
  for (int i : h.through[j]) {
    SubchainHandles::Walk& w = h.walk[i];
    Mat86& Y = w.Y;  // (W^h_k)^T, rows 6-7 zero
    Mat86& L = w.L;
    Vec8& A0 = w.A0;
    if (j == h.body[i]) {
      if constexpr (kInertia) {
        Y.setIdentity();
        L.setZero();
      }
      if constexpr (kForce) {
        A0.setZero();
        A0.head<6>() = d.At[j];
      }
    }
    Vec8* V = h.Vat(i, a);
    // at the handle's own body Y is the identity: V = P; and a floating
    // base's P is the identity too (V, below, the unit vectors)
    const bool atHandle = j == h.body[i], unitV = atHandle && j == 0 && d.floatingBase;
    // V = Y P with the columns summed in pairs: the pass is one long chain
    // of dependent updates of Y, so its latency is what counts
    if constexpr (kInertia)
      for (int r = 0; r < nu; ++r) {
        const Vec6& P = d.P[a + r];
        if (atHandle) {
          V[r] << P, 0.0, 0.0;
          continue;
        }
        V[r] = (Y.col(0) * P[0] + Y.col(1) * P[1]) + (Y.col(2) * P[2] + Y.col(3) * P[3]) +
               (Y.col(4) * P[4] + Y.col(5) * P[5]);
      }
    if (nu == 0) {
      // a weld: nothing to eliminate, only the shift below
    } else if (m.isPrescribed(k)) {
      if constexpr (kForce)
        for (int r = 0; r < nu; ++r) A0 += V[r] * m.prescribed()[k].coordinate[r].acceleration(t);
    } else if (nu == 1) {
      // Lambda += V M_kk^-1 V^T, A0 += V M_kk^-1 u (eqs. 27-30 at the handle)
      const Vec8 VD = Dinv(0, 0) * V[0];
      if constexpr (kForce) A0 += VD * d.u[a];
      if constexpr (kInertia) {
        L.noalias() += VD * V[0].head<6>().transpose();
        // T (eq. 22) applied to W: W - U M_kk^-1 V^T, i.e. Y - V (M_kk^-1 U)^T
        if (jp >= 0) Y.noalias() -= VD * d.U[a].transpose();
      }
    } else if (unitV) {
      // V = I: V M_kk^-1 is M_kk^-1, and Lambda += M_kk^-1
      Vec8 VD[6];
      for (int r = 0; r < nu; ++r) {
        VD[r] << Dinv.col(r), 0.0, 0.0;
        if constexpr (kForce) A0 += VD[r] * d.u[a + r];
        if constexpr (kInertia) L.col(r) += VD[r];
      }
      if (kInertia && jp >= 0)
        for (int r = 0; r < nu; ++r) Y.noalias() -= VD[r] * d.U[a + r].transpose();
    } else {
      Vec8 VD[6];
      for (int r = 0; r < nu; ++r) {
        VD[r].setZero();
        for (int r2 = 0; r2 < nu; ++r2) VD[r] += Dinv(r2, r) * V[r2];
        if constexpr (kForce) A0 += VD[r] * d.u[a + r];
        if constexpr (kInertia) L.noalias() += VD[r] * V[r].head<6>().transpose();
      }
      if (kInertia && jp >= 0)
        for (int r = 0; r < nu; ++r) Y.noalias() -= VD[r] * d.U[a + r].transpose();
    }
    if (jp < 0) {
      if constexpr (kInertia) h.Lambda[i * nh + i] = L.topRows<6>();
      if constexpr (kForce) h.A0[i] = A0.head<6>();
      continue;
    }
    if constexpr (kInertia) {
      // S moves the forces to the parent's mass center (eq. 7): W <- S W, so
      // Y <- Y S^T adds r x-weighted columns 3-5 to columns 0-2
      const Vec3& rr = d.S[j].r();
      const double x = rr.x(), y = rr.y(), z = rr.z();
      Y.col(0) += y * Y.col(5) - z * Y.col(4);
      Y.col(1) += z * Y.col(3) - x * Y.col(5);
      Y.col(2) += x * Y.col(4) - y * Y.col(3);
    }
  }
}

}  // namespace catena::dynamics
