#include "Dynamics_Recursive.hpp"

#include <cmath>

namespace catena::dynamics {

namespace {

using Mat6x = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// Joint kinematics, with the common revolute case spelled out: it is the
// chain of the paper's examples and costs one sincos.
inline void jointKinematics(model::JointType type, const double* q, const double* v,
                            model::JointKinematics& jk)
{
  if (type == model::JointType::Revolute) {
    const double c = std::cos(q[0]), s = std::sin(q[0]);
    jk.R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    jk.p.setZero();
    jk.G.col(0) << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
    jk.c.setZero();
    return;
  }
  model::evaluateJoint(type, q, v, jk);
}

}  // namespace

void computeKinematicsBaseToTip(const Model& m, const double* q, const double* v,
                                SubchainData& d, BodyKinematics& kin)
{
  model::JointKinematics jk;
  for (int j = 0; j < d.nbody; ++j) {
    const int k = d.body[j];
    const int p = m.parent(k);
    const model::Joint& joint = m.joint(k);
    const int nu = d.vNum[j];
    const double* vk = v + m.vAdr(k);
    jointKinematics(joint.type, q + m.qAdr(k), vk, jk);

    // parent state: ground is at rest at the origin
    Mat3 Rp = Mat3::Identity();
    Vec3 op = Vec3::Zero(), cp = Vec3::Zero(), wp = Vec3::Zero(), vp = Vec3::Zero();
    Vec6 Atp = Vec6::Zero();
    if (p >= 0) {
      Rp = kin.R[p];
      op = kin.o[p];
      cp = kin.com[p];
      wp = kin.V[p].head<3>();
      vp = kin.V[p].tail<3>();
      if (d.parent[j] >= 0) Atp = d.At[d.parent[j]];
    }

    // poses: parent joint frame Jp, then child joint frame Jc, then mass center
    const model::Pose& tree = m.treePose(k);
    const Mat3 RpJ = Rp * tree.R;
    const Vec3 opJ = op + Rp * tree.p;
    kin.R[k].noalias() = RpJ * jk.R;
    kin.o[k] = opJ + RpJ * jk.p;
    kin.com[k] = kin.o[k] + kin.R[k] * m.comInJointFrame(k);
    const Vec3 dk = kin.com[k] - kin.o[k];  // Jc origin to mass center
    const Vec3 r = kin.com[k] - cp;         // parent mass center to mass center, eq. (6)
    d.S[j] = Shift(r);

    // partial velocities at the mass center (eq. 9) and the relative twist
    Vec3 wrel = Vec3::Zero(), prel = Vec3::Zero();
    for (int i = 0; i < nu; ++i) {
      Vec6& Pi = d.P[d.vAdr[j] + i];
      const Vec3 ang = RpJ * jk.G.block<3, 1>(0, i);
      const Vec3 lin = RpJ * jk.G.block<3, 1>(3, i);
      Pi.head<3>() = ang;
      Pi.tail<3>() = lin + ang.cross(dk);
      wrel += ang * vk[i];
      prel += lin * vk[i];
    }

    // velocities: V = S^T V_parent + P qdot
    const Vec3 w = wp + wrel;
    kin.V[k].head<3>() = w;
    kin.V[k].tail<3>() = vp + wp.cross(r) + prel + wrel.cross(dk);

    // A_t: the acceleration left when every qdd is zero (eqs. 4-5)
    const Vec3 rpo = kin.o[k] - cp;  // parent mass center to the Jc origin
    const Vec3 alpha = Atp.head<3>() + wp.cross(wrel) + RpJ * jk.c.head<3>();
    const Vec3 ao = Atp.tail<3>() + Atp.head<3>().cross(rpo) + wp.cross(wp.cross(rpo)) +
                    2.0 * wp.cross(prel) + RpJ * jk.c.tail<3>();
    d.At[j].head<3>() = alpha;
    d.At[j].tail<3>() = ao + alpha.cross(dk) + w.cross(w.cross(dk));
  }
}

void triangularizeTipToBase(const Model& m, double t, const AppliedLoads& loads,
                            const BodyKinematics& kin, SubchainData& d)
{
  // F = R - I A_t - gyroscopic moment (eq. 10); I-hat, F-hat start from the
  // body's own inertia and force (eqs. 18-19)
  for (int j = 0; j < d.nbody; ++j) {
    const int k = d.body[j];
    const double mass = m.body(k).mass;
    const Mat3 Ic = kin.R[k] * m.inertiaInJointFrame(k) * kin.R[k].transpose();
    const Vec3 w = kin.V[k].head<3>();
    Vec6& F = d.Fhat[j];
    F.head<3>() = loads.R[k].head<3>() - Ic * d.At[j].head<3>() - w.cross(Ic * w);
    F.tail<3>() = loads.R[k].tail<3>() - mass * d.At[j].tail<3>();
    Mat6& I = d.Ihat[j];
    I.setZero();
    I.topLeftCorner<3, 3>() = Ic;
    I.bottomRightCorner<3, 3>().diagonal().setConstant(mass);
  }

  for (int j = d.nbody - 1; j >= 0; --j) {
    const int k = d.body[j];
    const int nu = d.vNum[j], a = d.vAdr[j];
    const int jp = d.parent[j];
    const Mat6& I = d.Ihat[j];
    const Vec6& F = d.Fhat[j];
    const double* tau = loads.tau.data() + m.vAdr(k);

    Mat6 Ia;  // what body j passes to its parent: T^{ik} I-hat (S^{ik})^T before the shift
    Vec6 Fa;
    if (m.isPrescribed(k)) {
      // a specified joint transmits everything; its known qdd loads the parent
      Ia = I;
      Fa = F;
      for (int i = 0; i < nu; ++i) {
        d.U[a + i] = I * d.P[a + i];
        d.u[a + i] = tau[i] + d.P[a + i].dot(F);
        Fa -= d.U[a + i] * m.prescribed()[k].coordinate[i].acceleration(t);
      }
    } else if (nu == 1) {
      const Vec6& P = d.P[a];
      Vec6& U = d.U[a];
      U.noalias() = I * P;
      const double Dinv = 1.0 / P.dot(U);  // 1 / M_kk
      d.Dinv[d.dAdr[j]] = Dinv;
      d.u[a] = tau[0] + P.dot(F);
      if (jp < 0) continue;
      // T = S (U - I-hat P P^T / M_kk) (eq. 22) applied to I-hat and F-hat
      Ia.noalias() = I - (Dinv * U) * U.transpose();
      Fa.noalias() = F - (Dinv * d.u[a]) * U;
    } else if (nu > 1) {
      Eigen::Map<const Mat6x> P(d.P[a].data(), 6, nu);
      Eigen::Map<Mat6x> U(d.U[a].data(), 6, nu);
      U.noalias() = I * P;
      const MatX D = P.transpose() * U;  // M_kk
      Eigen::Map<MatX> Dinv(d.Dinv.data() + d.dAdr[j], nu, nu);
      Dinv = D.inverse();
      Eigen::Map<VecX> u(d.u.data() + a, nu);
      u = P.transpose() * F;
      for (int i = 0; i < nu; ++i) u[i] += tau[i];
      if (jp < 0) continue;
      const Mat6x UD = U * Dinv;
      Ia.noalias() = I - UD * U.transpose();
      Fa.noalias() = F - UD * u;
    } else {  // weld: nothing to eliminate
      Ia = I;
      Fa = F;
    }
    if (jp < 0) continue;
    // accumulate into the parent (eqs. 14-15)
    d.Ihat[jp] += d.S[j].shiftInertia(Ia);
    d.Fhat[jp] += d.S[j].shiftForce(Fa);
  }
}

void solveBaseToTip(const Model& m, double t, SubchainData& d)
{
  for (int j = 0; j < d.nbody; ++j) {
    const int k = d.body[j];
    const int nu = d.vNum[j], a = d.vAdr[j];
    const int jp = d.parent[j];
    // S^T eta-bar of the parent: the explicit-qdd acceleration carried in (eq. 25)
    const Vec6 Ain = jp >= 0 ? d.S[j].shiftMotion(d.Abar[jp]) : Vec6::Zero();
    Vec6& Abar = d.Abar[j];
    Abar = Ain;
    if (m.isPrescribed(k)) {
      // driving force: P^T (I-hat A-bar - F-hat) - tau = U^T A-bar - u
      for (int i = 0; i < nu; ++i) {
        d.eta[a + i] = m.prescribed()[k].coordinate[i].acceleration(t);
        Abar += d.P[a + i] * d.eta[a + i];
      }
      for (int i = 0; i < nu; ++i) d.drive[a + i] = d.U[a + i].dot(Abar) - d.u[a + i];
    } else if (nu == 1) {
      // eta = (P^T / M_kk) [F-hat - I-hat S^T eta-bar] (eq. 24)
      d.eta[a] = d.Dinv[d.dAdr[j]] * (d.u[a] - d.U[a].dot(Ain));
      Abar += d.P[a] * d.eta[a];
      d.drive[a] = 0.0;
    } else if (nu > 1) {
      Eigen::Map<const Mat6x> P(d.P[a].data(), 6, nu);
      Eigen::Map<const Mat6x> U(d.U[a].data(), 6, nu);
      Eigen::Map<const MatX> Dinv(d.Dinv.data() + d.dAdr[j], nu, nu);
      Eigen::Map<const VecX> u(d.u.data() + a, nu);
      Eigen::Map<VecX> eta(d.eta.data() + a, nu);
      eta.noalias() = Dinv * (u - U.transpose() * Ain);
      Abar.noalias() += P * eta;
      for (int i = 0; i < nu; ++i) d.drive[a + i] = 0.0;
    }
  }
}

RecursiveDynamics::RecursiveDynamics(const Model& m)
    : model_(m), kin_(m.nbody()), loads_(m.nbody(), m.nv()), drive_(m.nv(), 0.0)
{
  for (const Subchain& sc : m.subchains()) data_.emplace_back(m, sc);
}

void RecursiveDynamics::accelerations(double t, const double* q, const double* v, double* qdd)
{
  for (SubchainData& d : data_) computeKinematicsBaseToTip(model_, q, v, d, kin_);
  evaluateAppliedLoads(model_, t, q, v, kin_, loads_);
  for (SubchainData& d : data_) {
    triangularizeTipToBase(model_, t, loads_, kin_, d);
    solveBaseToTip(model_, t, d);
    for (int j = 0; j < d.nbody; ++j) {
      const int k = d.body[j];
      for (int i = 0; i < d.vNum[j]; ++i) {
        qdd[model_.vAdr(k) + i] = d.eta[d.vAdr[j] + i];
        drive_[model_.vAdr(k) + i] = d.drive[d.vAdr[j] + i];
      }
    }
  }
}

}  // namespace catena::dynamics
