#include "Dynamics_LoopJoint.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "Model_PlanarLoops.hpp"
#include "Spatial_Rotation.hpp"

namespace catena::dynamics {

using Mat6x = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;

namespace {

/// World pose of a frame given in body k's computational frame (world for ground).
model::Pose worldPose(int k, const model::Pose& inBody, const BodyKinematics& kin)
{
  if (k < 0) return inBody;
  return {kin.R[k] * inBody.R, kin.o[k] + kin.R[k] * inBody.p};
}

/// A revolute loop joint whose bodies the tree keeps in one plane, with its
/// two in-plane rows (Model_PlanarLoops.hpp): the general path below, term
/// for term, without its general parts: the turn fitted from Jp's and Jc's
/// columns, the misfit's rotation from its skew part (vee(M - M^T) / 2 of
/// M = Jc reach^T is the sum of reach_k x Jc_k over the columns k, halved)
/// and planarLoopRows()' two rows inline. False (nothing written) where the
/// misfit is not small: the general path takes it.
bool planarRevoluteLoop(const model::LoopJoint& lj, const BodyKinematics& kin, CutKinematics& ck)
{
  const int a = lj.joint.parent, b = lj.joint.child;
  Mat3 JpR, JcR;
  Vec3 Jpp, Jcp;
  if (a >= 0) {
    JpR.noalias() = kin.R[a] * lj.parentFrame.R;
    Jpp.noalias() = kin.R[a] * lj.parentFrame.p;
    Jpp += kin.o[a];
  } else {
    JpR = lj.parentFrame.R;
    Jpp = lj.parentFrame.p;
  }
  const Mat3& Rb = kin.R[b];
  JcR.noalias() = Rb * lj.childFrame.R;
  Jcp.noalias() = Rb * lj.childFrame.p;
  Jcp += kin.o[b];
  const Vec3 e0 = JpR.col(0), e1 = JpR.col(1), z = JpR.col(2);
  const Vec3 c0 = JcR.col(0), c1 = JcR.col(1), c2 = JcR.col(2);
  // the turn about z by atan2(y, x) that fits best: reach = Jp [c -s; s c]
  const double x = e0.dot(c0), y = e1.dot(c0), r = std::sqrt(x * x + y * y);
  const double inv = r > 0.0 ? 1.0 / r : 0.0, c = r > 0.0 ? x * inv : 1.0, s = y * inv;
  const Vec3 reach0 = c * e0 + s * e1, reach1 = c * e1 - s * e0;
  const Vec3 u = 0.5 * (reach0.cross(c0) + reach1.cross(c1) + z.cross(c2));
  const double trace = reach0.dot(c0) + reach1.dot(c1) + z.dot(c2);
  const double s2 = u.squaredNorm();
  if (!(s2 < 1e-8 && trace > 1.0)) return false;  // as model::jointMisfit()' rotation vector
  const Vec3 theta = (1.0 + s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0 + s2 * (5.0 / 112.0)))) * u;

  // (every spatial vector in its two halves: a Vec6 written as two Vec3s
  // and read back whole in the same function stalls on store forwarding)
  const Vec3 comA = a >= 0 ? kin.com[a] : Vec3::Zero();
  const Vec3& comB = kin.com[b];
  const Vec3 dk = comB - Jcp;
  const Vec3 rab = comB - comA;
  const Vec3 zxd = z.cross(dk);  // P = [z; z x dk]
  const double sp = 1.0 / (z.squaredNorm() + zxd.squaredNorm());

  // planarLoopRows(): the plane's motions of the kept rows, projected off
  // P, orthonormalized through their Gram matrix
  Vec3 mAng[2], mLin[2];
  double along[2];
  for (int j = 0; j < 2; ++j) {
    const int which = lj.planeMotions[j];
    const Vec3 axis = Rb * lj.plane.col(which);
    if (which == 0) {
      mAng[j] = axis;
      mLin[j].setZero();
      along[j] = z.dot(axis);
    } else {
      mAng[j].setZero();
      mLin[j] = axis;
      along[j] = zxd.dot(axis);
    }
  }
  const double g11 = 1.0 - along[0] * along[0] * sp, g21 = -along[0] * along[1] * sp,
               g22 = 1.0 - along[1] * along[1] * sp;
  const double ratio = g21 / g11;
  const double a0 = along[0] * sp, a1 = along[1] * sp;
  const Vec3 k1a = mAng[0] - a0 * z, k1l = mLin[0] - a0 * zxd;
  const Vec3 k2a = mAng[1] - a1 * z, k2l = mLin[1] - a1 * zxd;
  const double n0 = 1.0 / std::sqrt(g11), n1 = 1.0 / std::sqrt(g22 - g21 * ratio);
  const Vec3 row0a = k1a * n0, row0l = k1l * n0;
  const Vec3 row1a = (k2a - ratio * k1a) * n1, row1l = (k2l - ratio * k1l) * n1;

