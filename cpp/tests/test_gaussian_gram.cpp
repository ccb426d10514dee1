// The one-dimensional training kernel built from its upper triangle (gaussian_gram_of_values,
// docs/design.md §6): exactly symmetric, its entries the Gaussian of each pair written out
// with std::exp, with one scratch reused across sizes.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>

#include "kcca_test_data.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/gaussian_kernel.hpp"

namespace pi2kcca {
namespace {

TEST(GaussianGramOfValues, IsTheSymmetricKernelOfEveryPair) {
  std::mt19937 rng(11);
  Eigen::ArrayXd packed;  // one scratch for every size: resized each time
  for (const Eigen::Index n : {1, 2, 3, 5, 16, 17, 33, 250}) {
    SCOPED_TRACE("n=" + std::to_string(n));
    const Eigen::VectorXd x = testing::gaussian_samples(n, 1, rng);
    const double width = 0.7;
    Eigen::MatrixXd gram;
    gaussian_gram_of_values(x, width, packed, gram);
    ASSERT_EQ(gram.rows(), n);
    ASSERT_EQ(gram.cols(), n);
    EXPECT_TRUE((gram.array() == gram.transpose().array()).all());
    for (Eigen::Index j = 0; j < n; ++j) {
      EXPECT_EQ(gram(j, j), 1.0);
      for (Eigen::Index i = 0; i < n; ++i) {
        // The exponent (|·| < 40 here) is rounded in another order: a few ulp of it.
        const double expected = std::exp(-(x(i) - x(j)) * (x(i) - x(j)) / (2 * width * width));
        EXPECT_NEAR(gram(i, j), expected, 2e-14 * expected) << i << ", " << j;
      }
    }
  }
}

TEST(GaussianGramOfValues, RefusesAWidthOutsideTheNormalRange) {
  Eigen::ArrayXd packed;
  Eigen::MatrixXd gram;
  EXPECT_THROW(gaussian_gram_of_values(Eigen::VectorXd::Ones(3), 1e-300, packed, gram), InvalidArgument);
}

}  // namespace
}  // namespace pi2kcca
