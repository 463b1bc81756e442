#include "Dynamics_BaseFrame.hpp"

#include "Dynamics_Recursive.hpp"
#include "Dynamics_Triangularize.hpp"
#include "Spatial_Rotation.hpp"

namespace catena::dynamics {

namespace {

using Mat6x = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using TermsX = Eigen::Matrix<double, BaseFrameTerms::kTerms, Eigen::Dynamic, 0, BaseFrameTerms::kTerms, 6>;

/// The terms of body j's inertia force (eqs. 10, 18) per entry of z (file
/// comment), one row each: linear in w_b, -I (w_b x w_rel) - w_b x I w_rel -
/// w_rel x I w_b and -2 m w_b x v_rel; quadratic, -w_b x I w_b and
/// -m w_b x (w_b x r) by monomial.
void ownTerms(double m, const Mat3& I, const Vec3& r, const Vec3& w, const Vec3& v, BaseFrameTerms::Forces& F)
{
  using spatial::skew;
  const Mat3 Lt = I * skew(w) + skew(I * w) - skew(w) * I;
  const double vx = 2.0 * m * v.x(), vy = 2.0 * m * v.y(), vz = 2.0 * m * v.z();
  const double rx = m * r.x(), ry = m * r.y(), rz = m * r.z();
  // rows: w_x, w_y, w_z, w_x^2, w_y^2, w_z^2, w_x w_y, w_x w_z, w_y w_z;
  // columns: torque x, y, z, force x, y, z
  F << Lt(0, 0), Lt(1, 0), Lt(2, 0), 0.0, vz, -vy,  //
      Lt(0, 1), Lt(1, 1), Lt(2, 1), -vz, 0.0, vx,    //
      Lt(0, 2), Lt(1, 2), Lt(2, 2), vy, -vx, 0.0,    //
      0.0, I(2, 0), -I(1, 0), 0.0, ry, rz,           //
      -I(2, 1), 0.0, I(0, 1), rx, 0.0, rz,           //
      I(1, 2), -I(0, 2), 0.0, rx, ry, 0.0,           //
      -I(2, 0), I(2, 1), I(0, 0) - I(1, 1), -ry, -rx, 0.0,  //
      I(1, 0), I(2, 2) - I(0, 0), -I(1, 2), -rz, 0.0, -rx,  //
      I(1, 1) - I(2, 2), -I(0, 1), I(0, 2), 0.0, -rz, -ry,  //
      Eigen::Matrix<double, BaseFrameTerms::kTerms - 9, 6>::Zero();
}

}  // namespace

CATENA_FLATTEN void sweepBaseFrame(const Model& m, double t, const double* q, const double* v, const double* tau,
                                   SubchainData& d, BodyKinematics& rel, BaseFrameTerms& terms,
                                   const std::function<void(int)>& after)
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
  d.Ihat[0].setZero();
  d.Ihat[0].topLeftCorner<3, 3>() = m.inertiaInJointFrame(k0);
  d.Ihat[0].bottomRightCorner<3, 3>() = m.body(k0).mass * Mat3::Identity();
  d.Fhat[0].setZero();
  computeKinematicsBaseToTip(m, q, v, d, rel, -1, 1);