  // relative velocity at the child's mass center, the joint speed that
  // fits it, kappa (no slide, no c)
  Vec3 wp = Vec3::Zero(), vp = Vec3::Zero();
  if (a >= 0) {
    wp = kin.V[a].head<3>();
    vp = kin.V[a].tail<3>();
  }
  const Vec3 wRel = kin.V[b].head<3>() - wp;
  const Vec3 vRel = kin.V[b].tail<3>() - vp - wp.cross(rab);
  const double v0 = (z.dot(wRel) + zxd.dot(vRel)) * sp;
  const Vec3 wrel = z * v0;
  const Vec3 vop = vp + wp.cross(Jcp - comA);
  const Vec3 w = wp + wrel, vc = vop + w.cross(dk);
  const Vec3 alpha = wp.cross(wrel);
  const Vec3 ao = wp.cross(vop - vp);

  // violations: the misfit moved to the mass center, and V_rel, on the rows
  const Vec3 eLin = Jcp - Jpp + theta.cross(dk);

  ck.nu = 1;
  ck.rows = 2;
  ck.S = Shift(rab);
  ck.P.col(0) << z, zxd;
  for (int i = 1; i < 6; ++i) ck.P.col(i).setZero();
  for (int i = 0; i < 3; ++i) ck.chi.col(i) << row0a[i], row1a[i], 0.0, 0.0, 0.0, 0.0;
  for (int i = 0; i < 3; ++i) ck.chi.col(3 + i) << row0l[i], row1l[i], 0.0, 0.0, 0.0, 0.0;
  ck.kappa << alpha, ao + alpha.cross(dk) + w.cross(vc - vop);
  ck.positionError << row0a.dot(theta) + row0l.dot(eLin), row1a.dot(theta) + row1l.dot(eLin), 0.0, 0.0, 0.0, 0.0;
  ck.velocityError << row0a.dot(wRel) + row0l.dot(vRel), row1a.dot(wRel) + row1l.dot(vRel), 0.0, 0.0, 0.0, 0.0;
  return true;
}

}  // namespace

CutKinematics evaluateLoopJoint(const Model& m, int l, const BodyKinematics& kin)
{
  CutKinematics ck;
  evaluateLoopJoint(m, l, kin, ck);
  return ck;
}

