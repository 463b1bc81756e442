#include "Dynamics_MassMatrix.hpp"

#include <algorithm>
#include <stdexcept>

namespace catena::dynamics {

/// Conventions (Featherstone, "Rigid Body Dynamics Algorithms", ch. 2-6):
///
/// * Each body's frame is its child joint frame Jc. A spatial motion vector
///   [w; v_O] holds the angular velocity and the velocity of the body-fixed
///   point at the frame origin O; a spatial force [n_O; f] the moment about O
///   and the force; both in that frame's coordinates.
/// * ^kX_p maps parent motion coordinates to body k's: with Jc_k at
///   orientation E^T and origin r in the parent frame, X = [E 0; -E r~ E].
///   Forces go with X^T from child to parent.
/// * The joint's relative twist in Jc coordinates is v_J = S v with
///   S = [R^T G_w; R^T G_v] (evaluateJoint gives G in Jp coordinates, R = pose
///   of Jc in Jp).
/// * Accelerations are spatial (derivatives of the spatial velocity), so
///   a_k = X a_p + S vdot + c_J + v_k x v_J, with c_J the vdot-free part of
///   d/dt of the Jc *coordinates* of v_J (Featherstone's apparent derivative
///   in the moving frame, eq. 3.40). From the Jp-coordinate quantities of
///   evaluateJoint (w, pdot = G v, c = Gdot v, Rdot = w~ R):
///     d/dt(R^T w)    = R^T (wdot - w x w)       = R^T wdot
///     d/dt(R^T pdot) = R^T (pddot - w x pdot)
///   so c_J = [R^T c_w; R^T (c_v - w x pdot)].
/// * Ground is at rest: v = a = 0; gravity enters as an applied force through
///   each mass center (it is in the AppliedLoads resultants).
namespace {

using model::JointKinematics;
using model::Pose;
using spatial::skew;

// v x m for motion vectors (crm)
Vec6 crossMotion(const Vec6& v, const Vec6& m)
{
  const Vec3 w = v.head<3>(), vo = v.tail<3>();
  Vec6 r;
  r.head<3>() = w.cross(m.head<3>());
  r.tail<3>() = w.cross(m.tail<3>()) + vo.cross(m.head<3>());
  return r;
}

// v x* f for force vectors (crf = -crm^T)
Vec6 crossForce(const Vec6& v, const Vec6& f)
{
  const Vec3 w = v.head<3>(), vo = v.tail<3>();
  Vec6 r;
  r.head<3>() = w.cross(f.head<3>()) + vo.cross(f.tail<3>());
  r.tail<3>() = w.cross(f.tail<3>());
  return r;
}

// Plucker transform from frame A to frame B, where B has orientation Rb
// (columns: B's axes in A) and origin r (in A).
Mat6 pluckerTransform(const Mat3& Rb, const Vec3& r)
{
  const Mat3 E = Rb.transpose();
  Mat6 X;
  X.topLeftCorner<3, 3>() = E;
  X.topRightCorner<3, 3>().setZero();
  X.bottomLeftCorner<3, 3>() = -E * skew(r);
  X.bottomRightCorner<3, 3>() = E;
  return X;
}

// spatial inertia about the frame origin of a body with mass m, mass center
// c and central inertia Ic (frame axes)
Mat6 spatialInertia(double m, const Vec3& c, const Mat3& Ic)
{
  const Mat3 C = skew(c);
  Mat6 I;
  I.topLeftCorner<3, 3>() = Ic + m * C * C.transpose();
  I.topRightCorner<3, 3>() = m * C;
  I.bottomLeftCorner<3, 3>() = m * C.transpose();
  I.bottomRightCorner<3, 3>() = m * Mat3::Identity();
  return I;
}

}  // namespace

MassMatrixDynamics::MassMatrixDynamics(const Model& m)
    : model_(m),
      kin_(m.nbody()),
      loads_(m.nbody(), m.nv()),
      drive_(m.nv(), 0.0),
      M_(Eigen::MatrixXd::Zero(m.nv(), m.nv())),
      Q_(Eigen::VectorXd::Zero(m.nv())),
      inertia_(m.nbody()),
      X_(m.nbody()),
      S_(m.nbody()),
      vel_(m.nbody()),
      acc_(m.nbody()),
      force_(m.nbody()),
      composite_(m.nbody()),
      qdd_(Eigen::VectorXd::Zero(m.nv()))
{
  for (int k = 0; k < m.nbody(); ++k) {
    inertia_[k] = spatialInertia(m.body(k).mass, m.comInJointFrame(k), m.inertiaInJointFrame(k));
    S_[k].resize(6, m.vNum(k));
    for (int i = 0; i < m.vNum(k); ++i)
      (m.isPrescribed(k) ? prescribedSpeeds_ : freeSpeeds_).push_back(m.vAdr(k) + i);
  }
}

void MassMatrixDynamics::sweepKinematics(const double* q, const double* v)
{
  JointKinematics jk;
  for (int k = 0; k < model_.nbody(); ++k) {
    const model::JointType type = model_.joint(k).type;
    const int nu = model_.vNum(k);
    const double* vk = v + model_.vAdr(k);
    evaluateJoint(type, q + model_.qAdr(k), vk, jk);

    // Jc_k in the parent's computational frame
    const Pose& tp = model_.treePose(k);
    const Mat3 Rk = tp.R * jk.R;
    const Vec3 rk = tp.p + tp.R * jk.p;
    X_[k] = pluckerTransform(Rk, rk);

    // motion subspace and velocity-product term in Jc coordinates
    const Mat3 Rt = jk.R.transpose();
    MotionSubspace& S = S_[k];
    for (int i = 0; i < nu; ++i) {
      S.block<3, 1>(0, i) = Rt * jk.G.block<3, 1>(0, i);
      S.block<3, 1>(3, i) = Rt * jk.G.block<3, 1>(3, i);
    }
    Vec6 vJ = Vec6::Zero();
    Vec3 wJp = Vec3::Zero(), pdotJp = Vec3::Zero();  // Jp coordinates
    for (int i = 0; i < nu; ++i) {
      vJ += S.col(i) * vk[i];
      wJp += jk.G.block<3, 1>(0, i) * vk[i];
      pdotJp += jk.G.block<3, 1>(3, i) * vk[i];
    }
    Vec6 cJ;
    cJ.head<3>() = Rt * jk.c.head<3>();
    cJ.tail<3>() = Rt * (jk.c.tail<3>() - wJp.cross(pdotJp));

    const int p = model_.parent(k);
    if (p < 0) {
      vel_[k] = vJ;
      acc_[k] = cJ;  // ground at rest; v_k x v_J = v_J x v_J = 0
      kin_.R[k] = Rk;
      kin_.o[k] = rk;
    } else {
      vel_[k] = X_[k] * vel_[p] + vJ;
      acc_[k] = X_[k] * acc_[p] + cJ + crossMotion(vel_[k], vJ);
      kin_.R[k] = kin_.R[p] * Rk;
      kin_.o[k] = kin_.o[p] + kin_.R[p] * rk;
    }

    // world kinematics: mass center and its velocity
    const Vec3& c = model_.comInJointFrame(k);
    const Vec3 w = vel_[k].head<3>();
    kin_.com[k] = kin_.o[k] + kin_.R[k] * c;
    kin_.V[k].head<3>() = kin_.R[k] * w;
    kin_.V[k].tail<3>() = kin_.R[k] * (vel_[k].tail<3>() + w.cross(c));
  }
}

void MassMatrixDynamics::assembleMassMatrix()
{
  const int nb = model_.nbody();
  for (int k = 0; k < nb; ++k) composite_[k] = inertia_[k];
  for (int k = nb - 1; k >= 0; --k) {
    const int p = model_.parent(k);
    if (p >= 0) composite_[p].noalias() += X_[k].transpose() * composite_[k] * X_[k];
  }
  M_.setZero();
  for (int k = 0; k < nb; ++k) {
    const int nu = model_.vNum(k);
    if (nu == 0) continue;
    const int ak = model_.vAdr(k);
    MotionSubspace F = composite_[k] * S_[k];
    M_.block(ak, ak, nu, nu) = S_[k].transpose() * F;
    // walk to the root; weld bodies (nu = 0) just pass the force on
    for (int j = k; model_.parent(j) >= 0;) {
      F = X_[j].transpose() * F;
      j = model_.parent(j);
      const int nj = model_.vNum(j);
      if (nj == 0) continue;
      const int aj = model_.vAdr(j);
      M_.block(aj, ak, nj, nu) = S_[j].transpose() * F;
      M_.block(ak, aj, nu, nj) = M_.block(aj, ak, nj, nu).transpose();
    }
  }
}

void MassMatrixDynamics::assembleBias()
{
  const int nb = model_.nbody();
  for (int k = 0; k < nb; ++k) {
    // applied resultant about the mass center, world -> moment about Jc origin, Jc coordinates
    const Vec3 n = loads_.R[k].head<3>(), f = loads_.R[k].tail<3>();
    const Vec3 nO = n + (kin_.com[k] - kin_.o[k]).cross(f);
    Vec6 fext;
    fext.head<3>() = kin_.R[k].transpose() * nO;
    fext.tail<3>() = kin_.R[k].transpose() * f;
    const Vec6 h = inertia_[k] * vel_[k];
    force_[k] = inertia_[k] * acc_[k] + crossForce(vel_[k], h) - fext;
  }
  for (int k = nb - 1; k >= 0; --k) {
    const int nu = model_.vNum(k), ak = model_.vAdr(k);
    for (int i = 0; i < nu; ++i) Q_[ak + i] = loads_.tau[ak + i] - S_[k].col(i).dot(force_[k]);
    const int p = model_.parent(k);
    if (p >= 0) force_[p] += X_[k].transpose() * force_[k];
  }
}

void MassMatrixDynamics::accelerations(double t, const double* q, const double* v, double* qdd)
{
  sweepKinematics(q, v);
  evaluateAppliedLoads(model_, t, q, v, kin_, loads_, nullptr, external_);
  assembleMassMatrix();
  assembleBias();

  // specified accelerations
  for (int k = 0; k < model_.nbody(); ++k) {
    if (!model_.isPrescribed(k)) continue;
    const auto& coord = model_.prescribed()[k].coordinate;
    for (int i = 0; i < model_.vNum(k); ++i)
      qdd_[model_.vAdr(k) + i] = coord[i].acceleration(t);
  }

  // M_ff qdd_f = Q_f - M_fp qdd_p
  if (!freeSpeeds_.empty()) {
    Eigen::VectorXd rhs = Q_(freeSpeeds_);
    if (!prescribedSpeeds_.empty())
      rhs.noalias() -= M_(freeSpeeds_, prescribedSpeeds_) * qdd_(prescribedSpeeds_);
    llt_.compute(M_(freeSpeeds_, freeSpeeds_));
    if (llt_.info() != Eigen::Success)
      throw std::runtime_error("MassMatrixDynamics: the mass matrix of the free speeds is not "
                               "positive definite");
    const Eigen::VectorXd qddFree = llt_.solve(rhs);
    qdd_(freeSpeeds_) = qddFree;
  }

  std::fill(drive_.begin(), drive_.end(), 0.0);
  for (int i : prescribedSpeeds_) drive_[i] = M_.row(i).dot(qdd_) - Q_[i];
  for (int i = 0; i < model_.nv(); ++i) qdd[i] = qdd_[i];
}

void MassMatrixDynamics::jointLoads(double t, const double* q, const double* v, const double* qdd,
                                    const std::vector<Vec6>* extra, std::vector<Vec6>& out)
{
  sweepKinematics(q, v);
  evaluateAppliedLoads(model_, t, q, v, kin_, loads_, nullptr, external_);
  if (extra)
    for (int k = 0; k < model_.nbody(); ++k) loads_.R[k] += (*extra)[k];
  // accelerations with qdd: acc_ (qdd = 0) plus the qdd terms carried out the tree
  const int nb = model_.nbody();
  std::vector<Vec6> accq(nb);
  for (int k = 0; k < nb; ++k) {
    const int p = model_.parent(k), nu = model_.vNum(k);
    accq[k] = p < 0 ? Vec6::Zero() : Vec6(X_[k] * accq[p]);
    for (int i = 0; i < nu; ++i) accq[k] += S_[k].col(i) * qdd[model_.vAdr(k) + i];
    acc_[k] += accq[k];
  }
  const Eigen::VectorXd bias = Q_;  // bias() stays that of the last accelerations() call
  assembleBias();  // force_[k]: the joint force of body k's subtree, Jc coordinates about its origin
  Q_ = bias;
  out.resize(nb);
  for (int k = 0; k < nb; ++k) {
    out[k].head<3>() = kin_.R[k] * force_[k].head<3>();
    out[k].tail<3>() = kin_.R[k] * force_[k].tail<3>();
  }
}

}  // namespace catena::dynamics
