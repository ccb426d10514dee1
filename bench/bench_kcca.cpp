// One KCCA fit (fast path, default options) on paired views like joint perturbations:
// y = x² + noise per column, single-threaded. Cases of the bench protocol (cases.hpp):
// kcca.<p>d.n<n>.cpp for p = q = 1, 10 and n = 100, 500, seconds per fit.
#include <Eigen/Core>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include "cases.hpp"
#include "pi2kcca/kcca.hpp"
#include "timing.hpp"

namespace {

// The draws of bench_kcca.py's standard_draws: sums of 12 splitmix64 uniforms minus 6, the
// same doubles (integer arithmetic and additions only).
std::vector<double> standard_draws(std::uint64_t seed, int count) {
  std::uint64_t state = seed;
  std::vector<double> draws;
  for (int i = 0; i < count; ++i) {
    double total = 0.0;
    for (int u = 0; u < 12; ++u) {
      state += 0x9E3779B97F4A7C15ULL;
      std::uint64_t z = (state ^ (state >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      total += static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1p-53;
    }
    draws.push_back(total - 6.0);
  }
  return draws;
}

double fit_seconds(int dims, int n) {
  // The peers' views (bench_kcca.py's views): x row by row, then the noise; y = x² + 0.1·noise
  // with each product rounded on its own, as numpy computes it (volatile: not fused).
  const std::vector<double> draws = standard_draws(static_cast<std::uint64_t>(1000 * dims + n), 2 * n * dims);
  Eigen::MatrixXd x(n, dims), y(n, dims);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dims; ++j) {
      x(i, j) = draws[static_cast<std::size_t>(i * dims + j)];
      const volatile double square = x(i, j) * x(i, j);
      const volatile double noise = 0.1 * draws[static_cast<std::size_t>((n + i) * dims + j)];
      y(i, j) = square + noise;
    }
  const pi2kcca::KccaOptions options;
  const pi2kcca::KccaModel model = pi2kcca::fit_kcca(x, y, options);
  std::printf("INFO kcca.%dd.n%d.cpp rank_x %d rho_1 %.4f\n", dims, n, model.rank_x, model.correlations(0));
  const int calls = n < 500 || dims == 1 ? 10 : 1;
  return pi2kcca::bench::best_seconds_per_call([&] { pi2kcca::fit_kcca(x, y, options); }, calls, 5);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<pi2kcca::bench::Case> cases;
  for (const int dims : {1, 10})
    for (const int n : {100, 500})
      cases.push_back({"kcca." + std::to_string(dims) + "d.n" + std::to_string(n) + ".cpp",
                       "KCCA fit, fast path, " + std::to_string(dims) + "-D views, n = " + std::to_string(n) +
                           ", s per fit",
                       [dims, n] { return fit_seconds(dims, n); }});
  return pi2kcca::bench::run_cases(argc, argv, cases);
}