  // each body's own terms, while I-hat still holds its own inertia
  terms.F.resize(d.nbody);
  terms.C.resize(d.nv);
  for (int j = 0; j < d.nbody; ++j) {
    const int k = d.body[j];
    ownTerms(m.body(k).mass, d.Ihat[j].topLeftCorner<3, 3>(), rel.com[k], rel.V[k].head<3>(), rel.V[k].tail<3>(),
             terms.F[j]);
  }
  // the relative motion with the joints' own forces (I-hat, U, M_kk^-1,
  // u_0), and beside it the terms through the force half of eqs. (14-22):
  // u = P^T F, and the parent gets S (F - U M_kk^-1 u)
  triangularizeTipToBase(m, t, nullptr, tau, d, [&](int j) CATENA_LAMBDA_ALWAYS_INLINE {
    if (after) after(j);
    BaseFrameTerms::Forces& F = terms.F[j];
    const int nu = d.vNum[j], a = d.vAdr[j], jp = d.parent[j];
    if (nu == 1 && !d.specified[j]) {
      const Vec6& P = d.P[a];
      const BaseFrameTerms::Coefficients c =
          (F.col(0) * P[0] + F.col(1) * P[1]) + (F.col(2) * P[2] + F.col(3) * P[3]) + (F.col(4) * P[4] + F.col(5) * P[5]);
      terms.C[a] = c;
      if (jp < 0) return;
      const Vec6 DU = d.Dinv[d.dAdr[j]] * d.U[a];
      for (int col = 0; col < 6; ++col) F.col(col) -= c * DU[col];
    } else if (nu > 0) {
      Eigen::Map<const Mat6x> P(d.P[a].data(), 6, nu);
      const TermsX c = F * P;
      for (int i = 0; i < nu; ++i) terms.C[a + i] = c.col(i);
      if (jp < 0) return;
      // a specified joint transmits everything (its qdd is known)
      if (!d.specified[j]) {
        Eigen::Map<const Mat6x> U(d.U[a].data(), 6, nu);
        Eigen::Map<const MatX> Dinv(d.Dinv.data() + d.dAdr[j], nu, nu);
        F.noalias() -= c * (U * Dinv).transpose();
      }
    }
    if (jp < 0) return;
    // S moves each force to the parent's mass center: torque += r x force
    BaseFrameTerms::Forces& Fp = terms.F[jp];
    const Vec3& r = d.S[j].r();
    Fp.col(0) += F.col(0) + r.y() * F.col(5) - r.z() * F.col(4);
    Fp.col(1) += F.col(1) + r.z() * F.col(3) - r.x() * F.col(5);
    Fp.col(2) += F.col(2) + r.x() * F.col(4) - r.y() * F.col(3);
    Fp.col(3) += F.col(3);
    Fp.col(4) += F.col(4);
    Fp.col(5) += F.col(5);
  });
  terms.u0 = d.u;
}

void completeBaseFrame(const Vec3& wb, const BaseFrameTerms& terms, SubchainData& d)
{
  BaseFrameTerms::Coefficients z;
  z.setZero();
  z.head<9>() << wb, wb.x() * wb.x(), wb.y() * wb.y(), wb.z() * wb.z(), wb.x() * wb.y(), wb.x() * wb.z(),
      wb.y() * wb.z();
  for (int i = 0; i < d.nv; ++i) d.u[i] = terms.u0[i] + terms.C[i].dot(z);
}

Vec6 baseFrameAcceleration(int j, const SubchainData& d, const BodyKinematics& rel, const Vec3& wb)
{
  if (j == 0) return Vec6::Zero();
  const int k = d.body[j];
  const Vec3 r = rel.com[k], wr = rel.V[k].head<3>(), vr = rel.V[k].tail<3>();
  Vec6 A;
  A.head<3>() = d.At[j].head<3>() + wb.cross(wr);
  A.tail<3>() = d.At[j].tail<3>() + 2.0 * wb.cross(vr) + wb.cross(wb.cross(r));
  return A;
}

void baseFrameToWorld(int k, const BodyKinematics& rel, const Mat3& Rb, const Vec3& comb, const Vec3& wb,
                      const Vec3& vb, BodyKinematics& world)
{
  const Vec3 r = rel.com[k];
  Vec6 V;
  V.head<3>() = wb + rel.V[k].head<3>();
  V.tail<3>() = vb + wb.cross(r) + rel.V[k].tail<3>();
  world.R[k].noalias() = Rb * rel.R[k];
  world.o[k] = comb + Rb * rel.o[k];
  world.com[k] = comb + Rb * r;
  world.V[k] = rotateVector(Rb, V);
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
