// Task::evaluate (eq. 4's state and terminal costs) on trajectories filled in by hand, so
// every expected number is an explicit sum written out here, not the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/movement.hpp"
#include "pi2kcca/task.hpp"

using namespace pi2kcca;

namespace {

constexpr double dt = 0.1;
constexpr int steps = 5, dofs = 2, rollouts = 2;
const double inf = std::numeric_limits<double>::infinity();

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// evaluate reads only dt and the step count of the grid; the basis is irrelevant here.
PhaseGrid flat_grid() {
  return PhaseGrid::from_activations(1.0, dt, Eigen::VectorXd::LinSpaced(steps, 0.0, dt * (steps - 1)),
                                     Eigen::VectorXd::Ones(steps), Eigen::MatrixXd::Ones(steps, 1));
}

// Channel r·D + d is DOF d of rollout r. Every entry differs, so a mixed-up index shows.
TrajectoryBatch hand_made_batch() {
  TrajectoryBatch b;
  b.resize(rollouts, dofs, steps);
  for (int c = 0; c < rollouts * dofs; ++c)
    for (int n = 0; n < steps; ++n) {
      b.position(c, n) = -1.5 + 0.4 * n + 0.3 * c;  // crosses the limits below
      b.velocity(c, n) = 0.2 * (c + 1) - 0.05 * n;
      b.acceleration(c, n) = 1.0 + c - 0.5 * n;
    }
  return b;
}

double squared(double x) { return x * x; }

CostWeights only(double acceleration, double goal, double goal_velocity, double limits) {
  CostWeights w;
  w.acceleration = acceleration;
  w.goal = goal;
  w.goal_velocity = goal_velocity;
  w.joint_limits = limits;
  return w;
}

}  // namespace

TEST(TaskCosts, AccelerationIsWeightedSumOfSquaresTimesDt) {
  const TrajectoryBatch b = hand_made_batch();
  const Task task({}, only(0.7, 0.0, 0.0, 0.0));
  CostBatch out;
  task.evaluate(b, flat_grid(), Eigen::VectorXd::Zero(dofs), out);
  for (int r = 0; r < rollouts; ++r) {
    double total = 0.0;
    for (int n = 0; n < steps; ++n) {
      double q = 0.0;
      for (int d = 0; d < dofs; ++d) q += squared(b.acceleration(r * dofs + d, n));
      q *= 0.7 * dt;
      EXPECT_NEAR(out.per_step(n, r), q, 1e-12) << "step " << n << " rollout " << r;
      total += q;
    }
    EXPECT_NEAR(out.terms(r, acceleration_term), total, 1e-12);
    for (int t : {via_term, goal_term, control_term, limits_term}) EXPECT_EQ(out.terms(r, t), 0.0);
  }
}

// Every batch shape the per-step sums take apart (packets of rollouts, their DOFs in
// transposed packets and gathered beyond, the rollouts left over): each rollout's cost is
// its own squares' sum (against a long-double sum of the same entries, all distinct).
TEST(TaskCosts, AccelerationCostsOfEveryBatchShape) {
  const Task task({}, only(0.7, 0.0, 0.0, 0.0));
  for (const int r_count : {1, 3, 4, 5, 8, 9, 13})
    for (const int d_count : {1, 2, 3, 4, 5, 6, 7, 9}) {
      TrajectoryBatch b;
      b.resize(r_count, d_count, steps);
      b.position.setZero();
      b.velocity.setZero();
      for (Eigen::Index c = 0; c < b.acceleration.rows(); ++c)
        for (int n = 0; n < steps; ++n) b.acceleration(c, n) = std::sin(1.0 + 0.37 * c + 1.3 * n) * (1.0 + c);
      CostBatch out;
      task.evaluate(b, flat_grid(), Eigen::VectorXd::Zero(d_count), out);
      for (int r = 0; r < r_count; ++r)
        for (int n = 0; n < steps; ++n) {
          long double q = 0.0L;
          for (int d = 0; d < d_count; ++d) q += static_cast<long double>(squared(b.acceleration(r * d_count + d, n)));
          const double expected = static_cast<double>(q * 0.7L * static_cast<long double>(dt));
          EXPECT_NEAR(out.per_step(n, r), expected, 1e-14 * expected)
              << r_count << " rollouts x " << d_count << " DOFs: rollout " << r << ", step " << n;
        }
    }
}

