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
///
/// A handle's pass carries, instead of the handle's six load components, the
/// loads its cuts can put on it: the columns E of its touches' G side by side
/// (a planar revolute loop joint's 2, a tree cut's 6 - nu), wherever they
/// number at most 6 and the subchain is swept in world (its G known before
/// the sweep). Its V, Lambda and A0 are then E^T V, E_a^T Lambda E_b and
/// E^T A0 (in the handle's own columns), so that Gamma's blocks are read off
/// them; elsewhere E is the identity and they are the handle's full ones.
struct SubchainHandles {
  std::vector<int> body;  ///< local body index of each handle                           (nh)
  struct Touch {
    int cut = -1;
    int handle = -1;
    bool child = false;  ///< the handle is the cut's child (for a tree cut: this subchain's base), else its parent
    Mat6 G;             ///< 6 x rows: load on the handle per unit load measure number
    int rows = 0;       ///< the cut's
    int column = -1;    ///< where the handle is projected: its first column in the handle's E, else -1
  };
  std::vector<Touch> touch;                ///< the cuts whose loads act on this subchain
  std::vector<std::vector<int>> through;   ///< per local body: handles whose base path passes it
  std::vector<std::vector<int>> path;      ///< per handle: the local bodies from it to the base, with speeds
  std::vector<int> columns;  ///< per handle: the columns of its E (6 where E is the identity)
  std::vector<char> projected;  ///< per handle: E is its touches' G, else the identity
  std::vector<int> width;    ///< per handle: its pass's rows, its columns padded to 2, 4 or 8
  /// per handle, Y at its own body (where W is the identity), width x 6
  /// column-major: E^T, its touches' G side by side transposed (rows past
  /// its columns zero), where projected, else the identity. Formed before
  /// the sweep (formHandleLoads()), so that the pass starts from whole
  /// columns: Y built row by row and read back by columns at once stalls
  /// on store forwarding
  struct Start {
    alignas(64) double Y[48];
  };
  std::vector<Start> start;
  std::vector<Vec8> V;       ///< E^T V^h_k, V^h_k = P_k^T W^h_k, as one (padded) vector per speed, [h * nv + speed]
  std::vector<Mat6> Lambda;  ///< handle compliance blocks E_h^T Lambda_{hh'} E_h', [h * nh + h'] (columns x columns used)
  std::vector<Vec6> A0;      ///< E^T of the handle accelerations without cut loads            (nh)
  std::vector<Vec8> f;       ///< the solved F_c's loads on each handle, in its E's columns, padded (nh)
  /// per handle, its pass to the base so far (handleStep()), as width x 6
  /// (Y) and width x min(width, 6) (L) column-major arrays
  struct Walk {
    alignas(64) double Y[48];  ///< (E^T (W^h_k)^T): the handle's columns of the load carried to body k
    alignas(64) double L[48];  ///< the diagonal Lambda block so far
    alignas(64) double A0[8];
  };
  std::vector<Walk> walk;
  /// where two handles' paths meet: body j (with free speeds) that handles
  /// i < i2 both pass, by j then i; and the pairs (i, i2) that meet at all
  /// (the others' Lambda blocks stay zero)
  struct Meet {
    int j, i, i2;
  };
  std::vector<Meet> meets;
  std::vector<std::pair<int, int>> coupled;
  /// Gamma's blocks of the subchain, [touch a * touches + touch b]: where
  /// their entries start among the subchain's (row-major, side by side),
  /// and how many there are
  std::vector<int> blockAt;
  int entryCount = 0;
  bool everyTouchProjected = false;  ///< every block is Lambda~'s own (`copies`)
  /// Gamma's entries read straight off Lambda~ (both touches projected):
  /// Lambda's double `from` (of the blocks side by side) to the subchain's
  /// entry `at` (in the order of `at`)
  struct Copy {
    int from, at;
  };
  std::vector<Copy> copies;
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
/// `project`: whether handles may carry their cuts' columns (the subchain
/// is swept in world; false for a subchain swept in its base's frame, and
/// for the serial reference, which forms every handle's full blocks).
SubchainHandles layOutHandles(const Model& m, const CutSet& cuts, int s, const SubchainData& d, bool project = true);

/// G of each touch (the load on the handle per unit load measure number:
/// chi^T on the child, -S chi^T on the parent) and E of each projected
/// handle, from the cuts' geometry: before the sweep.
void formHandleLoads(const std::vector<CutKinematics>& cutKin, SubchainHandles& h);

/// One body of each handle's pass to the base (eqs. 27-30 at the handles).
template <unsigned kHalves>
void handleStep(const Model& m, double t, const SubchainData& d, SubchainHandles& h, int j);

/// The coupling blocks Lambda_{hh'} of handles whose base paths meet, from
/// the V that handleStep() kept.
void formHandleCouplings(const SubchainData& d, SubchainHandles& h);

/// Tip to base in world: the triangularization (eqs. 14-22) with the
/// handles' pass riding along, then their couplings. The kinematics
/// (d, kin) and applied loads are formed.
void sweepWithHandles(const Model& m, double t, const AppliedLoads& loads, SubchainData& d, SubchainHandles& h);

/// The subchain's blocks of Gamma and Psi (eq. 33), G^T Lambda G and chi
/// kappa - G^T A0 (a loop joint's rows with Baumgarte's terms), appended to
/// `values`; G from formHandleLoads().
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

namespace detail {

/// One body j of handle i's pass, its rows R (the handle's columns padded).
template <unsigned kHalves, int R>
inline void handleWalkStep(const Model& m, double t, const SubchainData& d, SubchainHandles& h, int i, int j)
{
  constexpr bool kInertia = kHalves & kInertiaHalf, kForce = kHalves & kForceHalf;
  constexpr int kLc = R < 6 ? R : 6;  // L's columns
  using VecR = Eigen::Matrix<double, R, 1>;
  const int nh = h.nh();
  const int k = d.body[j], nu = d.vNum[j], a = d.vAdr[j], jp = d.parent[j];
  const SubchainData::ConstBlock Dinv = d.jointDinv(j);
  SubchainHandles::Walk& w = h.walk[i];
  Eigen::Map<Eigen::Matrix<double, R, 6>, Eigen::Aligned16> Y(w.Y);  // E^T (W^h_k)^T, rows past the columns zero
  Eigen::Map<Eigen::Matrix<double, R, kLc>, Eigen::Aligned16> L(w.L);
  Eigen::Map<VecR, Eigen::Aligned16> A0(w.A0);
  const bool projected = h.projected[i];
  if (j == h.body[i]) {
    // at the handle's own body W is the identity: Y = E^T, A0 = E^T A
    const Eigen::Map<const Eigen::Matrix<double, R, 6>, Eigen::Aligned16> Y0(h.start[i].Y);
    if constexpr (kInertia) {
      Y = Y0;
      L.setZero();
    }
    if constexpr (kForce) {
      const Vec6& At = d.At[j];
      A0 = (Y0.col(0) * At[0] + Y0.col(1) * At[1]) + (Y0.col(2) * At[2] + Y0.col(3) * At[3]) +
           (Y0.col(4) * At[4] + Y0.col(5) * At[5]);
    }
  }
  Vec8* V = h.Vat(i, a);
  // at the handle's own body of a full handle V = P; and a floating base's P
  // is the identity too (V, below, the unit vectors)
  const bool atHandle = j == h.body[i] && !projected, unitV = atHandle && j == 0 && d.floatingBase;
  auto v = [&](int r) { return V[r].template head<R>(); };
  // V = Y P with the columns summed in pairs: the pass is one long chain
  // of dependent updates of Y, so its latency is what counts
  if constexpr (kInertia)
    for (int r = 0; r < nu; ++r) {
      const Vec6& P = d.P[a + r];
      if (atHandle) {
        V[r] << P, 0.0, 0.0;
        continue;
      }
      v(r) = (Y.col(0) * P[0] + Y.col(1) * P[1]) + (Y.col(2) * P[2] + Y.col(3) * P[3]) +
             (Y.col(4) * P[4] + Y.col(5) * P[5]);
    }
  if (nu == 0) {
    // a weld: nothing to eliminate, only the shift below
  } else if (m.isPrescribed(k)) {
    if constexpr (kForce)
      for (int r = 0; r < nu; ++r) A0 += v(r) * m.prescribed()[k].coordinate[r].acceleration(t);
  } else if (nu == 1) {
    // Lambda += V M_kk^-1 V^T, A0 += V M_kk^-1 u (eqs. 27-30 at the handle)
    const VecR VD = Dinv(0, 0) * v(0);
    if constexpr (kForce) A0 += VD * d.u[a];
    if constexpr (kInertia) {
      L.noalias() += VD * v(0).template head<kLc>().transpose();
      // T (eq. 22) applied to W: W - U M_kk^-1 V^T, i.e. Y - V (M_kk^-1 U)^T
      if (jp >= 0) Y.noalias() -= VD * d.U[a].transpose();
    }
  } else if (unitV) {
    // V = I: V M_kk^-1 is M_kk^-1, and Lambda += M_kk^-1 (only a full
    // handle's, R = 8, is at its own body with V = P)
    if constexpr (R == 8) {
      VecR VD[6];
      for (int r = 0; r < nu; ++r) {
        VD[r].setZero();
        VD[r].template head<6>() = Dinv.col(r);
        if constexpr (kForce) A0 += VD[r] * d.u[a + r];
        if constexpr (kInertia) L.col(r) += VD[r];
      }
      if (kInertia && jp >= 0)
        for (int r = 0; r < nu; ++r) Y.noalias() -= VD[r] * d.U[a + r].transpose();
    }
  } else {
    VecR VD[6];
    for (int r = 0; r < nu; ++r) {
      VD[r].setZero();
      for (int r2 = 0; r2 < nu; ++r2) VD[r] += Dinv(r2, r) * v(r2);
      if constexpr (kForce) A0 += VD[r] * d.u[a + r];
      if constexpr (kInertia) L.noalias() += VD[r] * v(r).template head<kLc>().transpose();
    }
    if (kInertia && jp >= 0)
      for (int r = 0; r < nu; ++r) Y.noalias() -= VD[r] * d.U[a + r].transpose();
  }
  if (jp < 0) {
    if constexpr (kInertia) h.Lambda[i * nh + i].template topLeftCorner<kLc, kLc>() = L.template topRows<kLc>();
    if constexpr (kForce) h.A0[i].template head<kLc>() = A0.template head<kLc>();
    return;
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

}  // namespace detail

template <unsigned kHalves>
void handleStep(const Model& m, double t, const SubchainData& d, SubchainHandles& h, int j)
{
  // one body of each handle's pass to the base: V^h_k, and with it the
  // diagonal compliance block and A0; W^h is carried as its transpose Y, so that
  // V = Y P, the update of eq. (22) and the shift are all column operations,
  // in the handle's columns only (E^T Y: two rows for a planar loop joint's
  // handle instead of six).
  // It runs inside the triangularization, just after body j's U, M_kk^-1 and
  // u: its chain of dependent updates of Y then overlaps the sweep's own.
  // V and Lambda belong to the triangularization's inertia half, A0 to its
  // force half (Dynamics_Triangularize.hpp).
  for (int i : h.through[j]) {
    switch (h.width[i]) {
      case 2: detail::handleWalkStep<kHalves, 2>(m, t, d, h, i, j); break;
      case 4: detail::handleWalkStep<kHalves, 4>(m, t, d, h, i, j); break;
      default: detail::handleWalkStep<kHalves, 8>(m, t, d, h, i, j); break;
    }
  }
}

}  // namespace catena::dynamics
