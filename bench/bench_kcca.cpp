// One KCCA fit (fast path, default options) on paired views like joint perturbations:
// y = x² + noise per column, single-threaded. Cases of the bench protocol (cases.hpp):
// kcca.<p>d.n<n>.cpp for p = q = 1, 10 and n = 100, 500, seconds per fit.
#include <Eigen/Core>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "cases.hpp"
#include "pi2kcca/kcca.hpp"
#include "timing.hpp"

namespace {

double fit_seconds(int dims, int n) {
  std::mt19937 rng(static_cast<unsigned>(1000 * dims + n));
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
  const Eigen::MatrixXd y =
      x.array().square().matrix() + 0.1 * Eigen::MatrixXd::NullaryExpr(n, dims, [&] { return normal(rng); });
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
