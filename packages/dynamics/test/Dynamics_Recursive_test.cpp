#include <gtest/gtest.h>

#include <cmath>

#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"
#include "Dynamics_Triangularize.hpp"
#include "Model_CutSet.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using namespace catena::dynamics;
using model::JointType;

namespace {

std::vector<double> accelerations(DynamicsEvaluator& e, const Model& m, double t,
                                  const std::vector<double>& q, const std::vector<double>& v)
{
  std::vector<double> qdd(m.nv());
  e.accelerations(t, q.data(), v.data(), qdd.data());
  return qdd;
}

model::Body pointLikeBody(const std::string& name, double mass, const Vec3& com, double inertia)
{
  model::Body b;
  b.name = name;
  b.mass = mass;
  b.com = com;
  b.inertia = Mat3::Identity() * inertia;
  return b;
}

}  // namespace

// M_kk^-1 of a floating body alone (no coupling of turning and moving) is
// formed by its two 3 x 3 halves: against Eigen's inverse, and refused where
// the halves couple or one is not positive definite. (The general small
// inverse, spatial::invertSymmetricPositive, is tested in Spatial_test.cpp.)
TEST(Triangularize, ABodyAlonesInverseByItsHalves)
{
  // a body alone: rotational inertia and mass, no coupling
  const Eigen::Matrix3d J = (Eigen::Matrix3d() << 2.0, 0.3, -0.1, 0.3, 1.5, 0.2, -0.1, 0.2, 1.1).finished();
  Mat6 I = Mat6::Zero();
  I.topLeftCorner<3, 3>() = J;
  I.bottomRightCorner<3, 3>() = 3.5 * Mat3::Identity();
  double D6[36];
  ASSERT_TRUE(detail::invertUncoupledInertia(I, D6));
  EXPECT_LT((Eigen::Map<const Mat6>(D6) - I.inverse()).norm(), 1e-15 * 10.0);
  I(4, 1) = I(1, 4) = 1e-3;  // coupled: not for it
  EXPECT_FALSE(detail::invertUncoupledInertia(I, D6));
  I(4, 1) = I(1, 4) = 0.0;
  I(0, 0) = -2.0;  // not positive definite
  EXPECT_FALSE(detail::invertUncoupledInertia(I, D6));
}

// The O(n) recursion and the O(n^3) mass-matrix solve agree on random trees
// of every joint type, with gravity, joint springs, dampers and forces, body
// loads and point-to-point elements.
TEST(RecursiveDynamics, MatchesMassMatrixOnRandomTrees)
{
  for (int nbody : {1, 2, 5, 12, 40}) {
    for (unsigned seed = 1; seed <= 6; ++seed) {
      test::RandomTreeOptions o;
      o.nbody = nbody;
      o.seed = seed * 31 + nbody;
      const Model m = test::randomTree(o);
      std::vector<double> q, v;
      test::randomState(m, seed, q, v);
      RecursiveDynamics rec(m);
      MassMatrixDynamics dense(m);
      const auto a = accelerations(rec, m, 0.3, q, v);
      const auto b = accelerations(dense, m, 0.3, q, v);
      EXPECT_LT(test::relativeDifference(a, b), 1e-10) << "nbody " << nbody << " seed " << seed;
      // both formulations see the same world kinematics
      for (int k = 0; k < m.nbody(); ++k) {
        EXPECT_LT((rec.kinematics().V[k] - dense.kinematics().V[k]).norm(), 1e-12);
        EXPECT_LT((rec.kinematics().com[k] - dense.kinematics().com[k]).norm(), 1e-12);
      }
    }
  }
}

