// The hybrid method against independent computations: the uncut O(n)
// recursion, Gamma = C M^-1 C^T from the O(n^3) mass matrix of the cut
// system, and the joint reaction loads of the uncut system from inverse
// dynamics (Newton-Euler over each cut's distal subtree).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include <Eigen/Eigenvalues>

#include "Dynamics_Hybrid.hpp"
#include "Dynamics_HybridHandles.hpp"
#include "Dynamics_HybridReference.hpp"
#include "Dynamics_LoopJoint.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"
#include "Model_PlanarLoops.hpp"
#include "Spatial_Rotation.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using namespace catena::dynamics;
using model::CutSet;
using model::JointType;

namespace {

Model randomModel(int nbody, unsigned seed, std::vector<JointType> types = {})
{
  test::RandomTreeOptions o;
  o.nbody = nbody;
  o.seed = seed;
  o.types = std::move(types);
  return test::randomTree(o);
}

std::vector<int> randomCuts(const Model& m, unsigned seed, double fraction)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> cuts;
  for (int k = 0; k < m.nbody(); ++k)
    if (u(rng) < fraction) cuts.push_back(k);
  return cuts;
}

std::vector<double> qddOf(DynamicsEvaluator& e, const Model& m, const std::vector<double>& q,
                          const std::vector<double>& v, double t = 0.2)
{
  std::vector<double> qdd(m.nv());
  e.accelerations(t, q.data(), v.data(), qdd.data());
  return qdd;
}

// Constraint load on the child of joint k (world, about the child's mass
// center) in the uncut system: the Newton-Euler balance of k's subtree.
Vec6 reactionLoad(const Model& m, const RecursiveDynamics& rec, const AppliedLoads& loads, int k,
                  const Vec6& jointLoad)
{
  const SubchainData& d = rec.subchainData()[0];
  const BodyKinematics& kin = rec.kinematics();
  Vec6 F = Vec6::Zero();
  for (int j = 0; j < m.nbody(); ++j) {
    int a = j;
    while (a >= 0 && a != k) a = m.parent(a);
    if (a != k) continue;  // not in k's subtree
    const Mat3 Ic = kin.R[j] * m.inertiaInJointFrame(j) * kin.R[j].transpose();
    const Vec6 A = d.At[j] + d.etaBar[j];
    const Vec3 w = kin.V[j].head<3>();
    Vec6 inertia;
    inertia << Ic * A.head<3>() + w.cross(Ic * w), m.body(j).mass * A.tail<3>();
    F += Shift(kin.com[j] - kin.com[k]).shiftForce(inertia - loads.R[j]);
  }
  return F - jointLoad;
}

}  // namespace

// Cutting nothing, some joints, or every joint gives the uncut qdd.
TEST(HybridDynamics, MatchesUncutRecursionOnRandomTreesAndCuts)
{
  DenseCutSolver solver;
  for (int nbody : {2, 6, 15, 40}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const Model m = randomModel(nbody, 1000 + seed * 7 + nbody);
      std::vector<double> q, v;
      test::randomState(m, seed, q, v);
      RecursiveDynamics rec(m);
      const auto ref = qddOf(rec, m, q, v);
      for (double fraction : {0.0, 0.2, 0.5, 1.0}) {
        const CutSet cuts = fraction == 1.0 ? CutSet::all(m) : CutSet::joints(m, randomCuts(m, seed, fraction));
        HybridDynamics hyb(m, cuts, solver);
        EXPECT_LT(test::relativeDifference(qddOf(hyb, m, q, v), ref), 1e-10)
            << "nbody " << nbody << " seed " << seed << " cuts " << cuts.cuts().size();
      }
    }
  }
}

