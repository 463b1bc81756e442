// The hybrid method with Gamma F_c = Psi solved on Tpetra by Belos/Ifpack2
// and Amesos2, on however many ranks the test runs: qdd equals the uncut O(n)
// recursion to the solver tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Teuchos_ParameterList.hpp>
#include <Teuchos_CommHelpers.hpp>
#include <Tpetra_Core.hpp>

#include "CutJoint_Distributed.hpp"
#include "CutJoint_Parallel.hpp"
#include "CutJoint_Solver.hpp"
#include "Dynamics_HybridReference.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_StatePartition.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using model::CutSet;
using model::Model;
using spatial::Vec3;
using test::distribute;
using test::Distributed;

namespace {


struct SolverCase {
  std::string solver, preconditioner, direct = "";
};

}  // namespace

TEST(TrilinosCutSolver, HybridMatchesUncutForEverySolverAndPreconditioner)
{
  std::vector<SolverCase> cases = {
      {"Pseudo Block CG", "RELAXATION"}, {"Pseudo Block CG", "BLOCK_RELAXATION"},
      {"Block CG", "CHEBYSHEV"},         {"GMRES", "ILUT"},
      {"MINRES", "NONE"},                {"TFQMR", "RILUK"},
      {"BiCGStab", "RELAXATION"},        {"Pseudo Block CG", "SCHWARZ"},
      {"Pseudo Block CG", "CUT BLOCKS"}, {"Pseudo Block CG", "RANK LDLT"},
      {"GMRES", "RANK LDLT"},            {"MINRES", "CUT BLOCKS"},
      {"Direct", "NONE"}};
  if (Tpetra::getDefaultComm()->getSize() == 1) cases.push_back({"Direct", "NONE", "KLU2"});
  for (int nbody : {12, 40}) {
    test::RandomTreeOptions o;
    o.nbody = nbody;
    o.seed = 42 + nbody;
    const Model m = test::randomTree(o);
    std::vector<double> q, v;
    test::randomState(m, 3, q, v);
    dynamics::RecursiveDynamics rec(m);
    std::vector<double> ref(m.nv()), qdd(m.nv());
    rec.accelerations(0.1, q.data(), v.data(), ref.data());
    for (const CutSet& cuts : std::vector<CutSet>{CutSet::balanced(m, 4), CutSet::all(m)}) {
      const Distributed dist = distribute(cuts);
      for (const SolverCase& sc : cases) {
        Teuchos::ParameterList ls, pc;
        ls.set("Solver Type", sc.solver);
        ls.set("Convergence Tolerance", 1e-13);
        ls.set("Maximum Iterations", 2000);
        pc.set("Type", sc.preconditioner);
        if (!sc.direct.empty()) ls.set("Direct Solver", sc.direct);
        if (sc.preconditioner == "RELAXATION") pc.set("relaxation: type", std::string("Jacobi"));
        cutjoint::TrilinosCutSolver solver(cuts, dist.cutOwner, ls, pc, Tpetra::getDefaultComm());
        dynamics::HybridDynamics hyb(m, cuts, solver, dist.owned, dist.exchange);
        hyb.accelerations(0.1, q.data(), v.data(), qdd.data());
        // cut everywhere on several ranks, some bases' parents' states come from their paths
        int paths = hyb.pathStates();
        Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_SUM, 1, &paths, &paths);
        if (Tpetra::getDefaultComm()->getSize() > 1 && static_cast<int>(cuts.cuts().size()) == nbody) {
          EXPECT_GT(paths, 0);
        }
        // Gamma's condition number scales the error in F_c, and qdd's with it
        EXPECT_LT(test::relativeDifference(qdd, ref), 1e-8)
            << solver.description() << ", " << cuts.cuts().size() << " cuts, " << nbody << " bodies";
        // TFQMR stops on a quasi-residual bound, so its true residual sits a little above the tolerance
        EXPECT_LT(solver.stats().residual, 1e-9) << solver.description();
      }
    }
  }
}

