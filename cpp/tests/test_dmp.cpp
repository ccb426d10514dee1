// DMP tests: each property is checked against an independent computation (closed-form
// spring–damper solution, the demonstration itself, linearity), not against the code
// under test run twice.
#include <gtest/gtest.h>

#include <cmath>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/errors.hpp"

using namespace pi2kcca;

namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

double rmse(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

}  // namespace

TEST(Phase, EqualsExponentialDecayOnTheGrid) {
  const Dmp dmp(vec({0.0}), vec({1.0}), 0.8);
  const PhaseGrid grid = dmp.grid(0.002);
  const double alpha_s = -std::log(0.01);
  for (int n = 0; n < grid.n_steps(); ++n)
    EXPECT_NEAR(grid.phase[n], std::exp(-alpha_s * n * 0.002 / 0.8), 1e-14);
  EXPECT_NEAR(grid.phase[grid.n_steps() - 1], 0.01, 1e-12);
}

TEST(Phase, BasisRowsArePartitionOfUnity) {
  const Dmp dmp(vec({0.0}), vec({1.0}), 0.5);
  const PhaseGrid grid = dmp.grid(0.001);
  const Eigen::VectorXd sums = grid.basis_t.colwise().sum();
  for (Eigen::Index n = 0; n < sums.size(); ++n) EXPECT_NEAR(sums[n], 1.0, 1e-12);
}

TEST(Rollout, ZeroWeightsFollowCriticallyDampedSolution) {
  // τ²ÿ + α τ ẏ + (α²/4)(y − g) = 0, y(0) = y0, ẏ(0) = 0 has the solution
  // y(t) = g + (y0 − g)(1 + a t) e^{−a t} with a = α/(2τ).
  const double tau = 0.5, dt = 1e-4, alpha = 25.0;
  const Eigen::VectorXd y0 = vec({0.3, -1.0}), g = vec({1.3, 2.0});
  const Dmp dmp(y0, g, tau);
  const PhaseGrid grid = dmp.grid(dt, 20001);  // 2 s: long enough to settle
  const TrajectoryBatch out = dmp.rollout(grid);
  const double a = alpha / (2 * tau);
  for (int n = 0; n < grid.n_steps(); n += 97) {
    const double t = grid.time[n];
    for (int d = 0; d < 2; ++d) {
      const double exact = g[d] + (y0[d] - g[d]) * (1 + a * t) * std::exp(-a * t);
      EXPECT_NEAR(out.position(d, n), exact, 2e-3 * std::abs(g[d] - y0[d]));
    }
  }
  EXPECT_NEAR(out.position(0, grid.n_steps() - 1), g[0], 1e-6);
  EXPECT_NEAR(out.position(1, grid.n_steps() - 1), g[1], 1e-6);
}

