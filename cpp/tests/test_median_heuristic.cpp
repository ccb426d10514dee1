// The median-heuristic width (docs/design.md §2 "KCCA"): exactly the median of the pairwise
// distances as numpy.median defines it, bit for bit, computed here by sorting all of them
// (the distance arithmetic itself is checked against numpy in tests/test_kcca.py).
// The library selects from a sample-bracketed subset instead; these data sets include
// many ties, clusters and outliers, where a sample is least like the whole.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kcca_test_data.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/gaussian_kernel.hpp"

namespace pi2kcca {
namespace {

// The library's own squared distances (their rounding depends on the build's flags, e.g.
// FMA contraction), all sorted; the median distance is the square root of the middle one,
// or the mean of the roots of the two.
double sorted_median_distance(const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd d = pairwise_squared_distances(x, x);
  std::vector<double> squared;
  for (Eigen::Index j = 0; j < x.rows(); ++j)
    for (Eigen::Index i = 0; i < j; ++i) squared.push_back(d(i, j));
  std::sort(squared.begin(), squared.end());
  const std::size_t h = squared.size() / 2;
  return squared.size() % 2 ? std::sqrt(squared[h]) : 0.5 * (std::sqrt(squared[h - 1]) + std::sqrt(squared[h]));
}

TEST(MedianHeuristic, EqualsTheSortedMedianBitForBit) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> small_integer(0, 3);
  for (const Eigen::Index n : {2, 3, 9, 10, 64, 65, 300}) {  // pair counts odd and even, tiny and large
    SCOPED_TRACE("n=" + std::to_string(n));
    const Eigen::MatrixXd one_d = testing::gaussian_samples(n, 1, rng);
    const Eigen::MatrixXd ten_d = testing::gaussian_samples(n, 10, rng);
    // Few distinct distances: the middle ranks sit inside long runs of ties.
    const Eigen::MatrixXd grid = Eigen::MatrixXd::NullaryExpr(n, 2, [&] { return double(small_integer(rng)); });
    // A tight cluster of 90 % of the samples and a far one: the distances are bimodal.
    Eigen::MatrixXd clusters = 1e-3 * testing::gaussian_samples(n, 3, rng);
    clusters.bottomRows(n / 10).array() += 1e3;
    // One sample far out shifts every one of its n − 1 distances.
    Eigen::MatrixXd outlier = testing::gaussian_samples(n, 10, rng);
    outlier.row(n - 1).array() += 1e6;
    for (const Eigen::MatrixXd* x : std::vector<const Eigen::MatrixXd*>{&one_d, &ten_d, &grid, &clusters, &outlier}) {
      const double expected = sorted_median_distance(*x);
      if (expected > 0.0)
        EXPECT_EQ(median_heuristic_width(*x), expected);
      else
        EXPECT_THROW(median_heuristic_width(*x), InvalidArgument);
    }
  }
}

// One-dimensional samples take the sorted-differences path; the matrix path and a full
// sort must agree with it bit for bit, at sizes where the bisection stops early (few
// pairs), runs to the end, and meets ties, clusters, an outlier and huge or tiny scales.
TEST(MedianHeuristic, OneDimensionalSamplesEqualTheMatrixPathBitForBit) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> small_integer(0, 5);
  for (const Eigen::Index n : {2, 3, 4, 17, 100, 101, 500, 1201}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const Eigen::MatrixXd normal = testing::gaussian_samples(n, 1, rng);
    const Eigen::MatrixXd ties = Eigen::MatrixXd::NullaryExpr(n, 1, [&] { return double(small_integer(rng)); });
    Eigen::MatrixXd clusters = 1e-3 * testing::gaussian_samples(n, 1, rng);
    clusters.bottomRows(n / 10).array() += 1e3;
    Eigen::MatrixXd outlier = testing::gaussian_samples(n, 1, rng);
    outlier(n - 1, 0) = 1e6;
    const Eigen::MatrixXd huge = 1e140 * testing::gaussian_samples(n, 1, rng);
    const Eigen::MatrixXd tiny = 1e-140 * testing::gaussian_samples(n, 1, rng);
    for (const Eigen::MatrixXd* x :
         std::vector<const Eigen::MatrixXd*>{&normal, &ties, &clusters, &outlier, &huge, &tiny}) {
      const double expected = sorted_median_distance(*x);
      if (!(expected > 0.0)) {
        EXPECT_THROW(median_heuristic_width(*x), InvalidArgument);
        continue;
      }
      EXPECT_EQ(median_heuristic_width(*x), expected);
      EXPECT_EQ(median_distance(pairwise_squared_distances(*x, *x)), expected);
    }
  }
}

TEST(MedianHeuristic, RefusesFewerThanTwoSamplesAndCoincidentOnes) {
  EXPECT_THROW(median_heuristic_width(Eigen::MatrixXd::Ones(1, 3)), InvalidArgument);
  EXPECT_THROW(median_heuristic_width(Eigen::MatrixXd(0, 2)), InvalidArgument);
  Eigen::MatrixXd mostly_equal = Eigen::MatrixXd::Zero(40, 2);
  mostly_equal(0, 0) = 1.0;  // 39 nonzero distances out of 780
  EXPECT_THROW(median_heuristic_width(mostly_equal), InvalidArgument);
  EXPECT_THROW(median_heuristic_width(mostly_equal.leftCols(1)), InvalidArgument);  // the 1-D path
  EXPECT_THROW(median_heuristic_width(Eigen::MatrixXd::Ones(1, 1)), InvalidArgument);
  Eigen::MatrixXd with_nan = Eigen::MatrixXd::Ones(5, 1);
  with_nan(2, 0) = std::nan("");
  EXPECT_THROW(median_heuristic_width(with_nan), InvalidArgument);
}

}  // namespace
}  // namespace pi2kcca
