/// \file Dynamics_MassMatrix_test.cpp
/// Checks of the O(n^3) reference (CRBA + Newton-Euler + Cholesky) against
/// things computed independently of it: closed-form solutions, the world
/// kinematics and energies, finite differences and Lagrange's equations.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include "Dynamics_MassMatrix.hpp"
#include "Spatial_Rotation.hpp"
#include "Support_RandomModel.hpp"

namespace catena::dynamics {
namespace {

using model::JointType;
using spatial::Mat3;
using spatial::Quat;
using spatial::Vec3;
using spatial::Vec6;

const std::vector<JointType> kAllTypes = {
    JointType::Revolute,  JointType::Prismatic, JointType::Cylindrical, JointType::Universal,
    JointType::Spherical, JointType::Planar,    JointType::Free,        JointType::Weld};
const std::vector<JointType> kScalarTypes = {JointType::Revolute,    JointType::Prismatic,
                                             JointType::Cylindrical, JointType::Universal,
                                             JointType::Planar,      JointType::Weld};

model::Model tree(unsigned seed, bool loads, const std::vector<JointType>& types = kAllTypes,
                  int nbody = 12)
{
  test::RandomTreeOptions o;
  o.nbody = nbody;
  o.seed = seed;
  o.types = types;
  o.loads = loads;
  return test::randomTree(o);
}

// q + h * qdot(q, v): a first-order step along the exact coordinate rates
std::vector<double> advance(const model::Model& m, const std::vector<double>& q,
                            const std::vector<double>& v, double h)
{
  std::vector<double> qdot(m.nq()), out(m.nq());
  for (int k = 0; k < m.nbody(); ++k)
    model::coordinateRates(m.joint(k).type, q.data() + m.qAdr(k), v.data() + m.vAdr(k),
                           qdot.data() + m.qAdr(k));
  for (int i = 0; i < m.nq(); ++i) out[i] = q[i] + h * qdot[i];
  return out;
}

Vec3 vee(const Mat3& W) { return 0.5 * Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)); }

double maxAbs(const Eigen::MatrixXd& a) { return a.size() ? a.cwiseAbs().maxCoeff() : 0.0; }

// ----------------------------------------------------------------------------

TEST(MassMatrix, SymmetricPositiveDefiniteOnRandomTrees)
{
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const model::Model m = tree(seed, true);
    MassMatrixDynamics dyn(m);
    std::vector<double> q, v, qdd(m.nv());
    for (unsigned s = 0; s < 3; ++s) {
      test::randomState(m, 100 * seed + s, q, v);
      dyn.accelerations(0.0, q.data(), v.data(), qdd.data());
      const Eigen::MatrixXd& M = dyn.massMatrix();
      ASSERT_EQ(M.rows(), m.nv());
      ASSERT_EQ(M.cols(), m.nv());
      // off-diagonal blocks are written with their transposes; the diagonal
      // blocks S^T Ic S and the accumulated X^T Ic X carry rounding only
      EXPECT_LE(maxAbs(M - M.transpose()), 1e-14 * maxAbs(M)) << "seed " << seed;
      const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
      // masses >= 0.5 kg and moments >= 0.05 kg m^2 with geometry of order 1 m:
      // the smallest eigenvalue stays far above rounding (~1e-14 * max)
      EXPECT_GT(ev.minCoeff(), 1e-8 * ev.maxCoeff()) << "seed " << seed;
      for (double x : qdd) EXPECT_TRUE(std::isfinite(x));
    }
  }
}

