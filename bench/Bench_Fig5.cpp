// The paper's Fig. 5: CPU time of one evaluation vs the number of processors
// N_P, for the hybrid (N_P subchains) and the full descriptor (every joint
// cut, the bodies dealt out to N_P processors), Jacobi-CG, zero-order hold,
// tolerance 1e-8.
//
//   catena-bench-fig5 phases --bodies N [--max-ranks P] [--out FILE] [--ranks-out FILE]
//       The data of the emulation (bench/emulate_fig5.py), measured on one process:
//       per N_P, the phases of an evaluation along an RK4 trajectory with every
//       subchain swept here (the solve's time and iterations); and, for each
//       emulated rank, what it sweeps (HybridDynamics with that rank's subchains
//       and no solve, at the deck's state).
//   mpirun -np P catena-bench-fig5 measure --bodies N [--steps S] [--out FILE]
//       The same two methods run on P MPI ranks along a trajectory.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "Bench_Args.hpp"
#include "Bench_Csv.hpp"
#include "Bench_Solvers.hpp"
#include "Bench_Systems.hpp"
#include "Bench_Timing.hpp"
#include "Bench_Trajectory.hpp"
#include "CutJoint_Parallel.hpp"
#include "Dynamics_Hybrid.hpp"

using namespace catena;
using model::CutSet;

namespace {

struct Options {
  int bodies = 32, maxRanks = 64, steps = 4;
  std::string out, ranksOut = "bench/results/fig5-ranks.csv";
};

CutSet cutSetFor(const std::string& method, const model::Model& m, int np)
{
  return method == "hybrid" ? CutSet::balanced(m, np) : CutSet::all(m);
}

void phases(const Options& o)
{
  const int n = o.bodies;
  const decks::Deck d = bench::fig4Chain(n, bench::kReleasedFromRest);
  FILE* csv = bench::openCsv(o.out, "bodies,method,np,cuts,rows,evaluations,ns_per_eval,kinematics_ns,sweep_ns,solve_ns,"
                                    "backsub_ns,gather_ns,iterations_per_solve,gather_doubles");
  FILE* rcsv = bench::openCsv(o.ranksOut, "bodies,method,np,rank,subchains,bodies_on_rank,kinematics_ns,sweep_ns,backsub_ns,gather_ns");
  std::vector<double> qdd(d.model.nv());
  for (const std::string method : {"hybrid", "descriptor"}) {
    std::string wholeRow;  // the descriptor's cut set, and so its one-process run, is the same for every N_P
    for (int np = 1; np <= std::min(o.maxRanks, n); np *= 2) {
      const CutSet cs = cutSetFor(method, d.model, np);
      if (method == "hybrid" || wholeRow.empty()) {
        // the whole evaluation on one process, along a trajectory
        bench::TimedCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0), bench::solverLists("Pseudo Block CG"));
        dynamics::HybridDynamics hyb(d.model, cs, solver);
        bench::TrajectoryRun run(d, hyb);
        run.advanceSteps(1);
        const int steps = run.calibrateSteps(20e-3, 2, 32);  // at most 0.13 s of motion: see Bench_Paper.cpp
        solver.clearRecord();
        hyb.setPhaseTiming(true);
        const bench::Timing whole = run.timeSegments(3, steps);
        const dynamics::HybridPhaseTimes p = hyb.phaseTimes();
        const double calls = std::max(1.0, double(p.calls));
        // HybridDynamics' packets, all ranks together: qdd, F_c, each cut
        // joint's two shares (the driving forces only with specified motion)
        long gatherDoubles = d.model.nv() + cs.rowCount();
        for (const model::CutJoint& c : cs.cuts()) gatherDoubles += c.isLoop() ? 0 : 2 * d.model.vNum(c.joint);
        char row[512];
        std::snprintf(row, sizeof row, "%zu,%d,%lld,%.0f,%.0f,%.0f,%.0f,%.0f,%.0f,%.3f,%ld", cs.cuts().size(),
                      cs.rowCount(), p.calls, whole.medianNs, p.kinematicsNs / calls, p.sweepNs / calls,
                      p.solveNs / calls, p.backSubstitutionNs / calls, p.gatherNs / calls, solver.meanIterations(),
                      gatherDoubles);
        wholeRow = row;
        std::printf("%5d bodies %-10s N_P %3d: %10.0f ns/eval = kin %8.0f + sweep %8.0f + solve %10.0f (%6.2f it) + back %7.0f + gather %7.0f\n",
                    n, method.c_str(), np, whole.medianNs, p.kinematicsNs / calls, p.sweepNs / calls,
                    p.solveNs / calls, solver.meanIterations(), p.backSubstitutionNs / calls, p.gatherNs / calls);
        std::fflush(stdout);
      }
      std::fprintf(csv, "%d,%s,%d,%s\n", n, method.c_str(), np, wholeRow.c_str());
      std::fflush(csv);
      // what each emulated rank sweeps: its subchains, no solve
      bench::NoCutSolve none;
      for (int r = 0; r < np; ++r) {
        const cutjoint::Distribution dist = cutjoint::distribute(cs, np, r);
        int bodies = 0;
        for (int s : dist.owned) bodies += static_cast<int>(cs.subchains()[s].bodies.size());
        if (dist.owned.empty()) continue;  // HybridDynamics reads an empty list as "all"
        dynamics::HybridDynamics part(d.model, cs, none, dist.owned);
        part.setPhaseTiming(true);
        bench::timeCall([&] { part.accelerations(0.0, d.q0.data(), d.v0.data(), qdd.data()); }, 7, 1e-3);
        const dynamics::HybridPhaseTimes& q = part.phaseTimes();
        const double c = std::max(1.0, double(q.calls));
        std::fprintf(rcsv, "%d,%s,%d,%d,%zu,%d,%.0f,%.0f,%.0f,%.0f\n", n, method.c_str(), np, r, dist.owned.size(),
                     bodies, q.kinematicsNs / c, q.sweepNs / c, q.backSubstitutionNs / c, q.gatherNs / c);
      }
      std::fflush(rcsv);
    }
  }
  std::fclose(csv);
  std::fclose(rcsv);
}

