// Iterative solves along trajectories: warm starts by the hold, Belos' CG
// iteration kept across solves against Belos' solver manager, and Catena's
// RANK LDLT preconditioner against block Jacobi.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <Teuchos_ParameterList.hpp>
#include <Tpetra_Core.hpp>

#include "CutJoint_Distributed.hpp"
#include "CutJoint_Solver.hpp"
#include "Dynamics_Hybrid.hpp"
#include "Dynamics_Integrator.hpp"
#include "Support_RandomModel.hpp"

using namespace catena;
using model::CutSet;
using model::Model;
using test::distribute;
using test::Distributed;

namespace {

/// A 48-body chain of revolute joints, no applied loads but gravity.
Model revoluteChain48()
{
  test::RandomTreeOptions o;
  o.nbody = 48;
  o.types = {model::JointType::Revolute};
  o.branching = 0.0;
  o.loads = false;
  o.seed = 3;
  return test::randomTree(o);
}

}  // namespace

namespace {

/// Iterations per solve over [from, to] of RK4 (1 ms steps) of the 48-body
/// chain cut at every joint, released from 0.3 rad, the most one solve took,
/// and the state at `to`.
struct ChainRun {
  double iterationsPerSolve = 0.0;
  int maxIterations = 0;
  std::vector<double> x;
};

/// The solver, with the most iterations any one solve took.
class MostIterations : public dynamics::CutSystemSolver {
public:
  explicit MostIterations(cutjoint::TrilinosCutSolver& s) : solver_(s) {}
  void solve(const CutSet& cuts, const dynamics::CutSystemValues& values, double t, bool discontinuity,
             std::vector<double>& lambda) override
  {
    solver_.solve(cuts, values, t, discontinuity, lambda);
    most = std::max(most, solver_.stats().iterations);
  }
  int most = 0;

private:
  cutjoint::TrilinosCutSolver& solver_;
};

ChainRun runChain(const Teuchos::ParameterList& ls, const Teuchos::ParameterList& pc, double from = 0.0,
                  double to = 0.01)
{
  const Model m = revoluteChain48();
  const CutSet cuts = CutSet::all(m);
  const Distributed dist = distribute(cuts);
  cutjoint::TrilinosCutSolver solver(cuts, dist.cutOwner, ls, pc, Tpetra::getDefaultComm());
  MostIterations counted(solver);
  dynamics::HybridDynamics hyb(m, cuts, counted, dist.owned, dist.exchange);
  dynamics::IntegratorOptions io;
  io.method = dynamics::IntegratorOptions::Method::RungeKutta4;
  io.timeStep = 1e-3;
  dynamics::Integrator integ(m, hyb, io);
  ChainRun run;
  run.x.assign(m.nq(), 0.3);
  run.x.resize(m.nq() + m.nv(), 0.0);
  double t = 0.0;
  if (from > 0.0) integ.advance(t, run.x, from);  // fills the hold's history
  const long long before = solver.stats().totalIterations, solves = solver.stats().solves;
  counted.most = 0;
  integ.advance(t, run.x, to);
  run.iterationsPerSolve = double(solver.stats().totalIterations - before) / (solver.stats().solves - solves);
  run.maxIterations = counted.most;
  return run;
}

}  // namespace

// The hold of earlier solutions along a trajectory: a second-order hold needs
// fewer CG iterations than a zero-order one on a smooth motion.
TEST(TrilinosCutSolver, HigherHoldOrderSavesIterations)
{
  std::vector<double> iterations;
  for (int hold : {0, 1, 2}) {
    Teuchos::ParameterList ls, pc;
    ls.set("Solver Type", std::string("Pseudo Block CG"));
    ls.set("Hold Order", hold);
    ls.set("Convergence Tolerance", 1e-10);
    pc.set("Type", std::string("RELAXATION"));
    pc.set("relaxation: type", std::string("Jacobi"));
    // 80 solves per hold order (136, 120 and 118 iterations each on 1 and 3 ranks)
    iterations.push_back(runChain(ls, pc, 0.01, 0.02).iterationsPerSolve);
  }
  EXPECT_LT(iterations[2], iterations[0]) << iterations[0] << " " << iterations[1] << " " << iterations[2];
  EXPECT_LT(iterations[1], iterations[0]);
}

// CG with no keys but Catena's defaults keeps Belos' CG iteration and its
// status tests across solves; any other key goes through Belos' solver
// manager, which makes them at every solve: the same iteration, to rounding.
TEST(TrilinosCutSolver, KeptCgIterationFollowsBelosSolverManager)
{
  Teuchos::ParameterList ls, pc;
  ls.set("Solver Type", std::string("Pseudo Block CG"));
  ls.set("Convergence Tolerance", 1e-10);
  pc.set("Type", std::string("CUT BLOCKS"));
  const ChainRun kept = runChain(ls, pc);
  Teuchos::ParameterList managed = ls;
  managed.set("Verbosity", 0);  // a key the kept iteration does not take
  const ChainRun manager = runChain(managed, pc);
  EXPECT_LT(test::relativeDifference(kept.x, manager.x), 1e-9);
  EXPECT_NEAR(kept.iterationsPerSolve, manager.iterationsPerSolve, 0.05 * manager.iterationsPerSolve + 0.5);
  EXPECT_GT(kept.iterationsPerSolve, 1.0);  // block Jacobi is not exact here: CG iterates
}

// RANK LDLT factors each rank's rows of Gamma: on one rank it is Gamma's
// inverse and CG takes one iteration; on several it is block Jacobi by
// ranks, and the rows coupling the ranks (a chain's: 5 per neighbour) bound
// CG's iterations, which stay far below point or cut-block Jacobi's.
TEST(TrilinosCutSolver, RankLdltIsExactOnOneRankAndStrongOnSeveral)
{
  const int ranks = Tpetra::getDefaultComm()->getSize();
  Teuchos::ParameterList ls, pc, blocks;
  ls.set("Solver Type", std::string("Pseudo Block CG"));
  ls.set("Convergence Tolerance", 1e-10);
  pc.set("Type", std::string("RANK LDLT"));
  blocks.set("Type", std::string("CUT BLOCKS"));
  const ChainRun ldlt = runChain(ls, pc), jacobi = runChain(ls, blocks);
  EXPECT_LT(test::relativeDifference(ldlt.x, jacobi.x), 1e-8);
  if (ranks == 1) {
    EXPECT_LE(ldlt.maxIterations, 1);
  } else {
    // CG's iterations are at most the rank of the preconditioned operator's
    // departure from the identity, + 1: the interface rows, 2 x 5 per cut between ranks
    EXPECT_LE(ldlt.maxIterations, 10 * (ranks - 1) + 1);
  }
  EXPECT_LT(ldlt.iterationsPerSolve, 0.5 * jacobi.iterationsPerSolve);
}