// Specified motion and a cut at a root joint (its parent is ground) on every
// rank count: qdd and the driving forces (which travel between the ranks only
// when the model has specified joints) equal the uncut recursion's.
TEST(TrilinosCutSolver, SpecifiedMotionAndGroundCutsOnEveryRank)
{
  test::RandomTreeOptions o;
  o.nbody = 24;
  o.seed = 5;
  o.newRoot = 0.0;
  o.types = {model::JointType::Revolute, model::JointType::Spherical, model::JointType::Prismatic};
  std::vector<int> specified;
  const Model m = test::withSpecifiedMotion(test::randomTree(o), 4, specified);
  ASSERT_EQ(specified.size(), 4u);
  std::vector<double> q, v;
  test::randomState(m, 9, q, v);
  dynamics::RecursiveDynamics rec(m);
  std::vector<double> ref(m.nv()), qdd(m.nv());
  rec.accelerations(0.3, q.data(), v.data(), ref.data());
  std::vector<int> ground;  // the root joint and two more, none of them specified
  for (int k = 0; k < m.nbody() && ground.size() < 3; ++k)
    if ((k == 0 || k % 7 == 3) && !m.isPrescribed(k)) ground.push_back(k);
  ASSERT_EQ(m.parent(ground[0]), -1);
  for (const CutSet& cuts : {CutSet::balanced(m, 4), CutSet::joints(m, ground)}) {
    const Distributed dist = distribute(cuts);
    for (const char* type : {"Direct", "Pseudo Block CG"}) {
      Teuchos::ParameterList ls, pc;
      ls.set("Solver Type", std::string(type));
      ls.set("Convergence Tolerance", 1e-13);
      pc.set("Type", std::string("NONE"));
      cutjoint::TrilinosCutSolver solver(cuts, dist.cutOwner, ls, pc, Tpetra::getDefaultComm());
      dynamics::HybridDynamics hyb(m, cuts, solver, dist.owned, dist.exchange);
      hyb.accelerations(0.3, q.data(), v.data(), qdd.data());
      EXPECT_LT(test::relativeDifference(qdd, ref), 1e-8) << type << ", " << cuts.cuts().size() << " cuts";
      EXPECT_LT(test::relativeDifference(hyb.drivingForces(), rec.drivingForces()), 1e-8) << type;
      double drive = 0.0;
      for (int k : specified) drive += std::abs(rec.drivingForces()[m.vAdr(k)]);
      EXPECT_GT(drive, 0.0);
    }
  }
}