// The fast path (HybridDynamics: the plan, the handle pass riding in the
// triangularization, the packets) against the serial reference that runs
// the paper's steps one after the other (Dynamics_HybridReference.hpp), on
// random trees with loads and random cuts and on mechanisms with loops
// (Baumgarte's terms on): the same qdd and cut loads to rounding; and the
// reference against the uncut recursion where there are no loops.
TEST(HybridDynamics, EqualsTheSerialReference)
{
  DenseCutSolver solver;
  int compared = 0;
  for (int nbody : {3, 12, 30}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      test::RandomTreeOptions o;
      o.nbody = nbody;
      o.seed = 300 + seed * 11 + nbody;
      std::vector<double> q, v;
      const bool loops = seed % 2 == 0;
      const Model m = loops ? test::randomClosedLoops(o, {JointType::Revolute, JointType::Spherical}, seed, q)
                            : test::randomTree(o);
      test::randomState(m, seed, q, v);  // (off the loops' manifold: Baumgarte's terms are not zero)
      RecursiveDynamics rec(m);
      const auto uncut = qddOf(rec, m, q, v);
      for (double fraction : {0.0, 0.3, 1.0}) {
        const CutSet cuts = fraction == 1.0 ? CutSet::all(m) : CutSet::joints(m, randomCuts(m, seed + 3, fraction));
        const BaumgarteGains gains{5.0, 7.0};
        HybridDynamics hyb(m, cuts, solver);
        hyb.setBaumgarte(gains);
        const auto fast = qddOf(hyb, m, q, v);
        std::vector<double> reference(m.nv()), loads;
        hybridAccelerations(m, cuts, solver, 0.2, q.data(), v.data(), reference.data(), &loads, gains);
        EXPECT_LT(test::relativeDifference(fast, reference), 1e-13)
            << "nbody " << nbody << " seed " << seed << " cuts " << cuts.cuts().size();
        ASSERT_EQ(loads.size(), hyb.cutLoads().size());
        EXPECT_LT(test::relativeDifference(hyb.cutLoads(), loads), 1e-12);
        if (!loops) {
          EXPECT_LT(test::relativeDifference(reference, uncut), 1e-10);
        }
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 36);
}

TEST(HybridDynamics, BalancedCutsOfAChainAndATree)
{
  DenseCutSolver solver;
  // the paper's chain (revolute joints) and a branched tree of every joint type
  for (double branching : {0.0, 0.4}) {
    test::RandomTreeOptions o;
    o.nbody = 64;
    o.seed = 5;
    o.branching = branching;
    o.newRoot = 0.0;
    if (branching == 0.0) o.types = {JointType::Revolute};
    const Model m = test::randomTree(o);
    std::vector<double> q, v;
    test::randomState(m, 9, q, v);
    RecursiveDynamics rec(m);
    const auto ref = qddOf(rec, m, q, v);
    for (int ns : {2, 3, 8}) {
      CutSet cuts = CutSet::balanced(m, ns);
      cuts.orderReverseCuthillMcKee();
      EXPECT_EQ(cuts.subchains().size(), static_cast<std::size_t>(ns)) << "branching " << branching;
      HybridDynamics hyb(m, cuts, solver);
      EXPECT_LT(test::relativeDifference(qddOf(hyb, m, q, v), ref), 1e-10) << ns;
    }
  }
}

// Gamma = C M^-1 C^T, brute force: the cut system's joint-space mass matrix
// from the O(n^3) code (each cut joint replaced by a free joint), and C from
// the Jacobians of the handles (unit-speed kinematics).
TEST(HybridDynamics, GammaEqualsCMinvCt)
{
  DenseCutSolver solver;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Model m = randomModel(9, 300 + seed);
    const CutSet cuts = CutSet::joints(m, randomCuts(m, seed + 50, 0.4));
    if (cuts.cuts().empty()) continue;
    std::vector<double> q, v;
    test::randomState(m, seed, q, v);
    HybridDynamics hyb(m, cuts, solver);
    qddOf(hyb, m, q, v);
    Eigen::MatrixXd gamma;
    Eigen::VectorXd psi;
    assembleDense(cuts, hyb.systemValues(), gamma, psi);

    // the cut system: cut joints become free joints from ground, posed like the original
    RecursiveDynamics rec(m);
    qddOf(rec, m, q, v);
    model::ModelBuilder b;
    for (int k = 0; k < m.nbody(); ++k) b.addBody(m.body(k));
    for (int k = 0; k < m.nbody(); ++k) {
      model::Joint j = m.joint(k);
      if (cuts.cutAt(k) >= 0) {
        j.type = JointType::Free;
        j.parent = -1;
        j.inParent = model::Pose();
      }
      b.addJoint(j);
    }
    const Model cm = b.build();
    std::vector<double> cq = cm.neutralConfiguration();
    for (int k = 0; k < m.nbody(); ++k) {
      const int ck = cm.bodyIndex(m.body(k).name);
      if (cuts.cutAt(k) >= 0) {
        const spatial::Quat quat(rec.kinematics().R[k]);
        const Vec3 o = rec.kinematics().o[k];
        double* x = cq.data() + cm.qAdr(ck);
        x[0] = o.x(), x[1] = o.y(), x[2] = o.z(), x[3] = quat.w(), x[4] = quat.x(), x[5] = quat.y(), x[6] = quat.z();
      } else {
        std::copy(q.begin() + m.qAdr(k), q.begin() + m.qAdr(k) + m.qNum(k), cq.begin() + cm.qAdr(ck));
      }
    }
    MassMatrixDynamics dense(cm);
    std::vector<double> unit(cm.nv(), 0.0), out(cm.nv());
    dense.accelerations(0.0, cq.data(), unit.data(), out.data());
    const Eigen::MatrixXd M = dense.massMatrix();
    // columns of C: chi_c (J_child - S_c^T J_parent) per unit speed
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(cuts.rowCount(), cm.nv());
    for (int i = 0; i < cm.nv(); ++i) {
      std::fill(unit.begin(), unit.end(), 0.0);
      unit[i] = 1.0;
      dense.accelerations(0.0, cq.data(), unit.data(), out.data());
      const BodyKinematics& kin = dense.kinematics();
      for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
        const model::CutJoint& cut = cuts.cuts()[c];
        const CutKinematics& ck = hyb.cutKinematics(static_cast<int>(c));
        Vec6 rel = kin.V[cm.bodyIndex(m.body(cut.joint).name)];
        if (cut.parentBody >= 0) rel -= ck.S.shiftMotion(kin.V[cm.bodyIndex(m.body(cut.parentBody).name)]);
        C.block(cut.rowAdr, i, cut.rows, 1) = ck.chi.topRows(cut.rows) * rel;
      }
    }
    const Eigen::MatrixXd brute = C * M.ldlt().solve(C.transpose());
    EXPECT_LT((gamma - brute).norm(), 1e-10 * brute.norm()) << "seed " << seed;
    EXPECT_LT((gamma - gamma.transpose()).norm(), 1e-12 * gamma.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gamma).eigenvalues().minCoeff(), 0.0);
  }
}

