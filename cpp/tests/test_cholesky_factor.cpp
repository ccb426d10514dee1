// The coupled exploration's Cholesky factor (cpp/src/cholesky_factor.*) against an
// independent one (Eigen's LLT) and against its definition A = LLᵀ, at every size from 1 to
// 70 (the column pairs, a last single column, the packets of 4 rows and the rows past the
// last whole packet), and its refusals.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "cholesky_factor.hpp"
#include "pi2kcca/errors.hpp"

using pi2kcca::detail::lower_cholesky;

namespace {

Eigen::MatrixXd random_spd(Eigen::Index n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd a(n, n + 2);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
  return a * a.transpose() / static_cast<double>(n) + 1e-3 * Eigen::MatrixXd::Identity(n, n);
}

}  // namespace

TEST(LowerCholesky, IsTheFactorOfTheMatrixAtEverySize) {
  std::mt19937_64 rng(17);
  for (Eigen::Index n = 1; n <= 70; ++n) {
    const Eigen::MatrixXd a = random_spd(n, rng);
    Eigen::MatrixXd l = Eigen::MatrixXd::Constant(3, 5, 7.0);  // resized, every entry written
    ASSERT_TRUE(lower_cholesky(a, l)) << n;
    ASSERT_EQ(l.rows(), n);
    ASSERT_EQ(l.cols(), n);
    const double scale = a.cwiseAbs().maxCoeff();
    EXPECT_LT((l * l.transpose() - a).cwiseAbs().maxCoeff(), 1e-14 * n * scale) << n;
    const Eigen::MatrixXd eigen_factor = Eigen::LLT<Eigen::MatrixXd>(a).matrixL();
    EXPECT_LT((l - eigen_factor).cwiseAbs().maxCoeff(), 1e-12 * std::sqrt(scale)) << n;
    for (Eigen::Index j = 0; j < n; ++j) {
      EXPECT_GT(l(j, j), 0.0) << n;
      for (Eigen::Index i = 0; i < j; ++i) ASSERT_EQ(l(i, j), 0.0) << n << ": (" << i << ", " << j << ")";
    }
  }
}

// Only the lower triangle is read: an upper triangle of anything gives the same factor.
TEST(LowerCholesky, ReadsTheLowerTriangleOnly) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd a = random_spd(23, rng);
  Eigen::MatrixXd scrambled = a;
  scrambled.triangularView<Eigen::StrictlyUpper>().setConstant(std::numeric_limits<double>::quiet_NaN());
  Eigen::MatrixXd l1, l2;
  ASSERT_TRUE(lower_cholesky(a, l1));
  ASSERT_TRUE(lower_cholesky(scrambled, l2));
  EXPECT_EQ(l1, l2);
}

// A diagonal matrix's factor is its square roots exactly (the exploration's first one).
TEST(LowerCholesky, OfADiagonalIsItsSquareRoots) {
  const Eigen::VectorXd d = Eigen::VectorXd::LinSpaced(13, 0.25, 9.0);
  Eigen::MatrixXd l;
  ASSERT_TRUE(lower_cholesky(Eigen::MatrixXd(d.asDiagonal()), l));
  EXPECT_EQ(l, Eigen::MatrixXd(d.cwiseSqrt().asDiagonal()));
}

// Not positive definite (a zero, a negative or a NaN pivot, early or in the last column, or
// an infinite entry) is refused.
TEST(LowerCholesky, RefusesWhatIsNotPositiveDefinite) {
  std::mt19937_64 rng(8);
  for (Eigen::Index n : {1, 2, 7, 16, 33}) {
    const Eigen::MatrixXd a = random_spd(n, rng);
    Eigen::MatrixXd l;
    Eigen::MatrixXd negative = -a;
    EXPECT_FALSE(lower_cholesky(negative, l)) << n;
    Eigen::MatrixXd singular = a;
    singular.row(n - 1).setZero();
    singular.col(n - 1).setZero();
    EXPECT_FALSE(lower_cholesky(singular, l)) << n;
    Eigen::MatrixXd not_a_number = a;
    not_a_number(n - 1, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(lower_cholesky(not_a_number, l)) << n;
    Eigen::MatrixXd infinite = a;
    infinite(n / 2, n / 2) = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(lower_cholesky(infinite, l)) << n;
  }
  // Indefinite with positive leading pivots: the last one is negative.
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(9, 9);
  indefinite(8, 7) = indefinite(7, 8) = 2.0;
  Eigen::MatrixXd l;
  EXPECT_FALSE(lower_cholesky(indefinite, l));
  EXPECT_THROW(lower_cholesky(Eigen::MatrixXd::Identity(3, 4), l), pi2kcca::InvalidArgument);
}
