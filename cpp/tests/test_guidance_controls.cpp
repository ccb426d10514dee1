// PI²-KCCA read per time step (the paper's ε_{t,k}), its shuffled control and the
// dependence diagnostic (docs/design.md §2 "PCM and guidance").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "coupled_noise.hpp"
#include "pi2kcca/guidance.hpp"
#include "pi2kcca/learner.hpp"
#include "scara_task.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

// A recording of dependent (or independent) noise in `updates` groups of `per_update`
// rollouts, each rollout once.
RecordedNoise grouped_recording(std::mt19937_64& rng, int updates, int per_update, bool dependent) {
  RecordedNoise recorded(updates * per_update);
  for (int u = 0; u < updates; ++u)
    recorded.record(coupled_noise(rng, per_update, dependent),
                    Eigen::VectorXd::Constant(per_update, 1.0 / per_update), kDofs, u);
  return recorded;
}

// A guidance whose PCM was fitted on 200 rollouts with joint 1 coupled to joint 0, and
// that guides the next update.
KccaGuidance guiding(std::mt19937_64& rng, bool shuffle) {
  KccaGuidanceOptions o;
  o.n_max = 200;
  o.shuffle_reference = shuffle;
  KccaGuidance guidance(o, kDofs, 7);
  std::vector<std::string> log;
  const Eigen::MatrixXd recorded = coupled_noise(rng, 200, true);
  guidance.conclude(1, 0.5, recorded, Eigen::VectorXd::Constant(200, 1.0 / 200), log);
  guidance.conclude(2, 0.1, recorded, Eigen::VectorXd::Constant(200, 1.0 / 200), log);
  return guidance;
}

}  // namespace

TEST(PerStep, RecordedStepsAreTheMiddlesOfEqualParts) {
  EXPECT_EQ(recorded_step_indices(20, 5), (std::vector<int>{2, 6, 10, 14, 18}));
  EXPECT_EQ(recorded_step_indices(500, 2), (std::vector<int>{125, 375}));
  EXPECT_EQ(recorded_step_indices(3, 10), (std::vector<int>{0, 1, 2}));
}

// Per-step recording keeps, at each recorded step, each rollout's ε_t with the copies that
// step's probabilities give it: base probabilities (0.5, 0.3, 0.15, 0.05) over 4 rollouts
// give shares (2, 1.2, 0.6, 0.2), floors (2, 1, 0, 0) and the one remaining copy to the
// largest remainder (0.6): copies (2, 1, 1, 0). Step n rotates the base by n.
TEST(PerStep, RecordsEachStepsNoiseWithThatStepsProbabilities) {
  const int steps = 20, rollouts = 4;
  const double base[4] = {0.5, 0.3, 0.15, 0.05};
  const int base_copies[4] = {2, 1, 1, 0};
  std::mt19937_64 rng(11);
  std::vector<Eigen::MatrixXd> eps(steps, Eigen::MatrixXd(kBasis, rollouts * kDofs));
  Eigen::MatrixXd p(steps, rollouts);
  for (int n = 0; n < steps; ++n) {
    standard_normal(rng, eps[n]);
    for (int r = 0; r < rollouts; ++r) p(n, r) = base[(r + n) % 4];
  }
  KccaGuidanceOptions o;
  o.recorded_steps = 5;
  KccaGuidance guidance(o, kDofs);
  std::vector<const Eigen::MatrixXd*> batches;
  for (const Eigen::MatrixXd& e : eps) batches.push_back(&e);
  std::vector<std::string> log;
  EXPECT_EQ(guidance.conclude(3, 0.5, batches, p, log), ExplorationMode::record);

  std::vector<RecordedRollout> expected;
  for (int n : {2, 6, 10, 14, 18})
    for (int r = 0; r < rollouts; ++r)
      if (base_copies[(r + n) % 4] > 0)
        expected.push_back({0, 3, base_copies[(r + n) % 4], eps[n].middleCols(r * kDofs, kDofs)});
  const auto& recorded = guidance.recorded().rollouts();
  ASSERT_EQ(recorded.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(recorded[i].id, static_cast<long>(i));
    EXPECT_EQ(recorded[i].update, 3);
    EXPECT_EQ(recorded[i].copies, expected[i].copies) << i;
    EXPECT_EQ(recorded[i].noise, expected[i].noise) << i;
  }
  EXPECT_EQ(guidance.recorded().n_pairs(), 5 * rollouts);
}

