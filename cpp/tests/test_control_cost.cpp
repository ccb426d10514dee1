// The control cost of eq. 4, ½(θ + M_tε)ᵀR(θ + M_tε) per step with R = r·I and
// M_t = g_t g_tᵀ/(g_tᵀg_t), checked against explicit K × K matrices on a hand-made grid.
#include <gtest/gtest.h>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/learner.hpp"
#include "pi2kcca/pi2.hpp"
#include "toy_problem.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

constexpr int steps = 4, k = 3, dofs = 2, rollouts = 2;
constexpr double r_weight = 0.3;

// Activations chosen by hand (not Gaussians): each step mixes the basis differently.
PhaseGrid hand_grid() {
  Eigen::MatrixXd act(steps, k);
  act << 1.0, 0.5, 0.1,
         0.4, 1.0, 0.3,
         0.1, 0.6, 1.0,
         0.0, 0.2, 0.9;
  return PhaseGrid::from_activations(1.0, 0.1, Eigen::VectorXd::LinSpaced(steps, 0.0, 0.3),
                                     Eigen::VectorXd::LinSpaced(steps, 1.0, 0.1), act);
}

Eigen::MatrixXd hand_theta() {  // K × D
  Eigen::MatrixXd theta(k, dofs);
  theta << 1.0, -2.0,
           0.5, 3.0,
          -1.5, 0.25;
  return theta;
}

// Σ_d ½ (θ_d + M_t ε)ᵀ (r·I) (θ_d + M_t ε), every matrix formed explicitly.
double explicit_control(const PhaseGrid& grid, const Eigen::MatrixXd& theta, int n,
                        const std::vector<Eigen::VectorXd>& eps_per_dof) {
  const Eigen::MatrixXd m = projection_matrix(grid, n);
  const Eigen::MatrixXd r_matrix = r_weight * Eigen::MatrixXd::Identity(k, k);
  double cost = 0.0;
  for (int d = 0; d < dofs; ++d) {
    const Eigen::VectorXd u = theta.col(d) + m * eps_per_dof[d];
    cost += 0.5 * u.dot(r_matrix * u);
  }
  return cost;
}

Eigen::VectorXd noise(int d, int rollout, int n = 0) {  // distinct per DOF, rollout, step
  Eigen::VectorXd e(k);
  for (int j = 0; j < k; ++j) e[j] = 0.7 * (j - 1) + 0.9 * d - 1.3 * rollout + 0.4 * n * (j + 1);
  return e;
}

}  // namespace

// Noise constant in time: coefficients from projection_coefficients, as the learner does.
TEST(ControlCost, MatchesExplicitProjectionMatricesForPerRolloutNoise) {
  const PhaseGrid grid = hand_grid();
  const Eigen::MatrixXd theta = hand_theta();
  std::vector<Eigen::MatrixXd> coefficients;
  for (int d = 0; d < dofs; ++d) {
    Eigen::MatrixXd eps(k, rollouts);
    for (int r = 0; r < rollouts; ++r) eps.col(r) = noise(d, r);
    coefficients.push_back(projection_coefficients(grid, eps));
  }
  const Eigen::MatrixXd cost = control_costs(grid, theta, coefficients, r_weight);
  ASSERT_EQ(cost.rows(), steps);
  ASSERT_EQ(cost.cols(), rollouts);
  for (int n = 0; n < steps; ++n)
    for (int r = 0; r < rollouts; ++r)
      EXPECT_NEAR(cost(n, r), explicit_control(grid, theta, n, {noise(0, r), noise(1, r)}), 1e-12)
          << "step " << n << " rollout " << r;
}

// Noise drawn per step: a_{t,k} = g_tᵀε_{t,k}/(g_tᵀg_t), computed here by hand.
TEST(ControlCost, MatchesExplicitProjectionMatricesForPerStepNoise) {
  const PhaseGrid grid = hand_grid();
  const Eigen::MatrixXd theta = hand_theta();
  std::vector<Eigen::MatrixXd> coefficients(dofs, Eigen::MatrixXd(steps, rollouts));
  for (int d = 0; d < dofs; ++d)
    for (int n = 0; n < steps; ++n)
      for (int r = 0; r < rollouts; ++r) {
        const Eigen::VectorXd g = normalised_basis(grid, n);
        coefficients[d](n, r) = g.dot(noise(d, r, n)) / g.dot(g);
      }
  const Eigen::MatrixXd cost = control_costs(grid, theta, coefficients, r_weight);
  for (int n = 0; n < steps; ++n)
    for (int r = 0; r < rollouts; ++r)
      EXPECT_NEAR(cost(n, r), explicit_control(grid, theta, n, {noise(0, r, n), noise(1, r, n)}), 1e-12)
          << "step " << n << " rollout " << r;
}

TEST(ControlCost, ZeroWeightGivesZerosAndBadShapesAreRejected) {
  const PhaseGrid grid = hand_grid();
  const std::vector<Eigen::MatrixXd> a(dofs, Eigen::MatrixXd::Ones(steps, rollouts));
  EXPECT_TRUE(control_costs(grid, hand_theta(), a, 0.0).isZero(0.0));
  EXPECT_THROW(control_costs(grid, hand_theta(), {a[0]}, r_weight), InvalidArgument);
  EXPECT_THROW(control_costs(grid, hand_theta().topRows(2), a, r_weight), InvalidArgument);
  const std::vector<Eigen::MatrixXd> short_a(dofs, Eigen::MatrixXd::Ones(steps - 1, rollouts));
  EXPECT_THROW(control_costs(grid, hand_theta(), short_a, r_weight), InvalidArgument);
}

// The learning curve's control term is the noise-free one: ε = 0, so ½ r Σ_d ‖θ_d‖² at
// every step, from the weights the History itself reports.
TEST(ControlCost, NoiseFreeTermInHistoryIsHalfRThetaSquaredTimesSteps) {
  const double r = 2e-3;
  LearnerOptions o = toy_options(Method::pi2, 3);
  o.h = 10.0;
  const History h = Learner(toy_dmp(), toy_terminal_task(r), o).run(4);
  const int n_steps = h.grid.n_steps();
  ASSERT_EQ(n_steps, 51);
  for (int u = 0; u <= 3; ++u) {
    double theta_squared = 0.0;
    for (Eigen::Index d = 0; d < h.weights[u].rows(); ++d)
      for (Eigen::Index j = 0; j < h.weights[u].cols(); ++j) theta_squared += h.weights[u](d, j) * h.weights[u](d, j);
    EXPECT_NEAR(h.cost_terms(u, control_term), 0.5 * r * theta_squared * n_steps,
                1e-12 * theta_squared) << "update " << u;
    EXPECT_GT(h.cost_terms(u, control_term), 0.0);
  }
  EXPECT_NE(h.weights[3], h.weights[0]);  // the weights moved, so every u is a new check
}
