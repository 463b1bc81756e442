// Scale-out of the hybrid method (issue 14): what each of N_P ranks does in
// one evaluation with the state distributed, measured on one process, for
// bench/emulate_scale.py.
//
//   catena-bench-scale phases --system chain|tree --bodies N [--max-ranks P] [--prefix 0|1] [--cg 0|1]
//                             [--out FILE] [--cuts-out FILE] [--solve-out FILE]
//
// Per N_P = 1, 2, 4, ... (N_P balanced subchains, CutSet::balanced, dealt
// out by cutjoint::distribute as `catena run` does):
//  - per rank (FILE, default bench/results/scale-ranks.csv): HybridDynamics
//    with that rank's subchains and the state distributed, its messages
//    answered at once by a link that hands back the right states (so the
//    phase timer holds the rank's own work alone, no waiting), a solver that
//    does nothing; and the time of the parents' path states it forms for
//    its distal cuts (Dynamics_PathState.hpp). --prefix 1 (the default)
//    offers the exchange's parallel prefix (HybridExchange::sendPrefix), 0 the
//    hop-by-hop states of before;
//  - per cut (CUTS FILE, default bench/results/scale-cuts.csv): the ranks of
//    its two sides, the nearest cut between ranks below it, its rows;
//  - per N_P (SOLVE FILE, default bench/results/scale-solve.csv): the uncut
//    recursion (timed again for each N_P), and the Gamma F_c = Psi solve on one process with every
//    subchain: the sparse direct LDL^T at the deck's state (what each rank
//    does after summing Gamma, redundantly), the doubles of that sum, and
//    with --cg 1 Jacobi-CG (tolerance 1e-8, zero-order hold) along an RK4
//    trajectory from rest: time and iterations per solve; and one level of
//    the direct solve's elimination over the ranks (CutJoint_RankReduction.cpp)
//    with Gamma's largest cut, the same Eigen operations, merge_ns.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "Bench_Args.hpp"
#include "Bench_Csv.hpp"
#include "Bench_Solvers.hpp"
#include "Bench_Systems.hpp"
#include "Bench_Timing.hpp"
#include "Bench_Trajectory.hpp"
#include "CutJoint_Parallel.hpp"
#include "Dynamics_Hybrid.hpp"
#include "Dynamics_PathState.hpp"
#include "Dynamics_Recursive.hpp"

using namespace catena;
using model::CutSet;

namespace {

struct Options {
  std::string system = "chain";
  int bodies = 1024, maxRanks = 64;
  bool prefix = true, cg = false;
  std::string out = "bench/results/scale-ranks.csv", cutsOut = "bench/results/scale-cuts.csv",
              solveOut = "bench/results/scale-solve.csv";
};

/// An exchange whose every message is answered at once with the right state
/// (from one process's kinematics of the whole system): the ranks' work
/// without their waits.
class InstantExchange final : public dynamics::HybridExchange {
public:
  InstantExchange(const model::Model& m, const CutSet& cs, const dynamics::BodyKinematics& world,
                  const std::vector<double>& q, const std::vector<double>& v, const std::vector<int>& owner,
                  bool prefix)
      : m_(m), cs_(cs), world_(world), q_(q), v_(v), owner_(owner), prefix_(prefix)
  {
  }
  const std::vector<int>& ownerOfSubchain() const override { return owner_; }
  bool pointToPoint() const override { return true; }
  bool parallelPrefix() const override { return prefix_; }
  void gather(const std::vector<double>& mine, std::vector<double>& all) override { all = mine; }
  void sendParentState(int, const double*) override {}
  void receiveParentState(int s, double* state) override
  {
    world_.getState(cs_.cuts()[cs_.subchains()[s].baseCut].parentBody, state);
  }
  void sendCutState(int, const double*) override {}
  void receiveCutState(int c, double* state) override
  {
    const int k = cs_.cuts()[c].joint;
    std::copy(q_.begin() + m_.qAdr(k), q_.begin() + m_.qAdr(k) + m_.qNum(k), state);
    std::copy(v_.begin() + m_.vAdr(k), v_.begin() + m_.vAdr(k) + m_.vNum(k), state + m_.qNum(k));
  }
  void sendShare(int, const double*) override {}
  void receiveShare(int, double* share) override { std::fill(share, share + kShareSize, 0.0); }
  void sendBodyState(int, int, const double*) override {}
  void receiveBodyState(int body, double* state) override { world_.getState(body, state); }
  void sendPrefix(int, int, const double*) override {}
  void receivePrefix(int, int, int from, double* state) override
  {
    world_.getState(cs_.cuts()[from].parentBody, state);
  }

private:
  const model::Model& m_;
  const CutSet& cs_;
  const dynamics::BodyKinematics& world_;
  const std::vector<double>&q_, &v_;
  std::vector<int> owner_;
  bool prefix_;
};

/// The median over `calls` single calls of each phase (and of the whole
/// call): on a loaded machine a preempted call then moves no number, where
/// the phase timer's sums over many calls would carry it.
struct PhaseMedians {
  double kinematics = 0, baseState = 0, sweep = 0, solve = 0, back = 0, gather = 0, total = 0;
};

template <class F>
PhaseMedians phaseMedians(dynamics::HybridDynamics& h, F&& call, int calls = 201)
{
  std::vector<double> k, b, s, so, bs, g, t;
  for (int i = 0; i < 20; ++i) call();  // warm
  for (int i = 0; i < calls; ++i) {
    h.setPhaseTiming(true);
    const auto t0 = std::chrono::steady_clock::now();
    call();
    t.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    const dynamics::HybridPhaseTimes& p = h.phaseTimes();
    k.push_back(p.kinematicsNs);
    b.push_back(p.baseStateNs);
    s.push_back(p.sweepNs);
    so.push_back(p.solveNs);
    bs.push_back(p.backSubstitutionNs);
    g.push_back(p.gatherNs);
  }
  h.setPhaseTiming(false);
  auto med = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x[x.size() / 2];
  };
  return {med(k), med(b), med(s), med(so), med(bs), med(g), med(t)};
}

