// The evolution path (CMA-ES cumulation, evolution_path.hpp) on the one-DOF toy problem,
// where P is one-hot on the best rollout so every quantity of two updates is known from
// the History: the winner's noise ε*_u = B⁻¹(θ_u − θ_{u−1}), the mean step δθ_u, μ_eff = 1.
// By hand: p₁ = √(1 − a²)·δθ₁, p₂ = a·p₁ + √(1 − a²)·δθ₂, and
// trace Σ_u = (1 − η − c₁)·trace Σ_{u−1} + η‖ε*_u‖² + c₁‖p_u‖² (no eigenvalue bound bites).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/evolution_path.hpp"
#include "pi2kcca/learner.hpp"
#include "toy_problem.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

constexpr int k = 3;
constexpr double eta = 0.3, c1 = 0.2, a = 0.6;

double trace_of(const History& h, int u) { return k * h.exploration(u, 0) * h.exploration(u, 0); }

}  // namespace

TEST(EvolutionPath, TwoUpdatesByHand) {
  for (Method method : {Method::pi2_cma, Method::pi2_coupled, Method::pi2_block}) {
    LearnerOptions o = toy_options(method, 2);
    o.cma.learning_rate = eta;
    o.cma.path.enabled = true;
    o.cma.path.learning_rate = c1;
    o.cma.path.decay = a;
    const History h = Learner(toy_dmp(), toy_terminal_task(), o).run(8);
    const auto b = explicit_pi2_map(h.grid).colPivHouseholderQr();
    const Eigen::VectorXd step1 = (h.weights[1] - h.weights[0]).transpose();
    const Eigen::VectorXd step2 = (h.weights[2] - h.weights[1]).transpose();
    const double root = std::sqrt(1 - a * a);
    const Eigen::VectorXd p1 = root * step1, p2 = a * p1 + root * step2;
    const double trace1 = (1 - eta - c1) * trace_of(h, 0) + eta * b.solve(step1).squaredNorm() + c1 * p1.squaredNorm();
    const double trace2 = (1 - eta - c1) * trace1 + eta * b.solve(step2).squaredNorm() + c1 * p2.squaredNorm();
    EXPECT_NEAR(trace_of(h, 1), trace1, 1e-6 * trace1) << method_name(method);
    EXPECT_NEAR(trace_of(h, 2), trace2, 1e-6 * trace2) << method_name(method);
    // Without the path the same seed gives another trace: the test sees the path.
    o.cma.path.enabled = false;
    const History plain = Learner(toy_dmp(), toy_terminal_task(), o).run(8);
    EXPECT_GT(std::abs(trace_of(plain, 2) - trace2), 1e-3 * trace2) << method_name(method);
  }
}

TEST(EvolutionPath, PathAndBlendFormulas) {
  Eigen::VectorXd p(2), step(2);
  p << 1.0, -2.0;
  step << 0.5, 4.0;
  advance_path(p, step, 4.0, 0.8);
  EXPECT_NEAR(p[0], 0.8 * 1.0 + std::sqrt(0.36 * 4.0) * 0.5, 1e-15);
  EXPECT_NEAR(p[1], 0.8 * -2.0 + std::sqrt(0.36 * 4.0) * 4.0, 1e-15);
  Eigen::VectorXd w(4);
  w << 0.5, 0.25, 0.25, 0.0;
  EXPECT_NEAR(effective_samples(w), 1.0 / (0.25 + 2 * 0.0625), 1e-15);
  EvolutionPathOptions on;
  on.enabled = true;
  on.learning_rate = 0.1;
  const Eigen::MatrixXd old = Eigen::MatrixXd::Identity(2, 2), est = 2 * old;
  const Eigen::MatrixXd got = blend_covariance(old, est, 0.5, on, p);
  EXPECT_TRUE(got.isApprox(0.4 * old + 0.5 * est + 0.1 * p * p.transpose(), 1e-15));
  EXPECT_EQ(blend_covariance(old, est, 0.5, EvolutionPathOptions{}, p), 0.5 * old + 0.5 * est);
}

TEST(EvolutionPath, BadOptionsAreRejected) {
  EvolutionPathOptions o;
  o.enabled = true;
  o.learning_rate = 0.6;
  EXPECT_THROW(o.validate(0.5), InvalidArgument);  // η + c₁ > 1
  EXPECT_NO_THROW(o.validate(0.4));
  o.decay = 1.0;
  EXPECT_THROW(o.validate(0.4), InvalidArgument);
  o.enabled = false;
  EXPECT_NO_THROW(o.validate(0.4));  // options of a path that is off are not used
}
