// The path probabilities' exponential (exp_nonpositive.hpp) against the long-double
// exponential of the C library: within one unit in the last place, exact at 0, rounded
// into the subnormal range and to 0 below it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "exp_nonpositive.hpp"

namespace {

// |got − e^x| in units of the last place of e^x: the spacing of doubles in e^x's own binade
// (not the one above a power of two that e^x rounds up to, twice as wide), the smallest
// subnormal's where e^x is subnormal or below.
double ulps_from_exact(double got, double x) {
  const long double exact = std::exp(static_cast<long double>(x));
  const int binade = std::max(std::ilogb(exact), std::numeric_limits<double>::min_exponent - 1);
  const long double ulp = std::ldexp(1.0L, binade - (std::numeric_limits<double>::digits - 1));
  return static_cast<double>(std::fabs(static_cast<long double>(got) - exact) / ulp);
}

std::vector<double> exponentials(std::vector<double> x) {
  pi2kcca::detail::exp_nonpositive(x.data(), static_cast<Eigen::Index>(x.size()));
  return x;
}

}  // namespace

TEST(ExpNonpositive, WithinOneUlpOverTheProbabilitiesRange) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-12.0, 0.0);
  std::vector<double> x(200001);
  for (double& v : x) v = uniform(rng);
  const std::vector<double> e = exponentials(x);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, ulps_from_exact(e[i], x[i]));
  EXPECT_LT(worst, 1.0);
}

TEST(ExpNonpositive, WithinOneUlpDownToTheSmallestSubnormal) {
  // Every 1/64 from −746 to 0, and around the edges of the normal and subnormal ranges.
  std::vector<double> x;
  for (int i = 0; i <= 746 * 64; ++i) x.push_back(-i / 64.0);
  for (double edge : {-708.3964185322641, -745.1332191019411, -744.44007192138122}) {
    x.push_back(std::nextafter(edge, 0.0));
    x.push_back(edge);
    x.push_back(std::nextafter(edge, -1e9));
  }
  const std::vector<double> e = exponentials(x);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_LE(ulps_from_exact(e[i], x[i]), 1.0) << "x = " << x[i];
}

TEST(ExpNonpositive, ExactAtZeroAndZeroFarBelow) {
  const std::vector<double> e = exponentials({0.0, -0.0, -1e-300, -746.0, -1e4, -1e308,
                                              -std::numeric_limits<double>::infinity(),
                                              std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(e[0], 1.0);
  EXPECT_EQ(e[1], 1.0);
  EXPECT_EQ(e[2], 1.0);
  for (int i = 3; i < 7; ++i) EXPECT_EQ(e[i], 0.0) << i;
  EXPECT_TRUE(std::isnan(e[7]));
}

// One argument below −708 takes the whole array through the subnormal-safe scaling; a
// normal result is the same either way, bit for bit.
TEST(ExpNonpositive, NormalResultsDoNotDependOnTheOtherArguments) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> uniform(-708.0, 0.0);
  std::vector<double> x(1001);
  for (double& v : x) v = uniform(rng);
  std::vector<double> with_tiny = x;
  with_tiny.push_back(-720.0);
  const std::vector<double> alone = exponentials(x), together = exponentials(with_tiny);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(alone[i], together[i]) << "x = " << x[i];
}

// Each result is the same bits whether its argument goes through the vectorised loop's
// body (packets of 4 or, in the AVX-512 copy, 8) or alone through its scalar remainder:
// the arithmetic is element by element, so the vector width cannot change it.
TEST(ExpNonpositive, ResultsDoNotDependOnTheVectorWidth) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-745.0, 0.0);
  for (const std::size_t n : {1, 3, 4, 7, 8, 9, 15, 16, 17, 33, 1000}) {
    std::vector<double> x(n);
    for (double& v : x) v = uniform(rng);
    const std::vector<double> together = exponentials(x);
    for (std::size_t i = 0; i < n; ++i) {
      double alone = x[i];
      pi2kcca::detail::exp_nonpositive(&alone, 1);
      EXPECT_EQ(together[i], alone) << "x = " << x[i] << " of " << n;
    }
  }
}

// Eq. 5's normalised exponentials of a rows × cols array: each the plain exponential divided
// by its row's sum, added up here in column order, by a product with its inverse, bit for
// bit; for shapes within one tile of rows and across several with a remainder, one and
// several columns, and a subnormal argument (the raise reporting it).
TEST(ExpNonpositive, NormalisedRowsAreTheColumnOrderSumsOfTheSameExponentials) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-30.0, 0.0);
  for (const auto& [rows, cols] : {std::pair<int, int>{1, 1}, {7, 1}, {8, 2}, {500, 10}, {13, 3}, {4, 11}, {17, 5}}) {
    for (bool subnormal : {false, true}) {
      std::vector<double> x(static_cast<std::size_t>(rows) * cols);
      for (double& v : x) v = uniform(rng);
      if (subnormal) x.back() = -720.0;
      const std::vector<double> plain = exponentials(x);
      std::vector<double> normalised = x;
      const bool raised_subnormal =
          pi2kcca::detail::raise_to_lowest(normalised.data(), static_cast<Eigen::Index>(normalised.size()));
      ASSERT_EQ(raised_subnormal, subnormal);
      pi2kcca::detail::exp_normalised_rows(normalised.data(), rows, cols, raised_subnormal);
      for (int i = 0; i < rows; ++i) {
        double sum = plain[i];
        for (int j = 1; j < cols; ++j) sum += plain[static_cast<std::size_t>(j) * rows + i];
        const double inverse = 1.0 / sum;
        for (int j = 0; j < cols; ++j) {
          const std::size_t at = static_cast<std::size_t>(j) * rows + i;
          EXPECT_EQ(normalised[at], plain[at] * inverse) << rows << " x " << cols << ", row " << i << ", column " << j;
        }
      }
    }
  }
}