// Subchains whose proximal neighbour another rank sweeps have their poses
// formed relative to their base (Dynamics_RelativePoses.hpp), their base's parent
// state coming by message: qdd and every body's world kinematics equal the
// uncut recursion's, for chains and trees, with and without joint loads, and
// with a subchain that must keep the proximal poses (a body load on it).
TEST(TrilinosCutSolver, RelativePosesMatchTheUncutRecursion)
{
  const int P = Tpetra::getDefaultComm()->getSize();
  for (int variant = 0; variant < 4; ++variant) {
    test::RandomTreeOptions o;
    o.nbody = 40;
    o.seed = 11 + variant;
    o.newRoot = 0.0;
    o.loads = false;
    o.branching = variant == 0 ? 0.0 : 0.4;
    if (variant == 1) o.types = {model::JointType::Revolute, model::JointType::Spherical, model::JointType::Free};
    model::ModelBuilder b = test::randomTreeBuilder(o);
    if (variant == 2) {
      // joint springs and dampers, the cut joints' own entering as loads
      o.types = {model::JointType::Revolute, model::JointType::Prismatic, model::JointType::Universal};
      b = test::randomTreeBuilder(o);
      model::JointLoad spring;
      spring.stiffness = 0.7;
      spring.damping = 0.2;
      for (int k = 0; k < o.nbody; k += 3) b.setJointLoad(k, spring);
    }
    if (variant == 3) b.addBodyLoad({o.nbody - 1, Vec3(1.0, 2.0, 3.0), Vec3(0.1, 0.0, 0.0), Vec3(0.0, 0.5, 0.0), true});
    const Model m = b.build();
    std::vector<double> q, v;
    test::randomState(m, 7 + variant, q, v);
    dynamics::RecursiveDynamics rec(m);
    std::vector<double> ref(m.nv()), qdd(m.nv());
    rec.accelerations(0.2, q.data(), v.data(), ref.data());
    const dynamics::BodyKinematics refKin = rec.kinematics();
    // 1e-10, or ten times the disagreement of two independent methods (the
    // O(n) recursion and the O(n^3) mass matrix) where the conditioning of
    // this random state makes that larger
    dynamics::MassMatrixDynamics dense(m);
    std::vector<double> denseQdd(m.nv());
    dense.accelerations(0.2, q.data(), v.data(), denseQdd.data());
    const double tol = std::max(1e-10, 10.0 * test::relativeDifference(denseQdd, ref));
    const CutSet cuts = CutSet::balanced(m, std::max(P, 3));
    const Distributed dist = distribute(cuts);
    Teuchos::ParameterList ls, pc;
    ls.set("Solver Type", std::string("Direct"));
    pc.set("Type", std::string("NONE"));
    cutjoint::TrilinosCutSolver solver(cuts, dist.cutOwner, ls, pc, Tpetra::getDefaultComm());
    dynamics::HybridOptions options;
    options.alwaysRelativePoses = true;
    dynamics::HybridDynamics hyb(m, cuts, solver, dist.owned, dist.exchange, options);
    for (int call = 0; call < 2; ++call) {  // the second call reuses every buffer
      hyb.accelerations(0.2, q.data(), v.data(), qdd.data());
      EXPECT_LT(test::relativeDifference(qdd, ref), tol) << "variant " << variant << ", call " << call;
    }
    const dynamics::BodyKinematics& kin = hyb.kinematics();
    for (int k = 0; k < m.nbody(); ++k) {
      EXPECT_LT((kin.R[k] - refKin.R[k]).norm(), 1e-12) << "body " << k;
      EXPECT_LT((kin.com[k] - refKin.com[k]).norm(), 1e-12) << "body " << k;
      EXPECT_LT((kin.V[k] - refKin.V[k]).norm(), 1e-11 * (1.0 + refKin.V[k].norm())) << "body " << k;
    }
    int relative = hyb.relativePoseSubchains();
    Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_SUM, 1, &relative, &relative);
    // every subchain but the root is the distal neighbour of another rank's
    // when the ranks own one run each, unless a body load keeps it in world
    if (P > 1 && variant != 3) {
      EXPECT_GT(relative, 0) << "variant " << variant;
    }
  }
}