// The cut loads are the uncut system's joint reaction loads, and Psi = Gamma
// times them.
TEST(HybridDynamics, CutLoadsEqualInverseDynamicsReactions)
{
  DenseCutSolver solver;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Model m = randomModel(12, 500 + seed);
    const CutSet cuts = CutSet::joints(m, randomCuts(m, seed + 80, 0.5));
    std::vector<double> q, v;
    test::randomState(m, seed, q, v);
    RecursiveDynamics rec(m);
    qddOf(rec, m, q, v, 0.2);
    AppliedLoads loads(m.nbody(), m.nv());
    evaluateAppliedLoads(m, 0.2, q.data(), v.data(), rec.kinematics(), loads);
    HybridDynamics hyb(m, cuts, solver);
    qddOf(hyb, m, q, v, 0.2);
    Eigen::VectorXd lambdaId(cuts.rowCount());
    for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
      const model::CutJoint& cut = cuts.cuts()[c];
      const CutKinematics& ck = hyb.cutKinematics(static_cast<int>(c));
      // the cut joint's own generalized forces, as the equal and opposite load pair
      Vec6 jointLoad = Vec6::Zero();
      if (ck.nu > 0) {
        const Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> P = ck.P.leftCols(ck.nu);
        const Eigen::Map<const Eigen::VectorXd> tau(loads.tau.data() + m.vAdr(cut.joint), ck.nu);
        jointLoad = P * (P.transpose() * P).ldlt().solve(tau);
      }
      const Vec6 F = reactionLoad(m, rec, loads, cut.joint, jointLoad);
      // an ideal joint's load does no work along its free directions
      if (ck.nu > 0) {
        EXPECT_LT((ck.P.leftCols(ck.nu).transpose() * F).norm(), 1e-9 * (1.0 + F.norm()));
      }
      EXPECT_LT((hyb.cutLoad(static_cast<int>(c)) - F).norm(), 1e-9 * (1.0 + F.norm())) << "seed " << seed;
      lambdaId.segment(cut.rowAdr, cut.rows) = ck.chi.topRows(cut.rows) * F;
    }
    Eigen::MatrixXd gamma;
    Eigen::VectorXd psi;
    assembleDense(cuts, hyb.systemValues(), gamma, psi);
    EXPECT_LT((gamma * lambdaId - psi).norm(), 1e-9 * (1.0 + psi.norm()));
  }
}