void measure(const Options& o, const cutjoint::ParallelSession& session)
{
  const int n = o.bodies, np = session.size();
  const decks::Deck d = bench::fig4Chain(n, bench::kReleasedFromRest);
  FILE* csv = session.rank() == 0
                  ? bench::openCsv(o.out, "bodies,method,ranks,cuts,rows,steps,ns_per_eval_median,ns_per_eval_min,iterations_per_solve")
                  : nullptr;
  for (const std::string method : {"hybrid", "descriptor"}) {
    const CutSet cs = cutSetFor(method, d.model, np);
    const cutjoint::Distribution dist = cutjoint::distribute(cs, np, session.rank());
    bench::TimedCutSolver solver(cs, dist.ownerOfCut, bench::solverLists("Pseudo Block CG"));
    cutjoint::ExchangeOptions gatherOnly;  // the replicated exchange the emulation models
    gatherOnly.pointToPoint = false;
    dynamics::HybridDynamics hyb(d.model, cs, solver, dist.owned, session.exchange(cs, dist, gatherOnly));
    bench::TrajectoryRun run(d, hyb);
    run.advanceSteps(1);
    solver.clearRecord();
    // every rank runs the same steps: evaluations are collective
    const bench::Timing t = run.timeSegments(5, o.steps);
    if (csv) {
      std::printf("%5d bodies %-10s on %d ranks (%zu cuts): %10.0f ns/eval, %.2f iterations per solve\n", n,
                  method.c_str(), np, cs.cuts().size(), t.medianNs, solver.meanIterations());
      std::fprintf(csv, "%d,%s,%d,%zu,%d,%d,%.0f,%.0f,%.3f\n", n, method.c_str(), np, cs.cuts().size(), cs.rowCount(),
                   o.steps, t.medianNs, t.minNs, solver.meanIterations());
      std::fflush(csv);
    }
  }
  if (csv) std::fclose(csv);
}

}  // namespace

int main(int argc, char** argv)
{
  cutjoint::ParallelSession session(&argc, &argv);
  const char* usage = "usage: %s phases|measure --bodies N [--max-ranks P] [--steps S] [--out FILE] [--ranks-out FILE]\n";
  if (argc < 2) {
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  Options o;
  o.out = "bench/results/fig5-" + mode + ".csv";
  const bool ok = bench::parseOptions(argc, argv, usage, [&o](const std::string& key, const std::string& value) {
    if (key == "--bodies") o.bodies = std::atoi(value.c_str());
    else if (key == "--max-ranks") o.maxRanks = std::atoi(value.c_str());
    else if (key == "--steps") o.steps = std::atoi(value.c_str());
    else if (key == "--out") o.out = value;
    else if (key == "--ranks-out") o.ranksOut = value;
    else return false;
    return true;
  });
  if (!ok) return 2;
  if (mode == "phases" && session.size() == 1) phases(o);
  else if (mode == "measure") measure(o, session);
  else {
    std::fprintf(stderr, mode == "phases" ? "phases runs on one process\n" : "unknown mode\n");
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  return 0;
}