TEST(RecursiveDynamics, MatchesMassMatrixForEachJointTypeAlone)
{
  for (JointType t : {JointType::Revolute, JointType::Prismatic, JointType::Cylindrical,
                      JointType::Universal, JointType::Spherical, JointType::Planar,
                      JointType::Free}) {
    test::RandomTreeOptions o;
    o.nbody = 8;
    o.types = {t};
    o.seed = 7;
    const Model m = test::randomTree(o);
    std::vector<double> q, v;
    test::randomState(m, 3, q, v);
    RecursiveDynamics rec(m);
    MassMatrixDynamics dense(m);
    EXPECT_LT(test::relativeDifference(accelerations(rec, m, 0, q, v), accelerations(dense, m, 0, q, v)),
              1e-10)
        << model::jointTypeName(t);
  }
}

// qdd = -m g l sin(theta) / (I_c + m l^2) for a body hanging at distance l
// below a horizontal revolute axis.
TEST(RecursiveDynamics, SimplePendulumMatchesAnalyticAcceleration)
{
  const double mass = 2.0, l = 0.75, Ic = 0.03, g = 9.81;
  model::ModelBuilder b;
  b.addBody(pointLikeBody("bob", mass, Vec3(0.0, -l, 0.0), Ic));
  model::Joint j;
  j.name = "pivot";
  j.child = 0;
  b.addJoint(j, Vec3::UnitZ());
  b.setGravity(Vec3(0.0, -g, 0.0));
  const Model m = b.build();
  RecursiveDynamics rec(m);
  for (double theta : {0.0, 0.3, -1.2, 2.5}) {
    const auto qdd = accelerations(rec, m, 0.0, {theta}, {0.7});
    EXPECT_NEAR(qdd[0], -mass * g * l * std::sin(theta) / (Ic + mass * l * l), 1e-13);
  }
}

// Planar double pendulum of (nearly) point masses against the textbook
// closed form in absolute angles th1, th2 from the downward vertical.
TEST(RecursiveDynamics, DoublePendulumMatchesClosedForm)
{
  const double m1 = 1.3, m2 = 0.7, L1 = 1.1, L2 = 0.8, g = 9.81, eps = 1e-12;
  model::ModelBuilder b;
  b.addBody(pointLikeBody("upper", m1, Vec3(0.0, -L1, 0.0), eps));
  b.addBody(pointLikeBody("lower", m2, Vec3(0.0, -L2, 0.0), eps));
  model::Joint j1, j2;
  j1.name = "shoulder";
  j1.child = 0;
  j2.name = "elbow";
  j2.parent = 0;
  j2.child = 1;
  j2.inParent.p = Vec3(0.0, -L1, 0.0);
  b.addJoint(j1);
  b.addJoint(j2);
  b.setGravity(Vec3(0.0, -g, 0.0));
  const Model m = b.build();
  RecursiveDynamics rec(m);
  const double th1 = 0.6, th2 = -0.4, w1 = 1.2, w2 = -0.5;
  const auto qdd = accelerations(rec, m, 0.0, {th1, th2 - th1}, {w1, w2 - w1});
  const double den = 2 * m1 + m2 - m2 * std::cos(2 * th1 - 2 * th2);
  const double a1 = (-g * (2 * m1 + m2) * std::sin(th1) - m2 * g * std::sin(th1 - 2 * th2) -
                     2 * std::sin(th1 - th2) * m2 * (w2 * w2 * L2 + w1 * w1 * L1 * std::cos(th1 - th2))) /
                    (L1 * den);
  const double a2 = 2 * std::sin(th1 - th2) *
                    (w1 * w1 * L1 * (m1 + m2) + g * (m1 + m2) * std::cos(th1) +
                     w2 * w2 * L2 * m2 * std::cos(th1 - th2)) /
                    (L2 * den);
  EXPECT_NEAR(qdd[0], a1, 1e-9);
  EXPECT_NEAR(qdd[1], a2 - a1, 1e-9);
}

