// Gaussian kernels and their centring (paper §3.2; DESIGN §2 "KCCA").
#include "pi2kcca/gaussian_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

Eigen::MatrixXd pairwise_squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  // ‖a‖² + ‖b‖² − 2abᵀ: one matrix product instead of a loop over pairs; rounding can
  // push coincident pairs slightly below zero, hence the clamp.
  Eigen::MatrixXd d = -2.0 * a * b.transpose();
  d.colwise() += a.rowwise().squaredNorm();
  d.rowwise() += b.rowwise().squaredNorm().transpose();
  return d.cwiseMax(0.0);
}

double median_heuristic_width(const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.rows();
  const Eigen::MatrixXd d = pairwise_squared_distances(x, x);
  std::vector<double> pairs;
  pairs.reserve(static_cast<std::size_t>(n * (n - 1) / 2));
  for (Eigen::Index j = 1; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i) pairs.push_back(d(i, j));
  // The median of squared distances is the square of the median distance (monotone map),
  // so select on squared values and take square roots of the one or two middle ones.
  const auto upper = pairs.begin() + static_cast<std::ptrdiff_t>(pairs.size() / 2);
  std::nth_element(pairs.begin(), upper, pairs.end());
  double median = std::sqrt(*upper);
  if (pairs.size() % 2 == 0) median = 0.5 * (median + std::sqrt(*std::max_element(pairs.begin(), upper)));
  if (!(median > 0.0))
    throw InvalidArgument(
        "the median pairwise distance of the samples is 0 (most pairs coincide); give the "
        "kernel width explicitly");
  return median;
}

Eigen::MatrixXd gaussian_kernel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double width) {
  require_positive(width, "kernel width");
  return (pairwise_squared_distances(a, b) * (-0.5 / (width * width))).array().exp().matrix();
}

KernelCentring centring_of(const Eigen::MatrixXd& train_gram) {
  KernelCentring c;
  c.column_means = train_gram.colwise().mean();
  c.grand_mean = c.column_means.mean();
  return c;
}

Eigen::MatrixXd centre_train_gram(const Eigen::MatrixXd& train_gram, const KernelCentring& c) {
  // HKH = K − 1mᵀ − m1ᵀ + ḡ11ᵀ with m the column means (K symmetric: rows have the same).
  Eigen::MatrixXd centred = train_gram.rowwise() - c.column_means;
  centred.colwise() -= c.column_means.transpose();
  return (centred.array() + c.grand_mean).matrix();
}

Eigen::MatrixXd centre_test_gram(const Eigen::MatrixXd& test_gram, const KernelCentring& c) {
  Eigen::MatrixXd centred = test_gram.rowwise() - c.column_means;
  centred.colwise() -= test_gram.rowwise().mean();
  return (centred.array() + c.grand_mean).matrix();
}

}  // namespace pi2kcca
