// The sequential results of the paper's section III, reproduced.
//
//   catena-bench-paper fig4 [--min-bodies N] [--max-bodies N] [--descriptor jacobi,cut-blocks,rank-ldlt,eigen-cg]
//                      [--hybrid-cuts 4,16|none] [--out FILE]
//       Fig. 4: one evaluation along an RK4 trajectory for the chain of N = 2 ... 4096
//       bodies: state-space O(n), full descriptor (CG, zero-order hold, 1e-8;
//       Catena's Trilinos solver with point Jacobi, CUT BLOCKS and RANK LDLT, and a
//       lean Eigen Jacobi-CG: --descriptor picks among them, default all), and the
//       hybrid with 4 and 16 cuts (--hybrid-cuts; sparse direct and Trilinos Jacobi-CG).
//   catena-bench-paper iterations --bodies N [--steps S] [--speed W] [--holds 0,1,2]
//                      [--preconditioners jacobi,sgs,...] [--out FILE]
//       CG iterations per solve over S RK4 steps (default 10), full descriptor and 16
//       subchains, from rest (W = 0, default) or from random joint speeds of +-W rad/s.
//   catena-bench-paper branched --system star|tree --bodies N [--pattern FILE] [--out FILE]
//       Section III.C: a star (bodies 2..N on body 1) or a binary tree, per-evaluation
//       time and Gamma's size, fill and bandwidth with and without reverse Cuthill-McKee
//       (CG with Jacobi and with ILU(0), whose fill depends on the numbering).
//   catena-bench-paper solve [--bodies N] [--steps S] [--preconditioners jacobi,...] [--out FILE]
//       The cost of one solve of Gamma F_c = Psi alone, along the RK4 trajectory:
//       a 5-row Gamma (the 2-body chain cut at its joint: the fixed cost of a
//       solve) and the full descriptor of the N-body chain (default 32); the
//       median over the 4 S solves of S RK4 steps (default 10) after one step of
//       warm-up, and iterations per solve.
//
// Each mode appends CSV rows to FILE (default bench/results/paper-<mode>.csv).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "Bench_Args.hpp"
#include "Bench_Csv.hpp"
#include "Bench_Solvers.hpp"
#include "Bench_Systems.hpp"
#include "Bench_Trajectory.hpp"
#include "CutJoint_Parallel.hpp"
#include "Dynamics_Hybrid.hpp"
#include "Dynamics_Recursive.hpp"

using namespace catena;
using model::CutSet;

