// Closed loops against an independent Lagrange-multiplier solution
// (tests/support/Support_Lagrange.hpp): the hybrid method with loop-closing
// joints, Gamma of the loops, the redundant four-bar, projection, drift.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

#include "Dynamics_Hybrid.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_LoopProjection.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Support_Lagrange.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using namespace catena::dynamics;
using model::CutSet;
using model::JointType;
using spatial::Vec3;
using test::admissibleSpeeds;
using test::lagrangeQdd;
using test::loopJacobian;
using test::loopVelocities;
using test::minimumNorm;

namespace {

test::RandomTreeOptions treeOptions(int nbody, unsigned seed)
{
  test::RandomTreeOptions o;
  o.nbody = nbody;
  o.seed = seed;
  o.newRoot = 0.0;
  return o;
}

const std::vector<JointType> kLoopTypes = {JointType::Spherical, JointType::Revolute, JointType::Universal,
                                           JointType::Cylindrical, JointType::Prismatic, JointType::Planar,
                                           JointType::Weld};

}  // namespace

TEST(ClosedLoop, RandomTreesWithLoopsMatchLagrangeMultipliers)
{
  // every loop-joint type, loops to ground and between bodies, with no,
  // some and all tree joints cut as well
  for (unsigned seed = 1; seed <= 7; ++seed) {
    std::vector<double> q;
    const std::vector<JointType> loops = {kLoopTypes[seed % kLoopTypes.size()], kLoopTypes[(seed + 3) % kLoopTypes.size()]};
    const Model m = test::randomClosedLoops(treeOptions(14, seed), loops, seed, q);
    ASSERT_EQ(m.loopJoints().size(), 2u);
    const std::vector<double> v = admissibleSpeeds(m, q, seed + 100);
    const std::vector<double> expected = lagrangeQdd(m, q, v);
    for (const CutSet& cuts : {CutSet::none(m), CutSet::joints(m, {3, 7, 11}), CutSet::all(m)}) {
      DenseCutSolver solver;
      solver.setWarningSink({});
      HybridDynamics hyb(m, cuts, solver);
      std::vector<double> qdd(m.nv());
      hyb.accelerations(0.2, q.data(), v.data(), qdd.data());
      // (measured 1e-15 to 8e-12; the central differences of gamma are good to ~1e-10)
      EXPECT_LT(test::relativeDifference(qdd, expected), 1e-9)
          << "seed " << seed << ", " << cuts.cuts().size() << " cuts";
      // the state is on the constraints by both definitions
      EXPECT_LT(hyb.positionViolation(), 1e-12);
      EXPECT_LT(hyb.velocityViolation(), 1e-10);
    }
  }
}

