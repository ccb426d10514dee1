// PI²-KCCA: recording, the PCM (eq. 9), guided exploration (§3.3) and the learner method.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/gaussian_kernel.hpp"
#include "pi2kcca/guidance.hpp"
#include "pi2kcca/learner.hpp"
#include "coupled_noise.hpp"
#include "scara_task.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;


TEST(Recording, ProportionalAllocationIsLargestRemainder) {
  Eigen::VectorXd p(4);
  p << 0.52, 0.27, 0.13, 0.08;
  const std::vector<int> copies = proportional_allocation(p, 10);
  EXPECT_EQ(copies, (std::vector<int>{5, 3, 1, 1}));  // floors 5, 2, 1, 0; remainders .7, .8 win
  for (int k = 0; k < 4; ++k) EXPECT_LT(std::abs(copies[k] - 10 * p[k]), 1.0);
  EXPECT_EQ(proportional_allocation(Eigen::VectorXd::Constant(4, 0.25), 2), (std::vector<int>{1, 1, 0, 0}));
  EXPECT_THROW(proportional_allocation(-p, 10), InvalidArgument);
}

TEST(Recording, KeepsTheNewestPairs) {
  std::mt19937_64 rng(1);
  RecordedNoise recorded(25);
  for (int u = 0; u < 4; ++u) {
    Eigen::VectorXd p = Eigen::VectorXd::Zero(10);
    p.head(5).setConstant(0.2);  // 5 rollouts × 2 copies per update
    recorded.record(coupled_noise(rng, 10, false), p, kDofs);
  }
  EXPECT_EQ(recorded.n_pairs(), 25);
  int copies = 0;
  for (const RecordedRollout& r : recorded.rollouts()) copies += r.copies;
  EXPECT_EQ(copies, 25);
  // 20 distinct rollouts recorded, 40 pairs; the oldest 15 pairs are gone.
  EXPECT_EQ(recorded.rollouts().back().id, 19);
  EXPECT_EQ(recorded.rollouts().front().id, 7);
  EXPECT_EQ(recorded.rollouts().front().copies, 1);
}

TEST(Pcm, HasTheDocumentedStructure) {
  std::mt19937_64 rng(2);
  const Eigen::MatrixXd eps = coupled_noise(rng, 200, true);
  const PseudoCovariance pcm = fitted_pcm(eps);
  const Eigen::MatrixXd& m = pcm.matrix;
  ASSERT_EQ(m.rows(), kDofs);
  ASSERT_EQ(m.cols(), kDofs);
  for (int i = 0; i < kDofs; ++i)
    for (int j = 0; j < kDofs; ++j) {
      EXPECT_EQ(std::isnan(m(i, j)), std::isnan(m(j, i)));
      if (!std::isnan(m(i, j))) {
        EXPECT_EQ(m(i, j), m(j, i));
      }
    }
  EXPECT_TRUE(std::isnan(m(1, 2)));  // between two non-reference joints: not estimated
  for (int j = 1; j < kDofs; ++j) {
    const JointCoupling& c = *pcm.couplings[j];
    EXPECT_GE(m(0, j), 0.0);
    EXPECT_LT(m(0, j), 1.0);
    EXPECT_EQ(m(0, j), c.model.correlations[0]);
    // Γ = trace(K̃)/n recomputed from the training rows: 1 − the mean of the kernel.
    const double n = c.model.n_samples();
    for (const auto& [joint, rows, width] :
         {std::tuple{0, c.model.x_train, c.model.width_x}, std::tuple{j, c.model.y_train, c.model.width_y}}) {
      const Eigen::MatrixXd k = gaussian_kernel(rows, rows, width);
      const Eigen::MatrixXd centred = centre_train_gram(k, centring_of(k));
      EXPECT_NEAR(m(joint, joint), centred.trace() / n, 1e-12);
      EXPECT_NEAR(m(joint, joint), 1.0 - k.mean(), 1e-12);
      EXPECT_GE(m(joint, joint), 0.0);
      EXPECT_LE(m(joint, joint), 1.0 - 1.0 / n + 1e-12);
    }
  }
  EXPECT_TRUE(pcm.couplings[1]->test.significant) << pcm.couplings[1]->test.describe();
  EXPECT_FALSE(pcm.couplings[2]->test.significant) << pcm.couplings[2]->test.describe();
  EXPECT_EQ(pcm.couplings[1]->test.n_test, 100);  // odd ids of 200 distinct rollouts
  EXPECT_TRUE(std::isnan(pcm.heldout_correlations()[0]));
}