TEST(CutSet, NumbersRowsAndReducesBandwidthOnATree)
{
  const Model m = randomModel(60, 77);
  CutSet cuts = CutSet::all(m);
  int rows = 0;
  for (const auto& c : cuts.cuts()) rows += c.rows;
  EXPECT_EQ(cuts.rowCount(), rows);
  EXPECT_EQ(cuts.subchains().size(), static_cast<std::size_t>(m.nbody()));
  const int before = cuts.bandwidth();
  cuts.orderReverseCuthillMcKee();
  EXPECT_LE(cuts.bandwidth(), before);
  // subchain bookkeeping survives the renumbering
  for (std::size_t c = 0; c < cuts.cuts().size(); ++c) {
    EXPECT_EQ(cuts.cutAt(cuts.cuts()[c].joint), static_cast<int>(c));
    EXPECT_EQ(cuts.subchains()[cuts.cuts()[c].distal].baseCut, static_cast<int>(c));
  }
}

// The balanced partition equalizes its own work model: on a revolute chain,
// each subchain's bodies (w = 7/6 each), times 1 + handle cost if it has a
// distal cut, plus the pose cost per proximal body, agree to within about
// one body; without costs the subchains have equal length.
TEST(CutSet, BalancedEqualizesItsWorkModel)
{
  test::RandomTreeOptions o;
  o.nbody = 1024;
  o.branching = 0.0;
  o.newRoot = 0.0;
  o.types = {JointType::Revolute};
  o.loads = false;
  const Model m = test::randomTree(o);
  struct Case {
    int subchains;
    double handle, pose;
  };
  for (const Case& c : {Case{2, 0.0, 0.0}, Case{4, 0.0, 0.0}, Case{2, 0.2, 0.0}, Case{2, 0.2, 0.25},
                        Case{4, 0.2, 0.25}}) {
    const CutSet cuts = CutSet::balanced(m, c.subchains, c.handle, c.pose);
    ASSERT_EQ(cuts.subchains().size(), static_cast<std::size_t>(c.subchains));
    std::vector<double> work;
    for (const model::Subchain& sc : cuts.subchains()) {
      const double own = 7.0 / 6.0 * sc.bodies.size() * (sc.distalCuts.empty() ? 1.0 : 1.0 + c.handle);
      work.push_back(own + c.pose * sc.bodies.front());  // bodies are numbered base to tip
    }
    const auto [lo, hi] = std::minmax_element(work.begin(), work.end());
    EXPECT_LT(*hi - *lo, 2.0 * (1.0 + c.handle) * 7.0 / 6.0 + c.pose)
        << c.subchains << " subchains, handle " << c.handle << ", pose " << c.pose;
  }
  // the pose cost moves the cut towards the tip: the distal rank forms its base's parent's state from the path
  EXPECT_LT(CutSet::balanced(m, 2, 0.2, 0.25).subchains().back().bodies.size(),
            CutSet::balanced(m, 2, 0.2, 0.0).subchains().back().bodies.size());
}

TEST(CutSet, RefusesToCutASpecifiedJoint)
{
  model::ModelBuilder b;
  model::Body body;
  body.name = "a";
  b.addBody(body);
  model::Joint j;
  j.name = "drive";
  j.child = 0;
  b.addJoint(j);
  model::PrescribedMotion pm;
  pm.coordinate.resize(1);
  b.setPrescribedMotion(0, pm);
  const Model m = b.build();
  EXPECT_THROW(CutSet::joints(m, {0}), std::invalid_argument);
}

