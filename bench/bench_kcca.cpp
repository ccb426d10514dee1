// Times one KCCA fit (default options) on paired views like joint perturbations:
// y = x² + noise per column. Run single-threaded; prints the best of several repeats per
// fit. Then the fit time against n for 1-D and 10-D views and its growth exponent (the
// log-log slope between successive sizes and over the whole range), for the fast path and,
// with --dense, for the dense reference solver too (minutes at n = 2000).
// Usage: bench_kcca [repeats] [--dense]
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "pi2kcca/kcca.hpp"
#include "timing.hpp"

namespace {

struct Views {
  Eigen::MatrixXd x, y;
};

Views square_link(int n, int dims, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Views v;
  v.x = Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
  v.y = v.x.array().square().matrix() + 0.1 * Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
  return v;
}

// Seconds per fit: batches of calls so that one batch lasts a few milliseconds at least.
double fit_seconds(const Views& v, pi2kcca::KccaSolver solver, int repeats) {
  pi2kcca::KccaOptions options;
  options.solver = solver;
  const auto fit = [&] { pi2kcca::fit_kcca(v.x, v.y, options); };
  const double once = pi2kcca::bench::best_seconds_per_call(fit, 1, 1);
  const int calls = once < 2e-3 ? static_cast<int>(2e-3 / once) + 1 : 1;
  const int runs = once > 2.0 ? 1 : repeats;  // the dense solver at n ≥ 1000
  return pi2kcca::bench::best_seconds_per_call(fit, calls, runs);
}

void growth_table(int dims, pi2kcca::KccaSolver solver, const char* name, int repeats) {
  const std::vector<int> sizes{100, 200, 500, 1000, 2000};
  std::vector<double> ms;
  std::printf("\n%s path, %d-D views: fit time against n, slope = d log t / d log n\n", name, dims);
  std::printf("%6s %12s %8s\n", "n", "fit_ms", "slope");
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    std::mt19937 rng(static_cast<unsigned>(100 + sizes[i] + dims));
    ms.push_back(1e3 * fit_seconds(square_link(sizes[i], dims, rng), solver, repeats));
    if (i == 0)
      std::printf("%6d %12.3f %8s\n", sizes[i], ms[i], "");
    else
      std::printf("%6d %12.3f %8.2f\n", sizes[i], ms[i],
                  std::log(ms[i] / ms[i - 1]) / std::log(double(sizes[i]) / sizes[i - 1]));
  }
  std::printf("%6s %12s %8.2f\n", "all", "", std::log(ms.back() / ms.front()) / std::log(double(sizes.back()) / sizes.front()));
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 7;
  bool dense = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--dense") == 0)
      dense = true;
    else
      repeats = std::atoi(argv[i]);
  }
  if (repeats < 1) {
    std::fprintf(stderr, "usage: bench_kcca [repeats >= 1] [--dense]\n");
    return 2;
  }
  std::mt19937 rng(1);
  std::printf("%6s %4s %12s %12s %8s\n", "n", "p=q", "fast_ms", "rank_x", "rho_1");
  for (const int dims : {1, 10}) {
    for (const int n : {50, 100, 200, 500}) {
      const Views v = square_link(n, dims, rng);
      const pi2kcca::KccaModel model = pi2kcca::fit_kcca(v.x, v.y);
      const double seconds = fit_seconds(v, pi2kcca::KccaSolver::fast, repeats);
      std::printf("%6d %4d %12.3f %12d %8.4f\n", n, dims, 1e3 * seconds, model.rank_x, model.correlations(0));
    }
  }
  for (const int dims : {1, 10}) {
    growth_table(dims, pi2kcca::KccaSolver::fast, "fast", repeats);
    if (dense) growth_table(dims, pi2kcca::KccaSolver::generalized_eigen, "dense (generalized_eigen)", repeats);
  }
  return 0;
}