TEST(ClosedLoop, GammaOfLoopsIsCMinvCt)
{
  // with no tree cuts Gamma holds only the loop rows: chi-rows of Catena's
  // own Jacobian (the projector's), against the O(n^3) mass matrix
  std::vector<double> q;
  const Model m = test::randomClosedLoops(treeOptions(10, 1), {JointType::Spherical, JointType::Universal}, 1, q);
  const std::vector<double> v = admissibleSpeeds(m, q, 9);
  const CutSet cuts = CutSet::none(m);
  DenseCutSolver solver;
  solver.setWarningSink({});
  HybridDynamics hyb(m, cuts, solver);
  std::vector<double> qdd(m.nv());
  hyb.accelerations(0.0, q.data(), v.data(), qdd.data());
  Eigen::MatrixXd gamma;
  Eigen::VectorXd psi;
  assembleDense(cuts, hyb.systemValues(), gamma, psi);
  MassMatrixDynamics mm(m);
  mm.accelerations(0.0, q.data(), v.data(), qdd.data());
  LoopProjector projector(m);
  const Eigen::MatrixXd C = projector.jacobian(q.data());
  // rows in the order of the cuts: both loop cuts follow in declaration order here
  Eigen::MatrixXd Cc(C.rows(), C.cols());
  int r = 0;
  for (std::size_t l = 0; l < m.loopJoints().size(); ++l) {
    const model::CutJoint& cut = cuts.cuts()[cuts.loopCutAt(static_cast<int>(l))];
    Cc.middleRows(cut.rowAdr, cut.rows) = C.middleRows(r, cut.rows);
    r += cut.rows;
  }
  const Eigen::MatrixXd expected = Cc * mm.massMatrix().llt().solve(Cc.transpose());
  EXPECT_LT((gamma - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff());
  // and Catena's rows span the same constraints as this file's
  const Eigen::MatrixXd Ct = loopJacobian(m, mm, q);
  Eigen::MatrixXd both(Ct.rows() + C.rows(), C.cols());
  both << Ct, C;
  EXPECT_EQ(minimumNorm(both).rank(), minimumNorm(Ct).rank());
  EXPECT_EQ(solver.singularSolves(), 0);  // this seed's loops are independent
}

namespace {

// A planar four-bar (hinges along y) closed by a spatial revolute: 3 of its 5
// constraint rows repeat what the parallel hinges already enforce. With
// planarRows the model keeps only the other 2 (Model_PlanarLoops.hpp);
// `close` is the loop joint's type, its axis along y too.
Model fourBar(bool planarRows = true, JointType close = JointType::Revolute, const Vec3& closeAxis = Vec3::UnitY())
{
  model::ModelBuilder b;
  b.setPlanarLoopRows(planarRows);
  auto rod = [&](const std::string& name, double length, double mass) {
    model::Body body;
    body.name = name;
    body.mass = mass;
    body.com = Vec3(length / 2, 0, 0);
    body.inertia = Vec3(1e-3, mass * length * length / 12, mass * length * length / 12).asDiagonal();
    return b.addBody(body);
  };
  const int crank = rod("crank", 1.0, 1.0), coupler = rod("coupler", 3.0, 3.0), rocker = rod("rocker", 2.5, 2.5);
  auto hinge = [&](const std::string& name, int parent, int child, const Vec3& at, const Vec3& inChild,
                   bool loop) {
    model::Joint j;
    j.name = name;
    j.parent = parent;
    j.child = child;
    j.inParent.p = at;
    j.inChild.p = inChild;
    if (loop) {
      j.type = close;
      b.addLoopJoint(j, closeAxis);
    } else {
      b.addJoint(j, Vec3::UnitY());
    }
  };
  hinge("crank hinge", -1, crank, Vec3::Zero(), Vec3::Zero(), false);
  hinge("crank-coupler", crank, coupler, Vec3(1, 0, 0), Vec3::Zero(), false);
  hinge("rocker hinge", -1, rocker, Vec3(3, 0, 0), Vec3::Zero(), false);
  hinge("close", coupler, rocker, Vec3(3, 0, 0), Vec3(2.5, 0, 0), true);
  b.setGravity(Vec3(0, 0, -9.81));
  return b.build();
}

}  // namespace

TEST(ClosedLoop, RedundantFourBarIsDetectedAndSolvedByMinimumNorm)
{
  // every row of the loop joint kept: the solver finds the repeats
  const Model m = fourBar(false);
  std::vector<double> q = {-1.0472, 0.4712, -1.5644}, v = {3.0, 0.0, 0.0};
  LoopProjector projector(m);
  const LoopViolation left = projector.project(q.data(), v.data(), 1e-12);
  ASSERT_LT(left.position, 1e-11);
  ASSERT_LT(left.velocity, 1e-11);
  const std::vector<double> expected = lagrangeQdd(m, q, v);
  std::vector<std::string> warnings;
  DenseCutSolver solver;
  solver.setWarningSink([&](const std::string& w) { warnings.push_back(w); });
  const CutSet cuts = CutSet::none(m);
  HybridDynamics hyb(m, cuts, solver);
  std::vector<double> qdd(m.nv());
  hyb.accelerations(0.0, q.data(), v.data(), qdd.data());
  EXPECT_LT(test::relativeDifference(qdd, expected), 1e-8);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("rank 2 of 5"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("'close'"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("t = 0"), std::string::npos) << warnings[0];
  EXPECT_EQ(solver.singularSolves(), 1);
  // the same rank again is not repeated
  hyb.accelerations(0.1, q.data(), v.data(), qdd.data());
  EXPECT_EQ(warnings.size(), 1u);
  EXPECT_EQ(solver.singularSolves(), 2);
}

TEST(ClosedLoop, PlanarLoopRowsGiveTheSameAccelerations)
{
  // the four-bar closed by joints of four types (a weld cannot close it): with only the in-plane rows
  // kept (Model_PlanarLoops.hpp) Gamma is regular where every row made it
  // singular, and the accelerations are those of every row kept and of the
  // independent Lagrange multipliers, with no tree cuts and with every tree
  // joint cut (where the repeats are combinations of the tree cuts' rows)
  struct Case {
    JointType type;
    Vec3 axis;
    int rows, allRows;
  };
  for (const Case& c : {Case{JointType::Revolute, Vec3::UnitY(), 2, 5}, Case{JointType::Spherical, Vec3::UnitY(), 2, 3},
                        Case{JointType::Cylindrical, Vec3::UnitY(), 2, 4}, Case{JointType::Prismatic, Vec3::UnitX(), 2, 5}}) {
    const std::string what = model::jointTypeName(c.type);
    const Model m = fourBar(true, c.type, c.axis), full = fourBar(false, c.type, c.axis);
    ASSERT_EQ(m.loopJoints()[0].rows, c.rows) << what;
    ASSERT_EQ(full.loopJoints()[0].rows, c.allRows) << what;
    std::vector<double> q = {-1.0472, 0.4712, -1.5644}, v = {3.0, -1.0, 0.5};
    LoopProjector projector(full);
    const LoopViolation left = projector.project(q.data(), v.data(), 1e-13);
    ASSERT_LT(left.position, 1e-12) << what;
    ASSERT_LT(left.velocity, 1e-12) << what;
    const std::vector<double> expected = lagrangeQdd(m, q, v);
    for (bool all : {false, true}) {
      DenseCutSolver reduced, every;
      reduced.setWarningSink({});
      every.setWarningSink({});
      const CutSet cm = all ? CutSet::all(m) : CutSet::none(m), cf = all ? CutSet::all(full) : CutSet::none(full);
      EXPECT_EQ(cf.rowCount() - cm.rowCount(), c.allRows - c.rows) << what;
      HybridDynamics hm(m, cm, reduced), hf(full, cf, every);
      std::vector<double> qm(m.nv()), qf(m.nv());
      hm.accelerations(0.2, q.data(), v.data(), qm.data());
      hf.accelerations(0.2, q.data(), v.data(), qf.data());
      // (every row: the minimum-norm solve of a singular Gamma, good to ~1e-12)
      EXPECT_LT(test::relativeDifference(qm, qf), 1e-10) << what << (all ? ", all cut" : "");
      EXPECT_LT(test::relativeDifference(qm, expected), 1e-8) << what << (all ? ", all cut" : "");
      // the loop's rows are regular now (the descriptor's still repeat
      // nothing: its out-of-plane rows hold the floating bodies in the plane)
      EXPECT_EQ(reduced.singularSolves(), 0) << what << (all ? ", all cut" : "");
      EXPECT_LT(hm.positionViolation(), 1e-12) << what;
      // Gamma of the kept rows against C M^-1 C^T of the projector's rows (the same ones)
      if (!all) {
        Eigen::MatrixXd gamma;
        Eigen::VectorXd psi;
        assembleDense(cm, hm.systemValues(), gamma, psi);
        MassMatrixDynamics mm(m);
        mm.accelerations(0.2, q.data(), v.data(), qm.data());
        LoopProjector kept(m);
        const Eigen::MatrixXd C = kept.jacobian(q.data());
        ASSERT_EQ(C.rows(), c.rows) << what;
        const Eigen::MatrixXd brute = C * mm.massMatrix().llt().solve(C.transpose());
        EXPECT_LT((gamma - brute).cwiseAbs().maxCoeff(), 1e-10 * brute.cwiseAbs().maxCoeff()) << what;
        EXPECT_GT(Eigen::FullPivLU<Eigen::MatrixXd>(gamma).rank(), c.rows - 1) << what;
      }
    }
  }
}

TEST(ClosedLoop, ProjectionRestoresTheConstraints)
{
  std::vector<double> q;
  const Model m = test::randomClosedLoops(treeOptions(12, 3), {JointType::Revolute, JointType::Spherical}, 3, q);
  std::vector<double> v = admissibleSpeeds(m, q, 4);
  // knock the state off the constraints
  for (std::size_t i = 0; i < q.size(); ++i) q[i] += 1e-3 * std::sin(3.0 * i);
  for (int k = 0; k < m.nbody(); ++k) model::normalizeCoordinates(m.joint(k).type, q.data() + m.qAdr(k));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] += 1e-2 * std::cos(2.0 * i);
  LoopProjector projector(m);
  const LoopViolation before = projector.violation(q.data(), v.data());
  EXPECT_GT(before.position, 1e-5);
  const LoopViolation after = projector.project(q.data(), v.data(), 1e-12);
  EXPECT_LT(after.position, 1e-12);
  EXPECT_LT(after.velocity, 1e-12);
  // by this file's own constraint rows too
  MassMatrixDynamics mm(m);
  EXPECT_LT(loopVelocities(m, mm, q, v).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(ClosedLoop, FourBarStaysClosedAndConservesEnergyOverTenSeconds)
{
  // Dormand-Prince at 1e-10 with Baumgarte alpha = beta = 10: the violation
  // stays at the integration error, energy is conserved (no dissipation)
  const Model m = fourBar();
  std::vector<double> q = {-1.0472, 0.4712, -1.5644}, v = {3.0, 0.0, 0.0};
  LoopProjector projector(m);
  projector.project(q.data(), v.data(), 1e-12);
  DenseCutSolver solver;
  solver.setWarningSink({});
  const CutSet cuts = CutSet::none(m);
  HybridDynamics hyb(m, cuts, solver);
  hyb.setBaumgarte({10.0, 10.0});
  IntegratorOptions o;
  o.absTol = o.relTol = 1e-10;
  Integrator integ(m, hyb, o);
  std::vector<double> x = q;
  x.insert(x.end(), v.begin(), v.end());
  std::vector<double> qdd(m.nv());
  hyb.accelerations(0.0, x.data(), x.data() + m.nq(), qdd.data());
  const double e0 = computeEnergy(m, x.data(), hyb.kinematics()).total();
  double t = 0.0, worstPosition = 0.0, worstVelocity = 0.0, worstEnergy = 0.0;
  for (int i = 1; i <= 100; ++i) {
    integ.advance(t, x, 0.1 * i);
    const LoopViolation now = projector.violation(x.data(), x.data() + m.nq());
    worstPosition = std::max(worstPosition, now.position);
    worstVelocity = std::max(worstVelocity, now.velocity);
    hyb.accelerations(t, x.data(), x.data() + m.nq(), qdd.data());
    worstEnergy = std::max(worstEnergy, std::abs(computeEnergy(m, x.data(), hyb.kinematics()).total() - e0));
  }
  EXPECT_LT(worstPosition, 1e-8);
  EXPECT_LT(worstVelocity, 1e-7);
  EXPECT_LT(worstEnergy, 1e-7 * std::abs(e0));
}
