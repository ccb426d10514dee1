// The basis product Aᵀ B (basis_product.hpp) gives Eigen's product bit for bit, on every
// shape: those it computes itself (an even number of rows) and those it hands to Eigen.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include "basis_product.hpp"
#include "differing_bits.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/dmp.hpp"
#include "pi2kcca/phase.hpp"

namespace {

using pi2kcca::testing::differing_bits;
using pi2kcca::detail::column_support;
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
        transposed_product(a, b, column_support(b), product);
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
      transposed_product(a, b, column_support(b), without);
      transposed_product(a, b, column_support(b), with, zero_rows);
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
    transposed_product(a, b, column_support(b), product);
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
  transposed_product(a_block, b_block, column_support(b_block), product);
  EXPECT_EQ(differing_bits(product, by_eigen), 0);
}

// A grid's basis is 0 beyond a band of basis functions at each step: spread entries inside
// a random band per column (starting at odd and even k, before, across and after the
// first multiple of 8 k's where the 4- and 2-row kernels alternate accumulators; some
// columns all 0), and A's entries both spread and so small that chains underflow to zeros
// of either sign. The product skips the terms outside the support, bit for bit Eigen's;
// and so with a support that covers more than the band.
TEST(BasisProduct, SkipsTheZerosOutsideTheSupportBitForBit) {
  std::mt19937_64 rng(13);
  for (const Eigen::Index rows : {2, 4, 6, 8, 10, 12, 14, 22, 60, 62})
    for (const Eigen::Index depth : {3, 10, 16, 17, 24})
      for (const Eigen::Index cols : {1, 2, 5, 9, 500}) {
        std::uniform_int_distribution<Eigen::Index> pick(0, depth);
        Eigen::MatrixXd b = spread(depth, cols, rng);
        for (Eigen::Index j = 0; j < cols; ++j) {
          Eigen::Index first = pick(rng), end = pick(rng);
          if (first > end) std::swap(first, end);
          b.col(j).head(first).setZero();
          b.col(j).tail(depth - end).setZero();
        }
        for (const double tiny : {1.0, 0x1p-1060}) {
          const Eigen::MatrixXd a = tiny * spread(depth, rows, rng);
          Eigen::MatrixXd by_eigen, product, with_covering;
          by_eigen.noalias() = a.transpose() * b;
          transposed_product(a, b, column_support(b), product);
          EXPECT_EQ(differing_bits(product, by_eigen), 0) << rows << " x " << depth << " x " << cols << " scale " << tiny;
          Eigen::Matrix2Xi covering(2, cols);
          covering.row(0).setZero();
          covering.row(1).setConstant(static_cast<int>(depth));
          transposed_product(a, b, covering, with_covering);
          EXPECT_EQ(differing_bits(with_covering, by_eigen), 0) << rows << " x " << depth << " x " << cols;
        }
      }
}

TEST(BasisProduct, ColumnSupportIsFromTheFirstToTheLastEntryThatIsNotZero) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(6, 5);
  b(2, 0) = 1.0;                                                    // one entry: [2, 3)
  b(1, 1) = -0.0, b(3, 1) = 2.0, b(4, 1) = -1.0;                    // −0 is 0: [3, 5)
  b(0, 2) = std::nan(""), b(5, 2) = 1e-300;                         // NaN is not 0: [0, 6)
  b(0, 4) = 3.0, b(2, 4) = 0.0, b(5, 4) = 4.0;                      // a zero inside: [0, 6)
  const Eigen::Matrix2Xi support = column_support(b);               // column 3 all 0: [0, 0)
  Eigen::Matrix2Xi expected(2, 5);
  expected << 2, 3, 0, 0, 0,
              3, 5, 6, 0, 6;
  EXPECT_EQ(support, expected);
}

// A grid's basis_support: outside it every step's basis is 0, its first and last entries
// are not, and about a third of the UR5 grid's entries (10 basis functions, 500 steps) are
// beyond it.
TEST(BasisProduct, GridSupportBoundsEachStepsBasis) {
  const double alpha_s = pi2kcca::DmpOptions{}.alpha_s();
  const auto basis = pi2kcca::BasisFunctions::evenly_spaced_in_time(10, alpha_s);
  const pi2kcca::PhaseGrid grid = pi2kcca::PhaseGrid::make(basis, alpha_s, 0.5, 0.001, 500);
  ASSERT_EQ(grid.basis_support.cols(), grid.n_steps());
  long outside = 0;
  for (int n = 0; n < grid.n_steps(); ++n) {
    const int first = grid.basis_support(0, n), end = grid.basis_support(1, n);
    ASSERT_LT(first, end) << n;
    EXPECT_NE(grid.basis_t(first, n), 0.0) << n;
    EXPECT_NE(grid.basis_t(end - 1, n), 0.0) << n;
    EXPECT_TRUE(grid.basis_t.col(n).head(first).isZero(0.0)) << n;
    EXPECT_TRUE(grid.basis_t.col(n).tail(grid.n_basis() - end).isZero(0.0)) << n;
    outside += grid.n_basis() - (end - first);
  }
  EXPECT_GT(outside, grid.basis_t.size() / 5);
}

// A support that reaches beyond B's rows covers them all: the same bits, nothing read
// beyond them.
TEST(BasisProduct, ASupportBeyondTheRowsCoversThem) {
  std::mt19937_64 rng(17);
  const Eigen::MatrixXd a = spread(10, 12, rng), b = spread(10, 9, rng);
  Eigen::Matrix2Xi beyond(2, 9);
  beyond.row(0).setConstant(-3);
  beyond.row(1).setConstant(15);
  Eigen::MatrixXd by_eigen, product;
  by_eigen.noalias() = a.transpose() * b;
  transposed_product(a, b, beyond, product);
  EXPECT_EQ(differing_bits(product, by_eigen), 0);
}

TEST(BasisProduct, RejectsASupportOfOtherColumns) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Ones(10, 6), b = Eigen::MatrixXd::Ones(10, 20);
  Eigen::MatrixXd c;
  EXPECT_THROW(transposed_product(a, b, column_support(b.leftCols(19)), c), pi2kcca::InvalidArgument);
}

}  // namespace
