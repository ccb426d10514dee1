// Learners on the paper's Experiment 1 and the invariants of a run.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/learner.hpp"
#include "pi2kcca/movement.hpp"
#include "pi2kcca/pi2.hpp"
#include "scara_task.hpp"
#include "toy_problem.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

double via_error(const Robot& robot, const Eigen::MatrixXd& trajectory) {
  return (robot.fk_position(trajectory.col(300)) - scara_via_target()).norm();
}

}  // namespace

TEST(Learner, Pi2CmaSolvesScaraViaOnePointForEverySeed) {
  const Robot robot = scara_robot();
  const Dmp dmp = scara_demo_dmp();
  const Learner learner(dmp, scara_via_one_task(robot), scara_options(Method::pi2_cma));
  const double demo_error = via_error(robot, dmp.rollout(dmp.grid(scara_dt)).position);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const History h = learner.run(seed);
    ASSERT_EQ(h.cost.size(), 101);
    EXPECT_LT(h.cost[100], 0.1 * h.cost[0]) << "seed " << seed;
    EXPECT_LT(via_error(robot, h.final_trajectory.position), demo_error) << "seed " << seed;
  }
}

TEST(Learner, Pi2AndPiBBImproveToo) {
  const Robot robot = scara_robot();
  for (Method method : {Method::pi2, Method::pi2bb}) {
    const Learner learner(scara_demo_dmp(), scara_via_one_task(robot), scara_options(method));
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const History h = learner.run(seed);
      EXPECT_LT(h.cost[100], 0.5 * h.cost[0]) << method_name(method) << " seed " << seed;
    }
  }
}

TEST(Learner, SameSeedSameHistoryBitForBit) {
  const Robot robot = scara_robot();
  LearnerOptions o = scara_options(Method::pi2_cma);
  o.updates = 15;
  o.reuse = 3;
  const Learner learner(scara_demo_dmp(), scara_via_one_task(robot), o);
  const History a = learner.run(7), b = learner.run(7), c = learner.run(8);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.exploration, b.exploration);
  for (size_t u = 0; u < a.weights.size(); ++u) EXPECT_EQ(a.weights[u], b.weights[u]);
  EXPECT_EQ(a.final_trajectory.position, b.final_trajectory.position);
  EXPECT_NE(a.cost, c.cost);
}

// A thread's runs share their workspaces (learner.cpp): a run after runs of other sizes
// and kinds (per-step noise, elites, another problem, an exception halfway) is the run
// made first, bit for bit.
TEST(Learner, RunsAfterOtherRunsOnTheThreadAreTheSame) {
  const Robot robot = scara_robot();
  LearnerOptions o = scara_options(Method::pi2_cma);
  o.updates = 8;
  const Learner learner(scara_demo_dmp(), scara_via_one_task(robot), o);
  const History first = learner.run(4);
  LearnerOptions per_step = scara_options(Method::pi2);
  per_step.updates = 3;
  per_step.noise = NoiseMode::per_step;
  Learner(scara_demo_dmp(), scara_via_one_task(robot), per_step).run(1);
  LearnerOptions elites = scara_options(Method::pi2);
  elites.updates = 3;
  elites.reuse = 2;
  elites.rollouts = 7;
  Learner(scara_demo_dmp(), scara_via_one_task(robot), elites).run(1);
  Learner(toy_dmp(), toy_terminal_task(0.5), toy_options(Method::pi2bb, 5)).run(2);
  LearnerOptions failing = scara_options(Method::pi2_cma);
  failing.updates = 3;
  failing.sigma = Eigen::VectorXd::Constant(1, 1e300);  // its rollouts overflow
  EXPECT_ANY_THROW(Learner(scara_demo_dmp(), scara_via_one_task(robot), failing).run(3));
  const History again = learner.run(4);
  EXPECT_EQ(again.cost, first.cost);
  EXPECT_EQ(again.cost_terms, first.cost_terms);
  EXPECT_EQ(again.exploration, first.exploration);
  for (size_t u = 0; u < first.weights.size(); ++u) EXPECT_EQ(again.weights[u], first.weights[u]);
}

TEST(Learner, PerStepNoiseLearnsToo) {
  const Robot robot = scara_robot();
  LearnerOptions o = scara_options(Method::pi2);
  o.noise = NoiseMode::per_step;
  // Noise drawn afresh every millisecond averages out within each basis function's
  // window, so it needs a larger σ than noise held for the whole rollout.
  o.sigma = Eigen::VectorXd::Constant(1, 100.0);
  o.updates = 30;
  const History h = Learner(scara_demo_dmp(), scara_via_one_task(robot), o).run(1);
  EXPECT_LT(h.cost[30], 0.5 * h.cost[0]);
}