void evaluateLoopJoint(const Model& m, int l, const BodyKinematics& kin, CutKinematics& ck)
{
  const model::LoopJoint& lj = m.loopJoints()[l];
  const model::JointType type = lj.joint.type;
  const bool revolute = type == model::JointType::Revolute;
  if (revolute && lj.planar() && lj.rows == 2 && planarRevoluteLoop(lj, kin, ck)) return;
  const int a = lj.joint.parent, b = lj.joint.child;
  ck.nu = model::speedCount(type);
  ck.rows = lj.rows;  // 6 - nu, or a planar loop's in-plane rows (Model_PlanarLoops.hpp)

  // the two frames, the joint coordinates that fit them best, and what is left
  const model::Pose Jp = worldPose(a, lj.parentFrame, kin);
  const model::Pose Jc = worldPose(b, lj.childFrame, kin);
  double q[7];
  model::JointKinematics jk;
  if (revolute) {
    // fitCoordinates() and evaluateJoint() without the angle: the turn
    // about z by atan2(y, x) is [x -y; y x] / |(x, y)|, x and y the first
    // column of Jp^T Jc
    const double x = Jp.R.col(0).dot(Jc.R.col(0)), y = Jp.R.col(1).dot(Jc.R.col(0)), r = std::sqrt(x * x + y * y);
    const double inv = r > 0.0 ? 1.0 / r : 0.0, c = r > 0.0 ? x * inv : 1.0, s = y * inv;
    // (its G and c are not read below: the axis is Jp's z, and c is zero)
    jk.R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    jk.p.setZero();
  } else {
    model::fitCoordinates(type, Jp.R.transpose() * Jc.R, Jp.R.transpose() * (Jc.p - Jp.p), q);
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    model::evaluateJoint(type, q, zero, jk);
  }

  const Vec3 comA = a >= 0 ? kin.com[a] : Vec3::Zero();
  const Vec3& comB = kin.com[b];
  const Vec3 dk = comB - Jc.p;  // Jc origin to the child's mass center
  ck.S = Shift(comB - comA);

  // partial velocities at the child's mass center (eq. 9) and chi (eq. 32);
  // a revolute joint's one is its axis, Jp's z
  for (int i = ck.nu; i < 6; ++i) ck.P.col(i).setZero();  // (not a setZero() of the whole: a string store)
  for (int i = 0; i < ck.nu; ++i) {
    const Vec3 ang = revolute ? Vec3(Jp.R.col(2)) : Vec3(Jp.R * jk.G.block<3, 1>(0, i));
    const Vec3 lin = revolute ? Vec3::Zero() : Vec3(Jp.R * jk.G.block<3, 1>(3, i));
    ck.P.col(i) << ang, lin + ang.cross(dk);
  }
  if (lj.planar()) {
    model::planarLoopRows(lj, kin.R[b], ck.P, ck.nu, ck.chi);
  } else {
    ck.chi.setZero();
    ck.chi.topRows(ck.rows) = spatial::orthogonalComplement(Mat6x(ck.P.leftCols(ck.nu)));
  }

  // relative velocity at the child's mass center, and the joint speeds that fit it
  const Vec6 Va = a >= 0 ? kin.V[a] : Vec6::Zero();
  const Vec6& Vb = kin.V[b];
  const Vec6 Vrel = Vb - ck.S.shiftMotion(Va);
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
  if (ck.nu == 1) {
    v[0] = ck.P.col(0).dot(Vrel) / ck.P.col(0).squaredNorm();
  } else if (ck.nu > 0) {
    const Mat6x P = ck.P.leftCols(ck.nu);
    v.head(ck.nu) = (P.transpose() * P).ldlt().solve(P.transpose() * Vrel);
  }
  // c = Gdot v: zero but for these two (Model_Joint.cpp)
  if (type == model::JointType::Universal || type == model::JointType::Free) model::evaluateJoint(type, q, v.data(), jk);

  // kappa: the child's acceleration relative to the parent when every qdd and
  // the parent's acceleration are zero, as in the tree sweep (eqs. 4-5); a
  // revolute joint turns about its axis and neither slides nor has c
  const Vec3 wp = Va.head<3>(), vp = Va.tail<3>();
  Vec3 wrel = Vec3::Zero(), plin = Vec3::Zero(), cang = Vec3::Zero(), clin = Vec3::Zero();
  if (revolute) {
    wrel = ck.P.col(0).head<3>() * v[0];
  } else {
    for (int i = 0; i < ck.nu; ++i) {
      wrel += Jp.R * jk.G.block<3, 1>(0, i) * v[i];
      plin += Jp.R * jk.G.block<3, 1>(3, i) * v[i];
    }
    cang = Jp.R * jk.c.head<3>();
    clin = Jp.R * jk.c.tail<3>() + 2.0 * wp.cross(plin);
  }
  const Vec3 rpo = Jc.p - comA;
  const Vec3 vop = vp + wp.cross(rpo), vo = vop + plin;
  const Vec3 w = wp + wrel, vc = vo + w.cross(dk);
  const Vec3 alpha = wp.cross(wrel) + cang;
  const Vec3 ao = wp.cross(vop - vp) + clin;
  ck.kappa << alpha, ao + alpha.cross(dk) + w.cross(vc - vo);

  // violations: the pose of Jc off the joint's reach, rotation vector and
  // translation (moved to the mass center like a small motion), and the
  // relative velocity off the span of P
  const Vec6 e = model::jointMisfit(Jp.R, Jp.p, Jc.R, Jc.p, jk, dk);
  ck.positionError.setZero();
  ck.velocityError.setZero();
  for (int r = 0; r < ck.rows; ++r) {
    ck.positionError[r] = ck.chi.row(r).dot(e);
    ck.velocityError[r] = ck.chi.row(r).dot(Vrel);
  }
}

}  // namespace catena::dynamics
