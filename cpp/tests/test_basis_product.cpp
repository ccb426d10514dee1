// The basis product Aᵀ B (basis_product.hpp) gives Eigen's product bit for bit, on every
// shape: those it computes itself (an even number of rows) and those it hands to Eigen.
#include <gtest/gtest.h>

#include <random>

#include "basis_product.hpp"
#include "differing_bits.hpp"

namespace {

using pi2kcca::testing::differing_bits;
using pi2kcca::detail::transposed_product;

// Entries of either sign and of spread magnitudes (the order of the sums shows in the
// last bits), with exact zeros and negative zeros among them (C = chain + 0 shows there).
Eigen::MatrixXd spread(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-20, 20), pick(0, 19);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const int p = pick(rng);
    m.data()[i] = p == 0 ? 0.0 : p == 1 ? -0.0 : std::ldexp(unit(rng), exponent(rng));
  }
  return m;
}

TEST(BasisProduct, IsEigensProductBitForBit) {
  std::mt19937_64 rng(7);
  for (const Eigen::Index rows : {1, 2, 3, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 30, 40, 44, 60, 64, 100, 120, 122})
    for (const Eigen::Index cols : {1, 2, 3, 4, 5, 7, 9, 33, 499, 500, 501, 502})
      for (const Eigen::Index depth : {1, 3, 7, 8, 9, 10, 16, 17, 24}) {
        const Eigen::MatrixXd a = spread(depth, rows, rng), b = spread(depth, cols, rng);
        Eigen::MatrixXd by_eigen, product;
        by_eigen.noalias() = a.transpose() * b;
        transposed_product(a, b, product);
        ASSERT_EQ(product.rows(), rows);
        ASSERT_EQ(product.cols(), cols);
        EXPECT_EQ(differing_bits(product, by_eigen), 0) << rows << " x " << depth << " x " << cols;
      }
}

// Rows of zeros asked for below the product (the noise-free rollout's in a batch): the
// product above them is the one without, bit for bit, on the kernel's shapes and on those
// it hands to Eigen, and the rows below are +0.
TEST(BasisProduct, ZeroRowsBelowLeaveTheProductAsItIs) {
  std::mt19937_64 rng(5);
  for (const Eigen::Index rows : {1, 4, 6, 10, 60, 62})
    for (const Eigen::Index zero_rows : {1, 2, 6}) {
      const Eigen::MatrixXd a = spread(10, rows, rng), b = spread(10, 500, rng);
      Eigen::MatrixXd without, with = Eigen::MatrixXd::Constant(3, 3, 7.0);  // resized and overwritten
      transposed_product(a, b, without);
      transposed_product(a, b, with, zero_rows);
      ASSERT_EQ(with.rows(), rows + zero_rows);
      ASSERT_EQ(with.cols(), 500);
      EXPECT_EQ(differing_bits(with.topRows(rows), without), 0) << rows << " + " << zero_rows;
      EXPECT_EQ(differing_bits(with.bottomRows(zero_rows), Eigen::MatrixXd::Zero(zero_rows, 500)), 0)
          << rows << " + " << zero_rows;
    }
}

// Large products, which Eigen blocks into panels by cache size (k too, beyond a few
// hundred basis functions): still the same sums.
TEST(BasisProduct, IsEigensProductForLargeBatches) {
  std::mt19937_64 rng(11);
  const struct {
    Eigen::Index rows, depth, cols;
  } shapes[] = {{600, 10, 2001}, {600, 10, 4000}, {1204, 10, 2001}, {1204, 10, 4000}, {602, 10, 2001}, {1206, 10, 4000}, {600, 300, 2001},
                {60, 1000, 500}};
  for (const auto& shape : shapes) {
    const Eigen::MatrixXd a = spread(shape.depth, shape.rows, rng), b = spread(shape.depth, shape.cols, rng);
    Eigen::MatrixXd by_eigen, product;
    by_eigen.noalias() = a.transpose() * b;
    transposed_product(a, b, product);
    EXPECT_EQ(differing_bits(product, by_eigen), 0) << shape.rows << " x " << shape.depth << " x " << shape.cols;
  }
}

// Views with an outer stride (a block of a larger matrix) read as the matrices they show.
TEST(BasisProduct, ReadsBlocksInPlace) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd a = spread(14, 70, rng), b = spread(12, 520, rng);
  const auto a_block = a.block(2, 5, 10, 60);
  const auto b_block = b.block(1, 7, 10, 500);
  Eigen::MatrixXd by_eigen, product;
  by_eigen.noalias() = a_block.transpose() * b_block;
  transposed_product(a_block, b_block, product);
  EXPECT_EQ(differing_bits(product, by_eigen), 0);
}

}  // namespace
