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

/// The parts of the kinematics sweep, a mask: kFormPoses forms the poses
/// from q (without it they are read from kin: given, or relative to a base),
/// kTwists the twists, kGeometry P, S and the start of I-hat, kMotion A_t,
/// the start of F-hat and a floating base's cut-joint geometry (Pcut, kappa).
/// The inertia half of the triangularization needs only the poses and the
/// geometry, which is what lets a floating-base subchain start on it before
/// its base's motion is known (Dynamics_RelativePoses.hpp).
enum SweepPart : unsigned { kFormPoses = 1, kTwists = 2, kGeometry = 4, kMotion = 8 };
constexpr unsigned kWholeSweep = kFormPoses | kTwists | kGeometry | kMotion;

/// The kinematics sweep of bodies [first, bodies), its kParts only.
template <unsigned kParts>
CATENA_FLATTEN void kinematicsSweep(const Model& m, const double* q, const double* v, SubchainData& d, BodyKinematics& kin,
                     int bodies, int first = 0)
{
  constexpr bool kPoses = kParts & kFormPoses, kTwist = kParts & kTwists, kGeo = kParts & kGeometry,
                 kMot = kParts & kMotion;
  static_assert(!kMot || kTwist, "A_t is formed from the twists");
  const int nb = bodies < 0 ? d.nbody : std::min(bodies, d.nbody);
  // ground: at rest at the origin
  static const Mat3 kGroundR = Mat3::Identity();
  static const Vec3 kZero3 = Vec3::Zero();
  static const Vec6 kZero6 = Vec6::Zero();
  model::JointKinematics jk;
  if constexpr (kPoses) {
    // the revolute joints' sines and cosines, all at once (the others' are unused)
    // (a joint without coordinates, a weld last in q, has qAdr == nq: not read)
    for (int j = first; j < nb; ++j) d.angle[j] = m.qNum(d.body[j]) > 0 ? q[m.qAdr(d.body[j])] : 0.0;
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
    // where the joint's partial velocities go: a floating base's to Pcut (its
    // own P are the unit vectors)
    auto partial = [&](int i) -> double* { return floating ? d.Pcut.col(i).data() : d.P[a + i].data(); };
    constexpr bool kPartials = kGeo || kMot;  // a floating base's Pcut is part of its motion

    // the joint's motion in its own frames first, while little else is live
    // across the calls (a revolute joint, the common case, turns about z)
    const bool revolute = d.joint[j] == model::JointType::Revolute;
    double c = 1.0, s = 0.0;
    if (revolute) {
      if constexpr (kPoses) {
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
    Mat3& R = kin.R[k];
    Vec3& o = kin.o[k];
    Vec3 dk;  // Jc origin to mass center
    Vec3 wrel = Vec3::Zero(), prel = Vec3::Zero(), cang = Vec3::Zero(), clin = Vec3::Zero();
    if (revolute) {
      // about the z axis that Jp and Jc share (column 2 of Jp's axes), no offset
      Vec3 axis;
      if constexpr (kPoses) {
        const Mat3 RpJ = Rp * tree.R;
        R.col(0) = c * RpJ.col(0) + s * RpJ.col(1);
        R.col(1) = c * RpJ.col(1) - s * RpJ.col(0);
        R.col(2) = RpJ.col(2);
        o = op + Rp * tree.p;
        dk.noalias() = R * m.comInJointFrame(k);
        axis = RpJ.col(2);
      } else {
        dk = kin.com[k] - o;
        axis = R.col(2);
      }
      if constexpr (kPartials) {
        Eigen::Map<Vec6> P(partial(0));
        P.head<3>() = axis;
        P.tail<3>() = axis.cross(dk);
      }
      wrel = axis * vk[0];
    } else {
      const Mat3 RpJ = Rp * tree.R;
      if constexpr (kPoses) {
        R.noalias() = RpJ * jk.R;
        o = op + Rp * tree.p + RpJ * jk.p;
        dk.noalias() = R * m.comInJointFrame(k);
      } else {
        dk = kin.com[k] - o;
      }
      for (int i = 0; i < nu; ++i) {
        const Vec3 ang = RpJ * jk.G.block<3, 1>(0, i), lin = RpJ * jk.G.block<3, 1>(3, i);
        if constexpr (kPartials) {
          Eigen::Map<Vec6> P(partial(i));
          P.head<3>() = ang;
          P.tail<3>() = lin + ang.cross(dk);
        }
        wrel += ang * vk[i];
        prel += lin * vk[i];
      }
      if constexpr (kMot) {
        cang.noalias() = RpJ * jk.c.head<3>();
        clin.noalias() = RpJ * jk.c.tail<3>();
        clin += 2.0 * wp.cross(prel);  // Coriolis: Jc slides along the turning parent
      }
    }
    const Vec3 com = o + dk;
    if constexpr (kPoses) kin.com[k] = com;
    if constexpr (kGeo) {
      d.S[j] = Shift(com - cp);  // parent mass center to mass center, eq. (6)
      if (floating)
        for (int i = 0; i < 6; ++i) d.P[a + i] = Vec6::Unit(i);
    }
    if constexpr (!kTwist) {
      if constexpr (kGeo) {
        const Mat3 Ic = R * m.inertiaInJointFrame(k) * R.transpose();
        Mat6& I = d.Ihat[j];
        I.topLeftCorner<3, 3>() = Ic;
        I.topRightCorner<3, 3>().setZero();
        I.bottomLeftCorner<3, 3>().setZero();
        I.bottomRightCorner<3, 3>() = m.body(k).mass * Mat3::Identity();
      }
      continue;
    } else {
      // velocities: V = S^T V_parent + P qdot, by way of the Jc origin, first
      // as a point of the parent, then of the body
      const Vec3 rpo = o - cp;  // parent mass center to the Jc origin
      const Vec3 vop = vp + wp.cross(rpo), vo = vop + prel;
      const Vec3 w = wp + wrel;
      const Vec3 vc = vo + w.cross(dk);
      kin.V[k].head<3>() = w;
      kin.V[k].tail<3>() = vc;
      if constexpr (!kGeo && !kMot) continue;

      // the body's own inertia about its mass center
      const double mass = m.body(k).mass;
      const Mat3 Ic = R * m.inertiaInJointFrame(k) * R.transpose();
      if constexpr (kGeo) {
        // starts I-hat (eq. 18); the outboard bodies are added tip to base
        Mat6& I = d.Ihat[j];
        I.topLeftCorner<3, 3>() = Ic;
        I.topRightCorner<3, 3>().setZero();
        I.bottomLeftCorner<3, 3>().setZero();
        I.bottomRightCorner<3, 3>() = mass * Mat3::Identity();
      }
      if constexpr (kMot) {
        // A_t: the acceleration left when every qdd is zero (eqs. 4-5), the same
        // way (wp x (vop - vp) = wp x (wp x rpo) and w x (vc - vo) = w x (w x dk))
        const Vec3 alphap = Atp.head<3>(), ap = Atp.tail<3>();
        Vec3 alpha = alphap + wp.cross(wrel) + cang;
        const Vec3 ao = ap + alphap.cross(rpo) + wp.cross(vop - vp) + clin;
        Vec3 acom = ao + alpha.cross(dk) + w.cross(vc - vo);
        if (floating) {
          d.kappa << alpha, acom;
          alpha.setZero();
          acom.setZero();
        }
        d.At[j].head<3>() = alpha;
        d.At[j].tail<3>() = acom;
        // the inertia force -I A_t - w x I w starts F-hat (eqs. 10, 19); the
        // applied loads R of eq. (10) are added tip to base
        d.Fhat[j].head<3>() = -(Ic * alpha + w.cross(Ic * w));
        d.Fhat[j].tail<3>() = -mass * acom;
      }
    }
  }
}

}  // namespace

void computeKinematicsBaseToTip(const Model& m, const double* q, const double* v,
                                SubchainData& d, BodyKinematics& kin, int bodies, int first)
{
  kinematicsSweep<kWholeSweep>(m, q, v, d, kin, bodies, first);
}

void computeKinematicsGivenPoses(const Model& m, const double* q, const double* v, SubchainData& d,
                                 BodyKinematics& kin, int first)
{
  kinematicsSweep<kTwists | kGeometry | kMotion>(m, q, v, d, kin, -1, first);
}

void computeGeometryGivenPoses(const Model& m, const double* q, const double* v, SubchainData& d,
                               BodyKinematics& kin, int first)
{
  kinematicsSweep<kGeometry>(m, q, v, d, kin, -1, first);
}

void computeMotionGivenPoses(const Model& m, const double* q, const double* v, SubchainData& d,
                             BodyKinematics& kin, int first)
{
  kinematicsSweep<kTwists | kMotion>(m, q, v, d, kin, -1, first);
}

void computeMotionBaseToTip(const Model& m, const double* q, const double* v, SubchainData& d,
                            BodyKinematics& kin, int bodies)
{
  kinematicsSweep<kFormPoses | kTwists | kMotion>(m, q, v, d, kin, bodies);
}

void computePosesAndTwistsBaseToTip(const Model& m, const double* q, const double* v, SubchainData& d,
                                    BodyKinematics& kin, int bodies, int first)
{
  kinematicsSweep<kFormPoses | kTwists>(m, q, v, d, kin, bodies, first);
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

const BodyKinematics& RecursiveDynamics::kinematicsAt(const double* q, const double* v)
{
  for (SubchainData& d : data_) computePosesAndTwistsBaseToTip(model_, q, v, d, kin_);
  return kin_;
}

void RecursiveDynamics::accelerations(double t, const double* q, const double* v, double* qdd)
{
  for (SubchainData& d : data_) computeKinematicsBaseToTip(model_, q, v, d, kin_);
  evaluateAppliedLoads(model_, t, q, v, kin_, loads_, nullptr, external_);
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