// The phase timer (for the benchmarks' emulation of parallel runs) counts
// only while on, and does not change the result.
TEST(HybridDynamics, PhaseTimesSumWhileOn)
{
  DenseCutSolver solver;
  const Model m = randomModel(20, 77);
  std::vector<double> q, v;
  test::randomState(m, 3, q, v);
  HybridDynamics hyb(m, CutSet::balanced(m, 4), solver);
  const auto before = qddOf(hyb, m, q, v);
  EXPECT_EQ(hyb.phaseTimes().calls, 0);
  hyb.setPhaseTiming(true);
  const auto timed = qddOf(hyb, m, q, v);
  qddOf(hyb, m, q, v);
  const HybridPhaseTimes& p = hyb.phaseTimes();
  EXPECT_EQ(p.calls, 2);
  EXPECT_EQ(test::relativeDifference(timed, before), 0.0);
  for (double ns : {p.kinematicsNs, p.sweepNs, p.solveNs, p.backSubstitutionNs, p.gatherNs}) EXPECT_GE(ns, 0.0);
  EXPECT_GT(p.kinematicsNs + p.sweepNs + p.solveNs + p.backSubstitutionNs + p.gatherNs, 0.0);
  hyb.setPhaseTiming(false);
  qddOf(hyb, m, q, v);
  EXPECT_EQ(hyb.phaseTimes().calls, 0);
}

namespace {

// A planar ladder of n four-bars (hinges along z): cranks on the ground,
// a coupler on each but the last, each coupler closed onto the next crank
// by a revolute loop joint (2 in-plane rows: Model_PlanarLoops.hpp).
Model planarLadder(int n, bool planarRows = true)
{
  model::ModelBuilder b;
  b.setPlanarLoopRows(planarRows);
  auto rod = [&](const std::string& name) {
    model::Body body;
    body.name = name;
    body.mass = 1.0;
    body.com = Vec3(0.5, 0, 0);
    body.inertia = Vec3(1e-3, 1.0 / 12, 1.0 / 12).asDiagonal();
    return b.addBody(body);
  };
  auto joint = [&](const std::string& name, int parent, int child, const Vec3& at, const Vec3& inChild) {
    model::Joint j;
    j.name = name;
    j.type = JointType::Revolute;
    j.parent = parent;
    j.child = child;
    j.inParent.p = at;
    j.inChild.p = inChild;
    return j;
  };
  std::vector<int> crank, coupler;
  for (int i = 0; i <= n; ++i) crank.push_back(rod("crank" + std::to_string(i)));
  for (int i = 0; i < n; ++i) coupler.push_back(rod("coupler" + std::to_string(i)));
  for (int i = 0; i <= n; ++i) b.addJoint(joint("hinge" + std::to_string(i), -1, crank[i], Vec3(i, 0, 0), Vec3::Zero()));
  for (int i = 0; i < n; ++i)
    b.addJoint(joint("cc" + std::to_string(i), crank[i], coupler[i], Vec3(1, 0, 0), Vec3::Zero()));
  for (int i = 0; i < n; ++i)
    b.addLoopJoint(joint("loop" + std::to_string(i), coupler[i], crank[i + 1], Vec3(1, 0, 0), Vec3(1, 0, 0)));
  b.setGravity(Vec3(0, -9.81, 0));
  return b.build();
}

}  // namespace