namespace {

constexpr int kSegments = 9;
constexpr double kSegmentSeconds = 10e-3;
// at most 0.18 s of the fall in all (calibration and 9 segments), so that
// every N is timed over a similar stretch of motion
constexpr int kMaxSegmentSteps = 16;

struct Options {
  int bodies = 1024, minBodies = 2, maxBodies = 4096, steps = 10;
  std::vector<std::string> descriptor = {"jacobi", "cut-blocks", "rank-ldlt", "eigen-cg"};
  std::vector<int> hybridCuts = {4, 16};
  double speed = bench::kReleasedFromRest;
  std::string out, system = "tree", pattern;
  std::vector<int> holds = {0, 1, 2};
  std::vector<std::string> preconditioners = {"jacobi"};
};

/// One evaluator timed along a trajectory: ns per evaluation, and the
/// solver's iterations per solve over the timed segments.
struct Measured {
  bench::Timing t;
  double iterationsPerSolve = 0.0, solveNs = 0.0;  ///< mean ns of a solve of Gamma F_c = Psi alone
  long long evaluations = 0;
};

Measured measure(const decks::Deck& d, dynamics::DynamicsEvaluator& e, bench::RecordingSolver* solver)
{
  bench::TrajectoryRun run(d, e);
  run.advanceSteps(1);  // the first solve starts from zero and builds the Tpetra objects
  const auto t0 = std::chrono::steady_clock::now();
  const int steps = run.calibrateSteps(kSegmentSeconds, 1, kMaxSegmentSteps);
  // evaluations of a tenth of a second or more (large descriptor systems) get 3 segments
  const bool slow = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > 0.4;
  if (solver) solver->clearRecord();
  const long long e0 = run.evaluations();
  Measured m;
  m.t = run.timeSegments(slow ? 3 : kSegments, steps);
  m.evaluations = run.evaluations() - e0;
  if (solver) {
    m.iterationsPerSolve = solver->meanIterations();
    m.solveNs = solver->meanSolveNs();
  }
  return m;
}

/// Gamma's size and shape for a cut set's current numbering.
struct GammaShape {
  int rows = 0, blocks = 0, bandwidth = 0;
  long long nonzeros = 0;
};

GammaShape shapeOf(const CutSet& cs)
{
  GammaShape g;
  g.rows = cs.rowCount();
  g.blocks = cs.blockCount();
  g.bandwidth = cs.bandwidth();
  const auto adj = cs.couplings();
  for (std::size_t a = 0; a < adj.size(); ++a)
    for (int b : adj[a]) g.nonzeros += static_cast<long long>(cs.cuts()[a].rows) * cs.cuts()[b].rows;
  return g;
}

std::vector<int> evenCuts(int n, int k)
{
  std::vector<int> joints;
  for (int i = 1; i <= k; ++i) joints.push_back(i * n / (k + 1));
  return joints;
}

// Fig. 4
void fig4(const Options& o)
{
  FILE* csv = bench::openCsv(o.out, "bodies,method,cuts,rows,solver,ns_per_eval_median,ns_per_eval_min,evaluations,iterations_per_solve");
  std::printf("%6s %-12s %5s %6s %-13s %14s %10s %12s\n", "bodies", "method", "cuts", "rows", "solver", "ns/eval", "iter/solve",
              "solve ns");
  auto report = [&](int n, const char* method, const CutSet* cs, const char* solver, const Measured& m) {
    const int cuts = cs ? static_cast<int>(cs->cuts().size()) : 0, rows = cs ? cs->rowCount() : 0;
    std::printf("%6d %-12s %5d %6d %-13s %14.0f %10.2f %12.0f\n", n, method, cuts, rows, solver, m.t.medianNs,
                m.iterationsPerSolve, m.solveNs);
    std::fprintf(csv, "%d,%s,%d,%d,%s,%.0f,%.0f,%lld,%.3f\n", n, method, cuts, rows, solver, m.t.medianNs, m.t.minNs,
                 m.evaluations, m.iterationsPerSolve);
    std::fflush(stdout);
    std::fflush(csv);
  };
  const auto wanted = [&o](const std::string& solver) {
    return std::find(o.descriptor.begin(), o.descriptor.end(), solver) != o.descriptor.end();
  };
  for (int n = o.minBodies; n <= o.maxBodies; n *= 2) {
    const decks::Deck d = bench::fig4Chain(n, bench::kReleasedFromRest);
    {
      dynamics::RecursiveDynamics rec(d.model);
      report(n, "state-space", nullptr, "-", measure(d, rec, nullptr));
    }
    {
      const CutSet cs = CutSet::all(d.model);
      // the paper's Jacobi-CG, then Catena's block Jacobi and rank LDL^T preconditioners
      for (const char* prec : {"jacobi", "cut-blocks", "rank-ldlt"}) {
        if (!wanted(prec)) continue;
        bench::TimedCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0),
                                     bench::solverLists("Pseudo Block CG", 0, 1e-8, prec));
        dynamics::HybridDynamics hyb(d.model, cs, solver);
        const std::string label = std::string("cg") + (prec[0] == 'j' ? "" : std::string("-") + prec);
        report(n, "descriptor", &cs, label.c_str(), measure(d, hyb, &solver));
      }
      if (wanted("eigen-cg")) {
        bench::EigenCgSolver lean;
        dynamics::HybridDynamics leanHyb(d.model, cs, lean);
        report(n, "descriptor", &cs, "eigen-cg", measure(d, leanHyb, &lean));
      }
    }
    for (int k : o.hybridCuts) {
      if (k >= n) continue;
      const CutSet cs = CutSet::joints(d.model, evenCuts(n, k));
      for (const char* type : {"Direct", "Pseudo Block CG"}) {
        bench::TimedCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0), bench::solverLists(type));
        dynamics::HybridDynamics hyb(d.model, cs, solver);
        report(n, "hybrid", &cs, type[0] == 'D' ? "direct" : "cg", measure(d, hyb, &solver));
      }
    }
  }
  std::fclose(csv);
}

