// The hybrid method on the paper's Fig. 4 chain.
//
//   catena-bench-hybrid cuts  [--bodies N] [--out FILE]   cost per evaluation vs number of cuts (one rank)
//   mpirun -np P catena-bench-hybrid ranks [--bodies N] [--handle-cost H] [--pose-cost P] [--relative-poses 0|1]
//                                          [--state distributed|replicated] [--prefix 0|1] [--direct NAME]
//                                          [--out FILE] [--phases-out FILE]
//                         one evaluation and one RK4 step with P subchains on P ranks vs the uncut chain
//                         on one rank, and where each rank's time goes (PHASES FILE); --relative-poses 1
//                         sweeps every subchain it can in its base's frame (default: where
//                         HybridDynamics' costs say); --state replicated gives every rank the whole
//                         state (as with loop joints), each forming its base's parent's state itself;
//                         --prefix 0 sends the parents' states hop by hop instead of by the link's
//                         parallel prefix, --direct "Summed LDLT" sums Gamma on every rank instead of
//                         eliminating it over the ranks (bench/README.md, "Scale-out")
//
// (Iterations per solve vs hold order and preconditioner: catena-bench-paper iterations.)
// Each mode appends CSV rows to FILE (default bench/results/hybrid-<mode>.csv).
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "Bench_Csv.hpp"
#include "Bench_Solvers.hpp"
#include "Bench_Systems.hpp"
#include "Bench_Timing.hpp"
#include "CutJoint_Parallel.hpp"
#include "CutJoint_Solver.hpp"
#include "Decks_Deck.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_Recursive.hpp"
#include "Dynamics_StatePartition.hpp"

using namespace catena;

namespace {

// per-evaluation cost with k evenly spaced cuts, one rank
void cuts(int n, const std::string& out, const cutjoint::ParallelSession& session)
{
  const decks::Deck d = bench::fig4Chain(n);
  FILE* csv = bench::openCsv(out, "bodies,cuts,solver,ns_per_eval_median,ns_per_eval_min,ratio_to_uncut");
  std::vector<double> qdd(d.model.nv());
  dynamics::RecursiveDynamics rec(d.model);
  const bench::Timing base = bench::timeCall([&] { rec.accelerations(0, d.q0.data(), d.v0.data(), qdd.data()); });
  std::printf("%6s %5s %-10s %14s %10s\n", "bodies", "cuts", "solver", "ns/eval", "vs uncut");
  std::printf("%6d %5d %-10s %14.0f %10.2f\n", n, 0, "-", base.medianNs, 1.0);
  std::fprintf(csv, "%d,0,none,%.0f,%.0f,1.0\n", n, base.medianNs, base.minNs);
  for (int k : {1, 2, 4, 8, 16, 32, 64}) {
    if (k >= n) break;
    std::vector<int> joints;
    for (int i = 1; i <= k; ++i) joints.push_back(i * n / (k + 1));
    const model::CutSet cs = model::CutSet::joints(d.model, joints);
    for (const char* type : {"Direct", "Pseudo Block CG"}) {
      const bench::SolverLists s = bench::solverLists(type, 1, 1e-10);
      cutjoint::TrilinosCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0), s.linear, s.prec, session.comm());
      dynamics::HybridDynamics hyb(d.model, cs, solver);
      const bench::Timing t = bench::timeCall([&] { hyb.accelerations(0, d.q0.data(), d.v0.data(), qdd.data()); });
      std::printf("%6d %5d %-10s %14.0f %10.2f\n", n, k, type[0] == 'D' ? "direct" : "cg", t.medianNs, t.medianNs / base.medianNs);
      std::fprintf(csv, "%d,%d,%s,%.0f,%.0f,%.3f\n", n, k, type[0] == 'D' ? "direct" : "cg", t.medianNs, t.minNs,
                   t.medianNs / base.medianNs);
    }
  }
  std::fclose(csv);
}

// P balanced subchains on P ranks vs the uncut chain on one rank
/// One fixed RK4 step of 10 us from (t, x), as `catena run` takes it.
dynamics::IntegratorOptions rk4Step()
{
  dynamics::IntegratorOptions o;
  o.method = dynamics::IntegratorOptions::Method::RungeKutta4;
  o.timeStep = 1e-5;
  return o;
}