// M = sum_k J_k^T diag(I_k, m_k) J_k with J_k the world twist [w; v_com] of body
// k per unit speed, read from the world kinematics one speed at a time.
TEST(MassMatrix, EqualsJacobianAssemblyFromWorldKinematics)
{
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const model::Model m = tree(seed, false);
    MassMatrixDynamics dyn(m);
    std::vector<double> q, v, qdd(m.nv());
    test::randomState(m, seed, q, v);
    std::vector<Eigen::MatrixXd> J(m.nbody(), Eigen::MatrixXd::Zero(6, m.nv()));
    for (int i = 0; i < m.nv(); ++i) {
      std::vector<double> e(m.nv(), 0.0);
      e[i] = 1.0;
      dyn.accelerations(0.0, q.data(), e.data(), qdd.data());
      for (int k = 0; k < m.nbody(); ++k) J[k].col(i) = dyn.kinematics().V[k];
    }
    dyn.accelerations(0.0, q.data(), v.data(), qdd.data());
    Eigen::MatrixXd Mref = Eigen::MatrixXd::Zero(m.nv(), m.nv());
    for (int k = 0; k < m.nbody(); ++k) {
      const Mat3& Rk = dyn.kinematics().R[k];
      Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
      D.topLeftCorner<3, 3>() = Rk * m.inertiaInJointFrame(k) * Rk.transpose();
      D.bottomRightCorner<3, 3>() = m.body(k).mass * Mat3::Identity();
      Mref += J[k].transpose() * D * J[k];
    }
    // two summation orders of the same O(1) products: rounding only
    EXPECT_LT(maxAbs(dyn.massMatrix() - Mref), 1e-12 * maxAbs(Mref)) << "seed " << seed;
  }
}

TEST(MassMatrix, KineticEnergyMatchesWorldKinematics)
{
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const model::Model m = tree(seed, true);
    MassMatrixDynamics dyn(m);
    std::vector<double> q, v, qdd(m.nv());
    test::randomState(m, 7 * seed, q, v);
    dyn.accelerations(0.0, q.data(), v.data(), qdd.data());
    const Eigen::Map<const Eigen::VectorXd> vv(v.data(), m.nv());
    const double T = 0.5 * vv.dot(dyn.massMatrix() * vv);
    const double Tw = computeEnergy(m, q.data(), dyn.kinematics()).kinetic;
    // same quantity by two routes: rounding only
    EXPECT_NEAR(T, Tw, 1e-12 * std::max(1.0, Tw)) << "seed " << seed;
  }
}

// Simple pendulum: a revolute joint about world x at a pivot, the mass center a
// distance l below the pivot (and offset along the axis, which must not
// matter), a full central inertia tensor. Exact:
//   (I_xx + m l^2) theta'' = -m g l sin(theta), independent of theta'.
TEST(MassMatrix, PendulumMatchesClosedForm)
{
  const double mass = 2.0, l = 0.7, g = 9.81;
  model::Body b;
  b.name = "bob";
  b.mass = mass;
  b.com = Vec3(0.3, 0.0, -l);
  b.inertia << 0.05, 0.01, -0.005,  //
      0.01, 0.04, 0.002,            //
      -0.005, 0.002, 0.03;
  model::ModelBuilder mb;
  mb.addBody(b);
  model::Joint j;
  j.name = "pivot";
  j.type = JointType::Revolute;
  j.parent = -1;
  j.child = 0;
  j.inParent.p = Vec3(1.0, 2.0, 3.0);
  mb.addJoint(j, Vec3::UnitX());
  mb.setGravity(Vec3(0.0, 0.0, -g));
  const model::Model m = mb.build();
  MassMatrixDynamics dyn(m);
  for (double theta : {0.0, 0.3, 1.2, -2.5, 3.0}) {
    for (double rate : {0.0, 1.7, -4.0}) {
      double qdd = 0.0;
      dyn.accelerations(0.0, &theta, &rate, &qdd);
      const double expect = -mass * g * l * std::sin(theta) / (b.inertia(0, 0) + mass * l * l);
      // closed form vs. one 1x1 solve: rounding only
      EXPECT_NEAR(qdd, expect, 1e-12 * g / l) << "theta " << theta << " rate " << rate;
      EXPECT_NEAR(dyn.massMatrix()(0, 0), b.inertia(0, 0) + mass * l * l, 1e-14);
      const Vec3 com = dyn.kinematics().com[0];
      EXPECT_NEAR((com - Vec3(1.3, 2.0 + l * std::sin(theta), 3.0 - l * std::cos(theta))).norm(),
                  0.0, 1e-14);
    }
  }
}