namespace {

// A model with joint springs, dampers, constant and tabulated forces on
// every third joint (cut joints among them), a body load, a point-to-point
// element from the ground and one between bodies far apart: loads a
// distributed state must still evaluate from its share alone.
Model loadedTree(int nbody, unsigned seed, double branching, std::vector<int>* specified = nullptr)
{
  test::RandomTreeOptions o;
  o.nbody = nbody;
  o.seed = seed;
  o.newRoot = 0.0;
  o.loads = false;
  o.branching = branching;
  o.types = {model::JointType::Revolute, model::JointType::Prismatic, model::JointType::Universal,
             model::JointType::Revolute, model::JointType::Spherical, model::JointType::Free};
  model::ModelBuilder b = test::randomTreeBuilder(o);
  for (int k = 1; k < nbody; k += 3) {
    const model::JointType type = o.types[k % o.types.size()];  // drawn in turn
    if (!model::hasScalarCoordinates(type)) continue;
    const int nu = type == model::JointType::Universal ? 2 : 1;
    model::JointLoad l;
    l.stiffness = 0.7;
    l.damping = 0.2;
    l.constant = {0.3};
    l.table.times = {0.0, 1.0};
    l.table.values = {std::vector<double>(nu, 0.1), std::vector<double>(nu, 0.9)};
    b.setJointLoad(k, l);
  }
  b.addBodyLoad({nbody - 1, Vec3(1.0, 2.0, 3.0), Vec3(0.1, 0.0, 0.0), Vec3(0.0, 0.5, 0.0), true});
  model::PointToPointElement tether;
  tether.bodyA = -1;
  tether.bodyB = nbody / 2;
  tether.pointA = Vec3(0.5, 0.0, 1.0);
  tether.freeLength = 0.2;
  tether.stiffness = 30.0;
  tether.damping = 0.5;
  b.addPointToPoint(tether);
  model::PointToPointElement strut;  // between bodies far apart: on two ranks once cut
  strut.bodyA = 2;
  strut.bodyB = nbody - 3;
  strut.freeLength = 0.5;
  strut.stiffness = 20.0;
  strut.damping = 0.3;
  b.addPointToPoint(strut);
  const Model m = b.build();
  if (!specified) return m;
  return test::withSpecifiedMotion(m, 3, *specified);
}

Teuchos::ParameterList listWith(const std::string& name, const std::string& value)
{
  Teuchos::ParameterList l;
  l.set(name, value);
  return l;
}

// The hybrid method with the sparse direct solve, asking for a distributed state.
struct DirectDistributed {
  DirectDistributed(const Model& m, const CutSet& cuts, const Distributed& dist, bool relative = false)
      : solver(cuts, dist.cutOwner, listWith("Solver Type", "Direct"), listWith("Type", "NONE"), Tpetra::getDefaultComm()),
        hyb(m, cuts, solver, dist.owned, dist.exchange, options(relative))
  {
  }
  static dynamics::HybridOptions options(bool relative)
  {
    dynamics::HybridOptions o;
    o.distributedState = true;
    o.alwaysRelativePoses = relative;
    return o;
  }
  cutjoint::TrilinosCutSolver solver;
  dynamics::HybridDynamics hyb;
};

// This rank's share of (q, v) in the model's layout, NaN elsewhere, and
// which speeds are its own.
struct ShareOfState {
  ShareOfState(const Model& m, const dynamics::HybridDynamics& hyb, const std::vector<double>& qAll,
               const std::vector<double>& vAll)
      : q(m.nq(), std::numeric_limits<double>::quiet_NaN()), v(m.nv(), std::numeric_limits<double>::quiet_NaN()),
        ownedSpeed(m.nv(), 0)
  {
    const dynamics::StatePartition share = hyb.distributedState() ? dynamics::StatePartition(m, hyb.ownedBodies())
                                                                  : dynamics::StatePartition(m);
    std::vector<double> x(share.size());
    share.gather(qAll.data(), vAll.data(), x.data());
    share.scatter(x.data(), q.data(), v.data());
    for (int k : share.bodies())
      for (int i = 0; i < m.vNum(k); ++i) ownedSpeed[m.vAdr(k) + i] = 1;
  }
  std::vector<double> q, v;
  std::vector<char> ownedSpeed;
};

// Every rank's owned entries summed into one vector (each is owned once).
std::vector<double> sumOfShares(const std::vector<double>& x, const std::vector<char>& owned)
{
  std::vector<double> mine(x.size(), 0.0), all(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    if (owned[i]) mine[i] = x[i];
  Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_SUM, static_cast<int>(x.size()), mine.data(), all.data());
  return all;
}

}  // namespace