TEST(Learner, HistoryHasOneEntryPerUpdate) {
  const Robot robot = scara_robot();
  LearnerOptions o = scara_options(Method::pi2);
  o.updates = 4;
  const History h = Learner(scara_demo_dmp(), scara_via_one_task(robot), o).run(0);
  EXPECT_EQ(h.cost.size(), 5);
  EXPECT_EQ(h.cost_terms.rows(), 5);
  EXPECT_EQ(h.rollout_mean_cost.size(), 4);
  EXPECT_EQ(h.weights.size(), 5u);
  EXPECT_EQ(h.mode.size(), 4u);
  for (int u = 0; u < 5; ++u) EXPECT_NEAR(h.cost_terms.row(u).sum(), h.cost[u], 1e-9 * h.cost[u]);
  for (int u = 0; u < 4; ++u) {
    EXPECT_LE(h.rollout_min_cost[u], h.rollout_mean_cost[u]);
    // Trate = 1 − J_u/J_{u−1}, written as a ratio rather than the learner's difference.
    EXPECT_NEAR(h.trate[u], 1.0 - h.cost[u + 1] / h.cost[u], 1e-12);
    EXPECT_EQ(h.trate[u] > 0.0, h.cost[u + 1] < h.cost[u]) << "update " << u + 1;
  }
  // Plain PI² decays exploration on its schedule: Σ_u = decay^u Σ_0, so σ_u = σ_0·decay^{u/2}.
  EXPECT_NEAR(h.exploration(4, 0), 20.0 * std::pow(0.99, 2.0), 1e-9);
}

// Without guidance the learner rolls θ_u's noise-free rollout out with update u + 1's batch
// (a rollout of zero noise): J_u and its terms must be what the movement's noise-free
// rollout of θ_u alone gives, bit for bit, whatever the batch around it (elites, a control
// cost, the coupled learner's noise). The last is rolled out alone (the only one, without updates).
TEST(Learner, NoiseFreeCostsInTheBatchAreTheNoiseFreeRolloutsOwn) {
  const Robot robot = scara_robot();
  const Dmp dmp = scara_demo_dmp();
  const Task task = scara_via_one_task(robot);
  const JointMovement movement(dmp, task);
  struct Case {
    Method method;
    int reuse, updates;
  };
  for (const Case c : {Case{Method::pi2_cma, 0, 6}, Case{Method::pi2, 3, 6}, Case{Method::pi2bb, 0, 6},
                       Case{Method::pi2_coupled, 0, 6}, Case{Method::pi2_cma, 0, 1}, Case{Method::pi2_cma, 0, 0}}) {
    LearnerOptions o = scara_options(c.method);
    o.updates = c.updates;
    o.reuse = c.reuse;
    const History h = Learner(dmp, task, o).run(11);
    const PhaseGrid grid = dmp.grid(o.dt, o.n_steps);
    for (int u = 0; u <= o.updates; ++u) {
      // θ's mixture by Eigen's product, which the learner's basis product equals bit for bit.
      const Eigen::MatrixXd theta_mixture = h.weights[static_cast<std::size_t>(u)] * grid.basis_t;
      CostBatch alone;
      std::vector<std::string> notes;
      movement.noise_free_costs(grid, theta_mixture, alone, notes);
      for (int t = 0; t < n_cost_terms; ++t)
        EXPECT_EQ(h.cost_terms(u, t), alone.terms(0, t)) << method_name(c.method) << " update " << u << " term " << t;
    }
  }
}

// Trate's sign on a run whose cost both falls and rises (the toy PI^BB run with one-hot P
// follows the best fresh rollout, which can be worse than the current mean): positive
// exactly when the cost fell, negative exactly when it rose, 0 only when it is unchanged.
TEST(Learner, TrateIsPositiveExactlyWhenTheCostFell) {
  const History h = Learner(toy_dmp(), toy_terminal_task(), toy_options(Method::pi2bb, 30)).run(3);
  int fell = 0, rose = 0;
  for (int u = 1; u <= 30; ++u) {
    const double before = h.cost[u - 1], after = h.cost[u];
    EXPECT_EQ(h.trate[u - 1] > 0.0, after < before) << "update " << u;
    EXPECT_EQ(h.trate[u - 1] < 0.0, after > before) << "update " << u;
    EXPECT_NEAR(h.trate[u - 1] * before, before - after, 1e-12 * before) << "update " << u;
    fell += after < before;
    rose += after > before;
  }
  EXPECT_GT(fell, 0);
  EXPECT_GT(rose, 0);
}

