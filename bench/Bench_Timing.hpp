#pragma once
/// \file Bench_Timing.hpp
/// Robust timing of a short call: the median and minimum over batches, each
/// batch long enough (about 2 ms) for the clock to be exact.
#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

namespace catena::bench {

struct Timing {
  double medianNs = 0.0, minNs = 0.0;
};

/// Calls per batch: doubled until one batch takes longer than batchSeconds.
template <class F>
int batchSize(F&& f, double batchSeconds)
{
  using clock = std::chrono::steady_clock;
  int reps = 1;
  for (;;) {
    const auto t0 = clock::now();
    for (int i = 0; i < reps; ++i) f();
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    if (s > batchSeconds || reps > (1 << 24)) return reps;
    reps *= 2;
  }
}

/// ns per call of one batch of `reps` calls
template <class F>
double timeBatch(F&& f, int reps)
{
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  for (int i = 0; i < reps; ++i) f();
  return std::chrono::duration<double, std::nano>(clock::now() - t0).count() / reps;
}

inline Timing summarize(std::vector<double> ns)
{
  std::sort(ns.begin(), ns.end());
  return {ns[ns.size() / 2], ns.front()};
}

template <class F>
Timing timeCall(F&& f, int batches = 31, double batchSeconds = 2e-3)
{
  const int reps = batchSize(f, batchSeconds);
  std::vector<double> ns(batches);
  for (double& x : ns) x = timeBatch(f, reps);
  return summarize(std::move(ns));
}

/// Two calls timed in alternating batches, so that both see the same load on
/// a shared machine and their ratio is steadier than from two separate runs.
template <class F, class G>
std::pair<Timing, Timing> timeCallPair(F&& f, G&& g, int batches = 31, double batchSeconds = 2e-3)
{
  const int repsF = batchSize(f, batchSeconds), repsG = batchSize(g, batchSeconds);
  std::vector<double> nsF(batches), nsG(batches);
  for (int b = 0; b < batches; ++b) {
    nsF[b] = timeBatch(f, repsF);
    nsG[b] = timeBatch(g, repsG);
  }
  return {summarize(std::move(nsF)), summarize(std::move(nsG))};
}

}  // namespace catena::bench
