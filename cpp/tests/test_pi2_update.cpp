// PI²'s update of every DOF at once from the noise's basis projections (the learner's path
// for per-rollout noise) against eq. 6 and the time average written out with explicit
// K × K projection matrices, and the eigenvalue clamp's shortcut against the
// eigendecomposition.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>
#include <random>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/exploration.hpp"
#include "pi2kcca/pi2.hpp"
#include "toy_problem.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

// V clamp(Λ) Vᵀ from the eigendecomposition, the clamp's definition.
Eigen::MatrixXd clamped_by_eigendecomposition(const Eigen::MatrixXd& sigma, const EigenvalueBounds& b) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma);
  const double floor = std::max(b.relative_min * eig.eigenvalues().maxCoeff(), b.absolute_min);
  const Eigen::VectorXd lambda = eig.eigenvalues().cwiseMax(floor).cwiseMin(b.absolute_max);
  return eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
}

// a·b + c as the core's sums take it: fused where the CPU has FMA.
double multiply_add(double a, double b, double c) {
#ifdef FP_FAST_FMA
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

}  // namespace

// 1 to 8 DOFs take the sums compiled for their DOF count (fewer DOFs than a vector register
// holds, exactly as many, more, with overlapping packets at 5 to 7), 9 the one for any
// count; up to 6 DOFs the time average in packets, 7 and 8 one by one; 3 basis functions the
// time average row by row, 8 and 10 in packets of basis functions (10 with an overlapping
// last packet); 3, 4 and 11 rollouts.
TEST(Pi2Updates, EveryDofFromProjectionsMatchesExplicitProjectionMatrices) {
  for (int basis : {3, 8, 10}) {
    DmpOptions options;
    options.n_basis = basis;
    const Dmp dmp(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 0.5, options);
    const PhaseGrid grid = dmp.grid(0.01);
    for (int rollouts : {3, 4, 11})
    for (int dofs : {1, 3, 4, 5, 6, 7, 8, 9}) {
      std::mt19937_64 rng(5);
      Eigen::MatrixXd eps(grid.n_basis(), rollouts * dofs);  // column r·D + d
      standard_normal(rng, eps);
      eps *= 20.0;
      Eigen::MatrixXd costs(grid.n_steps(), rollouts);
      standard_normal(rng, costs);
      const Eigen::MatrixXd p = path_probabilities(cost_to_go(costs.cwiseAbs()), 10.0);
      const Eigen::MatrixXd projections = eps.transpose() * grid.basis_t;
      const Eigen::MatrixXd deltas = pi2_parameter_updates(grid, p, projections, dofs);
      ASSERT_EQ(deltas.rows(), grid.n_basis());
      ASSERT_EQ(deltas.cols(), dofs);
      for (int d = 0; d < dofs; ++d) {
        Eigen::MatrixXd eps_d(grid.n_basis(), rollouts);
        for (int r = 0; r < rollouts; ++r) eps_d.col(r) = eps.col(r * dofs + d);
        // Eq. 6 with δθ_{t_i} = M_{t_i} Σ_k P_{i,k} ε_k, time-averaged.
        const Eigen::VectorXd expected =
            explicit_pi2_update(grid, [&](int i) { return Eigen::VectorXd(eps_d * p.row(i).transpose()); });
        EXPECT_LT((deltas.col(d) - expected).norm(), 1e-12 * expected.norm())
            << basis << " basis functions, " << rollouts << " rollouts, " << dofs << " DOFs, DOF " << d;
      }
      EXPECT_THROW(pi2_parameter_updates(grid, p, projections, dofs + 1), InvalidArgument);
      EXPECT_THROW(pi2_parameter_updates(grid, p.topRows(3), projections, dofs), InvalidArgument);
    }
  }
}