TEST(TaskCosts, RolloutsOfAnotherStepCountThanTheGridAreAnError) {
  const Task task({}, only(0.7, 0.0, 0.0, 0.0));
  TrajectoryBatch b;
  b.resize(rollouts, dofs, steps + 1);
  CostBatch out;
  EXPECT_THROW(task.evaluate(b, flat_grid(), Eigen::VectorXd::Zero(dofs), out), InvalidArgument);
}

// DOF 0 has limits [−1, 0.5]; DOF 1 only a lower limit −0.8 (upper +inf: no limit). The
// hand-made positions run from −1.5 to 1.0, so both sides are violated at some steps.
TEST(TaskCosts, JointLimitViolationsPerStepAndTotal) {
  const TrajectoryBatch b = hand_made_batch();
  const Eigen::VectorXd lower = vec({-1.0, -0.8}), upper = vec({0.5, inf});
  const Task task({}, only(0.0, 0.0, 0.0, 3.0), nullptr, lower, upper);
  CostBatch out;
  task.evaluate(b, flat_grid(), Eigen::VectorXd::Zero(dofs), out);
  int violated_steps = 0;
  for (int r = 0; r < rollouts; ++r) {
    double total = 0.0;
    for (int n = 0; n < steps; ++n) {
      double v = 0.0;
      for (int d = 0; d < dofs; ++d) {
        const double q = b.position(r * dofs + d, n);
        if (q > upper[d]) v += squared(q - upper[d]);
        if (q < lower[d]) v += squared(lower[d] - q);
      }
      violated_steps += v > 0.0;
      EXPECT_NEAR(out.per_step(n, r), 3.0 * dt * v, 1e-12) << "step " << n << " rollout " << r;
      total += 3.0 * dt * v;
    }
    EXPECT_NEAR(out.terms(r, limits_term), total, 1e-12);
  }
  // The data really exercises the term (not a vacuous 0 = 0), and not at every step.
  EXPECT_GT(violated_steps, 2);
  EXPECT_LT(violated_steps, rollouts * steps);
  // Rollout 0 step 0: DOF 0 at −1.5 is 0.5 below −1, DOF 1 at −1.2 is 0.4 below −0.8.
  EXPECT_NEAR(out.per_step(0, 0), 3.0 * dt * (0.25 + 0.16), 1e-12);
}

// φ_N = w_goal·‖y_N − g‖² + w_goal_vel·‖ẏ_N‖², charged at the last step only, although the
// velocities are nonzero at every step.
TEST(TaskCosts, GoalAndGoalVelocityOnlyAtTheLastStep) {
  const TrajectoryBatch b = hand_made_batch();
  const Eigen::VectorXd goal = vec({0.3, -0.2});
  const Task task({}, only(0.0, 4.0, 2.0, 0.0));
  CostBatch out;
  task.evaluate(b, flat_grid(), goal, out);
  const int last = steps - 1;
  for (int r = 0; r < rollouts; ++r) {
    double position_error = 0.0, speed = 0.0;
    for (int d = 0; d < dofs; ++d) {
      position_error += squared(b.position(r * dofs + d, last) - goal[d]);
      speed += squared(b.velocity(r * dofs + d, last));
    }
    EXPECT_GT(speed, 0.0);
    const double terminal = 4.0 * position_error + 2.0 * speed;
    EXPECT_NEAR(out.per_step(last, r), terminal, 1e-12);
    EXPECT_NEAR(out.terms(r, goal_term), terminal, 1e-12);
    for (int n = 0; n < last; ++n) EXPECT_EQ(out.per_step(n, r), 0.0);
  }
  // Rollout 1's last velocities are 0.2·3 − 0.2 = 0.4 and 0.2·4 − 0.2 = 0.6.
  EXPECT_NEAR(out.per_step(last, 1) - 4.0 * (squared(b.position(2, last) - 0.3) +
                                             squared(b.position(3, last) + 0.2)),
              2.0 * (0.16 + 0.36), 1e-12);
}

