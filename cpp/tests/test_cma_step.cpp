// The covariance step of PI²-CMA / PI^BB (Stulp & Sigaud 2012): Σ ← (1−η)Σ + ηΣ_new, decay
// versus adaptation, and the probabilities it weights the samples with. The learner runs use
// the one-DOF toy problem (toy_problem.hpp) where P is one-hot on the best rollout, so
// Σ_new = ε*ε*ᵀ is known from the History: trace(Σ) = K·exploration².
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "pi2kcca/learner.hpp"
#include "pi2kcca/pi2.hpp"
#include "toy_problem.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

constexpr int k = 3;
constexpr double sigma = 50.0, eta = 0.3;

double trace_of(const History& h, int u) { return k * h.exploration(u, 0) * h.exploration(u, 0); }

Eigen::VectorXd step(const History& h, int u) { return (h.weights[u] - h.weights[u - 1]).transpose(); }

LearnerOptions cma_options(Method method, int updates) {
  LearnerOptions o = toy_options(method, updates);
  o.cma.learning_rate = eta;
  return o;
}

}  // namespace

TEST(CmaStep, TimeAveragedProbabilitiesWeightStepsByRemainingTime) {
  const int steps = 6, rollouts = 4;
  Eigen::MatrixXd p(steps, rollouts);
  for (int i = 0; i < steps; ++i)
    for (int r = 0; r < rollouts; ++r) p(i, r) = 1.0 + std::sin(1.7 * i + 0.9 * r);  // not normalised: linearity is the point
  const Eigen::VectorXd got = time_averaged_probabilities(p);
  double norm = 0.0;
  for (int i = 0; i < steps; ++i) norm += steps - i;  // N − i, i = 0 … N−1
  ASSERT_EQ(got.size(), rollouts);
  for (int r = 0; r < rollouts; ++r) {
    double sum = 0.0;
    for (int i = 0; i < steps; ++i) sum += (steps - i) * p(i, r);
    EXPECT_NEAR(got[r], sum / norm, 1e-14) << "rollout " << r;
  }
}

// PI^BB with one-hot P: θ_u − θ_{u−1} is the winning ε itself, so the blended covariance
// has trace (1−η)·trace(Σ_{u−1}) + η‖θ_u − θ_{u−1}‖².
TEST(CmaStep, PiBBBlendsOldCovarianceWithTheWinnersOuterProduct) {
  const History h = Learner(toy_dmp(), toy_terminal_task(), cma_options(Method::pi2bb, 4)).run(2);
  EXPECT_NEAR(trace_of(h, 0), k * sigma * sigma, 1e-9);
  for (int u = 1; u <= 4; ++u) {
    const double expected = (1 - eta) * trace_of(h, u - 1) + eta * step(h, u).squaredNorm();
    EXPECT_NEAR(trace_of(h, u), expected, 1e-9 * expected) << "update " << u;
  }
}

// PI² (projected update) with adaptation: θ_u − θ_{u−1} = Bε* (B: toy_problem.hpp), so
// ε* = B⁻¹(θ_u − θ_{u−1}) and the same recursion holds with ‖ε*‖². This also checks the
// mean update against the explicit projections: a wrong δθ gives a wrong ε* here.
TEST(CmaStep, Pi2WithAdaptationBlendsTheWinnersNoise) {
  for (Method method : {Method::pi2_cma, Method::pi2}) {
    LearnerOptions o = cma_options(method, 4);
    o.covariance = CovarianceUpdate::adapt;
    const History h = Learner(toy_dmp(), toy_terminal_task(), o).run(6);
    const auto b = explicit_pi2_map(h.grid).colPivHouseholderQr();
    for (int u = 1; u <= 4; ++u) {
      const Eigen::VectorXd winner = b.solve(step(h, u));
      const double expected = (1 - eta) * trace_of(h, u - 1) + eta * winner.squaredNorm();
      EXPECT_NEAR(trace_of(h, u), expected, 1e-6 * expected) << method_name(method) << " update " << u;
    }
  }
}

