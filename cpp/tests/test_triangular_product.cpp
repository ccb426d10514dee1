// The noise's triangular product L z (triangular_product.hpp) gives Eigen's
// L.triangularView<Lower>() * z bit for bit up to K = 12 (PI²-CMA's per-DOF noise), and
// above it (pi2-coupled's joint factor) its own sums, within rounding of Eigen's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "triangular_product.hpp"
#include "differing_bits.hpp"

namespace {

using pi2kcca::testing::differing_bits;
using pi2kcca::detail::lower_triangular_product;

// Entries of either sign over forty binary orders of magnitude (the order of the sums
// shows in the last bits), some exactly zero.
Eigen::MatrixXd draws(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> exponent(-20, 20), pick(0, 29);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = pick(rng) == 0 ? 0.0 : std::ldexp(normal(rng), exponent(rng));
  return m;
}

TEST(TriangularProduct, IsEigensProductBitForBit) {
  std::mt19937_64 rng(17);
  for (Eigen::Index k = 1; k <= 12; ++k)
    for (Eigen::Index cols = 1; cols <= 41; ++cols)
      for (int trial = 0; trial < 4; ++trial) {
        // The upper triangle holds numbers too: only the lower one may be read.
        const Eigen::MatrixXd lower = draws(k, k, rng), z = draws(k, cols, rng);
        Eigen::MatrixXd by_eigen = z, product = z;
        by_eigen = lower.triangularView<Eigen::Lower>() * by_eigen;
        lower_triangular_product(lower, product);
        ASSERT_EQ(differing_bits(product, by_eigen), 0) << k << " x " << cols << ", trial " << trial;
      }
}

// A block of a larger matrix (the per-DOF noise of a batch) is multiplied in place.
TEST(TriangularProduct, WorksOnABlockInPlace) {
  std::mt19937_64 rng(4);
  const Eigen::MatrixXd lower = draws(10, 10, rng);
  Eigen::MatrixXd batch = draws(12, 30, rng);
  const Eigen::MatrixXd before = batch;
  lower_triangular_product(lower, batch.block(1, 5, 10, 10));
  Eigen::MatrixXd expected = before;
  expected.block(1, 5, 10, 10) = lower.triangularView<Eigen::Lower>() * before.block(1, 5, 10, 10);
  EXPECT_EQ(differing_bits(batch, expected), 0);
}

// Above 12 rows: every size to 70 (the packets of 4 rows from the bottom, the rows left at
// the top, up to 8 columns at a time and the rest), against Eigen's product to rounding,
// the upper triangle not read, in place on a block of a larger matrix (the rest of it left
// as it was). A lower triangle of ones times the unit columns gives their suffix sums'
// pattern exactly, so a term taken from the wrong row or left out shows.
TEST(TriangularProduct, AboveTwelveRowsIsTheProductToRounding) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal;
  for (Eigen::Index k = 13; k <= 70; ++k)
    for (Eigen::Index cols : {1, 7, 8, 10, 17}) {
      Eigen::MatrixXd lower(k, k), batch(k + 3, cols + 2);
      for (Eigen::Index i = 0; i < lower.size(); ++i) lower.data()[i] = normal(rng);
      for (Eigen::Index i = 0; i < batch.size(); ++i) batch.data()[i] = normal(rng);
      const Eigen::MatrixXd before = batch;
      lower_triangular_product(lower, batch.block(1, 1, k, cols));
      const Eigen::MatrixXd expected = lower.triangularView<Eigen::Lower>() * before.block(1, 1, k, cols);
      const double scale = expected.cwiseAbs().maxCoeff();
      EXPECT_LT((batch.block(1, 1, k, cols) - expected).cwiseAbs().maxCoeff(), 1e-14 * k * scale) << k << " x " << cols;
      batch.block(1, 1, k, cols) = before.block(1, 1, k, cols);
      EXPECT_EQ(batch, before) << k << " x " << cols;
    }
  const Eigen::Index k = 37;
  Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(k, k), unit = Eigen::MatrixXd::Identity(k, k);
  ones.triangularView<Eigen::StrictlyUpper>().setConstant(5.0);  // not to be read
  lower_triangular_product(ones, unit);
  EXPECT_EQ(unit, Eigen::MatrixXd(Eigen::MatrixXd::Ones(k, k).triangularView<Eigen::Lower>()));
}

}  // namespace