void ranks(int n, double handleCost, double poseCost, bool relative, bool distributed, bool prefix,
           const std::string& direct, const std::string& out, const std::string& phasesOut,
           const cutjoint::ParallelSession& session)
{
  const decks::Deck d = bench::fig4Chain(n);
  std::vector<double> qdd(d.model.nv());
  std::vector<double> x0 = d.q0;
  x0.insert(x0.end(), d.v0.begin(), d.v0.end());
  // the uncut chain on rank 0 alone: the other ranks sleep meanwhile (a
  // rank polling in MPI slowed this baseline by up to 30 % on 2 cores)
  double uncut = 0.0, uncutStep = 0.0;
  if (session.rank() == 0) {
    dynamics::RecursiveDynamics rec(d.model);
    // the first timing of a process runs cold (clock ramp, first touches):
    // up to 25 % slower than the second, which is the one kept
    for (int pass = 0; pass < 2; ++pass)
      uncut = bench::timeCall([&] { rec.accelerations(0, d.q0.data(), d.v0.data(), qdd.data()); }).medianNs;
    dynamics::Integrator serial(d.model, rec, rk4Step());
    std::vector<double> x = x0;
    double t = 0.0;
    uncutStep = bench::timeCall([&] { serial.advance(t, x, t + 1e-5); }).medianNs;
  }
  session.quietBarrier();
  const model::CutSet cs = model::CutSet::balanced(d.model, session.size(), handleCost, poseCost);
  const cutjoint::Distribution dist = cutjoint::distribute(cs, session.size(), session.rank());
  bench::SolverLists s = bench::solverLists("Direct");
  s.linear.set("Direct Solver", direct);
  cutjoint::TrilinosCutSolver solver(cs, dist.ownerOfCut, s.linear, s.prec, session.comm());
  cutjoint::ExchangeOptions exchange;
  exchange.parallelPrefix = prefix;
  dynamics::HybridOptions options;
  options.distributedState = distributed;
  options.alwaysRelativePoses = relative;
  dynamics::HybridDynamics hyb(d.model, cs, solver, dist.owned, session.exchange(cs, dist, exchange), options);
  // every rank runs the same number of calls: the evaluation is collective
  const bench::Timing t = bench::timeCall([&] { hyb.accelerations(0, d.q0.data(), d.v0.data(), qdd.data()); }, 21, 0.0);
  // one RK4 step, each rank integrating its share of the state
  double hybridStep = 0.0;
  {
    const dynamics::StatePartition share = hyb.distributedState() ? dynamics::StatePartition(d.model, hyb.ownedBodies())
                                                                  : dynamics::StatePartition(d.model);
    dynamics::Integrator parallel(d.model, hyb, rk4Step(), share, [&](double v) { return session.max(v); });
    std::vector<double> x(share.size());
    share.gather(d.q0.data(), d.v0.data(), x.data());
    double ts = 0.0;
    hybridStep = bench::timeCall([&] { parallel.advance(ts, x, ts + 1e-5); }, 21, 0.0).medianNs;
  }
  // where each rank's time goes: the phases of 200 more calls
  hyb.setPhaseTiming(true);
  for (int i = 0; i < 200; ++i) hyb.accelerations(0, d.q0.data(), d.v0.data(), qdd.data());
  const dynamics::HybridPhaseTimes& ph = hyb.phaseTimes();
  const int np = session.size(), me = session.rank();
  constexpr int kPhases = 6;
  std::vector<double> phases(kPhases * np, 0.0);
  const double perCall = 1.0 / static_cast<double>(ph.calls);
  const double mine[kPhases] = {ph.kinematicsNs, ph.baseStateNs,        ph.sweepNs,
                                ph.solveNs,      ph.backSubstitutionNs, ph.gatherNs};
  for (int i = 0; i < kPhases; ++i) phases[kPhases * me + i] = mine[i] * perCall;
  session.sum(phases);
  std::vector<double> framed(np, 0.0);  // subchains whose poses each rank forms relative to their base
  framed[me] = hyb.relativePoseSubchains();
  session.sum(framed);
  std::vector<double> med = {t.medianNs};
  session.sum(med);  // keep ranks in step; rank 0 reports its own timing
  if (session.rank() == 0) {
    const char* state = hyb.distributedState() ? "distributed" : "replicated";
    FILE* ph = bench::openCsv(phasesOut, "bodies,ranks,state,pose_cost,relative_poses,rank,bodies_on_rank,relative_pose_subchains,"
                                         "kinematics_ns,base_state_ns,sweep_ns,solve_ns,backsub_ns,gather_ns");
    for (int r = 0; r < np; ++r) {
      const double* p = phases.data() + kPhases * r;
      std::printf("  rank %d [ns]: kinematics %.0f, base state %.0f, sweep %.0f, solve %.0f, back-substitution %.0f, "
                  "gather %.0f\n",
                  r, p[0], p[1], p[2], p[3], p[4], p[5]);
      std::size_t bodies = 0;
      for (int s : cutjoint::distribute(cs, np, r).owned) bodies += cs.subchains()[s].bodies.size();
      std::fprintf(ph, "%d,%d,%s,%.2f,%d,%d,%zu,%d,%.0f,%.0f,%.0f,%.0f,%.0f,%.0f\n", n, np, state, poseCost, relative ? 1 : 0, r, bodies,
                   static_cast<int>(framed[r]), p[0], p[1], p[2], p[3], p[4], p[5]);
    }
    std::fclose(ph);
    FILE* csv = bench::openCsv(out, "bodies,ranks,cuts,state,handle_cost,pose_cost,relative_poses,tip_bodies,ns_uncut_1rank,"
                                    "ns_hybrid,speedup,ns_step_uncut_1rank,ns_step_hybrid,step_speedup,prefix,direct_solver");
    const std::size_t tip = cs.subchains().back().bodies.size();
    std::printf("%d bodies: uncut 1 rank %.0f ns, hybrid %d ranks (%zu cuts, state %s, handle cost %.2f, pose cost %.2f, "
                "%zu bodies in the tip subchain%s) %.0f ns, speedup %.2f; RK4 step %.0f vs %.0f ns, speedup %.2f\n",
                n, uncut, session.size(), cs.cuts().size(), state, handleCost, poseCost, tip,
                relative ? ", relative poses" : "", t.medianNs, uncut / t.medianNs, uncutStep, hybridStep,
                uncutStep / hybridStep);
    std::fprintf(csv, "%d,%d,%zu,%s,%.2f,%.2f,%d,%zu,%.0f,%.0f,%.3f,%.0f,%.0f,%.3f,%d,%s\n", n, session.size(), cs.cuts().size(),
                 state, handleCost, poseCost, relative ? 1 : 0, tip, uncut, t.medianNs, uncut / t.medianNs, uncutStep,
                 hybridStep, uncutStep / hybridStep, prefix ? 1 : 0, direct.c_str());
    std::fclose(csv);
  }
}

}  // namespace

