// The O(n) recursion on the paper's Fig. 4 chain (identical unit bodies,
// arbitrarily oriented revolute joints) for N = 2 ... 4096: ns per call and
// per body, to show the cost is linear. Writes bench/results/recursion.csv.
//
//   catena-bench-recursion [--out FILE] [--max-bodies N] [--method recursive|mass-matrix|passes]
//
// --method passes times the passes of the recursion one by one (full
// kinematics, the poses-and-twists-only kinematics that a distal MPI rank
// forms for the proximal bodies, applied loads, triangularization,
// back-substitution, the poses relative to a floating base and the rest of
// the kinematics from given poses): the per-body costs behind CutSet's handle
// and pose costs and HybridDynamics' choice of relative poses
// (bench/README.md, "Two ranks vs one").
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>

#include "Bench_Systems.hpp"
#include "Bench_Timing.hpp"
#include "Decks_Deck.hpp"
#include "Dynamics_RelativePoses.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_PathState.hpp"
#include "Dynamics_Recursive.hpp"

using namespace catena;

namespace {

int passes(const std::string& out, int maxBodies)
{
  FILE* csv = std::fopen(out.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 1;
  }
  std::fprintf(csv, "bodies,pass,ns_per_body_median,ns_per_body_min\n");
  std::printf("%7s %-22s %10s %10s\n", "bodies", "pass", "ns/body", "min");
  for (int n = 64; n <= maxBodies; n *= 4) {
    const decks::Deck deck = bench::fig4Chain(n);
    const model::Model& m = deck.model;
    const double* q = deck.q0.data();
    const double* v = deck.v0.data();
    dynamics::SubchainData d(m, m.subchains()[0]);
    dynamics::BodyKinematics kin(m.nbody());
    dynamics::AppliedLoads loads(m.nbody(), m.nv());
    dynamics::computeKinematics(m, q, v, d, kin, dynamics::kAllKinematics);
    dynamics::evaluateAppliedLoads(m, 0.0, q, v, kin, loads);
    auto row = [&](const char* name, auto&& f) {
      const bench::Timing t = bench::timeCall(f);
      std::printf("%7d %-22s %10.1f %10.1f\n", n, name, t.medianNs / n, t.minNs / n);
      std::fprintf(csv, "%d,%s,%.2f,%.2f\n", n, name, t.medianNs / n, t.minNs / n);
    };
    row("kinematics", [&] { dynamics::computeKinematics(m, q, v, d, kin, dynamics::kAllKinematics); });
    row("poses and twists", [&] { dynamics::computeKinematics(m, q, v, d, kin, dynamics::kFormPoses | dynamics::kTwists); });
    row("applied loads", [&] { dynamics::evaluateAppliedLoads(m, 0.0, q, v, kin, loads); });
    // the triangularization accumulates into I-hat and F-hat: each timed
    // call starts from the kinematics' values, so both are timed together
    row("kinematics+triangular", [&] {
      dynamics::computeKinematics(m, q, v, d, kin, dynamics::kAllKinematics);
      dynamics::triangularizeTipToBase(m, 0.0, loads, kin, d);
    });
    row("back-substitution", [&] { dynamics::solveBaseToTip(m, 0.0, d); });
    // a floating-base subchain's poses relative to its base, and the rest
    // of its kinematics in world from the poses (all bodies but the first,
    // cut off at joint 1)
    const model::CutSet cut = model::CutSet::joints(m, {1});
    dynamics::SubchainData f(m, cut.subchains()[1]);
    dynamics::BodyKinematics rel(m.nbody());
    row("relative poses", [&] { dynamics::computeRelativePoses(m, q, v, f, rel); });
    row("kinematics given poses", [&] { dynamics::computeKinematics(m, q, v, d, kin, dynamics::kTwists | dynamics::kGeometry | dynamics::kMotion); });
    // the halves of it a subchain in its base's frame runs before and after
    // the base's state arrives (Dynamics_RelativePoses.hpp)
    row("geometry given poses", [&] { dynamics::computeKinematics(m, q, v, d, kin, dynamics::kGeometry); });
    row("motion given poses", [&] { dynamics::computeKinematics(m, q, v, d, kin, dynamics::kTwists | dynamics::kMotion); });
    // the tip's world state alone, in eight lanes (Dynamics_PathState.hpp):
    // what a distal process forms of the proximal subchain
    dynamics::BodyPathState tip(m, m.nbody() - 1);
    row("tip state", [&] { tip.compute(q, v, kin); });
    std::fflush(stdout);
  }
  std::fclose(csv);
  return 0;
}

}  // namespace

int main(int argc, char** argv)
{
  std::string out = "bench/results/recursion.csv", method = "recursive";
  int maxBodies = 4096;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--max-bodies") && i + 1 < argc) maxBodies = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--method") && i + 1 < argc) method = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--out FILE] [--max-bodies N] [--method recursive|mass-matrix|passes]\n", argv[0]);
      return 2;
    }
  }
  if (method == "passes") return passes(out, maxBodies);
  FILE* csv = std::fopen(out.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], out.c_str());
    return 1;
  }
  std::fprintf(csv, "method,bodies,ns_per_call_median,ns_per_call_min,ns_per_body_median\n");
  std::printf("%-12s %7s %14s %14s %12s\n", "method", "bodies", "ns/call(med)", "ns/call(min)", "ns/body");
  for (int n = 2; n <= maxBodies; n *= 2) {
    const decks::Deck deck = bench::fig4Chain(n);
    std::unique_ptr<dynamics::DynamicsEvaluator> dyn;
    if (method == "mass-matrix") dyn = std::make_unique<dynamics::MassMatrixDynamics>(deck.model);
    else dyn = std::make_unique<dynamics::RecursiveDynamics>(deck.model);
    std::vector<double> qdd(deck.model.nv());
    const bench::Timing t = bench::timeCall(
        [&] { dyn->accelerations(0.0, deck.q0.data(), deck.v0.data(), qdd.data()); });
    std::printf("%-12s %7d %14.0f %14.0f %12.1f\n", method.c_str(), n, t.medianNs, t.minNs, t.medianNs / n);
    std::fprintf(csv, "%s,%d,%.1f,%.1f,%.2f\n", method.c_str(), n, t.medianNs, t.minNs, t.medianNs / n);
    std::fflush(stdout);
  }
  std::fclose(csv);
  return 0;
}