// With the state distributed, a rank reads only its own bodies' coordinates
// and speeds (the others are NaN here) and writes only their qdd and driving
// forces; over the ranks together, every speed's qdd equals the uncut
// recursion's, for chains and trees, cut at a few joints and at every one,
// with the base-frame sweep and without, with loads and specified motion.
TEST(TrilinosCutSolver, DistributedStateReadsOnlyItsShare)
{
  const int P = Tpetra::getDefaultComm()->getSize();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int baseFrames = 0;  // subchains swept in their base's frame, over the cases that ask for it
  for (int variant = 0; variant < 3; ++variant) {
    std::vector<int> specified;
    const Model m = loadedTree(36, 21 + variant, variant == 0 ? 0.0 : 0.4, variant == 2 ? &specified : nullptr);
    std::vector<double> q, v;
    test::randomState(m, 4 + variant, q, v);
    dynamics::RecursiveDynamics rec(m);
    std::vector<double> ref(m.nv());
    rec.accelerations(0.4, q.data(), v.data(), ref.data());
    for (const CutSet& cuts : {CutSet::balanced(m, std::max(P, 3)), CutSet::all(m)})
      for (bool relative : {false, true}) {
        // the serial reference of the paper's steps (Dynamics_HybridReference.hpp)
        dynamics::DenseCutSolver dense;
        std::vector<double> paper(m.nv());
        dynamics::hybridAccelerations(m, cuts, dense, 0.4, q.data(), v.data(), paper.data());
        DirectDistributed run(m, cuts, distribute(cuts), relative);
        dynamics::HybridDynamics& hyb = run.hyb;
        const std::string what = "variant " + std::to_string(variant) + ", " + std::to_string(cuts.cuts().size()) +
                                 " cuts" + (relative ? ", base frame" : "");
        EXPECT_EQ(hyb.distributedState(), P > 1) << what;
        if (!hyb.distributedState()) continue;
        baseFrames += hyb.relativePoseSubchains();
        const ShareOfState mine(m, hyb, q, v);
        const std::vector<double>&qs = mine.q, &vs = mine.v;
        const std::vector<char>& ownedSpeed = mine.ownedSpeed;
        std::vector<double> qdd(m.nv(), nan);
        for (int call = 0; call < 2; ++call) {  // the second call reuses every buffer and message
          hyb.accelerations(0.4, qs.data(), vs.data(), qdd.data());
          for (int i = 0; i < m.nv(); ++i)
            EXPECT_EQ(std::isnan(qdd[i]), !ownedSpeed[i]) << what << ": speed " << i << " written by the wrong rank";
          // 1e-8: the unloaded tree (variant 0) agrees to 1.9e-9 built by
          // clang 14 (the sanitizer build), below 1e-9 by GCC 12, on every
          // cut set alike: rounding of this model's q̈, not of the cut solve
          const std::vector<double> whole = sumOfShares(qdd, ownedSpeed);
          EXPECT_LT(test::relativeDifference(whole, ref), 1e-8) << what << ", call " << call;
          // the distributed path (plan, messages, base frames, prefix) and the reference: rounding apart
          EXPECT_LT(test::relativeDifference(whole, paper), 1e-10) << what << ", call " << call;
          if (!specified.empty()) {
            EXPECT_LT(test::relativeDifference(sumOfShares(hyb.drivingForces(), ownedSpeed), rec.drivingForces()), 1e-9)
                << what;
          }
        }
      }
  }
  Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_SUM, 1, &baseFrames, &baseFrames);
  if (P > 1) {
    EXPECT_GT(baseFrames, 0);
  }
}

// Chains dealt out in contiguous runs (the cuts between ranks join
// neighbours): the direct solve eliminates Gamma over the ranks and the
// parents' states come by the exchange's parallel prefix; qdd and F_c equal
// Gamma summed on every rank and the states going hop by hop, for one
// subchain per rank, several (their own cuts eliminated on the rank, and
// cut trees deeper than the ranks), every joint cut, and a chain with a
// branch off it, and the uncut recursion.
TEST(TrilinosCutSolver, EliminationOverTheRanksMatchesTheSummedSolve)
{
  const int P = Tpetra::getDefaultComm()->getSize();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double branching : {0.0, 0.05}) {
    test::RandomTreeOptions o;
    o.nbody = 48;
    o.seed = 31;
    o.newRoot = 0.0;
    o.branching = branching;
    o.loads = false;
    // (with every joint type this chain's Gamma is so badly conditioned cut
    // at every joint that the summed solve takes its minimum-norm way)
    o.types = {model::JointType::Revolute, model::JointType::Spherical, model::JointType::Prismatic};
    const Model m = test::randomTree(o);
    std::vector<double> q, v;
    test::randomState(m, 8, q, v);
    dynamics::RecursiveDynamics rec(m);
    std::vector<double> ref(m.nv());
    rec.accelerations(0.2, q.data(), v.data(), ref.data());
    for (const CutSet& cuts : {CutSet::balanced(m, P), CutSet::balanced(m, 3 * P), CutSet::all(m)}) {
      const Distributed dist = distribute(cuts);
      std::vector<std::vector<double>> results, loads;
      for (const char* direct : {"Sparse LDLT", "Summed LDLT"}) {
        Teuchos::ParameterList ls = listWith("Solver Type", "Direct");
        ls.set("Direct Solver", std::string(direct));
        cutjoint::TrilinosCutSolver solver(cuts, dist.cutOwner, ls, listWith("Type", "NONE"), Tpetra::getDefaultComm());
        // and with the summed solve the states hop by hop
        const bool summed = std::string(direct) == "Summed LDLT";
        dynamics::HybridDynamics hyb(m, cuts, solver, dist.owned, summed ? dist.hopByHop : dist.exchange,
                                     DirectDistributed::options(false));
        const ShareOfState mine(m, hyb, q, v);
        std::vector<double> qdd(m.nv(), nan);
        for (int call = 0; call < 2; ++call) hyb.accelerations(0.2, mine.q.data(), mine.v.data(), qdd.data());
        results.push_back(sumOfShares(qdd, mine.ownedSpeed));
        // a chain's cuts between ranks join neighbours: the elimination over the ranks ran
        const bool over = solver.description().find("over the ranks") != std::string::npos;
        if (std::string(direct) == "Summed LDLT" || P == 1) {
          EXPECT_FALSE(over);
        } else if (branching == 0.0) {
          EXPECT_TRUE(over);
        }
        std::vector<char> ownedRow(cuts.rowCount(), 0);
        for (int c : hyb.ownedRowCuts())
          for (int r = 0; r < cuts.cuts()[c].rows; ++r) ownedRow[cuts.cuts()[c].rowAdr + r] = 1;
        loads.push_back(sumOfShares(hyb.cutLoads(), ownedRow));
      }
      const std::string what = std::to_string(cuts.cuts().size()) + " cuts, branching " + std::to_string(branching);
      EXPECT_LT(test::relativeDifference(results[0], ref), 1e-9) << what;
      EXPECT_LT(test::relativeDifference(results[0], results[1]), 1e-11) << what;
      EXPECT_LT(test::relativeDifference(loads[0], loads[1]), 1e-9) << what;
    }
  }
}