TEST(Pcm, NeedsEnoughDistinctRolloutsOnBothSides) {
  std::mt19937_64 rng(3);
  EXPECT_FALSE(fit_pseudo_covariance(record_uniformly(coupled_noise(rng, 6, true)), 0, {}, 0.05));
  EXPECT_TRUE(fit_pseudo_covariance(record_uniformly(coupled_noise(rng, 8, true)), 0, {}, 0.05));
}

TEST(Pcm, FisherTestAndNormalQuantile) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(normal_quantile(0.05), -1.6448536269514722, 1e-13);
  const CouplingTest t = fisher_z_test(0.5, 28, 0.05);
  EXPECT_NEAR(t.z, std::atanh(0.5) * 5.0, 1e-12);
  EXPECT_TRUE(t.significant);
  EXPECT_FALSE(fisher_z_test(-0.9, 100, 0.05).significant);  // one-sided
  EXPECT_THROW(fisher_z_test(0.5, 3, 0.05), InvalidArgument);
}

// Many batches of 10 rollouts guided by one fitted PCM. Tolerances (5 standard errors):
// per batch the predicted part sums to zero, so a coordinate's grand mean is the residual
// √(1−ρ²)·z̄ alone, of variance ≤ Σ_ii/N; the batch mean of ‖ε_j‖² is
// ρ² tr Σ + (1−ρ²)Σ_r‖z_r‖²/R + 2ρ√(1−ρ²)√trΣ Σ_r ẑ_r b̂ᵀz_r/R, of variance
// ≤ (2 tr Σ² + tr Σ · λ_max)/R, hence ≤ that/B for the mean of B batches.
TEST(Guidance, GuidedNoiseHasZeroMeanTheTraceOfSigmaAndFollowsTheReference) {
  std::mt19937_64 rng(4);
  const PseudoCovariance pcm = fitted_pcm(coupled_noise(rng, 200, true));
  ASSERT_TRUE(pcm.couplings[1]->test.significant);
  GaussianExploration exploration(Eigen::VectorXd::Constant(kDofs, kSigma), kBasis);
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(kBasis, 100.0, 900.0);
  Eigen::MatrixXd rotation = Eigen::MatrixXd::Random(kBasis, kBasis);
  rotation = Eigen::HouseholderQR<Eigen::MatrixXd>(rotation).householderQ();
  const Eigen::MatrixXd sigma_1 = rotation * lambda.asDiagonal() * rotation.transpose();
  exploration.set_covariance(1, sigma_1);

  const int rollouts = 10, batches = 4000, n = rollouts * batches;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(kBasis), feature(n), along(n), plain_along(n);
  double sum_squares = 0.0;
  const Eigen::VectorXd& c = pcm.couplings[1]->direction;
  for (int b = 0; b < batches; ++b) {
    Eigen::MatrixXd eps;
    exploration.sample(rng, rollouts, eps);
    const Eigen::MatrixXd plain = eps;
    const GuidanceOutcome outcome = guide_noise(pcm, exploration, eps);
    ASSERT_EQ(outcome.guided, std::vector<int>{1});
    ASSERT_EQ(outcome.unguided.size(), 1u);
    for (int r = 0; r < rollouts; ++r) {
      ASSERT_EQ(eps.col(r * kDofs), plain.col(r * kDofs));          // the reference stays plain
      ASSERT_EQ(eps.col(r * kDofs + 2), plain.col(r * kDofs + 2));  // fallback: plain noise
      const Eigen::VectorXd e = eps.col(r * kDofs + 1);
      sum += e;
      sum_squares += e.squaredNorm();
      feature[b * rollouts + r] = c.dot(coupling_function(eps.col(r * kDofs)));
      along[b * rollouts + r] = c.dot(e);
      plain_along[b * rollouts + r] = c.dot(plain.col(r * kDofs + 1));
    }
  }
  const Eigen::VectorXd mean = sum / n;
  for (int i = 0; i < kBasis; ++i) EXPECT_LT(std::abs(mean[i]), 5.0 * std::sqrt(sigma_1(i, i) / n)) << i;
  const double trace = sigma_1.trace();
  const double trace_tolerance =
      5.0 * std::sqrt((2.0 * (sigma_1 * sigma_1).trace() + trace * lambda.maxCoeff()) / rollouts / batches);
  EXPECT_NEAR(sum_squares / n, trace, trace_tolerance);
  // Along the pre-image direction the guided noise of joint 1 follows f(ε_0), as the
  // training pairs did; the plain noise it replaced does not (|r| < 5/√n under independence).
  EXPECT_GT(pearson(along, feature), 0.5);
  EXPECT_LT(std::abs(pearson(plain_along, feature)), 5.0 / std::sqrt(n));
}