// A planar revolute loop joint's own path (two in-plane rows, the misfit
// from its skew part: Dynamics_LoopJoint.cpp) against the general one on the
// same ladder with all five rows kept: the same P, S and kappa; rows that
// are planarLoopRows()' and lie in the span of the five; and the errors on
// them the five rows' errors mapped over (chi_2 e = chi_2 chi_5^T chi_5 e,
// as chi_2 P = 0), with the bodies tipped out of the plane by 1e-5 rad and
// 1e-3 rad (the general path's rotation vector there).
TEST(LoopJoint, PlanarRevoluteEqualsTheGeneralPathOnItsRows)
{
  const Model two = planarLadder(3), five = planarLadder(3, /*planarRows=*/false);
  ASSERT_EQ(two.loopJoints()[0].rows, 2);
  ASSERT_EQ(five.loopJoints()[0].rows, 5);
  std::vector<double> q = two.neutralConfiguration(), v, unused;
  for (std::size_t i = 0; i < q.size(); ++i) q[i] += 0.2 * std::sin(3.0 * i + 1.0);  // off the loops, too
  test::randomState(two, 11, unused, v);
  const CutSet cuts = CutSet::joints(two, {});  // a subchain per crank
  BodyKinematics kin(two.nbody());
  for (const model::Subchain& sc : cuts.subchains()) {
    SubchainData d(two, sc);
    computeKinematics(two, q.data(), v.data(), d, kin, kAllKinematics);
  }
  int checked = 0;
  for (double tip : {0.0, 1e-5, 1e-3}) {
    BodyKinematics tipped = kin;
    for (int k = 0; k < two.nbody(); ++k)
      tipped.R[k] = Eigen::AngleAxisd(tip * (1 + k % 3), Vec3(1, 0.5 * k, 0).normalized()).toRotationMatrix() * kin.R[k];
    for (int l = 0; l < static_cast<int>(two.loopJoints().size()); ++l) {
      const std::string where = "tip " + std::to_string(tip) + ", loop " + std::to_string(l);
      const CutKinematics a = evaluateLoopJoint(two, l, tipped), b = evaluateLoopJoint(five, l, tipped);
      ASSERT_EQ(a.rows, 2) << where;
      ASSERT_EQ(a.nu, 1) << where;
      EXPECT_LT((a.P - b.P).norm(), 1e-14) << where;
      EXPECT_LT((a.S.shiftMotion(Vec6::Ones()) - b.S.shiftMotion(Vec6::Ones())).norm(), 1e-14) << where;
      EXPECT_LT((a.kappa - b.kappa).norm(), 1e-12 * (1.0 + b.kappa.norm())) << where;
      Mat6 chi;
      model::planarLoopRows(two.loopJoints()[l], tipped.R[two.loopJoints()[l].joint.child], a.P, 1, chi);
      EXPECT_LT((a.chi - chi).norm(), 1e-14) << where;
      const Eigen::Matrix<double, 2, 6> chi2 = a.chi.topRows<2>();
      const Eigen::Matrix<double, 5, 6> chi5 = b.chi.topRows<5>();
      EXPECT_LT((chi2 * chi2.transpose() - Eigen::Matrix2d::Identity()).norm(), 1e-14) << where;
      EXPECT_LT((chi2 - chi2 * chi5.transpose() * chi5).norm(), 1e-14) << where;
      const Eigen::Matrix<double, 2, 5> map = chi2 * chi5.transpose();
      EXPECT_LT((a.positionError.head<2>() - map * b.positionError.head<5>()).norm(),
                1e-12 * (1.0 + b.positionError.norm())) << where;
      EXPECT_LT((a.velocityError.head<2>() - map * b.velocityError.head<5>()).norm(),
                1e-12 * (1.0 + b.velocityError.norm())) << where;
      EXPECT_EQ(a.positionError.tail<4>().norm(), 0.0) << where;
      EXPECT_EQ(a.chi.bottomRows<4>().norm(), 0.0) << where;
      EXPECT_GT(a.positionError.head<2>().norm(), 1e-3) << where;  // the state is off the loops
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);
}

// A handle's pass in its cuts' columns only (E^T V, E^T Lambda E, E^T A0:
// Dynamics_HybridHandles.hpp) against the same steps in all six: the same
// blocks of Gamma and Psi and the same qdd from a given F_c, to rounding,
// on planar loops (2 columns), spatial loops (3 to 5), tree cuts (5) and
// handles whose cuts' columns number more than six (then all six).
TEST(HybridDynamics, HandlesInTheirCutsColumnsGiveTheFullBlocks)
{
  std::vector<Model> models;
  std::vector<std::vector<double>> states;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    test::RandomTreeOptions o;
    o.nbody = 12;
    o.seed = 40 + seed;
    std::vector<double> q;
    models.push_back(test::randomClosedLoops(o, {JointType::Spherical, JointType::Revolute, JointType::Cylindrical},
                                             seed, q));
    states.push_back(q);
  }
  models.push_back(planarLadder(3));
  states.push_back(models.back().neutralConfiguration());
  for (std::size_t i = 0; i < states.back().size(); ++i) states.back()[i] += 0.1 * std::sin(3.0 * i + 1.0);
  std::map<int, int> widths;  // over every case: handles of each width, 0 for all six columns
  for (std::size_t n = 0; n < models.size(); ++n) {
    const Model& m = models[n];
    std::vector<double> q = states[n], v;
    std::vector<double> unused;
    test::randomState(m, static_cast<unsigned>(n) + 7, unused, v);
    for (double fraction : {0.0, 0.3, 1.0}) {
      const CutSet cuts = fraction == 1.0 ? CutSet::all(m) : CutSet::joints(m, randomCuts(m, 60 + n, fraction));
      const int ns = static_cast<int>(cuts.subchains().size()), nc = static_cast<int>(cuts.cuts().size());
      std::vector<SubchainData> data;
      for (const model::Subchain& sc : cuts.subchains()) data.emplace_back(m, sc);
      BodyKinematics kin(m.nbody());
      for (SubchainData& d : data) computeKinematics(m, q.data(), v.data(), d, kin, kAllKinematics);
      AppliedLoads loads(m.nbody(), m.nv());
      evaluateAppliedLoads(m, 0.0, q.data(), v.data(), kin, loads);
      std::vector<CutKinematics> cutKin(nc);
      for (int c = 0; c < nc; ++c) {
        const model::CutJoint& cut = cuts.cuts()[c];
        if (cut.isLoop()) cutKin[c] = evaluateLoopJoint(m, cut.loop, kin);
        else treeCutKinematics(cut, data[cut.distal], kin, cutKin[c]);
      }
      std::vector<double> lambda(cuts.rowCount());
      for (std::size_t r = 0; r < lambda.size(); ++r) lambda[r] = std::cos(1.7 * r + 0.3);
      const BaumgarteGains gains{3.0, 4.0};
      CutSystemValues values[2];
      std::vector<std::vector<double>> eta[2];
      for (int project = 0; project < 2; ++project)
        for (int s = 0; s < ns; ++s) {
          SubchainData d = data[s];
          SubchainHandles h = layOutHandles(m, cuts, s, d, project == 1);
          if (project == 1)
            for (int i = 0; i < h.nh(); ++i) ++widths[h.projected[i] ? h.width[i] : 0];
          formHandleLoads(cutKin, h);
          sweepWithHandles(m, 0.0, loads, d, h);
          addSubchainBlocks(cuts, cutKin, gains, h, values[project]);
          backSubstituteWithHandles(m, 0.0, cuts, cutKin, lambda, nullptr, d, h);
          eta[project].push_back(d.eta);
        }
      if (nc == 0) continue;
      Eigen::MatrixXd gamma[2];
      Eigen::VectorXd psi[2];
      for (int project = 0; project < 2; ++project) assembleDense(cuts, values[project], gamma[project], psi[project]);
      const std::string where = "model " + std::to_string(n) + ", " + std::to_string(nc) + " cuts";
      EXPECT_LT((gamma[1] - gamma[0]).norm(), 1e-13 * gamma[0].norm()) << where;
      // (a loop joint with both bodies in one subchain adds G_a^T Lambda G_b
      // and its transpose in the other order: symmetric to rounding only)
      EXPECT_LT((gamma[1] - gamma[1].transpose()).norm(), 1e-15 * gamma[1].norm()) << where;
      EXPECT_LT((psi[1] - psi[0]).norm(), 1e-13 * psi[0].norm()) << where;
      for (int s = 0; s < ns; ++s) EXPECT_LT(test::relativeDifference(eta[1][s], eta[0][s]), 1e-13) << where;
    }
  }
  // every kind of handle was among them
  EXPECT_GT(widths[2], 0);
  EXPECT_GT(widths[4], 0);
  EXPECT_GT(widths[8], 0);
  EXPECT_GT(widths[0], 0);
}
