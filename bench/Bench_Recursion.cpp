// The O(n) recursion on the paper's Fig. 4 chain (identical unit bodies,
// arbitrarily oriented revolute joints) for N = 2 ... 4096: ns per call and
// per body, to show the cost is linear. Writes bench/results/recursion.csv.
//
//   catena-bench-recursion [--out FILE] [--max-bodies N] [--method recursive|mass-matrix]
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>

#include "Bench_Systems.hpp"
#include "Bench_Timing.hpp"
#include "Decks_Deck.hpp"
#include "Dynamics_MassMatrix.hpp"
#include "Dynamics_Recursive.hpp"

using namespace catena;

int main(int argc, char** argv)
{
  std::string out = "bench/results/recursion.csv", method = "recursive";
  int maxBodies = 4096;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--max-bodies") && i + 1 < argc) maxBodies = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--method") && i + 1 < argc) method = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--out FILE] [--max-bodies N] [--method recursive|mass-matrix]\n", argv[0]);
      return 2;
    }
  }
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
