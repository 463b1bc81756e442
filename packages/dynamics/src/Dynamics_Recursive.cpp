#include "Dynamics_Recursive.hpp"

#include "Dynamics_Triangularize.hpp"
#include "Spatial_Assert.hpp"
#include "Spatial_SinCos.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace catena::dynamics {

namespace {

/// The state of body k's parent that its step reads: pose and motion
/// (ground: at rest at the origin), and A_t (left out for a parent outside
/// the subchain).
struct ParentState {
  const Mat3& R;
  const Vec3& o;
  const Vec3& com;
  const Vec6& V;
  const Vec6& At;
};

/// What a joint contributes to its child's motion (the jcalc step), in world
/// components: the Jc origin to the mass center dk, the relative twist
/// [wrel; prel] at the Jc origin and the qdd-free rate of that twist
/// [cang; clin] (Coriolis included).
struct JointStep {
  Vec3 dk;
  Vec3 wrel = Vec3::Zero(), prel = Vec3::Zero(), cang = Vec3::Zero(), clin = Vec3::Zero();
};

/// Joint j of the subchain (eqs. 4-9 for one joint): with kFormPoses the
/// pose of its child (kin.R, kin.o) from the parent's, and with kGeometry or
/// kMotion its partial velocities at the mass center (eq. 9) into d.P, or
/// for a floating base into d.Pcut (its own P are the unit vectors; its
/// joint's nu speeds give the cut joint's P and kappa, eqs. 31-33). A
/// revolute joint, the common case, turns about the z axis Jp and Jc share
/// with no offset, from the sines and cosines formed beforehand.
template <unsigned kParts>
inline JointStep jointStep(const Model& m, SubchainData& d, int j, const double* qk, const double* vk,
                           const ParentState& parent, BodyKinematics& kin, model::JointKinematics& jk)
{
  constexpr bool kPoses = kParts & kFormPoses, kMot = kParts & kMotion;
  constexpr bool kPartials = kParts & (kGeometry | kMotion);  // a floating base's Pcut is part of its motion
  const int k = d.body[j];
  const bool floating = j == 0 && d.floatingBase;
  const int nu = floating ? d.nuCut : d.vNum[j], a = d.vAdr[j];
  auto partial = [&](int i) -> double* { return floating ? d.Pcut.col(i).data() : d.P[a + i].data(); };
  const model::Pose& tree = m.treePose(k);
  Mat3& R = kin.R[k];
  Vec3& o = kin.o[k];
  JointStep js;
  if (d.joint[j] == model::JointType::Revolute) {
    Vec3 axis;
    if constexpr (kPoses) {
      const double c = d.cosq[j], s = d.sinq[j];
      const Mat3 RpJ = parent.R * tree.R;
      R.col(0) = c * RpJ.col(0) + s * RpJ.col(1);
      R.col(1) = c * RpJ.col(1) - s * RpJ.col(0);
      R.col(2) = RpJ.col(2);
      o = parent.o + parent.R * tree.p;
      js.dk.noalias() = R * m.comInJointFrame(k);
      axis = RpJ.col(2);
    } else {
      js.dk = kin.com[k] - o;
      axis = R.col(2);
    }
    if constexpr (kPartials) {
      Eigen::Map<Vec6> P(partial(0));
      P.head<3>() = axis;
      P.tail<3>() = axis.cross(js.dk);
    }
    js.wrel = axis * vk[0];
    return js;
  }
  model::evaluateJoint(d.joint[j], qk, vk, jk);
  const Mat3 RpJ = parent.R * tree.R;
  if constexpr (kPoses) {
    R.noalias() = RpJ * jk.R;
    o = parent.o + parent.R * tree.p + RpJ * jk.p;
    js.dk.noalias() = R * m.comInJointFrame(k);
  } else {
    js.dk = kin.com[k] - o;
  }
  for (int i = 0; i < nu; ++i) {
    const Vec3 ang = RpJ * jk.G.block<3, 1>(0, i), lin = RpJ * jk.G.block<3, 1>(3, i);
    if constexpr (kPartials) {
      Eigen::Map<Vec6> P(partial(i));
      P.head<3>() = ang;
      P.tail<3>() = lin + ang.cross(js.dk);
    }
    js.wrel += ang * vk[i];
    js.prel += lin * vk[i];
  }
  if constexpr (kMot) {
    js.cang.noalias() = RpJ * jk.c.head<3>();
    js.clin.noalias() = RpJ * jk.c.tail<3>();
    js.clin += 2.0 * parent.V.head<3>().cross(js.prel);  // Coriolis: Jc slides along the turning parent
  }
  return js;
}

/// Starts I-hat (eq. 18) with the body's own inertia about its mass center;
/// the outboard bodies are added tip to base.
inline void startArticulatedInertia(Mat6& I, const Mat3& Ic, double mass)
{
  I.topLeftCorner<3, 3>() = Ic;
  I.topRightCorner<3, 3>().setZero();
  I.bottomLeftCorner<3, 3>().setZero();
  I.bottomRightCorner<3, 3>() = mass * Mat3::Identity();
}

/// Body j after its joint's step: the mass center, S (eq. 6), with kTwists
/// its twist V = S^T V_parent + P qdot (by way of the Jc origin, first as a
/// point of the parent, then of the body), with kGeometry the start of
/// I-hat, with kMotion A_t, the acceleration left when every qdd is zero
/// (eqs. 4-5), and the start of F-hat (eqs. 10, 19).
template <unsigned kParts>
inline void bodyStep(const Model& m, SubchainData& d, int j, const ParentState& parent, const JointStep& js,
                     BodyKinematics& kin)
{
  constexpr bool kPoses = kParts & kFormPoses, kTwist = kParts & kTwists, kGeo = kParts & kGeometry,
                 kMot = kParts & kMotion;
  const int k = d.body[j], a = d.vAdr[j];
  const bool floating = j == 0 && d.floatingBase;
  const Mat3& R = kin.R[k];
  const Vec3& o = kin.o[k];
  const Vec3 com = o + js.dk;
  if constexpr (kPoses) kin.com[k] = com;
  if constexpr (kGeo) {
    d.S[j] = Shift(com - parent.com);  // parent mass center to mass center, eq. (6)
    if (floating)
      for (int i = 0; i < 6; ++i) d.P[a + i] = Vec6::Unit(i);
  }
  if constexpr (!kTwist) {
    if constexpr (kGeo) startArticulatedInertia(d.Ihat[j], R * m.inertiaInJointFrame(k) * R.transpose(), m.body(k).mass);
    return;
  } else {
    const Vec3 wp = parent.V.head<3>(), vp = parent.V.tail<3>();
    const Vec3 rpo = o - parent.com;  // parent mass center to the Jc origin
    const Vec3 vop = vp + wp.cross(rpo), vo = vop + js.prel;
    const Vec3 w = wp + js.wrel;
    const Vec3 vc = vo + w.cross(js.dk);
    kin.V[k].head<3>() = w;
    kin.V[k].tail<3>() = vc;
    if constexpr (!kGeo && !kMot) return;
    const double mass = m.body(k).mass;
    const Mat3 Ic = R * m.inertiaInJointFrame(k) * R.transpose();
    if constexpr (kGeo) startArticulatedInertia(d.Ihat[j], Ic, mass);
    if constexpr (kMot) {
      // (wp x (vop - vp) = wp x (wp x rpo) and w x (vc - vo) = w x (w x dk))
      const Vec3 alphap = parent.At.head<3>(), ap = parent.At.tail<3>();
      Vec3 alpha = alphap + wp.cross(js.wrel) + js.cang;
      const Vec3 ao = ap + alphap.cross(rpo) + wp.cross(vop - vp) + js.clin;
      Vec3 acom = ao + alpha.cross(js.dk) + w.cross(vc - vo);
      if (floating) {
        d.kappa << alpha, acom;
        alpha.setZero();
        acom.setZero();
      }
      d.At[j].head<3>() = alpha;
      d.At[j].tail<3>() = acom;
      // the inertia force -I A_t - w x I w starts F-hat; the applied loads R
      // of eq. (10) are added tip to base
      d.Fhat[j].head<3>() = -(Ic * alpha + w.cross(Ic * w));
      d.Fhat[j].tail<3>() = -mass * acom;
    }
  }
}

/// The sines and cosines of joints [first, nb) of d
/// (a joint without coordinates, a weld last in q, has qAdr == nq: not read)
void formSines(const Model& m, const double* q, SubchainData& d, int first, int nb)
{
  for (int j = first; j < nb; ++j) d.angle[j] = m.qNum(d.body[j]) > 0 ? q[m.qAdr(d.body[j])] : 0.0;
  if (nb > first) spatial::sinCos(d.angle.data() + first, nb - first, d.sinq.data() + first, d.cosq.data() + first);
}

/// The kinematics sweep of bodies [first, bodies), its kParts only: a
/// joint step and a body step per body, base to tip.
template <unsigned kParts>
CATENA_FLATTEN void kinematicsSweep(const Model& m, const double* q, const double* v, SubchainData& d,
                                    BodyKinematics& kin, int bodies, int first = 0)
{
  static_assert(!(kParts & kMotion) || (kParts & kTwists), "A_t is formed from the twists");
  const int nb = bodies < 0 ? d.nbody : std::min(bodies, d.nbody);
  static const Mat3 kGroundR = Mat3::Identity();
  static const Vec3 kZero3 = Vec3::Zero();
  static const Vec6 kZero6 = Vec6::Zero();
  if constexpr ((kParts & kFormPoses) != 0) {
    // the revolute joints' sines and cosines, all at once (the others' are
    // unused), unless formJointSines() formed them for this sweep
    if (!d.sinesFormed) formSines(m, q, d, first, nb);
    d.sinesFormed = false;
  }
  model::JointKinematics jk;
  for (int j = first; j < nb; ++j) {
    const int k = d.body[j], p = m.parent(k);
    const ParentState parent{p >= 0 ? kin.R[p] : kGroundR, p >= 0 ? kin.o[p] : kZero3, p >= 0 ? kin.com[p] : kZero3,
                             p >= 0 ? kin.V[p] : kZero6, d.parent[j] >= 0 ? d.At[d.parent[j]] : kZero6};
    const JointStep js = jointStep<kParts>(m, d, j, q + m.qAdr(k), v + m.vAdr(k), parent, kin, jk);
    bodyStep<kParts>(m, d, j, parent, js, kin);
  }
}

}  // namespace