// iterations per solve vs hold order and preconditioner
void iterations(const Options& o)
{
  const int n = o.bodies;
  const decks::Deck d = bench::fig4Chain(n, o.speed);
  const char* start = o.speed == 0.0 ? "rest" : "moving";
  FILE* csv = bench::openCsv(o.out, "bodies,start,method,cuts,rows,hold_order,preconditioner,t_end,solves,iterations_per_solve,max_iterations,ns_per_solve");
  for (const bool all : {true, false}) {
    if (!all && n <= 16) continue;
    const CutSet cs = all ? CutSet::all(d.model) : CutSet::joints(d.model, evenCuts(n, 15));
    for (const std::string& prec : o.preconditioners)
      for (int hold : o.holds) {
        bench::TimedCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0),
                                     bench::solverLists("Pseudo Block CG", hold, 1e-8, prec));
        dynamics::HybridDynamics hyb(d.model, cs, solver);
        bench::TrajectoryRun run(d, hyb);
        run.advanceSteps(1);  // the cold first solve is not a warm start
        solver.clearRecord();
        run.advanceSteps(o.steps);
        const char* method = all ? "descriptor" : "hybrid";
        std::printf("%5d bodies %-6s %-10s %4zu cuts hold %d %-9s: %zu solves, %7.2f iterations per solve (max %d), %9.0f ns per solve\n",
                    n, start, method, cs.cuts().size(), hold, prec.c_str(), solver.iterations().size(),
                    solver.meanIterations(), solver.maxIterations(), solver.meanSolveNs());
        std::fprintf(csv, "%d,%s,%s,%zu,%d,%d,%s,%.4f,%zu,%.3f,%d,%.0f\n", n, start, method, cs.cuts().size(), cs.rowCount(),
                     hold, prec.c_str(), run.time(), solver.iterations().size(), solver.meanIterations(),
                     solver.maxIterations(), solver.meanSolveNs());
        std::fflush(stdout);
        std::fflush(csv);
      }
  }
  std::fclose(csv);
}

// the cost of one solve alone: the fixed cost on a 5-row Gamma, and the descriptor
void solveCost(const Options& o)
{
  FILE* csv = bench::openCsv(o.out, "bodies,method,cuts,rows,solver,preconditioner,ns_per_solve_median,ns_per_solve_min,solves,iterations_per_solve");
  for (const int n : {2, o.bodies}) {
    const decks::Deck d = bench::fig4Chain(n, bench::kReleasedFromRest);
    const bool descriptor = n != 2;
    const CutSet cs = descriptor ? CutSet::all(d.model) : CutSet::joints(d.model, {1});
    const char* method = descriptor ? "descriptor" : "one cut";
    std::vector<std::pair<std::string, std::string>> runs = {{"Direct", "-"}};
    for (const std::string& p : o.preconditioners) runs.emplace_back("Pseudo Block CG", p);
    for (const auto& [type, prec] : runs) {
      bench::TimedCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0),
                                   bench::solverLists(type, 0, 1e-8, prec == "-" ? "jacobi" : prec));
      dynamics::HybridDynamics hyb(d.model, cs, solver);
      bench::TrajectoryRun run(d, hyb);
      run.advanceSteps(1);  // the first solve builds the Tpetra objects
      solver.clearRecord();
      run.advanceSteps(o.steps);
      std::vector<double> ns = solver.solveNs();
      std::sort(ns.begin(), ns.end());
      const double median = ns[ns.size() / 2];
      std::printf("%5d bodies %-10s %4zu cuts %5d rows %-15s %-9s: %9.0f ns per solve (min %.0f), %6.2f iterations per solve\n",
                  n, method, cs.cuts().size(), cs.rowCount(), type.c_str(), prec.c_str(), median, ns.front(),
                  solver.meanIterations());
      std::fprintf(csv, "%d,%s,%zu,%d,%s,%s,%.0f,%.0f,%zu,%.3f\n", n, method, cs.cuts().size(), cs.rowCount(),
                   type.c_str(), prec.c_str(), median, ns.front(), ns.size(), solver.meanIterations());
      std::fflush(stdout);
      std::fflush(csv);
    }
  }
  std::fclose(csv);
}

