#pragma once
// Minimal timing for the C++ benchmarks: the best of several repeats of a batch of calls,
// reported per call (the minimum is the least noisy estimate on a shared machine).
#include <algorithm>
#include <chrono>
#include <limits>

namespace pi2kcca::bench {

template <typename F>
double best_seconds_per_call(F&& f, int calls, int repeats = 7) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f();
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    best = std::min(best, elapsed.count() / calls);
  }
  return best;
}

/// Keeps the compiler from dropping a computation whose result is otherwise unused.
inline volatile double kept;
inline void keep(double value) { kept = value; }

}  // namespace pi2kcca::bench