/// The median over single calls (see PhaseMedians).
template <class F>
double medianOfCalls(F&& call, int calls = 201)
{
  std::vector<double> t;
  for (int i = 0; i < 20; ++i) call();
  for (int i = 0; i < calls; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    call();
    t.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// One level of the direct solve's elimination over the ranks
/// (CutJoint_RankReduction.cpp), the same Eigen operations on two elements
/// over cuts of `rows` rows: the merge (the shared cut's Cholesky, the
/// Schur complement on the outer cuts) and its back-substitution.
double mergeNs(int rows)
{
  // (every cut's block padded to 6 rows there: the cost does not depend on `rows`)
  (void)rows;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  using Mat6x12 = Eigen::Matrix<double, 6, 12>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  std::srand(1);
  const Mat12 B = Mat12::Random(), C = Mat12::Random();
  const Mat12 Sa = B * B.transpose() + 12.0 * Mat12::Identity(), Sb = C * C.transpose() + 12.0 * Mat12::Identity();
  const Vec12 ga = Vec12::Random(), gb = Vec12::Random(), outer = Vec12::Random();
  Vec6 sink = Vec6::Zero();
  const double ns = medianOfCalls([&] {
    const Mat6 Mss = Sa.bottomRightCorner<6, 6>() + Sb.topLeftCorner<6, 6>();
    Mat6x12 Mso;
    Mso.leftCols<6>() = Sa.bottomLeftCorner<6, 6>();
    Mso.rightCols<6>() = Sb.topRightCorner<6, 6>();
    Mat12 Moo = Mat12::Zero();
    Moo.topLeftCorner<6, 6>() = Sa.topLeftCorner<6, 6>();
    Moo.bottomRightCorner<6, 6>() = Sb.bottomRightCorner<6, 6>();
    const Vec6 gsh = ga.tail<6>() + gb.head<6>();
    Vec12 go;
    go.head<6>() = ga.head<6>();
    go.tail<6>() = gb.tail<6>();
    const Mat6 L = Eigen::LLT<Mat6>(Mss).matrixL();
    Mat6x12 X = Mso;
    Vec6 y = gsh;
    for (int i = 0; i < 6; ++i) {  // the row-by-row solve of CutJoint_RankReduction.cpp
      for (int k = 0; k < i; ++k) {
        X.row(i) -= L(i, k) * X.row(k);
        y[i] -= L(i, k) * y[k];
      }
      X.row(i) *= 1.0 / L(i, i);
      y[i] /= L(i, i);
    }
    for (int i = 5; i >= 0; --i) {
      for (int k = i + 1; k < 6; ++k) {
        X.row(i) -= L(k, i) * X.row(k);
        y[i] -= L(k, i) * y[k];
      }
      X.row(i) *= 1.0 / L(i, i);
      y[i] /= L(i, i);
    }
    const Mat12 S = Moo - Mso.transpose() * X;
    const Vec12 gs = go - Mso.transpose() * y;
    sink += y - X * outer + S.col(0).head<6>() + gs.head<6>();
  });
  if (!std::isfinite(sink[0])) std::printf(" ");
  return ns;
}

bool crosses(const CutSet& cs, const std::vector<int>& owner, int c)
{
  const model::CutJoint& cut = cs.cuts()[c];
  return !cut.isLoop() && cut.proximal >= 0 && owner[cut.proximal] != owner[cut.distal];
}

void phases(const Options& o)
{
  const int n = o.bodies;
  const decks::Deck d = o.system == "tree" ? bench::generatedSystem("Tree", n, 2, bench::kReleasedFromRest)
                                           : bench::fig4Chain(n, bench::kReleasedFromRest);
  const model::Model& m = d.model;
  FILE* rcsv = bench::openCsv(o.out, "system,bodies,np,prefix,rank,subchains,bodies_on_rank,relative_pose_subchains,"
                                     "kinematics_ns,base_state_ns,sweep_ns,backsub_ns,gather_ns,path_ns,path_bodies");
  FILE* ccsv = bench::openCsv(o.cutsOut, "system,bodies,np,cut,proximal_rank,distal_rank,below_cut,rows");
  FILE* scsv = bench::openCsv(o.solveOut, "system,bodies,np,subchains,cuts,rows,uncut_ns,direct_solve_ns,"
                                          "direct_eval_ns,sum_doubles,cg_solve_ns,cg_iterations_per_solve,merge_ns");
  std::vector<double> qdd(m.nv());
  dynamics::RecursiveDynamics rec(m);
  double uncut = 0.0;
  for (int pass = 0; pass < 2; ++pass)  // the first timing of a process runs cold
    uncut = medianOfCalls([&] { rec.accelerations(0.0, d.q0.data(), d.v0.data(), qdd.data()); });
  const dynamics::BodyKinematics world = rec.kinematics();
  for (int np = 1; np <= std::min(o.maxRanks, n); np *= 2) {
    // the uncut recursion again beside each N_P's measurements (a loaded
    // machine moves it by tens of per cent from minute to minute; the
    // emulation takes the median over the N_P rows)
    if (np > 1) uncut = medianOfCalls([&] { rec.accelerations(0.0, d.q0.data(), d.v0.data(), qdd.data()); });
    const CutSet cs = np == 1 ? CutSet::none(m) : CutSet::balanced(m, np);
    const int ns = static_cast<int>(cs.subchains().size()), nc = static_cast<int>(cs.cuts().size());
    const std::vector<int> owner = cutjoint::distribute(cs, np, 0).ownerOfSubchain;
    // the solve, one process, every subchain
    double directSolve = 0.0, directEval = 0.0, cgSolve = 0.0, cgIterations = 0.0;
    long sumDoubles = cs.rowCount();
    {
      const auto adj = cs.couplings();
      for (int c = 0; c < nc; ++c)
        for (int c2 : adj[c]) sumDoubles += static_cast<long>(cs.cuts()[c].rows) * cs.cuts()[c2].rows;
      bench::TimedCutSolver solver(cs, std::vector<int>(nc, 0), bench::solverLists("Direct"));
      dynamics::HybridDynamics hyb(m, cs, solver);
      const PhaseMedians pm = phaseMedians(hyb, [&] { hyb.accelerations(0.0, d.q0.data(), d.v0.data(), qdd.data()); });
      directEval = pm.total;
      directSolve = pm.solve;
    }
    if (o.cg && nc > 0) {
      bench::TimedCutSolver solver(cs, std::vector<int>(nc, 0), bench::solverLists("Pseudo Block CG"));
      dynamics::HybridDynamics hyb(m, cs, solver);
      bench::TrajectoryRun run(d, hyb);
      run.advanceSteps(1);
      const int steps = run.calibrateSteps(20e-3, 2, 16);
      solver.clearRecord();
      run.timeSegments(3, steps);
      cgSolve = solver.meanSolveNs();
      cgIterations = solver.meanIterations();
    }
    int maxRows = 0;
    for (const model::CutJoint& c : cs.cuts()) maxRows = std::max(maxRows, c.rows);
    const double merge = maxRows > 0 ? mergeNs(maxRows) : 0.0;
    std::fprintf(scsv, "%s,%d,%d,%d,%d,%d,%.0f,%.0f,%.0f,%ld,%.0f,%.3f,%.0f\n", o.system.c_str(), n, np, ns, nc,
                 cs.rowCount(), uncut, directSolve, directEval, sumDoubles, cgSolve, cgIterations, merge);
    std::fflush(scsv);
    for (int c = 0; c < nc; ++c) {
      const model::CutJoint& cut = cs.cuts()[c];
      int below = -1;
      if (crosses(cs, owner, c))
        for (int p = cut.proximal;;) {
          const int b = cs.subchains()[p].baseCut;
          if (b < 0 || cs.cuts()[b].proximal < 0) break;
          if (crosses(cs, owner, b)) {
            below = b;
            break;
          }
          p = cs.cuts()[b].proximal;
        }
      std::fprintf(ccsv, "%s,%d,%d,%d,%d,%d,%d,%d\n", o.system.c_str(), n, np, c,
                   cut.proximal >= 0 ? owner[cut.proximal] : -1, owner[cut.distal], below, cut.rows);
    }
    std::fflush(ccsv);
    // each rank's own work
    bench::NoCutSolve none;
    double worst = 0.0;
    for (int r = 0; r < np; ++r) {
      const cutjoint::Distribution dist = cutjoint::distribute(cs, np, r);
      if (dist.owned.empty()) continue;  // HybridDynamics reads an empty list as "all"
      int bodies = 0;
      for (int s : dist.owned) bodies += static_cast<int>(cs.subchains()[s].bodies.size());
      double pathNs = 0.0;
      int pathBodies = 0;
      PhaseMedians p;
      int relative = 0;
      if (np > 1) {
        dynamics::HybridOptions distributed;
        distributed.distributedState = true;
        dynamics::HybridDynamics part(
            m, cs, none, dist.owned, std::make_shared<InstantExchange>(m, cs, world, d.q0, d.v0, owner, o.prefix),
            distributed);
        p = phaseMedians(part, [&] { part.accelerations(0.0, d.q0.data(), d.v0.data(), qdd.data()); });
        relative = part.relativePoseSubchains();
        // the parents' path states of its cuts to other ranks
        for (int s : dist.owned)
          for (int c : cs.subchains()[s].distalCuts) {
            if (!crosses(cs, owner, c)) continue;
            const int from = m.parent(cs.subchains()[s].bodies[0]);
            dynamics::BodyPathState path(m, cs.cuts()[c].parentBody, from);
            dynamics::BodyKinematics kin = world;
            for (int k = cs.cuts()[c].parentBody; k != from; k = m.parent(k)) ++pathBodies;
            pathNs += medianOfCalls([&] { path.compute(d.q0.data(), d.v0.data(), kin); });
          }
      } else {
        dynamics::HybridDynamics part(m, cs, none, dist.owned);
        p = phaseMedians(part, [&] { part.accelerations(0.0, d.q0.data(), d.v0.data(), qdd.data()); });
      }
      worst = std::max(worst, p.total);
      std::fprintf(rcsv, "%s,%d,%d,%d,%d,%zu,%d,%d,%.0f,%.0f,%.0f,%.0f,%.0f,%.0f,%d\n", o.system.c_str(), n, np,
                   o.prefix ? 1 : 0, r, dist.owned.size(), bodies, relative, p.kinematics, p.baseState, p.sweep,
                   p.back, p.gather, pathNs, pathBodies);
    }
    std::fflush(rcsv);
    std::printf("%s %6d bodies N_P %3d: %3d subchains, %3d cuts; uncut %9.0f ns, direct solve %8.0f ns (%ld doubles), "
                "CG %8.0f ns (%.1f it); busiest rank's own work %8.0f ns\n",
                o.system.c_str(), n, np, ns, nc, uncut, directSolve, sumDoubles, cgSolve, cgIterations, worst);
    std::fflush(stdout);
  }
  std::fclose(rcsv);
  std::fclose(ccsv);
  std::fclose(scsv);
}

}  // namespace

int main(int argc, char** argv)
{
  cutjoint::ParallelSession session(&argc, &argv);
  const char* usage =
      "usage: %s phases --system chain|tree --bodies N [--max-ranks P] [--prefix 0|1] [--cg 0|1] [--out FILE] "
      "[--cuts-out FILE] [--solve-out FILE]\n";
  if (argc < 2 || std::string(argv[1]) != "phases" || session.size() != 1) {
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  Options o;
  const bool ok = bench::parseOptions(argc, argv, usage, [&o](const std::string& key, const std::string& value) {
    if (key == "--system") o.system = value;
    else if (key == "--bodies") o.bodies = std::atoi(value.c_str());
    else if (key == "--max-ranks") o.maxRanks = std::atoi(value.c_str());
    else if (key == "--prefix") o.prefix = std::atoi(value.c_str()) != 0;
    else if (key == "--cg") o.cg = std::atoi(value.c_str()) != 0;
    else if (key == "--out") o.out = value;
    else if (key == "--cuts-out") o.cutsOut = value;
    else if (key == "--solve-out") o.solveOut = value;
    else return false;
    return true;
  });
  if (!ok || (o.system != "chain" && o.system != "tree")) {
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  phases(o);
  return 0;
}