// A free body with its joint frame at the mass center, in gravity: Euler's
// equations I w' + w x I w = 0 in body axes, and the body-axes mass-center
// velocity obeys v' = R^T g - w x v.
TEST(MassMatrix, FreeBodyFollowsEulerEquations)
{
  model::Body b;
  b.name = "tumbler";
  b.mass = 1.3;
  b.com = Vec3(0.2, -0.1, 0.4);
  const Mat3 Rp = Quat(0.3, -0.5, 0.2, 0.8).normalized().toRotationMatrix();
  b.inertia = Rp * Vec3(0.1, 0.25, 0.3).asDiagonal() * Rp.transpose();
  b.inertia = 0.5 * (b.inertia + b.inertia.transpose()).eval();
  model::ModelBuilder mb;
  mb.addBody(b);
  model::Joint j;
  j.name = "float";
  j.type = JointType::Free;
  j.parent = -1;
  j.child = 0;
  j.inParent.R = Quat(0.9, 0.1, -0.3, 0.2).normalized().toRotationMatrix();
  j.inParent.p = Vec3(0.5, 0.0, -1.0);
  j.inChild.R = Quat(-0.2, 0.7, 0.1, 0.4).normalized().toRotationMatrix();
  j.inChild.p = b.com;
  mb.addJoint(j);
  const Vec3 g(0.3, -0.2, -9.81);
  mb.setGravity(g);
  const model::Model m = mb.build();
  MassMatrixDynamics dyn(m);
  std::vector<double> q, v, qdd(6);
  for (unsigned s = 1; s <= 5; ++s) {
    test::randomState(m, s, q, v);
    for (double& x : v) x *= 3.0;
    dyn.accelerations(0.0, q.data(), v.data(), qdd.data());
    const Mat3& I = m.inertiaInJointFrame(0);
    const Vec3 w(v[0], v[1], v[2]), vc(v[3], v[4], v[5]);
    const Mat3 Rw = j.inParent.R * spatial::rotationFromWxyz(q.data() + 3);
    const Vec3 wdot = I.ldlt().solve(-w.cross(I * w));
    const Vec3 vdot = Rw.transpose() * g - w.cross(vc);
    // O(10) magnitudes by two independent routes: rounding only
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(qdd[i], wdot[i], 1e-11) << "seed " << s;
      EXPECT_NEAR(qdd[3 + i], vdot[i], 1e-11) << "seed " << s;
    }
  }
}

// kin_.V against central differences of kin_.com and kin_.R along q' = rates(q, v).
TEST(MassMatrix, WorldVelocitiesMatchFiniteDifferences)
{
  const double h = 1e-5;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const model::Model m = tree(seed, true);
    MassMatrixDynamics dyn(m), dp(m), dm(m);
    std::vector<double> q, v, qdd(m.nv());
    test::randomState(m, 11 * seed, q, v);
    const std::vector<double> qp = advance(m, q, v, h), qm = advance(m, q, v, -h);
    dyn.accelerations(0.0, q.data(), v.data(), qdd.data());
    dp.accelerations(0.0, qp.data(), v.data(), qdd.data());
    dm.accelerations(0.0, qm.data(), v.data(), qdd.data());
    for (int k = 0; k < m.nbody(); ++k) {
      const BodyKinematics& K = dyn.kinematics();
      const Vec3 vfd = (dp.kinematics().com[k] - dm.kinematics().com[k]) / (2 * h);
      const Mat3 Rdot = (dp.kinematics().R[k] - dm.kinematics().R[k]) / (2 * h);
      const Vec3 wfd = vee(Rdot * K.R[k].transpose());
      // central difference: truncation ~ h^2 |x'''| ~ 1e-10 * O(10), rounding ~ 1e-16 / h ~ 1e-11
      EXPECT_LT((vfd - K.V[k].tail<3>()).norm(), 1e-7) << "body " << k << " seed " << seed;
      EXPECT_LT((wfd - K.V[k].head<3>()).norm(), 1e-7) << "body " << k << " seed " << seed;
    }
  }
}

