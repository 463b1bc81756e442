#include "Dynamics_Recursive.hpp"

#include "Dynamics_Triangularize.hpp"
#include "Spatial_SinCos.hpp"

#include <algorithm>
#include <cmath>

namespace catena::dynamics {

namespace {

using Mat6x = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

}  // namespace

namespace {

/// The kinematics sweep of bodies [first, bodies); kFull = false stops at
/// poses and twists (what a distal subchain's base needs from the proximal
/// bodies), skipping P, S, A_t and the start of I-hat and F-hat;
/// kPosesKnown reads the bodies' poses from kin instead of forming them (no
/// sines and cosines, no rotation products).
template <bool kFull, bool kPosesKnown = false>
CATENA_FLATTEN void kinematicsSweep(const Model& m, const double* q, const double* v, SubchainData& d, BodyKinematics& kin,
                     int bodies, int first = 0)
{
  const int nb = bodies < 0 ? d.nbody : std::min(bodies, d.nbody);
  // ground: at rest at the origin
  static const Mat3 kGroundR = Mat3::Identity();
  static const Vec3 kZero3 = Vec3::Zero();
  static const Vec6 kZero6 = Vec6::Zero();
  model::JointKinematics jk;
  if constexpr (!kPosesKnown) {
    // the revolute joints' sines and cosines, all at once (the others' are unused)
    for (int j = first; j < nb; ++j) d.angle[j] = q[m.qAdr(d.body[j])];
    if (nb > first) spatial::sinCos(d.angle.data() + first, nb - first, d.sinq.data() + first, d.cosq.data() + first);
  }
  for (int j = first; j < nb; ++j) {
    const int k = d.body[j];
    const int p = m.parent(k);
    // a floating base (the child of a cut joint) sweeps with its own 6 speeds;
    // its joint's nu speeds give the cut joint's P and kappa (eqs. 31-33)
    const bool floating = j == 0 && d.floatingBase;
    const int nu = floating ? d.nuCut : d.vNum[j], a = d.vAdr[j];
    const double* qk = q + m.qAdr(k);
    const double* vk = v + m.vAdr(k);

    // the joint's motion in its own frames first, while little else is live
    // across the calls (a revolute joint, the common case, turns about z)
    const bool revolute = d.joint[j] == model::JointType::Revolute;
    double c = 1.0, s = 0.0;
    if (revolute) {
      if constexpr (!kPosesKnown) {
        c = d.cosq[j];
        s = d.sinq[j];
      }
    } else {
      model::evaluateJoint(d.joint[j], qk, vk, jk);
    }

    // the parent's pose and motion; A_t of a parent outside the subchain is left out
    const Mat3& Rp = p >= 0 ? kin.R[p] : kGroundR;
    const Vec3& op = p >= 0 ? kin.o[p] : kZero3;
    const Vec3& cp = p >= 0 ? kin.com[p] : kZero3;
    const Vec6& Vp = p >= 0 ? kin.V[p] : kZero6;
    const Vec6& Atp = d.parent[j] >= 0 ? d.At[d.parent[j]] : kZero6;
    const Vec3 wp = Vp.head<3>(), vp = Vp.tail<3>();

    // pose of the parent joint frame Jp, then of the child joint frame Jc and
    // the mass center; the joint's partial velocities at the mass center
    // (eq. 9), its relative twist [wrel; prel] at the Jc origin and the qdd-free
    // rate of that twist [cang; clin], all in world components
    const model::Pose& tree = m.treePose(k);
    const Mat3 RpJ = Rp * tree.R;
    const Vec3 opJ = op + Rp * tree.p;
    Mat3& R = kin.R[k];
    Vec3& o = kin.o[k];
    Vec3 dk;  // Jc origin to mass center
    Vec3 wrel, prel, cang, clin;
    if (revolute) {
      // about the z axis that Jp and Jc share (column 2 of RpJ), no offset
      if constexpr (kPosesKnown) {
        dk = kin.com[k] - o;
      } else {
        R.col(0) = c * RpJ.col(0) + s * RpJ.col(1);
        R.col(1) = c * RpJ.col(1) - s * RpJ.col(0);
        R.col(2) = RpJ.col(2);
        o = opJ;
        dk.noalias() = R * m.comInJointFrame(k);
      }
      const Vec3 axis = RpJ.col(2);
      if constexpr (kFull) {
        d.P[a].head<3>() = axis;
        d.P[a].tail<3>() = axis.cross(dk);
      }
      wrel = axis * vk[0];
      prel.setZero();
      cang.setZero();
      clin.setZero();
    } else {
      if constexpr (kPosesKnown) {
        dk = kin.com[k] - o;
      } else {
        R.noalias() = RpJ * jk.R;
        o = opJ + RpJ * jk.p;
        dk.noalias() = R * m.comInJointFrame(k);
      }
      wrel.setZero();
      prel.setZero();
      for (int i = 0; i < nu; ++i) {
        const Vec3 ang = RpJ * jk.G.block<3, 1>(0, i), lin = RpJ * jk.G.block<3, 1>(3, i);
        if constexpr (kFull) {
          d.P[a + i].head<3>() = ang;
          d.P[a + i].tail<3>() = lin + ang.cross(dk);
        }
        wrel += ang * vk[i];
        prel += lin * vk[i];
      }
      cang.noalias() = RpJ * jk.c.head<3>();
      clin.noalias() = RpJ * jk.c.tail<3>();
      clin += 2.0 * wp.cross(prel);  // Coriolis: Jc slides along the turning parent
    }
    const Vec3 com = o + dk;
    if constexpr (!kPosesKnown) kin.com[k] = com;
    const Vec3 r = com - cp;  // parent mass center to mass center, eq. (6)
    if constexpr (kFull) d.S[j] = Shift(r);

    // velocities: V = S^T V_parent + P qdot, by way of the Jc origin, first
    // as a point of the parent, then of the body
    const Vec3 rpo = o - cp;  // parent mass center to the Jc origin
    const Vec3 vop = vp + wp.cross(rpo), vo = vop + prel;
    const Vec3 w = wp + wrel;
    const Vec3 vc = vo + w.cross(dk);
    kin.V[k].head<3>() = w;
    kin.V[k].tail<3>() = vc;

    if constexpr (kFull) {
      // A_t: the acceleration left when every qdd is zero (eqs. 4-5), the same
      // way (wp x (vop - vp) = wp x (wp x rpo) and w x (vc - vo) = w x (w x dk))
      const Vec3 alphap = Atp.head<3>(), ap = Atp.tail<3>();
      Vec3 alpha = alphap + wp.cross(wrel) + cang;
      const Vec3 ao = ap + alphap.cross(rpo) + wp.cross(vop - vp) + clin;
      Vec3 acom = ao + alpha.cross(dk) + w.cross(vc - vo);
      if (floating) {
        d.kappa << alpha, acom;
        for (int i = 0; i < nu; ++i) d.Pcut.col(i) = d.P[a + i];
        for (int i = 0; i < 6; ++i) d.P[a + i] = Vec6::Unit(i);
        alpha.setZero();
        acom.setZero();
      }
      d.At[j].head<3>() = alpha;
      d.At[j].tail<3>() = acom;

      // the body's own inertia about its mass center and its inertia force
      // -I A_t - w x I w start I-hat and F-hat (eqs. 10, 18-19); the applied
      // loads R of eq. (10) and the outboard bodies are added tip to base
      const double mass = m.body(k).mass;
      const Mat3 Ic = R * m.inertiaInJointFrame(k) * R.transpose();
      Mat6& I = d.Ihat[j];
      I.topLeftCorner<3, 3>() = Ic;
      I.topRightCorner<3, 3>().setZero();
      I.bottomLeftCorner<3, 3>().setZero();
      I.bottomRightCorner<3, 3>() = mass * Mat3::Identity();
      d.Fhat[j].head<3>() = -(Ic * alpha + w.cross(Ic * w));
      d.Fhat[j].tail<3>() = -mass * acom;
    }
  }
}

}  // namespace

void computeKinematicsBaseToTip(const Model& m, const double* q, const double* v,
                                SubchainData& d, BodyKinematics& kin, int bodies, int first)
{
  kinematicsSweep<true>(m, q, v, d, kin, bodies, first);
}

void computeKinematicsGivenPoses(const Model& m, const double* q, const double* v, SubchainData& d,
                                 BodyKinematics& kin, int first)
{
  kinematicsSweep<true, true>(m, q, v, d, kin, -1, first);
}

void computePosesAndTwistsBaseToTip(const Model& m, const double* q, const double* v, SubchainData& d,
                                    BodyKinematics& kin, int bodies, int first)
{
  kinematicsSweep<false>(m, q, v, d, kin, bodies, first);
}

void triangularizeTipToBase(const Model& m, double t, const AppliedLoads& loads,
                            const BodyKinematics& /*kin*/, SubchainData& d)
{
  triangularizeTipToBase(m, t, loads.R.data(), loads.tau.data(), d);
}

CATENA_FLATTEN void triangularizeTipToBase(const Model& m, double t, const Vec6* R, const double* tau,
                                           SubchainData& d)
{
  triangularizeTipToBase(m, t, R, tau, d, [](int) {});
}

CATENA_FLATTEN void solveBaseToTip(const Model& m, double t, SubchainData& d)
{
  static const Vec6 kZero6 = Vec6::Zero();
  for (int j = 0; j < d.nbody; ++j) {
    const int k = d.body[j];
    const int nu = d.vNum[j], a = d.vAdr[j];
    const int jp = d.parent[j];
    // eta-bar of the parent, and S^T of it: the explicit-qdd acceleration carried in (eq. 25)
    const Vec6& Ap = jp >= 0 ? d.Abar[jp] : kZero6;
    const Vec3 alphap = Ap.head<3>(), ap = Ap.tail<3>();
    const Vec3& r = d.S[j].r();
    const Vec3 alpha = alphap, acc = ap + alphap.cross(r);
    if (nu == 1 && !d.specified[j]) {
      // eta = (P^T / M_kk) [F-hat - I-hat S^T eta-bar] (eq. 24), as
      // (u - (S U)^T eta-bar_parent) / M_kk: S U does not wait for the parent,
      // whose eta-bar then enters through one dot product
      const Vec3 Ua = d.U[a].head<3>(), Ul = d.U[a].tail<3>();
      const Vec3 SUa = Ua + r.cross(Ul);
      const double eta = d.Dinv[d.dAdr[j]] * (d.u[a] - SUa.dot(alphap) - Ul.dot(ap));
      d.eta[a] = eta;
      d.drive[a] = 0.0;
      d.Abar[j].head<3>() = alpha + d.P[a].head<3>() * eta;
      d.Abar[j].tail<3>() = acc + d.P[a].tail<3>() * eta;
      continue;
    }
    Vec6& Abar = d.Abar[j];
    Abar.head<3>() = alpha;
    Abar.tail<3>() = acc;
    if (d.specified[j]) {
      // driving force: P^T (I-hat A-bar - F-hat) - tau = U^T A-bar - u
      for (int i = 0; i < nu; ++i) {
        d.eta[a + i] = m.prescribed()[k].coordinate[i].acceleration(t);
        Abar += d.P[a + i] * d.eta[a + i];
      }
      for (int i = 0; i < nu; ++i) d.drive[a + i] = d.U[a + i].dot(Abar) - d.u[a + i];
    } else if (nu > 1) {
      Eigen::Map<const Mat6x> P(d.P[a].data(), 6, nu);
      Eigen::Map<const Mat6x> U(d.U[a].data(), 6, nu);
      Eigen::Map<const MatX> Dinv(d.Dinv.data() + d.dAdr[j], nu, nu);
      Eigen::Map<const VecX> u(d.u.data() + a, nu);
      Eigen::Map<VecX> eta(d.eta.data() + a, nu);
      const Vec6 Ain = Abar;
      eta.noalias() = Dinv * (u - U.transpose() * Ain);
      Abar.noalias() += P * eta;
      for (int i = 0; i < nu; ++i) d.drive[a + i] = 0.0;
    }
  }
}

RecursiveDynamics::RecursiveDynamics(const Model& m)
    : model_(m), kin_(m.nbody()), loads_(m.nbody(), m.nv()), drive_(m.nv(), 0.0)
{
  for (const Subchain& sc : m.subchains()) {
    const SubchainData& d = data_.emplace_back(m, sc);
    std::vector<int>& speed = speed_.emplace_back();
    for (int j = 0; j < d.nbody; ++j)
      for (int i = 0; i < d.vNum[j]; ++i) speed.push_back(m.vAdr(d.body[j]) + i);
  }
}

void RecursiveDynamics::accelerations(double t, const double* q, const double* v, double* qdd)
{
  for (SubchainData& d : data_) computeKinematicsBaseToTip(model_, q, v, d, kin_);
  evaluateAppliedLoads(model_, t, q, v, kin_, loads_);
  for (std::size_t s = 0; s < data_.size(); ++s) {
    SubchainData& d = data_[s];
    triangularizeTipToBase(model_, t, loads_, kin_, d);
    solveBaseToTip(model_, t, d);
    const std::vector<int>& speed = speed_[s];
    for (int i = 0; i < d.nv; ++i) {
      qdd[speed[i]] = d.eta[i];
      drive_[speed[i]] = d.drive[i];
    }
  }
}

}  // namespace catena::dynamics
