// Gaussian kernels and their centring (paper §3.2; docs/design.md §2 "KCCA").
#include "pi2kcca/gaussian_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

Eigen::MatrixXd pairwise_squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  // Column j of the result is vectorised over the rows of a (contiguous, column-major).
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(a.rows(), b.rows());
  for (Eigen::Index j = 0; j < b.rows(); ++j)
    for (Eigen::Index c = 0; c < a.cols(); ++c) d.col(j).array() += (a.col(c).array() - b(j, c)).square();
  return d;
}

double median_distance(const Eigen::MatrixXd& squared_distances) {
  const Eigen::Index n = squared_distances.rows();
  std::vector<double> pairs;
  pairs.reserve(static_cast<std::size_t>(n * (n - 1) / 2));
  for (Eigen::Index j = 1; j < n; ++j)
    pairs.insert(pairs.end(), squared_distances.col(j).data(), squared_distances.col(j).data() + j);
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

double median_heuristic_width(const Eigen::MatrixXd& x) {
  return median_distance(pairwise_squared_distances(x, x));
}

Eigen::MatrixXd gaussian_of_squared_distances(Eigen::MatrixXd squared_distances, double width) {
  require_positive(width, "kernel width");
  const double scale = -0.5 / (width * width);
  // In place: n × n temporaries cost page faults.
  squared_distances.array() = (scale * squared_distances.array()).exp();
  return squared_distances;
}

Eigen::MatrixXd gaussian_kernel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double width) {
  return gaussian_of_squared_distances(pairwise_squared_distances(a, b), width);
}

KernelCentring centring_of(const Eigen::MatrixXd& train_gram) {
  KernelCentring c;
  c.column_means = train_gram.colwise().mean();
  c.grand_mean = c.column_means.mean();
  return c;
}

Eigen::MatrixXd centre_train_gram(Eigen::MatrixXd train_gram, const KernelCentring& c) {
  // HKH = K − 1mᵀ − m1ᵀ + ḡ11ᵀ with m the column means (K symmetric: rows have the same);
  // coefficient-wise, so safe in place.
  train_gram.array() = (train_gram.array().rowwise() - (c.column_means.array() - c.grand_mean)).colwise() -
                       c.column_means.transpose().array();
  return train_gram;
}

Eigen::MatrixXd centre_test_gram(const Eigen::MatrixXd& test_gram, const KernelCentring& c) {
  const Eigen::VectorXd row_means = test_gram.rowwise().mean();
  return ((test_gram.array().rowwise() - (c.column_means.array() - c.grand_mean)).colwise() -
          row_means.array())
      .matrix();
}

}  // namespace pi2kcca
