// The AVX-512 paths (eq. 6's sums, the eigensolver's reduction) against the narrow ones, bit
// for bit, on the same machine: detail::use_narrow_vectors turns the wide paths off. On a
// CPU without AVX-512 both runs take the narrow paths and agree trivially; the narrow
// path's own bits are pinned there by the chain and eigensolver tests.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <vector>

#include "differing_bits.hpp"
#include "pi2kcca/dmp.hpp"
#include "pi2kcca/exploration.hpp"
#include "pi2kcca/pi2.hpp"
#include "pi2kcca/symmetric_eigen.hpp"
#include "qr_chains.hpp"
#include "wide_vector_clones.hpp"

using namespace pi2kcca;

namespace {

Eigen::MatrixXd random_normal(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

// f() with the wide paths, then with the narrow ones (the CPU's choice restored after).
template <typename F>
auto wide_then_narrow(F&& f) {
  auto wide = f();
  detail::use_narrow_vectors(true);
  auto narrow = f();
  detail::use_narrow_vectors(false);
  return std::make_pair(wide, narrow);
}

}  // namespace

// Every size from 1 × 1 to 20 × 20 (the reduction's 8-row blocks and 4-row remainders),
// PI²-CMA's 10 × 10 in lists, and pi2-coupled's 60 × 60: eigenvalues, eigenvectors and
// clamps.
TEST(VectorWidth, EigensolverIsTheSameBitForBit) {
  std::mt19937_64 rng(21);
  std::vector<Eigen::Index> sizes;
  for (Eigen::Index n = 1; n <= 20; ++n) sizes.push_back(n);
  sizes.push_back(60);
  for (const Eigen::Index n : sizes) {
    const Eigen::MatrixXd a = random_normal(n, n, rng);
    const Eigen::MatrixXd sigma = 0.01 * a * a.transpose() - 0.001 * Eigen::MatrixXd::Identity(n, n);
    std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
    const auto [wide, narrow] = wide_then_narrow([&] {
      const SymmetricEigen eig(sigma);
      return std::make_pair(Eigen::MatrixXd(eig.values()), eig.vectors(all));
    });
    EXPECT_EQ(pi2kcca::testing::differing_bits(wide.first, narrow.first), 0) << n << " x " << n;
    EXPECT_EQ(pi2kcca::testing::differing_bits(wide.second, narrow.second), 0) << n << " x " << n;
    EigenvalueBounds bounds;
    bounds.relative_min = 0.05;
    const auto [wide_clamp, narrow_clamp] = wide_then_narrow([&] { return clamp_eigenvalues(sigma, bounds); });
    EXPECT_EQ(pi2kcca::testing::differing_bits(wide_clamp, narrow_clamp), 0) << n << " x " << n;
  }
  std::vector<Eigen::MatrixXd> covariances;
  for (int d = 0; d < 6; ++d) {
    const Eigen::MatrixXd a = random_normal(10, 10, rng);
    covariances.push_back(0.01 * a * a.transpose());
  }
  EigenvalueBounds bounds;
  bounds.relative_min = 0.05;
  const auto [wide, narrow] = wide_then_narrow([&] { return clamp_eigenvalues(covariances, bounds); });
  for (int d = 0; d < 6; ++d) EXPECT_EQ(pi2kcca::testing::differing_bits(wide[d], narrow[d]), 0) << "DOF " << d;
}

// The QR iteration's four chains of a sweep (above 16 × 16, blocks of 12 rows or more) in
// vector lanes against the same chains turned one by one: the same bits, eigenvalues and
// eigenvectors, from 17 × 17 to 70 × 70 (random and indefinite like pi2-coupled's masked
// blends, semi-definite, and with a 30-fold cluster).
TEST(VectorWidth, QrChainsInLanesAreTheChainsOneByOne) {
  std::mt19937_64 rng(5);
  for (Eigen::Index n = 17; n <= 70; ++n)
    for (int kind = 0; kind < 3; ++kind) {
      const Eigen::MatrixXd a = random_normal(n, n, rng);
      Eigen::MatrixXd sigma = 0.01 * a * a.transpose() - 0.001 * Eigen::MatrixXd::Identity(n, n);
      if (kind == 1) sigma = a * a.transpose();
      if (kind == 2) {
        const Eigen::MatrixXd b = a.leftCols(n / 4);
        sigma = b * b.transpose() + 1e-9 * Eigen::MatrixXd::Identity(n, n);
      }
      std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
      const auto decomposed = [&] {
        const SymmetricEigen eig(sigma);
        return std::make_pair(Eigen::MatrixXd(eig.values()), eig.vectors(all));
      };
      const auto in_lanes = decomposed();
      detail::rotate_chains_one_by_one(true);
      const auto one_by_one = decomposed();
      detail::rotate_chains_one_by_one(false);
      EXPECT_EQ(pi2kcca::testing::differing_bits(in_lanes.first, one_by_one.first), 0) << n << ", kind " << kind;
      EXPECT_EQ(pi2kcca::testing::differing_bits(in_lanes.second, one_by_one.second), 0) << n << ", kind " << kind;
    }
}

// Eq. 6's sums over the DOF counts with fixed-size code (1 to 8) and one above, basis
// counts below, at and above a register, and the learner's view of its batch (the rows of a
// taller matrix).
TEST(VectorWidth, ParameterUpdatesAreTheSameBitForBit) {
  for (int basis : {3, 8, 10, 17}) {
    DmpOptions options;
    options.n_basis = basis;
    const Dmp dmp(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 0.5, options);
    const PhaseGrid grid = dmp.grid(0.01);
    for (int rollouts : {1, 10})
      for (int dofs : {1, 3, 4, 5, 6, 7, 8, 9}) {
        std::mt19937_64 rng(3);
        const Eigen::MatrixXd costs = random_normal(grid.n_steps(), rollouts, rng).cwiseAbs();
        const Eigen::MatrixXd batch = random_normal(rollouts * dofs + 3, grid.n_steps(), rng);
        const Eigen::MatrixXd p = path_probabilities(cost_to_go(costs), 10.0);
        const auto [wide, narrow] = wide_then_narrow(
            [&] { return pi2_parameter_updates(grid, p, batch.topRows(rollouts * dofs), dofs); });
        EXPECT_EQ(pi2kcca::testing::differing_bits(wide, narrow), 0)
            << basis << " basis functions, " << rollouts << " rollouts, " << dofs << " DOFs";
      }
  }
}