int main(int argc, char** argv)
{
  cutjoint::ParallelSession session(&argc, &argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s cuts|ranks [--bodies N] [--out FILE]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  int n = 1024;
  double handleCost = model::CutSet::kHandleCost, poseCost = -1.0;
  bool relative = false, distributed = true, prefix = true;
  std::string direct = "Sparse LDLT";
  std::string out = "bench/results/hybrid-" + mode + ".csv", phasesOut = "bench/results/hybrid-ranks-phases.csv";
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--bodies")) n = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    else if (!std::strcmp(argv[i], "--handle-cost")) handleCost = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--pose-cost")) poseCost = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--relative-poses")) relative = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--phases-out")) phasesOut = argv[i + 1];
    else if (!std::strcmp(argv[i], "--state")) distributed = std::strcmp(argv[i + 1], "replicated") != 0;
    else if (!std::strcmp(argv[i], "--prefix")) prefix = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--direct")) direct = argv[i + 1];
  }
  // the driver's defaults: with the state distributed the distal rank waits
  // for its base's parent's state while the proximal one forms it, and the
  // balance does not move; with it on every rank, the distal rank forms it
  if (poseCost < 0.0) poseCost = distributed ? 0.0 : model::CutSet::kPoseCost;
  if (mode == "cuts") cuts(n, out, session);
  else if (mode == "ranks") ranks(n, handleCost, poseCost, relative, distributed, prefix, direct, out, phasesOut, session);
  else {
    std::fprintf(stderr, "unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  return 0;
}
