// KCCA fit time against the number of samples n (100 … 2000) and its growth exponent, the
// log-log slope d log t / d log n between successive sizes and over the whole range, for
// the fast path and, with --dense, for the dense reference solver (minutes at n = 2000).
// Views like joint perturbations: y = x² + noise per column, 1-D and 10-D. Single-threaded;
// each figure is the best of several repeats of a batch of fits. Not a case of the
// interleaved table (bench/README.md): one run takes far longer than a case may.
// Usage: kcca_growth [repeats] [--dense]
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

// Seconds per fit, in batches of at least about 2 ms (one repeat once a fit takes > 2 s).
double fit_seconds(int dims, int n, pi2kcca::KccaSolver solver, int repeats) {
  std::mt19937 rng(static_cast<unsigned>(1000 * dims + n));
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
  const Eigen::MatrixXd y =
      x.array().square().matrix() + 0.1 * Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
  pi2kcca::KccaOptions options;
  options.solver = solver;
  const auto fit = [&] { pi2kcca::fit_kcca(x, y, options); };
  const double once = pi2kcca::bench::best_seconds_per_call(fit, 1, 1);
  const int calls = once < 2e-3 ? static_cast<int>(2e-3 / once) + 1 : 1;
  return pi2kcca::bench::best_seconds_per_call(fit, calls, once > 2.0 ? 1 : repeats);
}

void growth_table(int dims, pi2kcca::KccaSolver solver, const char* name, int repeats) {
  const std::vector<int> sizes{100, 200, 500, 1000, 2000};
  std::vector<double> ms;
  std::printf("\n%s, %d-D views\n%6s %12s %8s\n", name, dims, "n", "fit_ms", "slope");
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    ms.push_back(1e3 * fit_seconds(dims, sizes[i], solver, repeats));
    std::printf("%6d %12.3f", sizes[i], ms[i]);
    if (i > 0) std::printf(" %8.2f", std::log(ms[i] / ms[i - 1]) / std::log(double(sizes[i]) / sizes[i - 1]));
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("%6s %12s %8.2f\n", "all", "",
              std::log(ms.back() / ms.front()) / std::log(double(sizes.back()) / sizes.front()));
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  bool dense = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--dense") == 0)
      dense = true;
    else if ((repeats = std::atoi(argv[i])) < 1) {
      std::fprintf(stderr, "usage: kcca_growth [repeats >= 1] [--dense]\n");
      return 2;
    }
  }
  for (const int dims : {1, 10}) {
    growth_table(dims, pi2kcca::KccaSolver::fast, "fast path", repeats);
    if (dense) growth_table(dims, pi2kcca::KccaSolver::generalized_eigen, "dense generalized_eigen", repeats);
  }
  return 0;
}
