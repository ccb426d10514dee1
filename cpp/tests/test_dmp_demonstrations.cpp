// One DMP from several demonstrations: N copies give the fit to one, the stacked fit is
// linear in the demonstrations (so noisy copies converge to the clean fit as N grows),
// and demonstrations of different lengths are time-normalised onto their mean duration.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/errors.hpp"

using namespace pi2kcca;

namespace {

const double dt = 0.001;

Eigen::MatrixXd demo_of(double duration) {
  Eigen::VectorXd start(2), goal(2);
  start << 0.1, -0.4;
  goal << 0.9, 0.3;
  return minimum_jerk(start, goal, duration, dt);
}

// A smooth perturbation that vanishes with its slope at both ends: a·sin²(πu)·sin(2πku).
Eigen::MatrixXd bump(int steps, const Eigen::Vector2d& amplitude, int k) {
  Eigen::MatrixXd b(2, steps);
  for (int n = 0; n < steps; ++n) {
    const double u = static_cast<double>(n) / (steps - 1);
    const double shape = std::pow(std::sin(M_PI * u), 2) * std::sin(2 * M_PI * k * u);
    b.col(n) = amplitude * shape;
  }
  return b;
}

}  // namespace

TEST(FitDemonstrations, CopiesOfOneDemonstrationGiveItsFit) {
  const Eigen::MatrixXd demo = demo_of(0.5) + bump(501, {0.2, -0.1}, 2);
  for (FitMethod method : {FitMethod::lwr, FitMethod::least_squares}) {
    DmpOptions options;
    options.fit_method = method;
    const Dmp once = Dmp::fit(demo, dt, options);
    for (int copies : {1, 2, 5}) {
      const Dmp many = Dmp::fit_demonstrations(std::vector<Eigen::MatrixXd>(copies, demo), dt, options);
      EXPECT_DOUBLE_EQ(many.tau(), once.tau());
      EXPECT_LT((many.start() - once.start()).norm(), 1e-15);
      EXPECT_LT((many.goal() - once.goal()).norm(), 1e-15);
      EXPECT_LT((many.weights() - once.weights()).norm(), 1e-11 * once.weights().norm()) << copies;
    }
  }
}

TEST(FitDemonstrations, StackedFitIsTheFitToTheMeanAndNoiseAveragesOut) {
  // The forcing targets are linear in the demonstration, and the perturbations keep every
  // start and goal: fitting N noisy copies is fitting their mean, so the error of the
  // weights falls like 1/√N towards the clean demonstration's.
  const Eigen::MatrixXd clean = demo_of(0.5);
  const Dmp truth = Dmp::fit(clean, dt);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::vector<Eigen::MatrixXd> noisy;
  std::vector<double> errors;
  Eigen::MatrixXd mean;
  for (int count : {4, 64, 1024}) {
    while (static_cast<int>(noisy.size()) < count)
      noisy.push_back(clean + bump(501, {normal(rng), normal(rng)}, 1) + bump(501, {normal(rng), normal(rng)}, 3));
    mean = Eigen::MatrixXd::Zero(2, 501);
    for (const Eigen::MatrixXd& d : noisy) mean += d / count;
    const Dmp stacked = Dmp::fit_demonstrations(noisy, dt);
    EXPECT_LT((stacked.weights() - Dmp::fit(mean, dt).weights()).norm(), 1e-9 * truth.weights().norm());
    errors.push_back((stacked.weights() - truth.weights()).norm());
  }
  // 16× more demonstrations: 4× less error expected; ask for at least 2×.
  EXPECT_LT(errors[1], errors[0] / 2);
  EXPECT_LT(errors[2], errors[1] / 2);
  // The movement differs from the clean fit's by about what the mean demonstration still
  // differs from the clean one (the DMP reproduces its demonstration closely).
  const Dmp last = Dmp::fit_demonstrations(noisy, dt);
  const PhaseGrid grid = last.grid(dt);
  const double residual_noise = (mean - clean).cwiseAbs().maxCoeff();
  EXPECT_LT((last.rollout(grid).position - truth.rollout(grid).position).cwiseAbs().maxCoeff(),
            2 * residual_noise);
}

TEST(FitDemonstrations, DifferentDurationsAreTimeNormalised) {
  // A 0.4 s and a 0.6 s minimum-jerk movement, stretched onto 0.5 s, are the 0.5 s one.
  const std::vector<Eigen::MatrixXd> demos = {demo_of(0.4), demo_of(0.6)};
  const std::vector<Eigen::MatrixXd> normalised = time_normalised(demos, dt);
  ASSERT_EQ(normalised.size(), 2u);
  const Eigen::MatrixXd reference = demo_of(0.5);
  for (const Eigen::MatrixXd& d : normalised) {
    ASSERT_EQ(d.cols(), reference.cols());
    EXPECT_LT((d - reference).cwiseAbs().maxCoeff(), 1e-5);
  }
  const Dmp dmp = Dmp::fit_demonstrations(demos, dt);
  EXPECT_DOUBLE_EQ(dmp.tau(), 0.5);
  const Dmp single = Dmp::fit(reference, dt);
  const PhaseGrid grid = dmp.grid(dt);
  EXPECT_LT((dmp.rollout(grid).position - single.rollout(grid).position).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(FitDemonstrations, BadInputIsNamed) {
  EXPECT_THROW(Dmp::fit_demonstrations({}, dt), InvalidArgument);
  try {
    Dmp::fit_demonstrations({demo_of(0.5), Eigen::MatrixXd::Zero(3, 400)}, dt);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("demonstrations[1] has 3 DOFs"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd nan_demo = demo_of(0.5);
  nan_demo(1, 7) = std::nan("");
  try {
    Dmp::fit_demonstrations({demo_of(0.5), nan_demo}, dt);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("demonstrations[1] contains NaN"), std::string::npos) << e.what();
  }
}
