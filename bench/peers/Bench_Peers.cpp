// Side by side with the peers: the same models in MuJoCo, Simbody, DART, KDL
// and Bullet (whichever this build found), against Catena's O(n) recursion
// measured in the same run. For each model (the Fig. 4 chain, a star, a
// binary tree: N unit bodies, random revolute axes, random state, gravity)
// and N = 8 ... 4096: ns per forward-dynamics call (median over batches,
// Bench_Timing.hpp; Catena timed in batches alternating with each peer's)
// and the largest difference in qdd from Catena's, relative to max |qdd|.
// Writes bench/results/peers.csv.
//
//   catena-bench-peers [--out FILE] [--max-bodies N] [--models chain,star,tree]
//                      [--engines NAME,...] [--setup-cap SECONDS] [--call-cap-ms MS]
//
// Slow cases are skipped, not waited for: each engine has size limits where
// the next size would take minutes (Peer_Registry.cpp), and as a safety net
// on slower machines an engine stops growing N for a model once its setup
// time or its call time, times its growth over the last doubling of N, would
// pass the caps (setup 30 s, call 1 s). Skipped rows are written with the reason.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "Bench_Systems.hpp"
#include "Bench_Timing.hpp"
#include "Dynamics_Recursive.hpp"
#include "Peer_Description.hpp"

using namespace catena;
using namespace catena::bench::peers;

namespace {

struct Options {
  std::string out = "bench/results/peers.csv";
  int maxBodies = 4096;
  std::vector<std::string> models{"chain", "star", "tree"};
  std::vector<std::string> engines;  // empty: all found
  double setupCapSeconds = 30.0;
  double callCapMs = 1000.0;
};

std::vector<std::string> splitList(const std::string& s)
{
  std::vector<std::string> parts;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

[[noreturn]] void usage(const char* prog)
{
  std::fprintf(stderr,
               "usage: %s [--out FILE] [--max-bodies N] [--models chain,star,tree] [--engines NAME,...]\n"
               "          [--setup-cap SECONDS] [--call-cap-ms MS]\n",
               prog);
  std::exit(2);
}

Options parseOptions(int argc, char** argv)
{
  Options o;
  for (int i = 1; i < argc; ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(argv[0]);
      return argv[++i];
    };
    if (!std::strcmp(argv[i], "--out")) o.out = value();
    else if (!std::strcmp(argv[i], "--max-bodies")) o.maxBodies = std::atoi(value().c_str());
    else if (!std::strcmp(argv[i], "--models")) o.models = splitList(value());
    else if (!std::strcmp(argv[i], "--engines")) o.engines = splitList(value());
    else if (!std::strcmp(argv[i], "--setup-cap")) o.setupCapSeconds = std::atof(value().c_str());
    else if (!std::strcmp(argv[i], "--call-cap-ms")) o.callCapMs = std::atof(value().c_str());
    else usage(argv[0]);
  }
  for (const std::string& m : o.models)
    if (m != "chain" && m != "star" && m != "tree") {
      std::fprintf(stderr, "%s: --models: unknown model '%s' (chain, star, tree)\n", argv[0], m.c_str());
      std::exit(2);
    }
  return o;
}

std::string generatorKind(const std::string& model)
{
  return model == "chain" ? "Chain" : model == "star" ? "Star" : "Tree";
}

double secondsSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// max_i |a_i - b_i| / max_i |b_i|
double maxRelativeDifference(const std::vector<double>& a, const std::vector<double>& b)
{
  double diff = 0.0, scale = 0.0;
  for (size_t i = 0; i < b.size(); ++i) {
    diff = std::max(diff, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  return std::isfinite(diff) ? diff / scale : INFINITY;
}

// The peer and Catena in alternating batches (Bench_Timing.hpp), so the ratio
// holds on a loaded machine; fewer batches for slow calls: about half a
// second of peer calls, 5 to 31 batches.
std::pair<bench::Timing, bench::Timing> timeAgainstCatena(const std::function<void()>& peer,
                                                         const std::function<void()>& catena,
                                                         double firstCallSeconds)
{
  const double batchSeconds = std::max(2e-3, firstCallSeconds);
  const int batches = std::clamp(static_cast<int>(0.5 / batchSeconds), 5, 31);
  return bench::timeCallPair(peer, catena, batches, batchSeconds);
}

// a relative difference above this is a translation bug, not roundoff (the
// mass-matrix methods reach 1e-7 on the 1024-body chain, bench/README.md)
constexpr double kAgreement = 1e-6;

// what is known about one engine on one model as N grows
struct Progress {
  std::string skipReason;  // non-empty: skip every larger N
  double lastNs = 0.0, lastSetup = 0.0;
};

}  // namespace

int main(int argc, char** argv)
{
  const Options opt = parseOptions(argc, argv);
  std::vector<PeerEntry> peers;
  for (const PeerEntry& p : availablePeers())
    if (opt.engines.empty() || std::find(opt.engines.begin(), opt.engines.end(), p.name) != opt.engines.end())
      peers.push_back(p);
  if (peers.empty()) {
    std::fprintf(stderr, "%s: no peer engine selected or found in this build\n", argv[0]);
    return 1;
  }
  FILE* csv = std::fopen(opt.out.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], opt.out.c_str());
    return 1;
  }
  std::fprintf(csv, "model,engine,bodies,ns_per_call,catena_ns_per_call,speedup,max_rel_diff,setup_s,"
                    "ns_per_call_min,catena_ns_per_call_min,note\n");
  std::printf("%-6s %-17s %6s %13s %13s %8s %10s %8s  %s\n", "model", "engine", "bodies", "ns/call",
              "catena ns", "speedup", "rel diff", "setup s", "note");
  for (const PeerEntry& p : peers) std::printf("# %s: %s\n", p.name.c_str(), p.method.c_str());