TEST(Fit, ReproducesMinimumJerkDemonstration) {
  const double dt = 0.001, duration = 0.5;
  const Eigen::VectorXd start = vec({0.0, 0.0, 0.0, 0.0}), goal = vec({0.7068, 1.1796, 0.0, 0.05});
  const Eigen::MatrixXd demo = minimum_jerk(start, goal, duration, dt);
  const double range = (goal - start).cwiseAbs().maxCoeff();
  // LWR (the paper's fit) is close; the joint least-squares fit is closer still.
  for (auto [method, tolerance] : {std::pair{FitMethod::lwr, 0.015}, {FitMethod::least_squares, 0.002}}) {
    DmpOptions options;
    options.fit_method = method;
    const Dmp dmp = Dmp::fit(demo, dt, options);
    const TrajectoryBatch out = dmp.rollout(dmp.grid(dt));
    ASSERT_EQ(out.n_steps(), demo.cols());
    EXPECT_LT(rmse(out.position, demo), tolerance * range);
    EXPECT_LT((out.position.col(out.n_steps() - 1) - goal).cwiseAbs().maxCoeff(), 0.005 * range);
    // q3 has g = y0: under goal_minus_start it gets no forcing and stays exactly put.
    EXPECT_EQ(out.position.row(2).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Fit, ReproducesSumOfSinesDemonstration) {
  const double dt = 0.001;
  const int steps = 1001;
  Eigen::MatrixXd demo(3, steps);
  // Sines riding on a minimum-jerk ramp, windowed by sin²(πu) so the movement starts and
  // ends at rest (a DMP always starts with zero velocity).
  const Eigen::MatrixXd ramp = minimum_jerk(vec({0.0, 0.2, -0.1}), vec({1.0, -0.4, 0.3}), 1.0, dt);
  const double amplitude[3] = {0.3, -0.2, 0.15}, cycles[3] = {2.0, 3.0, 1.5};
  for (int n = 0; n < steps; ++n) {
    const double u = n * dt, window = std::pow(std::sin(M_PI * u), 2);
    for (int d = 0; d < 3; ++d)
      demo(d, n) = ramp(d, n) + amplitude[d] * window * std::sin(2 * M_PI * cycles[d] * u);
  }
  DmpOptions options;
  options.n_basis = 30;  // a wiggly movement needs more basis functions than K = 10
  const Dmp dmp = Dmp::fit(demo, dt, options);
  const TrajectoryBatch out = dmp.rollout(dmp.grid(dt));
  const double range = (demo.rowwise().maxCoeff() - demo.rowwise().minCoeff()).maxCoeff();
  EXPECT_LT(rmse(out.position, demo), 0.02 * range);
  const Eigen::VectorXd end_error = out.position.col(steps - 1) - demo.col(steps - 1);
  EXPECT_LT(end_error.cwiseAbs().maxCoeff(), 0.02 * range);
}

TEST(Rollout, ForcingIsLinearInWeights) {
  const double dt = 0.002;
  const Dmp dmp(vec({0.1, -0.2}), vec({0.9, 0.4}), 0.5);
  const PhaseGrid grid = dmp.grid(dt);
  Eigen::MatrixXd w = Eigen::MatrixXd::Random(dmp.n_basis(), 2) * 50.0;  // K × D
  Eigen::MatrixXd batch(dmp.n_basis(), 6);
  batch << Eigen::MatrixXd::Zero(dmp.n_basis(), 2), w, 3.0 * w;
  TrajectoryBatch out;
  dmp.rollout_batch(grid, batch, out);
  // The system is linear in (y, z, f), so accelerations minus the zero-weight ones scale
  // with w: Δ(3w) = 3·Δ(w).
  const Eigen::MatrixXd base = out.acceleration_of(0);
  const Eigen::MatrixXd d1 = out.acceleration_of(1) - base;
  const Eigen::MatrixXd d3 = out.acceleration_of(2) - base;
  EXPECT_GT(d1.norm(), 1.0);
  EXPECT_LT((d3 - 3.0 * d1).norm(), 1e-9 * d3.norm());
}

TEST(Rollout, NewGoalIsReached) {
  const double dt = 0.001;
  const Eigen::MatrixXd demo = minimum_jerk(vec({0.0, 0.0}), vec({1.0, -0.5}), 0.5, dt);
  Dmp dmp = Dmp::fit(demo, dt);
  const Eigen::VectorXd new_goal = vec({1.5, 0.3});
  dmp.set_goal(new_goal);
  const TrajectoryBatch out = dmp.rollout(dmp.grid(dt, 1001));  // 1 s: settle
  EXPECT_LT((out.position.col(1000) - new_goal).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Rollout, NewTauStretchesMovementInTime) {
  const double dt = 0.0005;
  const Eigen::MatrixXd demo = minimum_jerk(vec({0.0}), vec({1.0}), 0.5, dt);
  Dmp dmp = Dmp::fit(demo, dt);
  const TrajectoryBatch fast = dmp.rollout(dmp.grid(dt));
  dmp.set_tau(1.0);
  const TrajectoryBatch slow = dmp.rollout(dmp.grid(dt));
  ASSERT_EQ(slow.n_steps(), 2 * fast.n_steps() - 1);
  // y_slow(2t) ≈ y_fast(t): the same path at half speed.
  double worst = 0.0;
  for (int n = 0; n < fast.n_steps(); ++n)
    worst = std::max(worst, std::abs(slow.position(0, 2 * n) - fast.position(0, n)));
  EXPECT_LT(worst, 5e-3);
  EXPECT_GT(std::abs(slow.position(0, fast.n_steps() - 1) - fast.position(0, fast.n_steps() - 1)),
            0.1);
}

TEST(BadInput, EachRaisesInvalidArgument) {
  const double dt = 0.01;
  const Eigen::MatrixXd good = minimum_jerk(vec({0.0}), vec({1.0}), 0.5, dt);
  EXPECT_THROW(Dmp::fit(Eigen::MatrixXd(), dt), InvalidArgument);
  Eigen::MatrixXd nan_demo = good;
  nan_demo(0, 3) = std::nan("");
  EXPECT_THROW(Dmp::fit(nan_demo, dt), InvalidArgument);
  Eigen::MatrixXd inf_demo = good;
  inf_demo(0, 3) = INFINITY;
  EXPECT_THROW(Dmp::fit(inf_demo, dt), InvalidArgument);
  EXPECT_THROW(Dmp::fit(good, 0.0), InvalidArgument);
  EXPECT_THROW(Dmp::fit(good, -0.1), InvalidArgument);
  EXPECT_THROW(Dmp::fit(good.leftCols(8), dt), InvalidArgument);  // 8 steps < 10 basis
  EXPECT_THROW(Dmp::fit(good, dt, {}, Eigen::MatrixXd::Zero(2, good.cols())), InvalidArgument);
  DmpOptions no_basis;
  no_basis.n_basis = 0;
  EXPECT_THROW(Dmp::fit(good, dt, no_basis), InvalidArgument);
  EXPECT_THROW(Dmp(vec({0.0, 1.0}), vec({1.0}), 0.5), InvalidArgument);
  Dmp dmp(vec({0.0}), vec({1.0}), 0.5);
  EXPECT_THROW(dmp.set_weights(Eigen::MatrixXd::Zero(2, 10)), InvalidArgument);
  EXPECT_THROW(dmp.set_tau(0.0), InvalidArgument);
  TrajectoryBatch out;
  EXPECT_THROW(dmp.rollout_batch(dmp.grid(dt), Eigen::MatrixXd::Zero(9, 1), out),
               InvalidArgument);
}

// A streamed rollout hands over exactly the stored trajectory's steps, in order; with
// the velocity at the last step only, it is null before.
template <typename Stream>
void expect_streamed_steps_equal(const TrajectoryBatch& stored, Stream&& stream,
                                 Dmp::StreamedVelocity velocity = Dmp::StreamedVelocity::every_step) {
  int visited = 0;
  const int last = stored.n_steps() - 1;
  stream([&](int n, const double* p, const double* v, const double* a) {
    ASSERT_EQ(n, visited++);
    const bool with_velocity = velocity == Dmp::StreamedVelocity::every_step || n == last;
    ASSERT_EQ(v != nullptr, with_velocity) << "step " << n;
    for (Eigen::Index c = 0; c < stored.position.rows(); ++c) {
      EXPECT_EQ(p[c], stored.position(c, n));
      if (with_velocity) EXPECT_EQ(v[c], stored.velocity(c, n));
      EXPECT_EQ(a[c], stored.acceleration(c, n));
    }
  });
  EXPECT_EQ(visited, stored.n_steps());
}

TEST(Rollout, StreamedStepsEqualTheStoredTrajectory) {
  const double dt = 0.002;
  const Dmp dmp = Dmp::fit(minimum_jerk(vec({0.0, 0.3}), vec({1.0, -0.2}), 0.5, dt), dt);
  const PhaseGrid grid = dmp.grid(dt);
  const Eigen::MatrixXd batch = Eigen::MatrixXd::Random(dmp.n_basis(), 3 * 2) * 30.0;
  TrajectoryBatch stored;
  dmp.rollout_batch(grid, batch, stored);
  expect_streamed_steps_equal(stored, [&](const Dmp::StepVisitor& visit) { dmp.stream_batch(grid, batch, visit); });
  // Odd and even step counts (the steps come in pairs), down to the shortest grids.
  for (const int steps : {grid.n_steps(), grid.n_steps() - 1, 2, 3}) {
    const PhaseGrid g = dmp.grid(dt, steps);
    dmp.rollout_batch(g, batch, stored);
    const auto last_step = Dmp::StreamedVelocity::last_step;
    expect_streamed_steps_equal(
        stored, [&](const Dmp::StepVisitor& visit) { dmp.stream_batch(g, batch, visit, last_step); }, last_step);
  }
}

// The learner's path: the mixture formed as θ's part plus the noise's projections, streamed.
// DOF and rollout counts such that θ's part, repeated per rollout by periods of lcm(D, 4)
// channels and packets, has no whole packet beyond the first period, several, and entries
// left over.
TEST(Rollout, StreamedMixtureOfMeanAndNoiseMatchesTheWeightsRollout) {
  const double dt = 0.002;
  for (const int dofs : {1, 2, 3, 5, 6, 9})
    for (const int rollouts : {1, 2, 3, 7, 10}) {
      const Eigen::VectorXd start = Eigen::VectorXd::LinSpaced(dofs, 0.0, 0.3);
      const Eigen::VectorXd goal = Eigen::VectorXd::LinSpaced(dofs, 1.0, -0.2);
      const Dmp dmp = Dmp::fit(minimum_jerk(start, goal, 0.5, dt), dt);
      const PhaseGrid grid = dmp.grid(dt);
      const Eigen::MatrixXd theta = dmp.weights().transpose();  // K × D
      const Eigen::MatrixXd eps = Eigen::MatrixXd::Random(dmp.n_basis(), rollouts * dofs) * 30.0;
      const Eigen::MatrixXd noise = eps.transpose() * grid.basis_t, mean = theta.transpose() * grid.basis_t;
      const Eigen::MatrixXd mixture = noise + mean.replicate(rollouts, 1);
      TrajectoryBatch stored, by_weights;
      dmp.rollout_mixture(grid, mixture, stored);
      dmp.rollout_batch(grid, theta.replicate(1, rollouts) + eps, by_weights);
      SCOPED_TRACE(std::to_string(dofs) + " DOFs x " + std::to_string(rollouts) + " rollouts");
      // Rounding apart, the split mixture is the weights' mixture g_iᵀ(θ + ε).
      EXPECT_LT((stored.position - by_weights.position).norm(), 1e-12 * by_weights.position.norm());
      EXPECT_LT((stored.acceleration - by_weights.acceleration).norm(), 1e-12 * by_weights.acceleration.norm());
      expect_streamed_steps_equal(stored,
                                  [&](const Dmp::StepVisitor& visit) { dmp.stream_mixture(grid, mixture, visit); });
      // The parts given apart, summed as they are integrated: the same sums, the same steps.
      expect_streamed_steps_equal(
          stored, [&](const Dmp::StepVisitor& visit) { dmp.stream_mixture(grid, noise, mean, visit); });
    }
  // Shapes that do not fit.
  const Dmp dmp = Dmp::fit(minimum_jerk(vec({0.0, 0.3}), vec({1.0, -0.2}), 0.5, dt), dt);
  const PhaseGrid grid = dmp.grid(dt);
  const Eigen::MatrixXd eps = Eigen::MatrixXd::Random(dmp.n_basis(), 3 * 2);
  const Eigen::MatrixXd noise = eps.transpose() * grid.basis_t;
  const Eigen::MatrixXd mean = dmp.weights() * grid.basis_t, mixture = noise + mean.replicate(3, 1);
  const auto ignore = [](int, const double*, const double*, const double*) {};
  EXPECT_THROW(dmp.stream_mixture(grid, mixture.leftCols(3), ignore), InvalidArgument);
  EXPECT_THROW(dmp.stream_mixture(grid, noise, mean.topRows(1), ignore), InvalidArgument);
  EXPECT_THROW(dmp.stream_mixture(grid, noise, mean.leftCols(3), ignore), InvalidArgument);
  EXPECT_THROW(dmp.stream_mixture(grid, noise.topRows(3), mean, ignore), InvalidArgument);
}