TEST(Learner, NanCostStopsTheRunNamingUpdateAndTerm) {
  ViaPoint via;
  via.time = 0.3;
  via.target = scara_via_target();
  // q2 is about 0.8 rad at the via time: the very first (noise-free) evaluation fails.
  const PositionKinematics broken = [](const Eigen::MatrixXd& q) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(q.rows(), 3);
    for (Eigen::Index i = 0; i < q.rows(); ++i) x(i, 0) = q(i, 1) > 0.5 ? std::nan("") : q(i, 0);
    return x;
  };
  const Task task({via}, CostWeights{}, broken);
  LearnerOptions o = scara_options(Method::pi2);
  o.updates = 3;
  try {
    Learner(scara_demo_dmp(), task, o).run(0);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("update 0"), std::string::npos) << what;
    EXPECT_NE(what.find("'via'"), std::string::npos) << what;
  }
}

TEST(Learner, BadOptionsAreRejected) {
  const Robot robot = scara_robot();
  const Task task = scara_via_one_task(robot);
  auto with = [&](auto change) {
    LearnerOptions o = scara_options(Method::pi2_cma);
    change(o);
    return o;
  };
  EXPECT_THROW(Learner(scara_demo_dmp(), task, with([](auto& o) { o.rollouts = 1; })), InvalidArgument);
  EXPECT_THROW(Learner(scara_demo_dmp(), task, with([](auto& o) { o.sigma = Eigen::VectorXd::Constant(3, 1.0); })),
               InvalidArgument);
  EXPECT_THROW(Learner(scara_demo_dmp(), task, with([](auto& o) { o.h = 0.0; })), InvalidArgument);
  EXPECT_THROW(Learner(scara_demo_dmp(), task, with([](auto& o) { o.reuse = 10; })), InvalidArgument);
  EXPECT_THROW(Learner(scara_demo_dmp(), task, with([](auto& o) { o.cma.learning_rate = 0.0; })),
               InvalidArgument);
  EXPECT_THROW(parse_method("pi3"), InvalidArgument);
  ViaPoint late;
  late.time = 0.9;
  late.target = scara_via_target();
  const Task late_task({late}, CostWeights{}, tool_position(robot));
  EXPECT_THROW(Learner(scara_demo_dmp(), late_task, scara_options(Method::pi2)).run(0), InvalidArgument);
}

// Covariance adaptation must keep Σ symmetric positive definite whatever the samples.
TEST(Covariance, StaysSpdUnderAdversarialSamples) {
  const int k = 10, r = 10;
  const EigenvalueBounds bounds;
  Eigen::MatrixXd identical(k, r);
  identical.colwise() = Eigen::VectorXd::LinSpaced(k, -1.0, 2.0);
  Eigen::MatrixXd outlier = Eigen::MatrixXd::Random(k, r) * 1e-3;
  outlier.col(3) *= 1e8;
  const Eigen::MatrixXd zeros = Eigen::MatrixXd::Zero(k, r);
  const Eigen::VectorXd equal = episode_probabilities(Eigen::VectorXd::Constant(r, 5.0), 10.0);
  Eigen::VectorXd one_hot = Eigen::VectorXd::Zero(r);
  one_hot[3] = 1.0;
  for (const auto& [eps, weights] : {std::pair{identical, equal}, {outlier, one_hot},
                                     {outlier, equal}, {zeros, equal}}) {
    const Eigen::MatrixXd sigma = clamp_eigenvalues(weighted_covariance(eps, weights), bounds);
    EXPECT_TRUE(sigma.isApprox(sigma.transpose(), 0.0) || (sigma - sigma.transpose()).norm() == 0.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma);
    const double lmax = eig.eigenvalues().maxCoeff(), lmin = eig.eigenvalues().minCoeff();
    EXPECT_GT(lmin, 0.0);
    EXPECT_GE(lmin, std::max(bounds.relative_min * lmax, bounds.absolute_min) * (1 - 1e-9));
    EXPECT_LE(lmax, bounds.absolute_max * (1 + 1e-9));
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(sigma).info(), Eigen::Success);
  }
  for (double p : equal) EXPECT_DOUBLE_EQ(p, 0.1);
}