// Loop joints with the state distributed: their bodies' states travel
// between the ranks, and qdd, F_c and the violations (off the constraints,
// with Baumgarte's terms) equal one process's.
TEST(TrilinosCutSolver, DistributedStateClosesLoopsAcrossRanks)
{
  const int P = Tpetra::getDefaultComm()->getSize();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::RandomTreeOptions o;
  o.nbody = 30;
  o.seed = 17;
  o.newRoot = 0.0;
  o.loads = false;
  std::vector<double> q, v;
  const Model m = test::randomClosedLoops(o, {model::JointType::Spherical, model::JointType::Revolute}, 5, q);
  test::randomState(m, 6, q, v);  // off the constraints: their violations enter Psi
  const dynamics::BaumgarteGains gains{5.0, 4.0};
  for (const CutSet& cuts : {CutSet::balanced(m, std::max(P, 3)), CutSet::all(m)}) {
    dynamics::DenseCutSolver dense;
    dense.setWarningSink({});
    dynamics::HybridDynamics serial(m, cuts, dense);
    serial.setBaumgarte(gains);
    std::vector<double> ref(m.nv());
    serial.accelerations(0.1, q.data(), v.data(), ref.data());
    DirectDistributed run(m, cuts, distribute(cuts));
    dynamics::HybridDynamics& hyb = run.hyb;
    hyb.setBaumgarte(gains);
    EXPECT_EQ(hyb.distributedState(), P > 1);
    const ShareOfState mine(m, hyb, q, v);
    const std::vector<char>& ownedSpeed = mine.ownedSpeed;
    std::vector<double> qdd(m.nv(), nan);
    hyb.accelerations(0.1, mine.q.data(), mine.v.data(), qdd.data());
    const std::string what = std::to_string(cuts.cuts().size()) + " cuts";
    EXPECT_LT(test::relativeDifference(sumOfShares(qdd, ownedSpeed), ref), 1e-9) << what;
    // and the serial reference of the paper's steps, loads too
    std::vector<double> paper(m.nv()), paperLoads;
    dynamics::hybridAccelerations(m, cuts, dense, 0.1, q.data(), v.data(), paper.data(), &paperLoads, gains);
    EXPECT_LT(test::relativeDifference(sumOfShares(qdd, ownedSpeed), paper), 1e-9) << what;
    EXPECT_LT(test::relativeDifference(serial.cutLoads(), paperLoads), 1e-12) << what;
    for (int l = 0; l < static_cast<int>(m.loopJoints().size()); ++l) {
      const model::CutJoint& cut = cuts.cuts()[cuts.loopCutAt(l)];
      std::vector<double> mine(cut.rows, 0.0), all(cut.rows);
      if (std::find(hyb.ownedRowCuts().begin(), hyb.ownedRowCuts().end(), cuts.loopCutAt(l)) != hyb.ownedRowCuts().end())
        for (int r = 0; r < cut.rows; ++r) mine[r] = hyb.cutLoads()[cut.rowAdr + r];
      Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_SUM, cut.rows, mine.data(), all.data());
      for (int r = 0; r < cut.rows; ++r)
        EXPECT_NEAR(all[r], serial.cutLoads()[cut.rowAdr + r], 1e-8 * (1.0 + std::abs(all[r]))) << what << ", loop " << l;
    }
    double pv = hyb.positionViolation(), worst = pv;
    Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_MAX, 1, &pv, &worst);
    EXPECT_GT(serial.positionViolation(), 1e-6);
    EXPECT_NEAR(worst, serial.positionViolation(), 1e-12) << what;
  }
}

