// Orientation DMP tests (Ude et al. 2014): unit norm over long rollouts, the goal
// reached, zero weights as the closed-form critically damped rotation, a demonstrated
// slerp reproduced, antipodal samples handled, goal and τ changes; the quaternion maps
// against their definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/orientation_dmp.hpp"

using namespace pi2kcca;

namespace {

Eigen::Quaterniond about(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

// slerp from a to b with a minimum-jerk profile u ↦ 10u³ − 15u⁴ + 6u⁵ plus a bump that
// overshoots (so the profile is non-trivial), and a second rotation about another axis.
Eigen::MatrixXd demonstration(int steps) {
  const Eigen::Quaterniond a = about({0.2, 0.3, 1.0}, 0.4), b = about({1.0, -0.5, 0.2}, 1.9);
  Eigen::MatrixXd q(4, steps);
  for (int n = 0; n < steps; ++n) {
    const double u = static_cast<double>(n) / (steps - 1);
    const double profile = u * u * u * (10 - 15 * u + 6 * u * u) + 0.3 * std::pow(std::sin(M_PI * u), 2);
    const Eigen::Quaterniond wobble = about({0.0, 1.0, 0.0}, 0.5 * std::sin(M_PI * u) * std::sin(2 * M_PI * u));
    q.col(n) = (wobble * a.slerp(profile, b)).coeffs();
  }
  return q;
}

double max_angle(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double worst = 0.0;
  for (Eigen::Index n = 0; n < a.cols(); ++n)
    worst = std::max(worst, rotation_angle(quaternion_at(a, n), quaternion_at(b, n)));
  return worst;
}

}  // namespace

TEST(Quaternion, LogAndExpAreInverseAndGiveTheRotationAngle) {
  for (double angle : {0.0, 1e-12, 0.3, 2.0, M_PI - 1e-9}) {
    const Eigen::Quaterniond q = about({1.0, 2.0, -0.5}, angle);
    const Eigen::Vector3d v = quaternion_log(q);
    EXPECT_NEAR(2 * v.norm(), angle, 1e-12);
    EXPECT_NEAR(std::abs(quaternion_exp(v).coeffs().dot(q.coeffs())), 1.0, 1e-15);
    // −q is the same orientation: the same logarithm.
    EXPECT_LT((quaternion_log(Eigen::Quaterniond(-q.coeffs())) - v).norm(), 1e-15);
  }
  // rotation_error(g, q) rotates q onto g: exp(e/2) ∗ q = ±g.
  const Eigen::Quaterniond g = about({0, 0, 1}, 1.0), q = about({1, 0, 0}, 0.5);
  const Eigen::Quaterniond reached = quaternion_exp(0.5 * rotation_error(g, q)) * q;
  EXPECT_NEAR(std::abs(reached.coeffs().dot(g.coeffs())), 1.0, 1e-14);
}

TEST(OrientationDmp, StaysUnitNormOverALongRollout) {
  const OrientationDmp fitted = OrientationDmp::fit(demonstration(501), 0.001);
  OrientationDmp dmp = fitted;
  dmp.set_tau(100.0);  // 100 s at 1 ms: 100 001 steps on the sphere
  const OrientationBatch out = dmp.rollout(dmp.grid(0.001));
  ASSERT_EQ(out.n_steps(), 100001);
  const Eigen::VectorXd norms = out.quaternion.colwise().norm();
  EXPECT_LT((norms.array() - 1.0).abs().maxCoeff(), 1e-12);
}

TEST(OrientationDmp, ZeroWeightsGiveTheCriticallyDampedRotation) {
  // About a fixed axis the error is e(t) = θ(t)·axis with θ̈ + (α_z/τ)θ̇ + (α_zβ_z/τ²)θ = 0,
  // θ(0) = θ0, θ̇(0) = 0: θ(t) = θ0 (1 + λt) e^{−λt}, λ = α_z/(2τ) for β_z = α_z/4.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -1.0, 0.4).normalized();
  const Eigen::Quaterniond start = about({1, 1, 0}, 0.7), goal = about(axis, 2.1) * start;
  const double tau = 0.8, dt = 1e-5, lambda = 25.0 / (2 * tau);
  const OrientationDmp dmp(start, goal, tau);
  const OrientationBatch out = dmp.rollout(dmp.grid(dt));
  for (int n = 0; n < out.n_steps(); n += 4000) {
    const double t = n * dt, expected = 2.1 * (1 + lambda * t) * std::exp(-lambda * t);
    const Eigen::Vector3d error = rotation_error(goal, quaternion_at(out.quaternion, n));
    EXPECT_NEAR(error.norm(), expected, 2e-4) << t;
    if (expected > 1e-3) {
      EXPECT_GT(error.normalized().dot(axis), 1 - 1e-9) << t;  // stays on the axis
    }
  }
}

TEST(OrientationDmp, FitReproducesADemonstratedSlerpAndReachesTheGoal) {
  const double dt = 0.001;
  const Eigen::MatrixXd demo = demonstration(501);
  for (auto [method, tolerance] : {std::pair{FitMethod::lwr, 0.05}, {FitMethod::least_squares, 0.01}}) {
    DmpOptions options;
    options.fit_method = method;
    options.n_basis = 20;
    const OrientationDmp dmp = OrientationDmp::fit(demo, dt, options);
    const OrientationBatch out = dmp.rollout(dmp.grid(dt));
    EXPECT_LT(max_angle(out.quaternion, demo), tolerance);
    // Given time to settle (4τ, where the phase and so the forcing has decayed to 1e-8),
    // it comes to rest at the goal.
    const OrientationBatch longer = dmp.rollout(dmp.grid(dt, 2001));
    EXPECT_LT(rotation_angle(quaternion_at(longer.quaternion, 2000), quaternion_at(demo, 500)), 1e-6);
    EXPECT_LT(longer.angular_velocity.col(2000).norm(), 1e-5);
  }
}

TEST(OrientationDmp, AntipodalSamplesAreTheSameDemonstration) {
  const Eigen::MatrixXd demo = demonstration(301);
  Eigen::MatrixXd flipped = demo;
  for (Eigen::Index n = 1; n < demo.cols(); n += 2) flipped.col(n) = -demo.col(n);
  const OrientationDmp a = OrientationDmp::fit(demo, 0.001), b = OrientationDmp::fit(flipped, 0.001);
  EXPECT_LT((a.weights() - b.weights()).norm(), 1e-12 * a.weights().norm());
}

TEST(OrientationDmp, GoalAndTauChange) {
  const double dt = 0.001;
  const OrientationDmp fitted = OrientationDmp::fit(demonstration(501), dt);
  // A new goal is reached.
  OrientationDmp moved = fitted;
  const Eigen::Quaterniond goal = about({0, 0, 1}, 0.6) * fitted.goal();
  moved.set_goal(goal);
  const OrientationBatch out = moved.rollout(moved.grid(dt, 1001));
  EXPECT_LT(rotation_angle(quaternion_at(out.quaternion, 1000), goal), 1e-3);
  // Twice τ: the same path at half the speed (step 2n of the slow one is step n).
  OrientationDmp slow = fitted;
  slow.set_tau(2 * fitted.tau());
  const OrientationBatch fast_out = fitted.rollout(fitted.grid(dt)), slow_out = slow.rollout(slow.grid(dt));
  double worst = 0.0;
  for (int n = 0; n < fast_out.n_steps(); ++n)
    worst = std::max(worst, rotation_angle(quaternion_at(fast_out.quaternion, n), quaternion_at(slow_out.quaternion, 2 * n)));
  EXPECT_LT(worst, 5e-3);
}

TEST(OrientationDmp, BatchRolloutsMatchSingleOnes) {
  const OrientationDmp fitted = OrientationDmp::fit(demonstration(201), 0.001);
  const PhaseGrid grid = fitted.grid(0.001);
  Eigen::MatrixXd weights(fitted.n_basis(), 6);
  weights.leftCols(3) = fitted.weights().transpose();
  weights.rightCols(3) = 2.0 * fitted.weights().transpose();
  OrientationBatch batch;
  fitted.rollout_batch(grid, weights, batch);
  OrientationDmp doubled = fitted;
  doubled.set_weights(2.0 * fitted.weights());
  // Equal up to the rounding of the mixture product, whose blocking depends on its size.
  EXPECT_LT((batch.quaternion_of(0) - fitted.rollout(grid).quaternion).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((batch.quaternion_of(1) - doubled.rollout(grid).quaternion).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(OrientationDmp, BadInputIsNamed) {
  EXPECT_THROW(OrientationDmp(Eigen::Quaterniond(0, 0, 0, 0), Eigen::Quaterniond::Identity(), 1.0), InvalidArgument);
  EXPECT_THROW(OrientationDmp::fit(Eigen::MatrixXd::Zero(3, 100), 0.001), InvalidArgument);
  Eigen::MatrixXd demo = demonstration(101);
  demo(2, 40) = std::nan("");
  EXPECT_THROW(OrientationDmp::fit(demo, 0.001), InvalidArgument);
  const OrientationDmp dmp(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), 1.0);
  OrientationBatch out;
  EXPECT_THROW(dmp.rollout_batch(dmp.grid(0.01), Eigen::MatrixXd::Zero(dmp.n_basis(), 4), out), InvalidArgument);
}