// Joint-space via points compare the joint vector at round(t_v/dt); 0.2 s is step 2.
TEST(TaskCosts, JointViaPointAtItsStep) {
  const TrajectoryBatch b = hand_made_batch();
  ViaPoint via;
  via.time = 0.2;
  via.target = vec({-0.4, 0.1});
  via.space = ViaSpace::joint;
  via.weight = 5.0;
  const Task task({via}, only(0.0, 0.0, 0.0, 0.0));
  CostBatch out;
  task.evaluate(b, flat_grid(), Eigen::VectorXd::Zero(dofs), out);
  for (int r = 0; r < rollouts; ++r) {
    double expected = 0.0;
    for (int d = 0; d < dofs; ++d) expected += squared(b.position(r * dofs + d, 2) - via.target[d]);
    expected *= 5.0;
    for (int n = 0; n < steps; ++n) EXPECT_NEAR(out.per_step(n, r), n == 2 ? expected : 0.0, 1e-12);
    EXPECT_NEAR(out.terms(r, via_term), expected, 1e-12);
  }
}

// Cartesian via points go through the kinematics: a planar two-link arm (links 1 and 0.5)
// with the height equal to q0, written here in closed form.
TEST(TaskCosts, CartesianViaPointsThroughAnalyticKinematics) {
  const TrajectoryBatch b = hand_made_batch();
  int calls = 0;
  const PositionKinematics arm = [&calls](const Eigen::MatrixXd& q) {
    ++calls;
    EXPECT_EQ(q.rows(), rollouts);  // one configuration per rollout
    EXPECT_EQ(q.cols(), dofs);
    Eigen::MatrixXd x(q.rows(), 3);
    for (Eigen::Index i = 0; i < q.rows(); ++i) {
      x(i, 0) = std::cos(q(i, 0)) + 0.5 * std::cos(q(i, 0) + q(i, 1));
      x(i, 1) = std::sin(q(i, 0)) + 0.5 * std::sin(q(i, 0) + q(i, 1));
      x(i, 2) = q(i, 0);
    }
    return x;
  };
  ViaPoint a, c;
  a.time = 0.1;
  a.target = vec({0.9, -0.6, -1.0});
  a.weight = 2.0;
  c.time = 0.3;
  c.target = vec({1.2, 0.3, 0.0});
  c.weight = 0.5;
  const Task task({a, c}, only(0.0, 0.0, 0.0, 0.0), arm);
  CostBatch out;
  task.evaluate(b, flat_grid(), Eigen::VectorXd::Zero(dofs), out);
  EXPECT_EQ(calls, 2);  // batched: once per via point, not once per rollout
  for (int r = 0; r < rollouts; ++r) {
    double total = 0.0;
    for (const auto& [via, n] : {std::pair{a, 1}, std::pair{c, 3}}) {
      const double q0 = b.position(r * dofs, n), q1 = b.position(r * dofs + 1, n);
      const double x = std::cos(q0) + 0.5 * std::cos(q0 + q1);
      const double y = std::sin(q0) + 0.5 * std::sin(q0 + q1);
      const double expected = via.weight * (squared(x - via.target[0]) + squared(y - via.target[1]) +
                                            squared(q0 - via.target[2]));
      EXPECT_NEAR(out.per_step(n, r), expected, 1e-12) << "step " << n << " rollout " << r;
      total += expected;
    }
    EXPECT_NEAR(out.terms(r, via_term), total, 1e-12);
  }
}

// All terms together: they add per step, and each rollout's per-step column sums to the
// total of its terms (what PI²'s cost-to-go sees is what the History reports).
TEST(TaskCosts, TermsAddUpToPerStepCosts) {
  const TrajectoryBatch b = hand_made_batch();
  ViaPoint via;
  via.time = 0.2;
  via.target = vec({0.0, 0.0});
  via.space = ViaSpace::joint;
  const Task task({via}, only(0.3, 1.5, 0.5, 2.0), nullptr, vec({-1.0, -1.0}), vec({0.5, 0.5}));
  CostBatch out;
  task.evaluate(b, flat_grid(), vec({0.1, 0.2}), out);
  for (int r = 0; r < rollouts; ++r) {
    double by_terms = 0.0;
    for (int t = 0; t < n_cost_terms; ++t) by_terms += out.terms(r, t);
    double by_steps = 0.0;
    for (int n = 0; n < steps; ++n) by_steps += out.per_step(n, r);
    EXPECT_NEAR(by_steps, by_terms, 1e-12);
    EXPECT_NEAR(out.total()[r], by_terms, 1e-12);
    for (int t : {acceleration_term, via_term, goal_term, limits_term}) EXPECT_GT(out.terms(r, t), 0.0);
  }
}