// The distributed integration takes the steps the serial one takes: the same
// trajectory to the solver's tolerance, each rank holding its share.
TEST(TrilinosCutSolver, DistributedIntegrationFollowsTheSerialOne)
{
  const Model m = loadedTree(30, 8, 0.3);
  std::vector<double> q, v;
  test::randomState(m, 2, q, v);
  dynamics::RecursiveDynamics rec(m);
  dynamics::IntegratorOptions io;  // Dormand-Prince, adaptive
  io.absTol = io.relTol = 1e-9;
  dynamics::Integrator serial(m, rec, io);
  std::vector<double> want = q;
  want.insert(want.end(), v.begin(), v.end());
  double t = 0.0;
  serial.advance(t, want, 0.3);

  const CutSet cuts = CutSet::balanced(m, 4);
  DirectDistributed run(m, cuts, distribute(cuts));
  dynamics::HybridDynamics& hyb = run.hyb;
  const int P = Tpetra::getDefaultComm()->getSize();
  const dynamics::StatePartition share = hyb.distributedState() ? dynamics::StatePartition(m, hyb.ownedBodies())
                                                                : dynamics::StatePartition(m);
  EXPECT_EQ(share.whole(), P == 1);
  auto maxOverRanks = [](double x) {
    double out = x;
    Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_MAX, 1, &x, &out);
    return out;
  };
  dynamics::Integrator parallel(m, hyb, io, share, maxOverRanks);
  std::vector<double> x(share.size());
  share.gather(q.data(), v.data(), x.data());
  double tp = 0.0;
  parallel.advance(tp, x, 0.3);
  EXPECT_EQ(tp, t);
  EXPECT_EQ(parallel.stats().steps, serial.stats().steps);
  std::vector<double> mine(share.size());
  share.gather(want.data(), want.data() + m.nq(), mine.data());
  EXPECT_LT(test::relativeDifference(x, mine), 1e-9);
  // every rank took the same steps
  long long steps = parallel.stats().steps, most = steps;
  Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_MAX, 1, &steps, &most);
  EXPECT_EQ(most, steps);
}

TEST(TrilinosCutSolver, UnknownSolverOrPreconditionerIsNamed)
{
  test::RandomTreeOptions o;
  o.nbody = 5;
  const Model m = test::randomTree(o);
  const CutSet cuts = CutSet::all(m);
  const Distributed dist = distribute(cuts);
  std::vector<double> q, v, qdd(m.nv());
  test::randomState(m, 1, q, v);
  for (const auto& [solverName, precName, expected] :
       {std::tuple<std::string, std::string, std::string>{"Conjugate Thing", "RELAXATION", "'Conjugate Thing'"},
        {"GMRES", "MAGIC", "'MAGIC'"}}) {
    Teuchos::ParameterList ls, pc;
    ls.set("Solver Type", solverName);
    pc.set("Type", precName);
    cutjoint::TrilinosCutSolver solver(cuts, dist.cutOwner, ls, pc, Tpetra::getDefaultComm());
    dynamics::HybridDynamics hyb(m, cuts, solver, dist.owned, dist.exchange);
    try {
      hyb.accelerations(0.0, q.data(), v.data(), qdd.data());
      ADD_FAILURE() << "no error for " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}
