// PI²'s cost-to-go and path probabilities (eq. 5) against their definitions written out in
// long double: every block of the rollouts' sums (8, 4, 2, 1 at a time), h large enough that
// exponentials go subnormal, rows of equal and of different costs, and costs at the edges
// of the double range, which must give probabilities and never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/pi2.hpp"

using namespace pi2kcca;

namespace {

Eigen::MatrixXd random_costs(Eigen::Index steps, Eigen::Index rollouts, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 10.0);
  Eigen::MatrixXd c(steps, rollouts);
  for (Eigen::Index i = 0; i < c.size(); ++i) c.data()[i] = uniform(rng);
  return c;
}

// P_{i,k} = e^{−h (S_{i,k} − min_k S_i)/(max_k S_i − min_k S_i)} / Σ_k (…), 1/R for equal S_i.
Eigen::MatrixXd reference_probabilities(const Eigen::MatrixXd& s, double h) {
  Eigen::MatrixXd p(s.rows(), s.cols());
  for (Eigen::Index i = 0; i < s.rows(); ++i) {
    const long double lo = s.row(i).minCoeff(), hi = s.row(i).maxCoeff();
    long double sum = 0.0L;
    for (Eigen::Index k = 0; k < s.cols(); ++k) {
      const long double e = hi > lo ? std::exp(-static_cast<long double>(h) * (s(i, k) - lo) / (hi - lo)) : 1.0L;
      p(i, k) = static_cast<double>(e);
      sum += e;
    }
    for (Eigen::Index k = 0; k < s.cols(); ++k) p(i, k) = static_cast<double>(p(i, k) / sum);
  }
  return p;
}

}  // namespace

// Step counts below, at and around the tiles of 8 steps the sums are taken in; each
// S_i is the sum of the remaining costs, and bit for bit S_{i+1} + cost_i added from the end.
TEST(CostToGo, SumsTheRemainingStepsOfEveryRollout) {
  for (Eigen::Index steps : {1, 7, 8, 9, 16, 23, 500})
    for (Eigen::Index rollouts : {1, 2, 3, 5, 8, 11, 17}) {
      const Eigen::MatrixXd costs = random_costs(steps, rollouts, 3);
      const Eigen::MatrixXd s = cost_to_go(costs);
      ASSERT_EQ(s.rows(), steps);
      ASSERT_EQ(s.cols(), rollouts);
      for (Eigen::Index k = 0; k < rollouts; ++k) {
        double from_the_end = 0.0;
        for (Eigen::Index i = steps - 1; i >= 0; --i) {
          from_the_end += costs(i, k);
          long double tail = 0.0L;
          for (Eigen::Index j = i; j < steps; ++j) tail += costs(j, k);
          EXPECT_NEAR(s(i, k), static_cast<double>(tail), 1e-12 * static_cast<double>(tail))
              << steps << " steps, " << rollouts << " rollouts";
          EXPECT_EQ(s(i, k), from_the_end) << steps << " steps, " << rollouts << " rollouts, step " << i;
        }
      }
    }
}

TEST(PathProbabilities, MatchEquationFiveWrittenOut) {
  for (Eigen::Index rollouts : {1, 2, 5, 10, 13})
    for (double h : {0.5, 10.0, 800.0}) {  // 800: most exponentials below e^-708, many subnormal
      Eigen::MatrixXd s = cost_to_go(random_costs(9, rollouts, 11));
      s.row(4).setConstant(3.0);  // a row of equal costs among rows of different ones
      const Eigen::MatrixXd p = path_probabilities(s, h), expected = reference_probabilities(s, h);
      ASSERT_EQ(p.rows(), 9);
      ASSERT_EQ(p.cols(), rollouts);
      for (Eigen::Index i = 0; i < p.size(); ++i)
        EXPECT_NEAR(p.data()[i], expected.data()[i], 1e-14 + 1e-13 * expected.data()[i])
            << rollouts << " rollouts, h " << h << ", entry " << i;
      EXPECT_LT((p.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-14);
    }
}

// Finite costs whose range overflows (±1e308) or whose −h/range does (a subnormal range)
// still give eq. 5's probabilities.
TEST(PathProbabilities, StayFiniteAtTheEdgesOfTheDoubleRange) {
  const double big = 1e308, tiny = 4e-320;
  Eigen::MatrixXd wide(2, 3), narrow(1, 3);
  wide << -big, 0.0, big, 1.0, 2.0, 3.0;
  narrow << 0.0, tiny, 2.0 * tiny;
  const Eigen::MatrixXd p = path_probabilities(wide, 2.0), q = path_probabilities(narrow, 2.0);
  ASSERT_TRUE(p.allFinite());
  ASSERT_TRUE(q.allFinite());
  // Every row is −big, 0, big or 1, 2, 3 or 0, tiny, 2·tiny: the same normalised costs 0, ½, 1.
  const Eigen::MatrixXd expected = reference_probabilities((Eigen::MatrixXd(1, 3) << 0.0, 0.5, 1.0).finished(), 2.0);
  for (Eigen::Index k = 0; k < 3; ++k) {
    EXPECT_NEAR(p(0, k), expected(0, k), 1e-15) << k;
    EXPECT_NEAR(p(1, k), expected(0, k), 1e-15) << k;
    EXPECT_NEAR(q(0, k), expected(0, k), 1e-15) << k;
  }
}

TEST(PathProbabilities, RejectBadInput) {
  EXPECT_THROW(path_probabilities(Eigen::MatrixXd::Ones(3, 2), 0.0), InvalidArgument);
  EXPECT_THROW(path_probabilities(Eigen::MatrixXd(0, 2), 1.0), InvalidArgument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Ones(3, 2);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(path_probabilities(nan, 1.0), InvalidArgument);
}