// The learning curve's cost J_u of a joint-space movement, streamed from θ's mixture with no
// trajectory kept, is the cost of θ's rollout stored and then evaluated, bit for bit.
TEST(TaskCosts, NoiseFreeCostsOfAJointMovementAreItsStoredRolloutsCosts) {
  const double step = 0.002;
  const Dmp dmp = Dmp::fit(minimum_jerk(vec({0.0, 0.3}), vec({1.0, -0.2}), 0.5, step), step);
  ViaPoint via;
  via.time = 0.2;
  via.target = vec({0.4, 0.0});
  via.space = ViaSpace::joint;
  via.weight = 5.0;
  const Task task({via}, only(0.01, 100.0, 1.0, 1.0), {}, vec({-0.1, -0.1}), vec({0.8, 0.25}));
  const JointMovement movement(dmp, task);
  const PhaseGrid grid = dmp.grid(step);
  const Eigen::MatrixXd theta = dmp.weights().transpose() + 30.0 * Eigen::MatrixXd::Random(dmp.n_basis(), 2);
  CostBatch streamed, stored;
  std::vector<std::string> notes;
  movement.noise_free_costs(grid, theta.transpose() * grid.basis_t, streamed, notes);
  TrajectoryBatch rollout;
  dmp.rollout_batch(grid, theta, rollout);
  task.evaluate(rollout, grid, dmp.goal(), stored);
  EXPECT_TRUE((streamed.per_step.array() == stored.per_step.array()).all());
  EXPECT_TRUE((streamed.terms.array() == stored.terms.array()).all());
  for (const int term : {acceleration_term, via_term, goal_term, limits_term}) EXPECT_GT(stored.terms(0, term), 0.0);
  EXPECT_TRUE(notes.empty());
}

// The learner's split mixture (the noise's part and θ's part apart): the joint movement's
// own evaluate_parts, which sums them as it integrates, and the default that forms the sum
// first both give evaluate's costs of the summed mixture, bit for bit.
TEST(TaskCosts, CostsOfTheMixturePartsAreTheCostsOfTheirSum) {
  const double step = 0.002;
  const Dmp dmp = Dmp::fit(minimum_jerk(vec({0.0, 0.3, -0.2}), vec({1.0, -0.2, 0.4}), 0.5, step), step);
  ViaPoint via;
  via.time = 0.2;
  via.target = vec({0.4, 0.0, 0.1});
  via.space = ViaSpace::joint;
  via.weight = 5.0;
  const Task task({via}, only(0.01, 100.0, 1.0, 1.0), {}, vec({-0.1, -0.1, -0.3}), vec({0.8, 0.25, 0.3}));
  const JointMovement movement(dmp, task);
  const PhaseGrid grid = dmp.grid(step);
  const int rollouts = 5;
  const Eigen::MatrixXd theta = dmp.weights().transpose();
  const Eigen::MatrixXd eps = 30.0 * Eigen::MatrixXd::Random(dmp.n_basis(), rollouts * dmp.n_dofs());
  const Eigen::MatrixXd noise = eps.transpose() * grid.basis_t, mean = theta.transpose() * grid.basis_t;
  CostBatch summed, streamed, by_default;
  std::vector<std::string> notes;
  movement.evaluate(grid, noise + mean.replicate(rollouts, 1), summed, notes);
  movement.evaluate_parts(grid, noise, mean, streamed, notes);
  movement.Movement::evaluate_parts(grid, noise, mean, by_default, notes);
  for (const CostBatch* costs : {&streamed, &by_default}) {
    EXPECT_TRUE((costs->per_step.array() == summed.per_step.array()).all());
    EXPECT_TRUE((costs->terms.array() == summed.terms.array()).all());
  }
  for (const int term : {acceleration_term, via_term, goal_term, limits_term})
    EXPECT_GT(summed.terms.col(term).minCoeff(), 0.0);
  EXPECT_THROW(movement.Movement::evaluate_parts(grid, noise.topRows(4), mean, by_default, notes), InvalidArgument);
  EXPECT_TRUE(notes.empty());
}
