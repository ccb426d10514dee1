// Times one KCCA fit (fast path, default options) on paired views like joint
// perturbations: y = x² + noise per column. Run single-threaded; prints the best of
// several repeats per fit. Usage: bench_kcca [repeats]
#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "pi2kcca/kcca.hpp"
#include "timing.hpp"

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 7;
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  std::printf("%6s %4s %12s %12s %8s\n", "n", "p=q", "fast_ms", "rank_x", "rho_1");
  for (const int dims : {1, 10}) {
    for (const int n : {50, 100, 200, 500}) {
      const Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
      const Eigen::MatrixXd y =
          x.array().square().matrix() + 0.1 * Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
      const pi2kcca::KccaOptions options;
      const pi2kcca::KccaModel model = pi2kcca::fit_kcca(x, y, options);
      const int calls = n < 500 || dims == 1 ? 10 : 1;
      const double seconds =
          pi2kcca::bench::best_seconds_per_call([&] { pi2kcca::fit_kcca(x, y, options); }, calls, repeats);
      std::printf("%6d %4d %12.3f %12d %8.4f\n", n, dims, 1e3 * seconds, model.rank_x, model.correlations(0));
    }
  }
  return 0;
}
