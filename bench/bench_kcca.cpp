// Times one KCCA fit (fast path, default options) on paired views like joint
// perturbations: y = x² + noise per column. Run single-threaded; prints median times.
// Usage: bench_kcca [repeats]
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "pi2kcca/kcca.hpp"

namespace {

double median_fit_ms(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, const pi2kcca::KccaOptions& options,
                     int repeats) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const pi2kcca::KccaModel model = pi2kcca::fit_kcca(x, y, options);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (!(model.correlations(0) >= 0.0)) std::abort();  // keeps the fit observable
  }
  std::nth_element(ms.begin(), ms.begin() + repeats / 2, ms.end());
  return ms[repeats / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 21;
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
      std::printf("%6d %4d %12.3f %12d %8.4f\n", n, dims, median_fit_ms(x, y, options, repeats), model.rank_x,
                  model.correlations(0));
    }
  }
  return 0;
}