// Guidance acts on every step's batch: the reference stays plain, the coupled joint is
// redrawn at each of the steps.
TEST(PerStep, GuidesEveryStep) {
  std::mt19937_64 rng(12);
  KccaGuidance guidance = guiding(rng, false);
  ASSERT_TRUE(guidance.pcm()->couplings[1]->test.significant);
  GaussianExploration exploration(Eigen::VectorXd::Constant(kDofs, kSigma), kBasis);
  const int steps = 30;
  std::vector<Eigen::MatrixXd> eps(steps), plain(steps);
  std::vector<Eigen::MatrixXd*> batches;
  for (int n = 0; n < steps; ++n) {
    exploration.sample(rng, 10, eps[n]);
    plain[n] = eps[n];
    batches.push_back(&eps[n]);
  }
  std::vector<std::string> log;
  guidance.explore(3, exploration, batches, log);
  for (int n = 0; n < steps; ++n)
    for (int r = 0; r < 10; ++r) {
      EXPECT_EQ(eps[n].col(r * kDofs), plain[n].col(r * kDofs));
      EXPECT_NE(eps[n].col(r * kDofs + 1), plain[n].col(r * kDofs + 1)) << "step " << n;
    }
  if (!guidance.pcm()->couplings[2]->test.significant) {
    ASSERT_EQ(log.size(), 1u);
    EXPECT_EQ(log[0].rfind("update 3: joint 2 explores unguided at 30 of 30 steps: not significant", 0), 0u)
        << log[0];
  }
}

// The shuffled control: per batch its predicted part has exactly the sum of squares of
// PI²-KCCA's (a permutation of the scores), its noise keeps the trace of Σ_j on average,
// and along the pre-image direction it no longer follows f(ε_0): |r| < 5/√n, the bound of
// independence, while PI²-KCCA's noise does (r > 0.5).
TEST(Shuffled, SameMagnitudeAsGuidanceAndNoLinkToTheReference) {
  std::mt19937_64 rng(13);
  const PseudoCovariance pcm = fitted_pcm(coupled_noise(rng, 200, true));
  ASSERT_TRUE(pcm.couplings[1]->test.significant);
  GaussianExploration exploration(Eigen::VectorXd::Constant(kDofs, kSigma), kBasis);
  const double rho = pcm.couplings[1]->model.correlations[0], residual = std::sqrt(1.0 - rho * rho);
  const Eigen::VectorXd& c = pcm.couplings[1]->direction;
  std::mt19937_64 shuffle(14);
  const int rollouts = 10, batches = 4000, n = rollouts * batches;
  Eigen::VectorXd feature(n), guided_along(n), shuffled_along(n);
  double shuffled_squares = 0.0;
  for (int b = 0; b < batches; ++b) {
    Eigen::MatrixXd plain;
    exploration.sample(rng, rollouts, plain);
    Eigen::MatrixXd guided = plain, shuffled = plain;
    guide_noise(pcm, exploration, guided);
    guide_noise(pcm, exploration, shuffled, &shuffle);
    double guided_part = 0.0, shuffled_part = 0.0;
    for (int r = 0; r < rollouts; ++r) {
      const Eigen::VectorXd z = plain.col(r * kDofs + 1);
      guided_part += (guided.col(r * kDofs + 1) - residual * z).squaredNorm();
      shuffled_part += (shuffled.col(r * kDofs + 1) - residual * z).squaredNorm();
      shuffled_squares += shuffled.col(r * kDofs + 1).squaredNorm();
      feature[b * rollouts + r] = c.dot(coupling_function(plain.col(r * kDofs)));
      guided_along[b * rollouts + r] = c.dot(guided.col(r * kDofs + 1));
      shuffled_along[b * rollouts + r] = c.dot(shuffled.col(r * kDofs + 1));
    }
    ASSERT_NEAR(shuffled_part, guided_part, 1e-9 * guided_part);
  }
  // Σ = σ²I: the tolerance of the guidance test with tr Σ² = Kσ⁴ and λ_max = σ².
  const double trace = kBasis * kSigma * kSigma, s2 = kSigma * kSigma;
  EXPECT_NEAR(shuffled_squares / n, trace, 5.0 * std::sqrt((2.0 * kBasis * s2 * s2 + trace * s2) / n));
  EXPECT_GT(pearson(guided_along, feature), 0.5);
  EXPECT_LT(std::abs(pearson(shuffled_along, feature)), 5.0 / std::sqrt(n));
}