// the block pattern of Gamma, one row per coupled pair of cuts
void writePattern(const std::string& path, const std::string& label, const CutSet& cs)
{
  FILE* f = bench::openCsv(path, "ordering,row,rows,col,cols");
  const auto adj = cs.couplings();
  for (std::size_t a = 0; a < adj.size(); ++a)
    for (int b : adj[a])
      std::fprintf(f, "%s,%d,%d,%d,%d\n", label.c_str(), cs.cuts()[a].rowAdr, cs.cuts()[a].rows, cs.cuts()[b].rowAdr,
                   cs.cuts()[b].rows);
  std::fclose(f);
}

// section III.C: branched systems
void branched(const Options& o)
{
  const int n = o.bodies;
  const bool star = o.system == "star";
  if (!star && o.system != "tree") {
    std::fprintf(stderr, "--system must be star or tree, not '%s'\n", o.system.c_str());
    std::exit(2);
  }
  const decks::Deck d = bench::generatedSystem(star ? "Star" : "Tree", n, 2, bench::kReleasedFromRest);
  FILE* csv = bench::openCsv(o.out, "system,bodies,method,cuts,rows,ordering,blocks,nonzeros,bandwidth,solver,ns_per_eval_median,ns_per_eval_min,iterations_per_solve");
  auto report = [&](const char* method, const CutSet* cs, const char* ordering, const char* solver, const Measured* m) {
    const GammaShape g = cs ? shapeOf(*cs) : GammaShape{};
    const int cuts = cs ? static_cast<int>(cs->cuts().size()) : 0;
    std::printf("%-4s %5d %-12s %5d cuts %6d rows %-7s %8d blocks %9lld nnz bw %6d %-6s %12.0f ns/eval %8.2f it/solve\n",
                o.system.c_str(), n, method, cuts, g.rows, ordering, g.blocks, g.nonzeros, g.bandwidth, solver,
                m ? m->t.medianNs : 0.0, m ? m->iterationsPerSolve : 0.0);
    std::fprintf(csv, "%s,%d,%s,%d,%d,%s,%d,%lld,%d,%s,%.0f,%.0f,%.3f\n", o.system.c_str(), n, method, cuts, g.rows,
                 ordering, g.blocks, g.nonzeros, g.bandwidth, solver, m ? m->t.medianNs : 0.0, m ? m->t.minNs : 0.0,
                 m ? m->iterationsPerSolve : 0.0);
    std::fflush(stdout);
    std::fflush(csv);
  };
  auto timeWith = [&](const CutSet& cs, const char* type, const char* prec = "jacobi") {
    bench::TimedCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0), bench::solverLists(type, 0, 1e-8, prec));
    dynamics::HybridDynamics hyb(d.model, cs, solver);
    return measure(d, hyb, &solver);
  };
  {
    dynamics::RecursiveDynamics rec(d.model);
    const Measured m = measure(d, rec, nullptr);
    report("state-space", nullptr, "-", "-", &m);
  }
  // full descriptor: the natural (breadth-first) numbering, then RCM
  CutSet all = CutSet::all(d.model);
  if (!o.pattern.empty()) writePattern(o.pattern, "natural", all);
  report("descriptor", &all, "natural", "-", nullptr);
  // Jacobi-CG does not see the numbering; ILU(0) does (its fill depends on it)
  for (const bool rcm : {false, true}) {
    if (rcm) {
      all.orderReverseCuthillMcKee();
      if (!o.pattern.empty()) writePattern(o.pattern, "rcm", all);
    }
    const char* ordering = rcm ? "rcm" : "natural";
    if (rcm && star) {
      // a star's Gamma is dense: no numbering changes its fill or bandwidth
      report("descriptor", &all, ordering, "-", nullptr);
      continue;
    }
    const Measured jacobi = timeWith(all, "Pseudo Block CG");
    report("descriptor", &all, ordering, "cg", &jacobi);
    const Measured ilu = timeWith(all, "Pseudo Block CG", "riluk");
    report("descriptor", &all, ordering, "cg-riluk", &ilu);
  }
  // the hybrid with 3 and 15 cuts (4 and 16 subchains). A star's satellites
  // can only be cut off one by one: the hub's subchain keeps the rest.
  for (int k : {3, 15}) {
    if (k >= n - 1) continue;
    std::vector<int> joints;
    for (int i = 0; i < k; ++i) joints.push_back(1 + i * (n - 1) / k);
    CutSet cs = star ? CutSet::joints(d.model, joints) : CutSet::balanced(d.model, k + 1);
    report("hybrid", &cs, "natural", "-", nullptr);
    cs.orderReverseCuthillMcKee();
    for (const char* type : {"Direct", "Pseudo Block CG"}) {
      const Measured m = timeWith(cs, type);
      report("hybrid", &cs, "rcm", type[0] == 'D' ? "direct" : "cg", &m);
    }
  }
  std::fclose(csv);
}