// World poses against the raw joint data (Joint::inParent in the parent body
// frame, not the precomputed tree poses): the child joint frame sits at the
// parent joint frame moved by the joint's relative pose.
TEST(MassMatrix, WorldPosesFollowJointDefinitions)
{
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const model::Model m = tree(seed, true);
    MassMatrixDynamics dyn(m);
    std::vector<double> q, v, qdd(m.nv());
    test::randomState(m, seed, q, v);
    dyn.accelerations(0.0, q.data(), v.data(), qdd.data());
    const BodyKinematics& K = dyn.kinematics();
    for (int k = 0; k < m.nbody(); ++k) {
      const model::Joint& jt = m.joint(k);
      const int p = m.parent(k);
      const Mat3 Rjp = (p < 0 ? Mat3::Identity() : K.bodyRotation(m, p)) * jt.inParent.R;
      const Vec3 ojp = p < 0 ? jt.inParent.p : K.pointPosition(m, p, jt.inParent.p);
      model::JointKinematics jk;
      model::evaluateJoint(jt.type, q.data() + m.qAdr(k), v.data() + m.vAdr(k), jk);
      // rounding in a chain of O(10) rotations: 1e-12
      EXPECT_LT((K.R[k] - Rjp * jk.R).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((K.o[k] - (ojp + Rjp * jk.p)).norm(), 1e-12);
      EXPECT_LT((K.com[k] - K.pointPosition(m, k, m.body(k).com)).norm(), 1e-12);
    }
  }
}

// Total energy along the exact dynamics: D(h) = (E(x + h f) - E(x - h f)) / 2h
// = dE/dt + O(h^2) with f = (q', qdd) (only the first-order state change
// matters: the second-order terms of E(x +- h f) cancel); Richardson's
// (4 D(h/2) - D(h)) / 3 removes the h^2 term. dE/dt must equal the power of
// the non-conservative loads (zero without them).
struct PowerCheck {
  double dEdt = 0.0, nonConservative = 0.0, scale = 0.0;
};

PowerCheck powerBalance(const model::Model& m, unsigned seed)
{
  const double h = 1e-3, t = 0.0;
  MassMatrixDynamics dyn(m), other(m);
  std::vector<double> q, v, qdd(m.nv()), scratch(m.nv());
  test::randomState(m, seed, q, v);
  dyn.accelerations(t, q.data(), v.data(), qdd.data());
  const BodyKinematics& K = dyn.kinematics();

  auto energy = [&](double step) {
    const std::vector<double> qs = advance(m, q, v, step);
    std::vector<double> vs(m.nv());
    for (int i = 0; i < m.nv(); ++i) vs[i] = v[i] + step * qdd[i];
    other.accelerations(t, qs.data(), vs.data(), scratch.data());
    return computeEnergy(m, qs.data(), other.kinematics()).total();
  };
  PowerCheck pc;
  const double Dh = (energy(h) - energy(-h)) / (2 * h);
  const double Dh2 = (energy(h / 2) - energy(-h / 2)) / h;
  pc.dEdt = (4 * Dh2 - Dh) / 3;

  // power of the loads that have no potential in computeEnergy
  double P = 0.0, scale = 0.0;
  for (int k = 0; k < m.nbody(); ++k) {
    const model::JointLoad& l = m.jointLoads()[k];
    std::vector<double> tau(m.vNum(k), 0.0);
    for (int i = 0; i < m.vNum(k); ++i) tau[i] = -l.damping * v[m.vAdr(k) + i];
    for (std::size_t i = 0; i < l.constant.size(); ++i) tau[i] += l.constant[i];
    l.table.addInterpolated(t, tau.data());
    for (int i = 0; i < m.vNum(k); ++i) {
      P += tau[i] * v[m.vAdr(k) + i];
      scale += std::abs(tau[i] * v[m.vAdr(k) + i]);
    }
  }
  for (const model::BodyLoad& l : m.bodyLoads()) {
    const Mat3 Rb = l.inWorldFrame ? Mat3::Identity() : K.bodyRotation(m, l.body);
    const Vec3 x = K.pointPosition(m, l.body, l.point);
    const double p = (Rb * l.force).dot(K.pointVelocity(l.body, x)) +
                     (Rb * l.torque).dot(K.V[l.body].head<3>());
    P += p;
    scale += std::abs(p);
  }
  for (const model::PointToPointElement& e : m.pointToPoint()) {
    const ElementState s = evaluateElement(m, e, K);
    P -= e.damping * s.rate * s.rate;
    scale += std::abs(s.tension * s.rate);
  }
  // the sizes of the individual power terms v_i (M qdd)_i
  const Eigen::VectorXd Mq = dyn.massMatrix() * Eigen::Map<const Eigen::VectorXd>(qdd.data(), m.nv());
  for (int i = 0; i < m.nv(); ++i) scale += std::abs(v[i] * Mq[i]);
  pc.nonConservative = P;
  pc.scale = scale;
  return pc;
}