// Decay: Σ_u = decay^u Σ_0 whatever the samples; the method's default picks decay for PI²
// only. Adaptation (checked above) would move the trace by the samples instead.
TEST(CmaStep, DecayScalesCovarianceAndDefaultsFollowTheMethod) {
  for (Method method : {Method::pi2_cma, Method::pi2bb, Method::pi2}) {
    for (CovarianceUpdate cov : {CovarianceUpdate::decay, CovarianceUpdate::method_default}) {
      LearnerOptions o = cma_options(method, 3);
      o.covariance = cov;
      o.decay = 0.8;
      const History h = Learner(toy_dmp(), toy_terminal_task(), o).run(1);
      const bool decays = cov == CovarianceUpdate::decay || method == Method::pi2;
      for (int u = 1; u <= 3; ++u) {
        const double decayed = k * sigma * sigma * std::pow(0.8, u);
        if (decays)
          EXPECT_NEAR(trace_of(h, u), decayed, 1e-9 * decayed) << method_name(method) << " update " << u;
        else
          EXPECT_GT(std::abs(trace_of(h, u) - decayed), 1e-3 * decayed) << method_name(method) << " update " << u;
      }
    }
  }
}

// Per-step noise: Σ_new = Σ_i (N−i) ε_{i,k*}ε_{i,k*}ᵀ / Σ_i (N−i). The noise is redrawn here
// from the seed (per step: K × R standard normals, column by column, one fresh
// std::normal_distribution per draw call, times σ, as GaussianExploration::sample does for
// one DOF). The winner k* is the rollout whose explicit PI² update (PI^BB: mean noise)
// reproduces θ₁ − θ₀; if the redrawn noise were wrong no rollout would match.
TEST(CmaStep, PerStepNoiseCovarianceIsTimeWeightedOverSteps) {
  for (Method method : {Method::pi2_cma, Method::pi2bb}) {
    LearnerOptions o = cma_options(method, 1);
    o.noise = NoiseMode::per_step;
    const std::uint64_t seed = 11;
    const History h = Learner(toy_dmp(), toy_terminal_task(), o).run(seed);
    const int steps = h.grid.n_steps(), rollouts = o.rollouts;
    std::mt19937_64 rng(seed);
    std::vector<Eigen::MatrixXd> eps(steps, Eigen::MatrixXd(k, rollouts));
    for (int n = 0; n < steps; ++n) {
      std::normal_distribution<double> normal(0.0, 1.0);
      for (int r = 0; r < rollouts; ++r)
        for (int j = 0; j < k; ++j) eps[n](j, r) = sigma * normal(rng);
    }
    const Eigen::VectorXd moved = step(h, 1);
    int winner = -1;
    for (int r = 0; r < rollouts; ++r) {
      Eigen::VectorXd predicted = Eigen::VectorXd::Zero(k);
      if (method == Method::pi2bb) {
        for (int n = 0; n < steps; ++n) predicted += eps[n].col(r) / steps;
      } else {
        predicted = explicit_pi2_update(h.grid, [&](int n) { return Eigen::VectorXd(eps[n].col(r)); });
      }
      if ((predicted - moved).norm() < 1e-9 * moved.norm()) winner = r;
    }
    ASSERT_GE(winner, 0) << method_name(method) << ": no rollout explains θ₁ − θ₀";
    double weighted = 0.0, norm = 0.0;
    for (int n = 0; n < steps; ++n) {
      weighted += (steps - n) * eps[n].col(winner).squaredNorm();
      norm += steps - n;
    }
    const double expected = (1 - eta) * k * sigma * sigma + eta * weighted / norm;
    EXPECT_NEAR(trace_of(h, 1), expected, 1e-9 * expected) << method_name(method);
  }
}