template <class T>
std::vector<T> listOf(const std::string& s)
{
  std::vector<T> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if constexpr (std::is_same_v<T, int>) v.push_back(std::atoi(item.c_str()));
    else v.push_back(item);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv)
{
  cutjoint::ParallelSession session(&argc, &argv);
  const char* usage = "usage: %s fig4|iterations|branched|solve [--bodies N] [--min-bodies N] [--max-bodies N] [--descriptor jacobi,...] [--hybrid-cuts 4,16|none] [--steps S] [--speed W] [--holds 0,1,2] "
                      "[--preconditioners jacobi,...] [--system star|tree] [--pattern FILE] [--out FILE]\n";
  if (argc < 2) {
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  Options o;
  o.out = "bench/results/paper-" + mode + ".csv";
  if (mode == "solve") o.bodies = 32;
  const bool ok = bench::parseOptions(argc, argv, usage, [&o](const std::string& key, const std::string& value) {
    if (key == "--bodies") o.bodies = std::atoi(value.c_str());
    else if (key == "--min-bodies") o.minBodies = std::atoi(value.c_str());
    else if (key == "--max-bodies") o.maxBodies = std::atoi(value.c_str());
    else if (key == "--descriptor") o.descriptor = listOf<std::string>(value);
    else if (key == "--hybrid-cuts") o.hybridCuts = value == "none" ? std::vector<int>{} : listOf<int>(value);
    else if (key == "--steps") o.steps = std::atoi(value.c_str());
    else if (key == "--speed") o.speed = std::atof(value.c_str());
    else if (key == "--holds") o.holds = listOf<int>(value);
    else if (key == "--preconditioners") o.preconditioners = listOf<std::string>(value);
    else if (key == "--system") o.system = value;
    else if (key == "--pattern") o.pattern = value;
    else if (key == "--out") o.out = value;
    else return false;
    return true;
  });
  if (!ok) return 2;
  if (mode == "fig4") fig4(o);
  else if (mode == "iterations") iterations(o);
  else if (mode == "branched") branched(o);
  else if (mode == "solve") solveCost(o);
  else {
    std::fprintf(stderr, "unknown mode '%s'\n", mode.c_str());
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  return 0;
}
