#include "Dynamics_BaseFrame.hpp"

#include "Dynamics_Recursive.hpp"

namespace catena::dynamics {

void sweepBaseFrameGeometry(const Model& m, const double* q, const double* v, SubchainData& d,
                            BodyKinematics& rel, std::vector<Mat3>& Ic)
{
  // the base is the frame: at its origin, unturned, held still; its six
  // speeds are its own angular and mass-center accelerations (eq. 31)
  const int k0 = d.body[0];
  rel.R[k0].setIdentity();
  rel.com[k0].setZero();
  rel.o[k0] = -m.comInJointFrame(k0);
  rel.V[k0].setZero();
  for (int i = 0; i < 6; ++i) d.P[d.vAdr[0] + i] = Vec6::Unit(i);
  d.S[0] = Shift();
  d.At[0].setZero();
  Ic.resize(d.nbody);
  Ic[0] = m.inertiaInJointFrame(k0);
  d.Ihat[0].setZero();
  d.Ihat[0].topLeftCorner<3, 3>() = Ic[0];
  d.Ihat[0].bottomRightCorner<3, 3>() = m.body(k0).mass * Mat3::Identity();
  computeKinematicsBaseToTip(m, q, v, d, rel, -1, 1);
  // the inertia half of the triangularization accumulates into I-hat: keep
  // each body's own inertia for its inertia force in stage 2
  for (int j = 1; j < d.nbody; ++j) Ic[j] = d.Ihat[j].topLeftCorner<3, 3>();
  triangularizeInertiaTipToBase(m, d);
}

void sweepBaseFrameMotion(const Model& m, double t, const AppliedLoads& loads, const Mat3& Rb, const Vec6& Vb,
                          const std::vector<Mat3>& Ic, SubchainData& d, BodyKinematics& rel)
{
  const Mat3 toLocal = Rb.transpose();
  const Vec3 wb = toLocal * Vb.head<3>(), vb = toLocal * Vb.tail<3>();
  for (int j = 0; j < d.nbody; ++j) {
    const int k = d.body[j];
    Vec3 w = wb, vc = vb, alpha = Vec3::Zero(), a = Vec3::Zero();  // the base: A_t = 0
    if (j > 0) {
      // the relative motion seen from a frame turning with w_b (file comment)
      const Vec3 r = rel.com[k], wr = rel.V[k].head<3>(), vr = rel.V[k].tail<3>();
      const Vec3 wbr = wb.cross(r);
      const Vec6 V = absoluteTwist(rel.V[k], r, wb, vb);
      w = V.head<3>();
      vc = V.tail<3>();
      alpha = d.At[j].head<3>() + wb.cross(wr);
      a = d.At[j].tail<3>() + 2.0 * wb.cross(vr) + wb.cross(wbr);
      d.At[j].head<3>() = alpha;
      d.At[j].tail<3>() = a;
    }
    rel.V[k].head<3>() = w;
    rel.V[k].tail<3>() = vc;
    // the inertia force -I A_t - w x I w starts F-hat (eqs. 10, 18-19)
    d.Fhat[j].head<3>() = -(Ic[j] * alpha + w.cross(Ic[j] * w));
    d.Fhat[j].tail<3>() = -m.body(k).mass * a;
  }
  triangularizeForcesTipToBase(m, t, loads, toLocal, d);
}

void baseFrameToWorld(int k, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb, BodyKinematics& world)
{
  world.R[k].noalias() = Rb * rel.R[k];
  world.o[k] = comb + Rb * rel.o[k];
  world.com[k] = comb + Rb * rel.com[k];
  world.V[k] = rotateVector(Rb, rel.V[k]);
}

Mat6 rotateBlock(const Mat3& Rb, const Mat6& B)
{
  Mat6 out;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c)
      out.block<3, 3>(3 * r, 3 * c).noalias() = Rb * B.block<3, 3>(3 * r, 3 * c) * Rb.transpose();
  return out;
}

}  // namespace catena::dynamics
