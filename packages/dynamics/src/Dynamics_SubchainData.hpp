#pragma once
/// \file Dynamics_SubchainData.hpp
/// Per-subchain workspace of the state-space O(n) recursion (paper eqs.
/// 3-26). Sized once from the model; every step overwrites it. Arrays are
/// indexed by the body's position j in Subchain::bodies (parents first) or,
/// for per-speed arrays, by the local speed address vAdr[j] .. + vNum[j].
/// Everything is in world components about each body's mass center.
#include <string>
#include <vector>

#include "Model_Model.hpp"
#include "Spatial_Shift.hpp"

namespace catena::dynamics {

using model::Model;
using model::Subchain;
using spatial::Mat3;
using spatial::Mat6;
using spatial::Shift;
using spatial::Vec3;
using spatial::Vec6;

struct SubchainData {
  SubchainData(const Model& m, const Subchain& sc);

  int nbody = 0;                ///< bodies in the subchain
  /// The base is the child of a cut joint: it floats, with the 6 speeds of
  /// its absolute [angular; mass-center] acceleration (P = U, eq. 31)
  bool floatingBase = false;
  int nv = 0;                   ///< generalized speeds of their inboard joints
  std::vector<int> body;        ///< model index of local body j                    (nbody)
  std::vector<int> parent;      ///< local index of the parent, -1 outside          (nbody)
  std::vector<int> vAdr, vNum;  ///< local speed slice of joint j                    (nbody)
  std::vector<int> dAdr;        ///< first entry of joint j's M_kk^-1 in Dinv       (nbody)
  std::vector<model::JointType> joint;  ///< type of joint j                         (nbody)
  std::vector<char> specified;  ///< 1 where joint j has specified motion            (nbody)

  std::vector<Shift> S;     ///< S^{ik}: parent mass center to body mass center, eq. (6)   (nbody)
  std::vector<Vec6> P;      ///< P^{ik}: partial velocities at the mass center, eq. (9)     (nv)
  std::vector<Vec6> At;     ///< A_t^{ik}: acceleration with all qdd = 0, eq. (4)          (nbody)
  std::vector<Mat6> Ihat;   ///< I-hat^{ik}: composite inertia, eqs. (14), (18)            (nbody)
  std::vector<Vec6> Fhat;   ///< F-hat^{ik}: composite force, eqs. (10), (15), (19)        (nbody)
  std::vector<Vec6> U;      ///< I-hat P: the columns that T removes, eq. (22)            (nv)
  std::vector<double> Dinv; ///< (M_kk)^-1 = (P^T I-hat P)^-1 of eq. (22), nu x nu each
  std::vector<double> u;    ///< tau + P^T F-hat: right side of eq. (24) before the eta-bar term  (nv)
  std::vector<Vec6> etaBar;   ///< eta-bar^{ik}: the part of A^{ik} explicit in qdd, eq. (25)  (nbody)
  std::vector<double> eta;  ///< eta^{ik}: qdd without cut-joint loads, eq. (24)           (nv)
  std::vector<double> drive;  ///< driving generalized force of specified joints           (nv)
  /// the first coordinate of each joint, its sine and cosine (what a
  /// revolute joint turns by), formed for all joints at once     (nbody)
  std::vector<double> angle, sinq, cosq;
  /// sinq and cosq are of the q of the next sweep that forms poses, which
  /// then uses them (formJointSines(); Dynamics_Recursive.hpp)
  bool sinesFormed = false;

  /// Joint j's slices: its columns of P and U (6 x nu), its M_kk^-1 (nu x
  /// nu, column-major) and its rows of u and eta.
  using Columns = Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>>;
  using ConstColumns = Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>>;
  using Block = Eigen::Map<Eigen::MatrixXd>;
  using ConstBlock = Eigen::Map<const Eigen::MatrixXd>;
  using Slice = Eigen::Map<Eigen::VectorXd>;
  using ConstSlice = Eigen::Map<const Eigen::VectorXd>;
  Columns jointP(int j) { return Columns(P[vAdr[j]].data(), 6, vNum[j]); }
  ConstColumns jointP(int j) const { return ConstColumns(P[vAdr[j]].data(), 6, vNum[j]); }
  ConstColumns jointU(int j) const { return ConstColumns(U[vAdr[j]].data(), 6, vNum[j]); }
  ConstBlock jointDinv(int j) const { return ConstBlock(Dinv.data() + dAdr[j], vNum[j], vNum[j]); }
  Slice jointu(int j) { return Slice(u.data() + vAdr[j], vNum[j]); }
  ConstSlice jointEta(int j) const { return ConstSlice(eta.data() + vAdr[j], vNum[j]); }
  /// What is inconsistent between this workspace and the model and subchain
  /// it was sized from (every array's length, the slices' addresses, parents
  /// before children), or empty: the check at the top of each evaluation in
  /// builds with CATENA_CHECKS (Spatial_Assert.hpp).
  std::string check(const Model& m) const;

  // the cut joint above a floating base (eqs. 31-33)
  int nuCut = 0;  ///< its degrees of freedom
  Mat6 Pcut;      ///< its partial velocities at the base's mass center, world (6 x nuCut)
  Vec6 kappa;     ///< the base's acceleration relative to the parent with qdd = 0: A_t of the cut joint
};

}  // namespace catena::dynamics