  int errors = 0;  // rows that disagree with Catena or whose setup failed
  for (const std::string& modelName : opt.models) {
    std::map<std::string, Progress> progress;
    for (int n = 8; n <= opt.maxBodies; n *= 2) {
      const decks::Deck deck = bench::generatedSystem(generatorKind(modelName), n);
      const model::Model& m = deck.model;
      dynamics::RecursiveDynamics catena(m);
      std::vector<double> qddCatena(m.nv()), qdd(m.nv()), qddScratch(m.nv());
      catena.accelerations(0.0, deck.q0.data(), deck.v0.data(), qddCatena.data());
      const auto catenaCall = [&] {
        catena.accelerations(0.0, deck.q0.data(), deck.v0.data(), qddScratch.data());
      };
      const PeerModel description = describeForPeers(m);

      for (const PeerEntry& peer : peers) {
        Progress& pr = progress[peer.name];
        auto row = [&](const bench::Timing& t, const bench::Timing& tc, double diff, double setup,
                       std::string note) {
          const double ns = t.medianNs, catenaNs = tc.medianNs;
          std::fprintf(csv, "%s,%s,%d,", modelName.c_str(), peer.name.c_str(), n);
          if (ns > 0.0)
            std::fprintf(csv, "%.1f,%.1f,%.3f,%.3e,%.3f,%.1f,%.1f,", ns, catenaNs, ns / catenaNs, diff, setup,
                         t.minNs, tc.minNs);
          else std::fprintf(csv, ",,,,,,,");
          std::replace(note.begin(), note.end(), ',', ';');  // one CSV field
          std::fprintf(csv, "%s\n", note.c_str());
          std::printf("%-6s %-17s %6d %13.0f %13.0f %8.2f %10.2e %8.2f  %s\n", modelName.c_str(),
                      peer.name.c_str(), n, ns, catenaNs, ns > 0.0 ? ns / catenaNs : 0.0, diff, setup,
                      note.c_str());
          if (diff > kAgreement || note.rfind("failed", 0) == 0) errors++;
          std::fflush(csv);
          std::fflush(stdout);
        };
        const int limit = description.isChain() ? peer.maxChainBodies : peer.maxTreeBodies;
        if (pr.skipReason.empty() && limit > 0 && n > limit)
          pr.skipReason = "N > " + std::to_string(limit) + ": " + peer.limitReason;
        if (!pr.skipReason.empty()) {
          row({}, {}, 0.0, 0.0, "skipped: " + pr.skipReason);
          continue;
        }
        std::unique_ptr<PeerEngine> engine;
        const auto t0 = std::chrono::steady_clock::now();
        try {
          engine = peer.make(description);
        } catch (const PeerUnsupported& e) {
          pr.skipReason = e.what();
          row({}, {}, 0.0, 0.0, "skipped: " + pr.skipReason);
          continue;
        } catch (const std::exception& e) {
          pr.skipReason = std::string("setup failed at N = ") + std::to_string(n) + ": " + e.what();
          row({}, {}, 0.0, 0.0, "failed: " + std::string(e.what()));
          continue;
        }
        const double setup = secondsSince(t0);

        const auto call = [&] {
          engine->setState(deck.q0.data(), deck.v0.data());
          engine->forwardDynamics(qdd.data());
        };
        const auto t1 = std::chrono::steady_clock::now();
        call();
        const double firstCall = secondsSince(t1);
        const double diff = maxRelativeDifference(qdd, qddCatena);
        const auto [t, tCatena] = timeAgainstCatena(call, catenaCall, firstCall);
        row(t, tCatena, diff, setup, diff > kAgreement ? "DISAGREES with Catena" : "");

        // stop before the next size would pass a cap
        const double growth = pr.lastNs > 0.0 ? std::clamp(t.medianNs / pr.lastNs, 2.0, 8.0) : 2.0;
        const double setupGrowth = pr.lastSetup > 0.05 ? std::clamp(setup / pr.lastSetup, 2.0, 16.0) : 8.0;
        pr.lastNs = t.medianNs;
        pr.lastSetup = setup;
        char why[200] = "";
        if (setupGrowth * setup > opt.setupCapSeconds)
          std::snprintf(why, sizeof why, "setup took %.1f s at N = %d, growing %.1fx per doubling (cap %.0f s)",
                        setup, n, setupGrowth, opt.setupCapSeconds);
        else if (growth * t.medianNs * 1e-6 > opt.callCapMs)
          std::snprintf(why, sizeof why, "%.1f ms per call at N = %d, growing %.1fx per doubling (cap %.0f ms)",
                        t.medianNs * 1e-6, n, growth, opt.callCapMs);
        pr.skipReason = why;
      }
    }
  }
  std::fclose(csv);
  if (errors > 0) {
    std::fprintf(stderr, "%s: %d rows failed or disagree with Catena by more than %.0e (see %s)\n", argv[0],
                 errors, kAgreement, opt.out.c_str());
    return 1;
  }
  return 0;
}