void formJointSines(const Model& m, const double* q, SubchainData& d)
{
  formSines(m, q, d, 0, d.nbody);
  d.sinesFormed = true;
}

void computeKinematics(const Model& m, const double* q, const double* v, SubchainData& d, BodyKinematics& kin,
                       unsigned parts, int bodies, int first)
{
  switch (parts) {
    case kAllKinematics: return kinematicsSweep<kAllKinematics>(m, q, v, d, kin, bodies, first);
    case kTwists | kGeometry | kMotion: return kinematicsSweep<kTwists | kGeometry | kMotion>(m, q, v, d, kin, bodies, first);
    case kGeometry: return kinematicsSweep<kGeometry>(m, q, v, d, kin, bodies, first);
    case kTwists | kMotion: return kinematicsSweep<kTwists | kMotion>(m, q, v, d, kin, bodies, first);
    case kFormPoses | kTwists | kMotion: return kinematicsSweep<kFormPoses | kTwists | kMotion>(m, q, v, d, kin, bodies, first);
    case kFormPoses | kTwists: return kinematicsSweep<kFormPoses | kTwists>(m, q, v, d, kin, bodies, first);
    default:
      throw std::invalid_argument("computeKinematics: parts " + std::to_string(parts) +
                                  " is not one of the sweeps (all; given poses: twists, geometry and motion, "
                                  "geometry, twists and motion; poses with twists, with or without motion)");
  }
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
    const Vec6& Ap = jp >= 0 ? d.etaBar[jp] : kZero6;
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
      d.etaBar[j].head<3>() = alpha + d.P[a].head<3>() * eta;
      d.etaBar[j].tail<3>() = acc + d.P[a].tail<3>() * eta;
      continue;
    }
    Vec6& etaBar = d.etaBar[j];
    etaBar.head<3>() = alpha;
    etaBar.tail<3>() = acc;
    if (d.specified[j]) {
      // driving force: P^T (I-hat A-bar - F-hat) - tau = U^T A-bar - u
      for (int i = 0; i < nu; ++i) {
        d.eta[a + i] = m.prescribed()[k].coordinate[i].acceleration(t);
        etaBar += d.P[a + i] * d.eta[a + i];
      }
      for (int i = 0; i < nu; ++i) d.drive[a + i] = d.U[a + i].dot(etaBar) - d.u[a + i];
    } else if (nu > 1) {
      // eta = M_kk^-1 (u - U^T A-bar), fixed-size columns (no dynamic-size products)
      const double* Dinv = d.Dinv.data() + d.dAdr[j];
      double w[6];
      for (int i = 0; i < nu; ++i) w[i] = d.u[a + i] - d.U[a + i].dot(etaBar);
      for (int i = 0; i < nu; ++i) {
        double e = 0.0;
        for (int i2 = 0; i2 < nu; ++i2) e += Dinv[i + nu * i2] * w[i2];
        d.eta[a + i] = e;
      }
      for (int i = 0; i < nu; ++i) etaBar += d.P[a + i] * d.eta[a + i];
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
  for (SubchainData& d : data_) computeKinematics(model_, q, v, d, kin_, kFormPoses | kTwists);
  return kin_;
}

void RecursiveDynamics::accelerations(double t, const double* q, const double* v, double* qdd)
{
  if constexpr (CATENA_CHECKS_ON)
    for (const SubchainData& d : data_) CATENA_ASSERT(d.check(model_).empty(), d.check(model_));
  for (SubchainData& d : data_) computeKinematics(model_, q, v, d, kin_, kAllKinematics);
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
