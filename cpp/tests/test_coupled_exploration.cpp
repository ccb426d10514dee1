// pi2-coupled and pi2-block (coupled_exploration.hpp): the PCM's pattern, the SPD guard
// of the masked blend, joint sampling, and pi2-block as per-joint PI²-CMA where the two
// coincide (the eigenvalue clamp of the whole matrix has only its absolute floor, which is
// the same for one block or all of them).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "pi2kcca/coupled_exploration.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/learner.hpp"
#include "pi2kcca/pi2.hpp"
#include "scara_task.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

double min_eigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff();
}

void expect_within_bounds(const Eigen::MatrixXd& sigma, const EigenvalueBounds& bounds, const std::string& what) {
  EXPECT_EQ((sigma - sigma.transpose()).norm(), 0.0) << what;
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sigma).eigenvalues();
  const double lmax = lambda.maxCoeff(), floor = std::max(bounds.relative_min * lmax, bounds.absolute_min);
  EXPECT_GE(lambda.minCoeff(), floor * (1 - 1e-6)) << what;
  EXPECT_LE(lmax, bounds.absolute_max * (1 + 1e-9)) << what;
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(sigma).info(), Eigen::Success) << what;
}

}  // namespace

TEST(CouplingMask, DiagonalBlocksAndTheReferenceJointsRowAndColumn) {
  const int dofs = 4, k = 2, ref = 1;
  const Eigen::MatrixXd coupled = coupling_mask(dofs, k, ref, true);
  const Eigen::MatrixXd block = coupling_mask(dofs, k, ref, false);
  ASSERT_EQ(coupled.rows(), dofs * k);
  for (int d = 0; d < dofs; ++d)
    for (int e = 0; e < dofs; ++e) {
      const double want = (d == e || d == ref || e == ref) ? 1.0 : 0.0;
      EXPECT_TRUE((coupled.block(d * k, e * k, k, k).array() == want).all()) << d << "," << e;
      EXPECT_TRUE((block.block(d * k, e * k, k, k).array() == (d == e ? 1.0 : 0.0)).all()) << d << "," << e;
    }
  EXPECT_THROW(coupling_mask(dofs, k, dofs, true), InvalidArgument);
}

// The all-ones matrix (one rollout moving every joint alike) is PSD; its masked pattern
// [[1,1,1],[1,1,0],[1,0,1]] has eigenvalues 1 − √2, 1, 1 + √2: the clamp must lift it.
TEST(CoupledCovariance, MaskedBlendCanBeIndefiniteAndTheStepIsSpd) {
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(3, 3);
  const Eigen::MatrixXd mask = coupling_mask(3, 1, 0, true);
  EXPECT_NEAR(min_eigenvalue(mask.cwiseProduct(ones)), 1.0 - std::sqrt(2.0), 1e-12);
  const EigenvalueBounds bounds;
  const Eigen::MatrixXd step = coupled_covariance_step(Eigen::MatrixXd::Identity(3, 3), ones, mask, 1.0,
                                                       EvolutionPathOptions{}, Eigen::VectorXd::Zero(3), bounds);
  expect_within_bounds(step, bounds, "all-ones estimate");
}

// Adversarial estimates: rank one along every joint at once, one huge outlier, all zero,
// and opposite couplings of the reference joint to two others; applied repeatedly with
// η = 1 (nothing of the old matrix left to keep it definite), with and without a path.
TEST(CoupledCovariance, StaysSpdUnderAdversarialSamples) {
  const int dofs = 3, k = 4, n = dofs * k, r = 10;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd tiny(n, r);
  for (Eigen::Index i = 0; i < tiny.size(); ++i) tiny.data()[i] = 1e-3 * normal(rng);
  Eigen::MatrixXd outlier = tiny;
  outlier.col(4) *= 1e9;
  Eigen::MatrixXd opposite(n, r);
  for (int c = 0; c < r; ++c) {
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(k, normal(rng));
    opposite.col(c) << x, x, -x;
  }
  const Eigen::MatrixXd same = Eigen::MatrixXd::Ones(n, r);
  const Eigen::VectorXd equal = Eigen::VectorXd::Constant(r, 1.0 / r);
  Eigen::VectorXd one_hot = Eigen::VectorXd::Zero(r);
  one_hot[4] = 1.0;
  EvolutionPathOptions path;
  path.enabled = true;
  path.learning_rate = 0.3;
  const EigenvalueBounds bounds;
  for (bool cross : {true, false}) {
    const Eigen::MatrixXd mask = coupling_mask(dofs, k, 0, cross);
    for (const auto& [eps, w] : {std::pair{same, equal}, {outlier, one_hot}, {outlier, equal},
                                 {Eigen::MatrixXd(Eigen::MatrixXd::Zero(n, r)), equal}, {opposite, equal}}) {
      Eigen::MatrixXd sigma = Eigen::MatrixXd::Identity(n, n);
      for (int u = 0; u < 5; ++u) {
        const bool with_path = u % 2 == 1;
        sigma = coupled_covariance_step(sigma, weighted_covariance(eps, w), mask, with_path ? 0.7 : 1.0,
                                        with_path ? path : EvolutionPathOptions{}, 1e4 * eps.col(0), bounds);
        expect_within_bounds(sigma, bounds, std::string(cross ? "coupled" : "block") + " step " + std::to_string(u));
      }
    }
  }
}