// Under independence the held-out test rejects at about its level: 20 independent data
// sets at α = 0.05 give ≥ 6 rejections with probability 0.3 %.
TEST(Guidance, IndependentJointsFallBackAtTheTestLevel) {
  std::mt19937_64 rng(5);
  int significant = 0;
  for (int set = 0; set < 20; ++set) {
    const PseudoCovariance pcm = fitted_pcm(coupled_noise(rng, 100, false));
    significant += pcm.couplings[1]->test.significant + pcm.couplings[2]->test.significant;
  }
  EXPECT_LE(significant, 2 * 5);  // 40 tests: ≥ 11 rejections has probability 0.2 %
}

TEST(Guidance, FallbackIsLoggedWithUpdateJointAndReason) {
  std::mt19937_64 rng(6);
  KccaGuidanceOptions o;
  o.n_max = 60;
  o.significance = 1e-12;  // z_{1−α} ≈ 7: independent noise cannot pass, so both joints fall back
  KccaGuidance guidance(o, kDofs);
  std::vector<std::string> log;
  const int rollouts = 60;
  const Eigen::MatrixXd recorded = coupled_noise(rng, rollouts, false);
  const Eigen::VectorXd equal = Eigen::VectorXd::Constant(rollouts, 1.0 / rollouts);
  EXPECT_EQ(guidance.conclude(1, 0.5, recorded, equal, log), ExplorationMode::record);
  ASSERT_TRUE(guidance.pcm());
  ASSERT_FALSE(guidance.pcm()->couplings[1]->test.significant);
  ASSERT_FALSE(guidance.pcm()->couplings[2]->test.significant);
  EXPECT_EQ(guidance.conclude(2, 0.3, recorded, equal, log), ExplorationMode::random);  // in the band
  EXPECT_EQ(guidance.conclude(3, 0.1, recorded, equal, log), ExplorationMode::random);  // Trate < min
  EXPECT_TRUE(log.empty());
  GaussianExploration exploration(Eigen::VectorXd::Constant(kDofs, kSigma), kBasis);
  Eigen::MatrixXd eps;
  exploration.sample(rng, 10, eps);
  const Eigen::MatrixXd plain = eps;
  guidance.explore(4, exploration, eps, log);
  EXPECT_EQ(eps, plain);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].rfind("update 4: joint 1 explores unguided: not significant: held-out correlation", 0), 0u)
      << log[0];
  EXPECT_EQ(log[1].rfind("update 4: joint 2 explores unguided", 0), 0u) << log[1];
  // Every joint fell back: the update's noise was plain, so a fast decrease records it.
  EXPECT_EQ(guidance.conclude(4, 0.5, recorded, equal, log), ExplorationMode::record);
}

TEST(Guidance, OptionsAreValidated) {
  auto rejects = [](auto change, int dofs = kDofs) {
    KccaGuidanceOptions o;
    change(o);
    EXPECT_THROW(o.validate(dofs), InvalidArgument);
  };
  rejects([](auto& o) { o.trate_min = 0.5; });
  rejects([](auto& o) { o.trate_max = std::nan(""); });
  rejects([](auto& o) { o.n_max = 6; });
  rejects([](auto& o) { o.reference_joint = kDofs; });
  rejects([](auto& o) { o.kcca.kappa = 0.0; });
  rejects([](auto& o) { o.kcca.n_components = 2; });
  rejects([](auto& o) { o.significance = 1.0; });
  rejects([](auto&) {}, 1);
  KccaGuidanceOptions o;
  o.trate_min = -std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(o.validate(kDofs));
  rejects([](auto& o) { o.recorded_steps = 0; });
  rejects([](auto& o) { o.diagnostic_permutations = -1; });
  LearnerOptions per_step = scara_options(Method::pi2_kcca);
  per_step.noise = NoiseMode::per_step;
  EXPECT_NO_THROW(per_step.validate(4));
}

