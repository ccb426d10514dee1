// Re-use of elite rollouts (LearnerOptions.reuse) on the one-DOF toy problem, where P is
// one-hot on the cheapest rollout (toy_problem.hpp), so each update's outcome is known.
//
// PI^BB then sets θ_u to the weights of the update's cheapest rollout. With reuse = 1 the
// elite carried into update u is the cheapest rollout of update u−1, i.e. θ_{u−1} itself;
// re-based on the new mean its ε is 0 and its cost is J_{u−1} (state cost plus the
// control cost of ε = 0). Hence:
//   * elite cheaper than every fresh rollout ⇒ θ_u = θ_{u−1} exactly and J_u = J_{u−1};
//   * otherwise θ_u is the best fresh rollout, and without control cost J_u is its cost.
// So J_u = min(J_{u−1}, cheapest fresh cost) from update 2 on (update 1 has no earlier
// rollouts to re-use): the curve never rises after update 1. Ignoring the elite
// breaks this (J_u is always the cheapest fresh cost, which sometimes rises), and so does
// keeping its ε relative to the old mean (θ would move although the elite won).
#include <gtest/gtest.h>

#include <algorithm>

#include "pi2kcca/learner.hpp"
#include "toy_problem.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

constexpr int updates = 30;

History toy_run(Method method, int reuse, double control, std::uint64_t seed) {
  LearnerOptions o = toy_options(method, updates);
  o.reuse = reuse;
  o.covariance = CovarianceUpdate::decay;  // keep exploring: Σ does not follow a one-hot P
  o.decay = 0.95;
  return Learner(toy_dmp(), toy_terminal_task(control), o).run(seed);
}

}  // namespace

TEST(Reuse, WithoutElitesThetaIsTheBestFreshRolloutAndTheCurveCanRise) {
  const History h = toy_run(Method::pi2bb, 0, 0.0, 3);
  int rises = 0;
  for (int u = 1; u <= updates; ++u) {
    EXPECT_NEAR(h.cost[u], h.rollout_min_cost[u - 1], 1e-12 * h.cost[u - 1]) << "update " << u;
    rises += h.cost[u] > h.cost[u - 1];
  }
  EXPECT_GT(rises, 0) << "the toy problem must be able to tell elitism from none";
}

TEST(Reuse, WithOneElitePiBBCostIsMinOfPreviousAndBestFresh) {
  for (std::uint64_t seed : {3u, 4u}) {
    const History h = toy_run(Method::pi2bb, 1, 0.0, seed);
    EXPECT_NEAR(h.cost[1], h.rollout_min_cost[0], 1e-12 * h.cost[0]) << "no elite yet";
    int elite_wins = 0, fresh_wins = 0;
    for (int u = 2; u <= updates; ++u) {
      const double expected = std::min(h.cost[u - 1], h.rollout_min_cost[u - 1]);
      EXPECT_NEAR(h.cost[u], expected, 1e-12 * h.cost[u - 1]) << "seed " << seed << " update " << u;
      if (h.cost[u - 1] < h.rollout_min_cost[u - 1]) {
        ++elite_wins;
        EXPECT_EQ(h.weights[u], h.weights[u - 1]) << "the winning elite has ε = 0 after re-basing";
      } else {
        ++fresh_wins;
      }
    }
    // Both branches happen, so both were checked.
    EXPECT_GT(elite_wins, 0) << "seed " << seed;
    EXPECT_GT(fresh_wins, 0) << "seed " << seed;
  }
}

// With a control cost the elite's cost must be recomputed around the new mean: its ε is 0,
// so its control cost is the noise-free ½ r‖θ‖²·N and its total is exactly J_{u−1}. θ
// stays put exactly when that beats every fresh rollout.
TEST(Reuse, EliteControlCostIsRecomputedForTheNewMean) {
  const History h = toy_run(Method::pi2bb, 1, 1e-8, 3);
  int elite_wins = 0;
  for (int u = 2; u <= updates; ++u) {
    ASSERT_GT(h.cost_terms(u - 1, control_term), 1e-3 * h.cost[u - 1]) << "control must matter";
    const bool elite_won = h.cost[u - 1] < h.rollout_min_cost[u - 1];
    elite_wins += elite_won;
    EXPECT_EQ(h.weights[u] == h.weights[u - 1], elite_won) << "update " << u;
  }
  EXPECT_GT(elite_wins, 0);
  EXPECT_LT(elite_wins, updates - 1);
}

// PI² proper (projected, time-averaged update δθ = Bε for one-hot P, B written out in
// toy_problem.hpp). Update 1 moves θ by Δ₁ = Bε* with ε* the best rollout's noise; the
// elite carried over has weights θ₀ + ε* = θ₀ + B⁻¹Δ₁. If it also wins update 2, its
// re-based noise is θ₀ + ε* − θ₁ and θ₂ − θ₁ = B(ε* − Δ₁) = Δ₁ − BΔ₁. Not re-basing
// would give Δ₁; ignoring the elite, B·(a fresh ε).
TEST(Reuse, Pi2UpdateFromAWinningEliteUsesItsNoiseReBasedOnTheNewMean) {
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 40 && checked < 3; ++seed) {
    const History h = toy_run(Method::pi2, 1, 0.0, seed);
    // Update 2's elite is update 1's cheapest rollout, of cost rollout_min_cost[0].
    if (!(h.rollout_min_cost[0] < h.rollout_min_cost[1])) continue;
    ++checked;
    const Eigen::MatrixXd b = explicit_pi2_map(h.grid);
    const Eigen::VectorXd delta1 = (h.weights[1] - h.weights[0]).transpose();
    const Eigen::VectorXd delta2 = (h.weights[2] - h.weights[1]).transpose();
    const Eigen::VectorXd expected = delta1 - b * delta1;
    EXPECT_LT((delta2 - expected).norm(), 1e-9 * delta1.norm()) << "seed " << seed;
    EXPECT_GT((delta2 - delta1).norm(), 1e-3 * delta1.norm()) << "B ≠ I, so the test can tell";
  }
  EXPECT_EQ(checked, 3);
}
