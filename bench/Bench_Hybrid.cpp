// The hybrid method on the paper's Fig. 4 chain.
//
//   catena-bench-hybrid cuts  [--bodies N] [--out FILE]   cost per evaluation vs number of cuts (one rank)
//   mpirun -np P catena-bench-hybrid ranks [--bodies N] [--out FILE]
//                         one evaluation with P subchains on P ranks vs the uncut chain on one rank
//   catena-bench-hybrid holds [--bodies N] [--out FILE]  Belos iterations per solve for hold orders 0, 1, 2
//
// Each mode appends CSV rows to FILE (default bench/results/hybrid-<mode>.csv).
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <Teuchos_ParameterList.hpp>

#include "Bench_Fig4Chain.hpp"
#include "Bench_Timing.hpp"
#include "CutJoint_Parallel.hpp"
#include "CutJoint_Solver.hpp"
#include "Decks_Deck.hpp"
#include "Dynamics_Integrator.hpp"
#include "Dynamics_Recursive.hpp"

using namespace catena;

namespace {

struct Solver {
  Teuchos::ParameterList linear, prec;
  Solver(const std::string& type, int hold = 1, double tol = 1e-10)
  {
    linear.set("Solver Type", type);
    linear.set("Hold Order", hold);
    linear.set("Convergence Tolerance", tol);
    linear.set("Maximum Iterations", 5000);
    prec.set("Type", std::string("RELAXATION"));
    prec.set("relaxation: type", std::string("Jacobi"));
  }
};

FILE* openCsv(const std::string& path, const char* header)
{
  FILE* f = std::fopen(path.c_str(), "a");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::exit(1);
  }
  if (std::ftell(f) == 0) std::fprintf(f, "%s\n", header);
  return f;
}

// per-evaluation cost with k evenly spaced cuts, one rank
void cuts(int n, const std::string& out, const cutjoint::ParallelSession& session)
{
  const decks::Deck d = bench::fig4Chain(n);
  FILE* csv = openCsv(out, "bodies,cuts,solver,ns_per_eval_median,ns_per_eval_min,ratio_to_uncut");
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
      Solver s(type);
      cutjoint::TrilinosCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0), s.linear, s.prec);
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
void ranks(int n, const std::string& out, const cutjoint::ParallelSession& session)
{
  const decks::Deck d = bench::fig4Chain(n);
  std::vector<double> qdd(d.model.nv());
  double uncut = 0.0;
  if (session.rank() == 0) {
    dynamics::RecursiveDynamics rec(d.model);
    uncut = bench::timeCall([&] { rec.accelerations(0, d.q0.data(), d.v0.data(), qdd.data()); }).medianNs;
  }
  const model::CutSet cs = model::CutSet::balanced(d.model, session.size());
  const cutjoint::Distribution dist = cutjoint::distribute(cs, session.size(), session.rank());
  Solver s("Direct");
  cutjoint::TrilinosCutSolver solver(cs, dist.ownerOfCut, s.linear, s.prec);
  dynamics::HybridDynamics hyb(d.model, cs, solver, dist.owned, session.summer());
  // every rank runs the same number of calls: the evaluation is collective
  const bench::Timing t = bench::timeCall([&] { hyb.accelerations(0, d.q0.data(), d.v0.data(), qdd.data()); }, 21, 0.0);
  std::vector<double> med = {t.medianNs};
  session.sum(med);  // keep ranks in step; rank 0 reports its own timing
  if (session.rank() == 0) {
    FILE* csv = openCsv(out, "bodies,ranks,cuts,ns_uncut_1rank,ns_hybrid,speedup");
    std::printf("%d bodies: uncut 1 rank %.0f ns, hybrid %d ranks (%zu cuts) %.0f ns, speedup %.2f\n", n, uncut,
                session.size(), cs.cuts().size(), t.medianNs, uncut / t.medianNs);
    std::fprintf(csv, "%d,%d,%zu,%.0f,%.0f,%.3f\n", n, session.size(), cs.cuts().size(), uncut, t.medianNs,
                 uncut / t.medianNs);
    std::fclose(csv);
  }
}

// iterations per solve along a trajectory for hold orders 0, 1, 2 (full descriptor and 8 subchains)
void holds(int n, const std::string& out, const cutjoint::ParallelSession& session)
{
  const decks::Deck d = bench::fig4Chain(n);
  FILE* csv = openCsv(out, "bodies,cuts,hold_order,solves,iterations_per_solve");
  for (const bool all : {true, false}) {
    const model::CutSet cs = all ? model::CutSet::all(d.model) : model::CutSet::balanced(d.model, 8);
    for (int hold : {0, 1, 2}) {
      Solver s("Pseudo Block CG", hold, 1e-8);
      cutjoint::TrilinosCutSolver solver(cs, std::vector<int>(cs.cuts().size(), 0), s.linear, s.prec);
      dynamics::HybridDynamics hyb(d.model, cs, solver);
      dynamics::IntegratorOptions io;
      io.method = dynamics::IntegratorOptions::Method::RungeKutta4;
      io.timeStep = 1e-3;
      dynamics::Integrator integ(d.model, hyb, io);
      std::vector<double> x = d.q0;
      x.insert(x.end(), d.v0.begin(), d.v0.end());
      double t = 0.0;
      integ.advance(t, x, 0.1);
      const auto& st = solver.stats();
      const double per = double(st.totalIterations) / double(st.solves);
      std::printf("%d bodies, %zu cuts, hold %d: %lld solves, %.2f iterations per solve\n", n, cs.cuts().size(),
                  hold, st.solves, per);
      std::fprintf(csv, "%d,%zu,%d,%lld,%.3f\n", n, cs.cuts().size(), hold, st.solves, per);
    }
  }
  std::fclose(csv);
}

}  // namespace

int main(int argc, char** argv)
{
  cutjoint::ParallelSession session(&argc, &argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s cuts|ranks|holds [--bodies N] [--out FILE]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  int n = 1024;
  std::string out = "bench/results/hybrid-" + mode + ".csv";
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--bodies")) n = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
  }
  if (mode == "cuts") cuts(n, out, session);
  else if (mode == "ranks") ranks(n, out, session);
  else if (mode == "holds") holds(n, out, session);
  else {
    std::fprintf(stderr, "unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  return 0;
}