// The paper's thresholds (0.4 / 0.2) come from its cost scale: on this fixture PI²-CMA's
// Trate exceeds 0.4 at most once per run, so no PCM forms. One threshold of 0.1 for both
// (no dead band) exercises both branches; these tests check the mechanism, not a gain.
LearnerOptions scara_kcca_options() {
  LearnerOptions o = scara_options(Method::pi2_kcca);
  o.kcca.trate_max = o.kcca.trate_min = 0.1;
  return o;
}

TEST(Pi2Kcca, RecordsAndGuidesOnScara) {
  const Robot robot = scara_robot();
  const Learner learner(scara_demo_dmp(), scara_via_one_task(robot), scara_kcca_options());
  int guiding_runs = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const History h = learner.run(seed);
    ASSERT_EQ(h.mode.size(), 100u);
    ASSERT_EQ(h.pcm.size(), 100u);
    int records = 0, guided = 0;
    bool pcm_seen = false;
    for (int u = 0; u < 100; ++u) {
      records += h.mode[u] == ExplorationMode::record;
      guided += h.mode[u] == ExplorationMode::guided;
      if (h.mode[u] == ExplorationMode::record) {
        EXPECT_GT(h.trate[u], 0.1);
      }
      // Guided only after a PCM was fitted and the previous Trate was below trate_min.
      if (h.mode[u] == ExplorationMode::guided) {
        EXPECT_TRUE(pcm_seen);
        EXPECT_LT(h.trate[u - 1], 0.1);
      }
      pcm_seen = pcm_seen || h.pcm[u].size() > 0;
      EXPECT_EQ(std::isnan(h.correlations(u, 0)), true);
    }
    EXPECT_GE(records, 1) << "seed " << seed;
    guiding_runs += guided > 0;
  }
  EXPECT_GE(guiding_runs, 1);
}

TEST(Pi2Kcca, SameSeedSameHistoryBitForBit) {
  const Robot robot = scara_robot();
  const Learner learner(scara_demo_dmp(), scara_via_one_task(robot), scara_kcca_options());
  const History a = learner.run(0), b = learner.run(0);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.exploration, b.exploration);
  EXPECT_EQ(a.trate, b.trate);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.log, b.log);
  EXPECT_TRUE(a.correlations.array().isNaN().matrix() == b.correlations.array().isNaN().matrix());
  EXPECT_EQ(a.correlations.array().isNaN().select(0.0, a.correlations),
            b.correlations.array().isNaN().select(0.0, b.correlations));
  ASSERT_EQ(a.pcm.size(), b.pcm.size());
  for (size_t u = 0; u < a.pcm.size(); ++u) {
    ASSERT_EQ(a.pcm[u].size(), b.pcm[u].size());
    EXPECT_EQ(a.pcm[u].array().isNaN().select(0.0, a.pcm[u]), b.pcm[u].array().isNaN().select(0.0, b.pcm[u]));
  }
  for (size_t u = 0; u < a.weights.size(); ++u) EXPECT_EQ(a.weights[u], b.weights[u]);
}

// Recording draws nothing from the run's generator: with guidance off, PI²-KCCA is PI²-CMA.
TEST(Pi2Kcca, WithoutGuidanceEqualsPi2Cma) {
  const Robot robot = scara_robot();
  LearnerOptions o = scara_kcca_options();
  o.kcca.trate_min = -std::numeric_limits<double>::infinity();
  const Task task = scara_via_one_task(robot);
  const History kcca = Learner(scara_demo_dmp(), task, o).run(3);
  const History cma = Learner(scara_demo_dmp(), task, scara_options(Method::pi2_cma)).run(3);
  EXPECT_GE(std::count(kcca.mode.begin(), kcca.mode.end(), ExplorationMode::record), 1);
  EXPECT_EQ(std::count(kcca.mode.begin(), kcca.mode.end(), ExplorationMode::guided), 0);
  EXPECT_EQ(kcca.cost, cma.cost);
  EXPECT_EQ(kcca.exploration, cma.exploration);
  for (size_t u = 0; u < kcca.weights.size(); ++u) EXPECT_EQ(kcca.weights[u], cma.weights[u]);
}