// A block-diagonal Σ gives the per-DOF noise of GaussianExploration from the same
// generator state; a coupled one correlates the joints as Σ says.
TEST(CoupledExploration, SamplesJointlyWithTheGivenCovariance) {
  const int dofs = 3, k = 2;
  Eigen::VectorXd sigma(dofs);
  sigma << 1.0, 2.0, 4.0;
  std::mt19937_64 a(5), b(5);
  Eigen::MatrixXd per_dof, joint;
  GaussianExploration(sigma, k).sample(a, 7, per_dof);
  CoupledExploration(sigma, k).sample(b, 7, joint);
  EXPECT_EQ(per_dof, joint);

  Eigen::MatrixXd target = coupling_mask(dofs, k, 0, true) * 0.3 + Eigen::MatrixXd::Identity(dofs * k, dofs * k);
  target = target * target.transpose();  // SPD, with every block filled
  CoupledExploration coupled(sigma, k);
  coupled.set_joint_covariance(target);
  EXPECT_EQ(coupled.covariance(1), target.block(k, k, k, k));
  const int samples = 200'000;
  std::mt19937_64 rng(9);
  Eigen::MatrixXd eps;
  coupled.sample(rng, samples, eps);
  const Eigen::MatrixXd stacked = stacked_noise(eps, dofs);
  const Eigen::MatrixXd empirical = stacked * stacked.transpose() / samples;
  EXPECT_LT((empirical - target).cwiseAbs().maxCoeff(), 0.03 * target.cwiseAbs().maxCoeff());
  EXPECT_THROW(coupled.set_joint_covariance(-target), NumericalError);
}

// pi2-block is per-joint PI²-CMA with one clamp over all blocks: where the clamp's floor
// is absolute only (min_relative_eigenvalue 0) the two are the same learner, up to the
// rounding of one big eigendecomposition and Cholesky factor instead of D small ones.
TEST(Pi2Block, EqualsPerJointPi2CmaWhereTheyCoincide) {
  const Robot robot = scara_robot();
  const Task task = scara_via_one_task(robot);
  for (NoiseMode noise : {NoiseMode::per_rollout, NoiseMode::per_step}) {
    for (bool path : {false, true}) {
      LearnerOptions cma = scara_options(Method::pi2_cma), block = scara_options(Method::pi2_block);
      for (LearnerOptions* o : {&cma, &block}) {
        o->updates = noise == NoiseMode::per_step ? 3 : 8;
        o->noise = noise;
        o->cma.bounds.relative_min = 0.0;
        o->cma.path.enabled = path;
      }
      const History a = Learner(scara_demo_dmp(), task, cma).run(4);
      const History b = Learner(scara_demo_dmp(), task, block).run(4);
      const std::string what = std::string(noise == NoiseMode::per_step ? "per step" : "per rollout") +
                               (path ? ", with path" : "");
      for (size_t u = 0; u < a.weights.size(); ++u)
        EXPECT_LT((a.weights[u] - b.weights[u]).norm(), 1e-9 * a.weights[u].norm()) << what << " update " << u;
      EXPECT_LT((a.exploration - b.exploration).norm(), 1e-9 * a.exploration.norm()) << what;
      EXPECT_LT(std::abs(a.cost.tail(1)[0] - b.cost.tail(1)[0]), 1e-6 * a.cost.tail(1)[0]) << what;
    }
  }
}

// The first update's noise is the same for every method (Σ₀ the same, drawn in the same
// order); from the second on the cross blocks make pi2-coupled explore differently.
TEST(Pi2Coupled, SharesTheFirstNoiseThenDepartsFromBlock) {
  const Robot robot = scara_robot();
  LearnerOptions coupled = scara_options(Method::pi2_coupled), block = scara_options(Method::pi2_block);
  coupled.updates = block.updates = 5;
  const Task task = scara_via_one_task(robot);
  const History a = Learner(scara_demo_dmp(), task, coupled).run(2);
  const History b = Learner(scara_demo_dmp(), task, block).run(2);
  EXPECT_EQ(a.weights[1], b.weights[1]);
  EXPECT_GT((a.weights[5] - b.weights[5]).norm(), 1e-6 * b.weights[5].norm());
}

TEST(Pi2Coupled, BadReferenceJointIsRejected) {
  const Robot robot = scara_robot();
  LearnerOptions o = scara_options(Method::pi2_coupled);
  o.coupling.reference_joint = 4;
  EXPECT_THROW(Learner(scara_demo_dmp(), scara_via_one_task(robot), o), InvalidArgument);
  o.coupling.reference_joint = 3;
  EXPECT_NO_THROW(Learner(scara_demo_dmp(), scara_via_one_task(robot), o));
}