TEST(MassMatrix, PowerBalanceConservative)
{
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const PowerCheck pc = powerBalance(tree(seed, false), 3 * seed);
    // h = 1e-3 with Richardson: truncation ~ h^4 |E^(5)| ~ 1e-12 * O(1e2),
    // rounding ~ eps |E| / h ~ 1e-11..1e-10 (|E| up to ~1e3); observed <= 1.1e-12 * scale
    EXPECT_LT(std::abs(pc.dEdt), 1e-10 * std::max(1.0, pc.scale))
        << "seed " << seed << " dE/dt " << pc.dEdt << " scale " << pc.scale;
  }
}

TEST(MassMatrix, PowerBalanceWithLoads)
{
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const PowerCheck pc = powerBalance(tree(seed, true), 5 * seed);
    // same error budget as the conservative check
    EXPECT_LT(std::abs(pc.dEdt - pc.nonConservative), 1e-10 * std::max(1.0, pc.scale))
        << "seed " << seed << " dE/dt " << pc.dEdt << " P_nc " << pc.nonConservative;
  }
}

// Scalar-coordinate joints (q' = v): Lagrange's equations give the bias
// independently of Newton-Euler from the CRBA mass matrix and the potential:
//   Q = -Mdot v + dT/dq - dV/dq,  T = v^T M(q) v / 2.
TEST(MassMatrix, BiasMatchesLagrangeEquations)
{
  const double h = 1e-5;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const model::Model m = tree(seed, false, kScalarTypes, 10);
    ASSERT_EQ(m.nq(), m.nv());
    const int n = m.nv();
    MassMatrixDynamics dyn(m), aux(m);
    std::vector<double> q, v, qdd(n), scratch(n);
    test::randomState(m, 13 * seed, q, v);
    dyn.accelerations(0.0, q.data(), v.data(), qdd.data());
    const Eigen::Map<const Eigen::VectorXd> vv(v.data(), n);

    auto massAt = [&](const std::vector<double>& qs) {
      aux.accelerations(0.0, qs.data(), v.data(), scratch.data());
      return Eigen::MatrixXd(aux.massMatrix());
    };
    auto potentialAt = [&](const std::vector<double>& qs) {
      aux.accelerations(0.0, qs.data(), v.data(), scratch.data());
      return computeEnergy(m, qs.data(), aux.kinematics()).potential;
    };
    std::vector<double> qp(n), qm(n);
    for (int i = 0; i < n; ++i) {
      qp[i] = q[i] + h * v[i];
      qm[i] = q[i] - h * v[i];
    }
    const Eigen::VectorXd Mdotv = (massAt(qp) - massAt(qm)) / (2 * h) * vv;
    Eigen::VectorXd expect(n);
    for (int i = 0; i < n; ++i) {
      qp = q;
      qm = q;
      qp[i] += h;
      qm[i] -= h;
      const double dT = 0.5 * vv.dot((massAt(qp) - massAt(qm)) * vv) / (2 * h);
      const double dV = (potentialAt(qp) - potentialAt(qm)) / (2 * h);
      expect[i] = -Mdotv[i] + dT - dV;
    }
    // central differences with h = 1e-5 of O(10..100) smooth functions
    const double scale = std::max(1.0, expect.cwiseAbs().maxCoeff());
    EXPECT_LT((dyn.bias() - expect).cwiseAbs().maxCoeff(), 1e-7 * scale) << "seed " << seed;
  }
}

