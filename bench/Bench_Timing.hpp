#pragma once
/// \file Bench_Timing.hpp
/// Robust timing of a short call: the median and minimum over batches, each
/// batch long enough (about 2 ms) for the clock to be exact.
#include <algorithm>
#include <chrono>
#include <vector>

namespace catena::bench {

struct Timing {
  double medianNs = 0.0, minNs = 0.0;
};

template <class F>
Timing timeCall(F&& f, int batches = 31, double batchSeconds = 2e-3)
{
  using clock = std::chrono::steady_clock;
  // calibrate the batch size
  int reps = 1;
  for (;;) {
    const auto t0 = clock::now();
    for (int i = 0; i < reps; ++i) f();
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    if (s > batchSeconds || reps > (1 << 24)) break;
    reps *= 2;
  }
  std::vector<double> ns(batches);
  for (double& x : ns) {
    const auto t0 = clock::now();
    for (int i = 0; i < reps; ++i) f();
    x = std::chrono::duration<double, std::nano>(clock::now() - t0).count() / reps;
  }
  std::sort(ns.begin(), ns.end());
  return {ns[ns.size() / 2], ns.front()};
}

}  // namespace catena::bench
