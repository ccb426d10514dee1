// The noise's triangular product L z (triangular_product.hpp) gives Eigen's
// L.triangularView<Lower>() * z bit for bit on every shape: the ones it sums itself
// (K ≤ 12) and the larger ones it hands to Eigen.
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
  for (Eigen::Index k = 1; k <= 16; ++k)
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

}  // namespace
