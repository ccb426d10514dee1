#pragma once
// Test data of the KCCA tests: paired views with and without a nonlinear link, centred
// Gaussian kernels written out entry by entry, and comparison up to a canonical pair's sign.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "pi2kcca/kcca.hpp"

namespace pi2kcca::testing {

inline Eigen::MatrixXd gaussian_samples(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return normal(rng); });
}

struct Views {
  Eigen::MatrixXd x, y;
};

// y's first column is x's first squared plus noise, so that the leading components are
// well separated; the other columns are independent.
inline Views related_views(Eigen::Index n, Eigen::Index p, Eigen::Index q, std::mt19937& rng) {
  Views v{gaussian_samples(n, p, rng), gaussian_samples(n, q, rng)};
  v.y.col(0) = v.x.col(0).array().square().matrix() + 0.3 * v.y.col(0);
  return v;
}

// K̃ = HKH with K_ij = exp(−‖s_i − s_j‖² / (2 width²)), by brute force.
inline Eigen::MatrixXd centred_gram(const Eigen::MatrixXd& s, double width) {
  const Eigen::Index n = s.rows();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) k(i, j) = std::exp(-(s.row(i) - s.row(j)).squaredNorm() / (2 * width * width));
  const Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  return h * k * h;
}

// Distance after choosing the better of the two signs a canonical pair can carry.
inline double distance_up_to_sign(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::min((a - b).cwiseAbs().maxCoeff(), (a + b).cwiseAbs().maxCoeff());
}

inline KccaOptions options_with(double kappa, int m, KccaSolver solver) {
  KccaOptions o;
  o.kappa = kappa;
  o.n_components = m;
  o.solver = solver;
  return o;
}

}  // namespace pi2kcca::testing