// Specified joints: both formulations give the same free accelerations and
// the same driving forces (the paper's D term).
TEST(RecursiveDynamics, SpecifiedMotionMatchesMassMatrix)
{
  for (unsigned seed = 1; seed <= 4; ++seed) {
    test::RandomTreeOptions o;
    o.nbody = 10;
    o.seed = 100 + seed;
    o.types = {JointType::Revolute, JointType::Spherical, JointType::Prismatic, JointType::Universal};
    const Model plain = test::randomTree(o);
    std::vector<int> specified;  // two joints with scalar coordinates, past the root
    const Model m = test::withSpecifiedMotion(plain, 2, specified);
    ASSERT_EQ(specified.size(), 2u);
    std::vector<double> q, v;
    test::randomState(m, seed, q, v);
    RecursiveDynamics rec(m);
    MassMatrixDynamics dense(m);
    const double t = 0.4;
    const auto a = accelerations(rec, m, t, q, v);
    const auto c = accelerations(dense, m, t, q, v);
    EXPECT_LT(test::relativeDifference(a, c), 1e-10);
    EXPECT_LT(test::relativeDifference(rec.drivingForces(), dense.drivingForces()), 1e-10);
    const int k = specified[0];
    EXPECT_NEAR(a[m.vAdr(k)], m.prescribed()[k].coordinate[0].acceleration(t), 1e-15);
  }
}

// The kinematics sweep split in two (poses and twists, then the rest from the
// poses) or three (then geometry and motion apart), and the
// triangularization split into its halves, form what the one sweep forms,
// for every joint type, on the whole tree and on a subchain cut off at a
// floating base.
TEST(RecursiveDynamics, SplitSweepsEqualTheWholeSweep)
{
  for (unsigned seed : {1u, 2u, 3u}) {
    test::RandomTreeOptions o;
    o.nbody = 30;
    o.seed = seed;
    const model::Model m = test::randomTree(o);
    std::vector<double> q, v;
    test::randomState(m, seed + 10, q, v);
    const model::CutSet cuts = model::CutSet::joints(m, {7});
    for (const model::Subchain& sc : cuts.subchains()) {
      SubchainData whole(m, sc), split(m, sc);
      BodyKinematics kinWhole(m.nbody()), kinSplit(m.nbody());
      // the parents outside this subchain, as both sweeps read them
      RecursiveDynamics rec(m);
      std::vector<double> qdd(m.nv());
      rec.accelerations(0.0, q.data(), v.data(), qdd.data());
      kinWhole = rec.kinematics();
      kinSplit = rec.kinematics();
      computeKinematics(m, q.data(), v.data(), whole, kinWhole, kAllKinematics);
      computeKinematics(m, q.data(), v.data(), split, kinSplit, kFormPoses | kTwists);
      computeKinematics(m, q.data(), v.data(), split, kinSplit, kTwists | kGeometry | kMotion);
      for (int j = 0; j < whole.nbody; ++j) {
        const int k = whole.body[j];
        EXPECT_LT((kinSplit.R[k] - kinWhole.R[k]).norm(), 1e-14);
        EXPECT_LT((kinSplit.com[k] - kinWhole.com[k]).norm(), 1e-13);
        EXPECT_LT((kinSplit.V[k] - kinWhole.V[k]).norm(), 1e-12);
        EXPECT_LT((split.At[j] - whole.At[j]).norm(), 1e-11 * (1.0 + whole.At[j].norm())) << "body " << k;
        EXPECT_LT((split.Ihat[j] - whole.Ihat[j]).norm(), 1e-13 * (1.0 + whole.Ihat[j].norm()));
        EXPECT_LT((split.Fhat[j] - whole.Fhat[j]).norm(), 1e-11 * (1.0 + whole.Fhat[j].norm()));
        EXPECT_LT((split.S[j].r() - whole.S[j].r()).norm(), 1e-13);
      }
      for (int i = 0; i < whole.nv; ++i) EXPECT_LT((split.P[i] - whole.P[i]).norm(), 1e-13);
      if (whole.floatingBase) {
        EXPECT_LT((split.Pcut - whole.Pcut).norm(), 1e-13);
        EXPECT_LT((split.kappa - whole.kappa).norm(), 1e-11 * (1.0 + whole.kappa.norm()));
      }
      // the geometry and the motion as two passes (the base-frame sweep's
      // halves), then the triangularization as its inertia and force halves:
      // the same numbers as one pass each
      SubchainData parts(m, sc);
      BodyKinematics kinParts = rec.kinematics();
      computeKinematics(m, q.data(), v.data(), parts, kinParts, kFormPoses | kTwists);
      computeKinematics(m, q.data(), v.data(), parts, kinParts, kGeometry);
      computeKinematics(m, q.data(), v.data(), parts, kinParts, kTwists | kMotion);
      AppliedLoads loads(m.nbody(), m.nv());
      evaluateAppliedLoads(m, 0.0, q.data(), v.data(), kinWhole, loads);
      triangularizeTipToBase(m, 0.0, loads.R.data(), loads.tau.data(), whole);
      triangularizeTipToBase<kInertiaHalf>(m, 0.0, nullptr, loads.tau.data(), parts, [](int) {});
      triangularizeTipToBase<kForceHalf>(m, 0.0, loads.R.data(), loads.tau.data(), parts, [](int) {});
      for (int j = 0; j < whole.nbody; ++j) {
        EXPECT_LT((parts.Ihat[j] - whole.Ihat[j]).norm(), 1e-12 * (1.0 + whole.Ihat[j].norm())) << "body " << j;
        EXPECT_LT((parts.Fhat[j] - whole.Fhat[j]).norm(), 1e-10 * (1.0 + whole.Fhat[j].norm())) << "body " << j;
        EXPECT_LT((parts.At[j] - whole.At[j]).norm(), 1e-11 * (1.0 + whole.At[j].norm())) << "body " << j;
      }
      for (int i = 0; i < whole.nv; ++i) {
        EXPECT_LT((parts.U[i] - whole.U[i]).norm(), 1e-12 * (1.0 + whole.U[i].norm()));
        EXPECT_NEAR(parts.u[i], whole.u[i], 1e-10 * (1.0 + std::abs(whole.u[i])));
      }
      if (whole.floatingBase) {
        EXPECT_LT((parts.Pcut - whole.Pcut).norm(), 1e-13);
      }
    }
  }
}