// With a planted coupling the real held-out correlation beats every permutation; without
// one it does so about as often as chance (1 in 11 for 10 permutations): 40 independent
// cases give ≥ 10 such wins with probability below 0.5 %.
TEST(Diagnostic, AboveChanceOnlyForAPlantedCoupling) {
  std::mt19937_64 rng(15), permute(16);
  KccaOptions kcca;
  const RecordedNoise planted = grouped_recording(rng, 10, 20, true);
  const PseudoCovariance pcm = *fit_pseudo_covariance(planted, 0, kcca, 0.05);
  const std::vector<DependenceCheck> checks = dependence_diagnostic(planted, pcm, kcca, 10, 4, permute);
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_EQ(checks[0].joint, 1);
  EXPECT_EQ(checks[0].update, 4);
  EXPECT_EQ(checks[0].heldout_correlation, pcm.couplings[1]->test.heldout_correlation);
  EXPECT_GT(checks[0].heldout_correlation, 0.8);
  EXPECT_LT(checks[0].permuted.maxCoeff(), 0.5);

  int wins = 0;
  std::vector<double> permuted;
  for (int set = 0; set < 20; ++set) {
    const RecordedNoise independent = grouped_recording(rng, 10, 20, false);
    const PseudoCovariance null_pcm = *fit_pseudo_covariance(independent, 0, kcca, 0.05);
    for (const DependenceCheck& check : dependence_diagnostic(independent, null_pcm, kcca, 10, 0, permute)) {
      wins += check.heldout_correlation > check.permuted.maxCoeff();
      permuted.insert(permuted.end(), check.permuted.data(), check.permuted.data() + check.permuted.size());
    }
  }
  EXPECT_LT(wins, 10);
  std::nth_element(permuted.begin(), permuted.begin() + permuted.size() / 2, permuted.end());
  EXPECT_LT(std::abs(permuted[permuted.size() / 2]), 0.05);  // 400 values of sd ≈ 1/√100
}

// Per-step PI²-KCCA on the SCARA task: it records and guides; without guidance it is
// per-step PI²-CMA bit for bit; its shuffled control follows it exactly until the first
// guided update (the permutations draw from a generator of their own).
TEST(PerStep, Pi2KccaRunsAndItsControlsSeparate) {
  const Robot robot = scara_robot();
  const Task task = scara_via_one_task(robot);
  LearnerOptions o = scara_options(Method::pi2_kcca);
  o.noise = NoiseMode::per_step;
  o.updates = 40;
  // Per-step noise averages over the steps: Trate stays near 0.01 on this fixture.
  o.kcca.trate_max = o.kcca.trate_min = 0.01;
  LearnerOptions shuffled = o;
  shuffled.method = Method::pi2_kcca_shuffled;
  LearnerOptions unguided = o;
  unguided.kcca.trate_min = -std::numeric_limits<double>::infinity();
  LearnerOptions cma = o;
  cma.method = Method::pi2_cma;
  int guided_runs = 0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const History h = Learner(scara_demo_dmp(), task, o).run(seed);
    const auto first = std::find(h.mode.begin(), h.mode.end(), ExplorationMode::guided);
    if (first == h.mode.end()) continue;
    ++guided_runs;
    EXPECT_FALSE(h.dependence.empty());
    const History s = Learner(scara_demo_dmp(), task, shuffled).run(seed);
    EXPECT_EQ(s.method, Method::pi2_kcca_shuffled);
    // History index u + 1 follows the first guided update (a guided joint may be one the
    // task's cost ignores, e.g. the SCARA's tool roll, so the weights tell, not the cost).
    const int u = static_cast<int>(first - h.mode.begin());
    EXPECT_EQ(s.cost.head(u + 1), h.cost.head(u + 1));
    for (int i = 0; i <= u; ++i) EXPECT_EQ(s.weights[i], h.weights[i]);
    EXPECT_NE(s.weights[u + 1], h.weights[u + 1]);
  }
  EXPECT_GE(guided_runs, 1);
  const History a = Learner(scara_demo_dmp(), task, unguided).run(5);
  const History b = Learner(scara_demo_dmp(), task, cma).run(5);
  EXPECT_GE(std::count(a.mode.begin(), a.mode.end(), ExplorationMode::record), 1);
  EXPECT_EQ(a.cost, b.cost);
  for (size_t u = 0; u < a.weights.size(); ++u) EXPECT_EQ(a.weights[u], b.weights[u]);
}