// Specified motion: the driving forces reported for a prescribed joint, applied
// as a constant joint force to the same model with that joint free, must
// reproduce the same accelerations (including the specified one).
model::Model drivenChain(bool prescribe, const std::vector<double>& force)
{
  model::ModelBuilder mb;
  const JointType types[4] = {JointType::Revolute, JointType::Cylindrical, JointType::Universal,
                              JointType::Spherical};
  for (int k = 0; k < 4; ++k) {
    model::Body b;
    b.name = "link" + std::to_string(k);
    b.mass = 1.0 + 0.3 * k;
    b.com = Vec3(0.1 * k, 0.4, -0.05);
    b.inertia = Vec3(0.05, 0.06, 0.08).asDiagonal();
    mb.addBody(b);
    model::Joint j;
    j.name = "j" + std::to_string(k);
    j.type = types[k];
    j.parent = k - 1;
    j.child = k;
    j.inParent.p = Vec3(0.0, 0.8, 0.1);
    j.inParent.R = Quat(1.0, 0.1 * k, -0.2, 0.05).normalized().toRotationMatrix();
    j.inChild.p = Vec3(0.05, -0.1, 0.0);
    mb.addJoint(j, Vec3(0.2, 1.0, 0.3 * k));
  }
  mb.setGravity(Vec3(0.0, 0.0, -9.81));
  if (prescribe) {
    model::PrescribedMotion pm;
    pm.coordinate.resize(2);
    pm.coordinate[0].polynomial = {0.1, 0.5, -0.3};
    pm.coordinate[0].amplitude = 0.4;
    pm.coordinate[0].frequency = 0.7;
    pm.coordinate[1].polynomial = {0.2, 0.0, 0.25};
    mb.setPrescribedMotion(1, pm);
  } else {
    model::JointLoad l;
    l.constant = force;
    mb.setJointLoad(1, l);
  }
  return mb.build();
}

TEST(MassMatrix, DrivingForcesReproduceSpecifiedMotion)
{
  const model::Model mp = drivenChain(true, {});
  ASSERT_TRUE(mp.isPrescribed(1));
  ASSERT_EQ(mp.prescribedSpeedCount(), 2);
  const double t = 0.8;
  std::vector<double> q, v;
  test::randomState(mp, 4, q, v);
  const int qa = mp.qAdr(1), va = mp.vAdr(1);
  for (int i = 0; i < 2; ++i) {
    q[qa + i] = mp.prescribed()[1].coordinate[i].value(t);
    v[va + i] = mp.prescribed()[1].coordinate[i].rate(t);
  }
  MassMatrixDynamics dp(mp);
  std::vector<double> qddP(mp.nv()), qddF(mp.nv());
  dp.accelerations(t, q.data(), v.data(), qddP.data());
  for (int i = 0; i < 2; ++i)
    EXPECT_DOUBLE_EQ(qddP[va + i], mp.prescribed()[1].coordinate[i].acceleration(t));
  const std::vector<double>& drive = dp.drivingForces();
  for (int i = 0; i < mp.nv(); ++i) {
    if (i < va || i >= va + 2) {
      EXPECT_EQ(drive[i], 0.0);
    }
  }

  const model::Model mf = drivenChain(false, {drive[va], drive[va + 1]});
  MassMatrixDynamics df(mf);
  df.accelerations(t, q.data(), v.data(), qddF.data());
  // same equations solved with a different partition: rounding times the
  // condition number of M (< 1e3 here)
  EXPECT_LT(test::relativeDifference(qddF, qddP), 1e-11);
}

}  // namespace
}  // namespace catena::dynamics