// Every sum of eq. 6 is one chain of multiply-adds from zero, over the rollouts in order,
// then over the steps in order for the time average, whichever register and lane holds it
// (AVX-512's 8 lanes where the CPU has them, Eigen's packets else, plain doubles for few
// DOFs): bit for bit the chains written out here. The projections are also taken as rows of
// a taller matrix, the learner's view of its batch, so that a step's channels are followed
// by others and an 8-lane register's lanes past the last DOF read real numbers.
TEST(Pi2Updates, EverySumIsOneChainOfMultiplyAddsInOrder) {
  for (int basis : {3, 4, 8, 10, 17}) {
    DmpOptions options;
    options.n_basis = basis;
    const Dmp dmp(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 0.5, options);
    const PhaseGrid grid = dmp.grid(0.01);
    const Eigen::Index steps = grid.n_steps();
    const Eigen::MatrixXd& averaging = grid.projected_averaging;
    for (int rollouts : {1, 10, 13})
      for (int dofs : {1, 2, 3, 4, 5, 6, 7, 8, 9, 12}) {
        std::mt19937_64 rng(7);
        Eigen::MatrixXd costs(steps, rollouts), batch(rollouts * dofs + 5, steps);
        standard_normal(rng, costs);
        standard_normal(rng, batch);
        const Eigen::MatrixXd p = path_probabilities(cost_to_go(costs.cwiseAbs()), 10.0);
        const auto projections = batch.topRows(rollouts * dofs);
        const Eigen::MatrixXd deltas = pi2_parameter_updates(grid, p, projections, dofs);
        Eigen::MatrixXd c(steps, dofs);
        for (Eigen::Index i = 0; i < steps; ++i)
          for (int d = 0; d < dofs; ++d) {
            double sum = 0.0;
            for (int k = 0; k < rollouts; ++k) sum = multiply_add(p(i, k), projections(k * dofs + d, i), sum);
            c(i, d) = sum;
          }
        Eigen::MatrixXd expected(basis, dofs);
        for (int j = 0; j < basis; ++j)
          for (int d = 0; d < dofs; ++d) {
            double sum = 0.0;
            for (Eigen::Index i = 0; i < steps; ++i) sum = multiply_add(averaging(j, i), c(i, d), sum);
            expected(j, d) = sum;
          }
        EXPECT_EQ(deltas, expected) << basis << " basis functions, " << rollouts << " rollouts, " << dofs << " DOFs";
      }
  }
}

// A grid of no steps updates nothing: δθ = 0 for every DOF count (the 8-lane sums leave
// out a last step, which there is not).
TEST(Pi2Updates, AGridOfNoStepsGivesZeros) {
  const PhaseGrid grid =
      PhaseGrid::from_activations(1.0, 0.01, Eigen::VectorXd(0), Eigen::VectorXd(0), Eigen::MatrixXd(0, 10));
  for (int dofs : {1, 4, 6, 7, 8, 9}) {
    const Eigen::MatrixXd p(0, 10), projections(10 * dofs, 0);
    const Eigen::MatrixXd deltas = pi2_parameter_updates(grid, p, projections, dofs);
    ASSERT_EQ(deltas.rows(), 10);
    ASSERT_EQ(deltas.cols(), dofs);
    EXPECT_TRUE((deltas.array() == 0.0).all()) << dofs << " DOFs";
  }
}

TEST(EigenvalueClamp, ShortcutAndEigendecompositionAgreeInAndOutOfBounds) {
  std::mt19937_64 rng(2);
  Eigen::MatrixXd q(6, 6);
  standard_normal(rng, q);
  const Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(q).householderQ();
  EigenvalueBounds b;
  b.relative_min = 0.01;
  // In bounds with room (the shortcut); in bounds but below relative_min·trace (the
  // eigendecomposition, nothing to clamp); and out of bounds at both ends.
  const std::vector<Eigen::VectorXd> spectra = {
      (Eigen::VectorXd(6) << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0).finished(),
      (Eigen::VectorXd(6) << 0.07, 1.0, 2.0, 3.0, 5.0, 6.0).finished(),
      (Eigen::VectorXd(6) << 1e-6, 1e-3, 2.0, 3.0, 5.0, 6.0).finished()};
  for (size_t s = 0; s < spectra.size(); ++s) {
    const Eigen::MatrixXd sigma = basis * spectra[s].asDiagonal() * basis.transpose();
    const Eigen::MatrixXd ours = clamp_eigenvalues(sigma, b);
    const Eigen::MatrixXd expected = clamped_by_eigendecomposition(sigma, b);
    EXPECT_LT((ours - expected).norm(), 1e-13 * expected.norm()) << "spectrum " << s;
    EXPECT_EQ(ours, ours.transpose()) << "spectrum " << s;
  }
  b.absolute_max = 5.5;
  const Eigen::MatrixXd sigma = basis * spectra[0].asDiagonal() * basis.transpose();
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(clamp_eigenvalues(sigma, b)).eigenvalues();
  EXPECT_NEAR(lambda.maxCoeff(), 5.5, 1e-12);
}