// The workspace check that CATENA_CHECKS builds run at each evaluation:
// silent on every subchain of a cut tree, and naming what is wrong when an
// array is missized, a slice misplaced or a joint's speed count stale.
TEST(SubchainData, CheckNamesAnInconsistentWorkspace)
{
  test::RandomTreeOptions o;
  o.nbody = 20;
  o.seed = 4;
  const Model m = test::randomTree(o);
  const model::CutSet cuts = model::CutSet::balanced(m, 4);
  for (const model::Subchain& sc : cuts.subchains()) {
    const SubchainData d(m, sc);
    EXPECT_EQ(d.check(m), "");
    SubchainData shortP = d;
    shortP.P.pop_back();
    EXPECT_NE(shortP.check(m).find("per-speed arrays"), std::string::npos);
    SubchainData moved = d;
    if (moved.nbody > 1) {
      ++moved.vAdr[1];
      EXPECT_NE(moved.check(m).find("contiguous speed"), std::string::npos);
    }
    SubchainData stale = d;
    stale.vNum[stale.nbody - 1] += 1;
    EXPECT_NE(stale.check(m).find("speed count"), std::string::npos);
    // the slices map the arrays themselves
    SubchainData e = d;
    const int j = e.nbody - 1;
    e.jointu(j).setConstant(2.5);
    EXPECT_EQ(e.u[e.vAdr[j]], 2.5);
    EXPECT_EQ(e.jointP(j).cols(), e.vNum[j]);
    EXPECT_EQ(e.jointDinv(j).rows(), e.vNum[j]);
  }
}
