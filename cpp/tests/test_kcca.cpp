// KCCA (paper §3.2, eq. 14 with D_κ): the two solvers agree, the solution satisfies the
// problem's own equations, it finds y = x² where linear CCA cannot, it finds nothing in
// independent views, and bad input is refused.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "kcca_test_data.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/kcca.hpp"

namespace pi2kcca {
namespace {

using testing::distance_up_to_sign;
using testing::gaussian_samples;
using testing::options_with;
using testing::related_views;
using testing::Views;

Eigen::MatrixXd uniform_samples(Eigen::Index rows, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  return Eigen::MatrixXd::NullaryExpr(rows, 1, [&] { return uniform(rng); });
}

Views square_link(Eigen::Index n, std::mt19937& rng) {
  Views v{uniform_samples(n, rng), Eigen::MatrixXd()};
  v.y = v.x.array().square().matrix() + 0.05 * gaussian_samples(n, 1, rng);
  return v;
}

TEST(Kcca, FastPathMatchesGeneralizedEigensolver) {
  std::mt19937 rng(7);
  struct Case {
    Eigen::Index n, p, q;
    double kappa;
  };
  for (const Case c : {Case{12, 1, 1, 1e-2}, Case{40, 1, 1, 1e-3}, Case{60, 3, 2, 1e-2}, Case{90, 2, 4, 0.3},
                       Case{80, 1, 1, 0.1}}) {
    SCOPED_TRACE("n=" + std::to_string(c.n) + " kappa=" + std::to_string(c.kappa));
    const Views train = related_views(c.n, c.p, c.q, rng);
    const Views test = related_views(25, c.p, c.q, rng);
    const int m = 3;
    const KccaModel fast = fit_kcca(train.x, train.y, options_with(c.kappa, m, KccaSolver::fast));
    const KccaModel exact = fit_kcca(train.x, train.y, options_with(c.kappa, m, KccaSolver::generalized_eigen));
    EXPECT_LT((fast.correlations - exact.correlations).cwiseAbs().maxCoeff(), 1e-9);
    const CanonicalVariates fast_test = transform(fast, test.x, test.y);
    const CanonicalVariates exact_test = transform(exact, test.x, test.y);
    for (int k = 0; k < m; ++k) {
      // α and β flip together, so compare u and v stacked under one sign.
      Eigen::VectorXd a(2 * c.n + 50), b(2 * c.n + 50);
      a << fast.train_u.col(k), fast.train_v.col(k), fast_test.u.col(k), fast_test.v.col(k);
      b << exact.train_u.col(k), exact.train_v.col(k), exact_test.u.col(k), exact_test.v.col(k);
      EXPECT_LT(distance_up_to_sign(a, b), 1e-6) << "component " << k;
    }
  }
}

TEST(Kcca, SolutionSatisfiesTheRegularisedProblem) {
  // Checks eq. 14's conditions from the definitions: unit constraint ‖(K̃ + rI)α‖ = 1,
  // objective αᵀK̃xK̃yβ = ρ, and K̃ = HKH built here by brute force.
  std::mt19937 rng(11);
  const Views v = related_views(50, 2, 1, rng);
  const KccaModel model = fit_kcca(v.x, v.y, options_with(0.05, 2, KccaSolver::fast));
  const Eigen::Index n = 50;
  const Eigen::MatrixXd kx = testing::centred_gram(v.x, model.width_x), ky = testing::centred_gram(v.y, model.width_y);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  EXPECT_DOUBLE_EQ(model.ridge, n * 0.05);
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd a = model.alpha.col(k), b = model.beta.col(k);
    EXPECT_NEAR(((kx + model.ridge * identity) * a).norm(), 1.0, 1e-10);
    EXPECT_NEAR(((ky + model.ridge * identity) * b).norm(), 1.0, 1e-10);
    EXPECT_NEAR(a.dot(kx * ky * b), model.correlations(k), 1e-10);
    EXPECT_LT((kx * a - model.train_u.col(k)).norm(), 1e-10);
  }
  EXPECT_GT(model.correlations(0), model.correlations(1));
}

TEST(Kcca, TrainingSamplesTransformToTrainingVariates) {
  // The test-kernel centring with training statistics reproduces K̃ on the training set.
  std::mt19937 rng(5);
  const Views v = related_views(30, 1, 2, rng);
  const KccaModel model = fit_kcca(v.x, v.y, options_with(0.01, 2, KccaSolver::fast));
  const CanonicalVariates again = transform(model, v.x, v.y);
  EXPECT_LT((again.u - model.train_u).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((again.v - model.train_v).cwiseAbs().maxCoeff(), 1e-12);
}

// Linear CCA of two one-dimensional views is the Pearson correlation; its held-out
// correlation keeps the sign the training data chose.
double linear_cca_heldout(const Views& train, const Views& test) {
  const double sign = columnwise_pearson(train.x, train.y)(0) < 0 ? -1.0 : 1.0;
  return sign * columnwise_pearson(test.x, test.y)(0);
}

TEST(Kcca, FindsSquareLinkThatLinearCcaMisses) {
  std::mt19937 rng(2024);
  const Views train = square_link(200, rng);
  const Views test = square_link(2000, rng);
  const KccaModel model = fit_kcca(train.x, train.y);
  EXPECT_GT(heldout_correlation(model, test.x, test.y)(0), 0.9);
  EXPECT_LT(std::abs(linear_cca_heldout(train, test)), 0.3);
  EXPECT_GT(loo_correlation(model)(0), 0.9);
}

TEST(Kcca, FindsNothingInIndependentViews) {
  std::mt19937 rng(99);
  const Eigen::Index n_test = 2000;
  const KccaModel model = fit_kcca(gaussian_samples(200, 1, rng), gaussian_samples(200, 1, rng));
  EXPECT_LT(model.correlations(0), 1.0);
  // u depends on x_test only and v on y_test only, so their true correlation is 0 and the
  // sample correlation has standard deviation ≈ 1/√n_test: 5 of those is a 6·10⁻⁷ event.
  const double bound = 5.0 / std::sqrt(static_cast<double>(n_test));
  EXPECT_LT(std::abs(heldout_correlation(model, gaussian_samples(n_test, 1, rng), gaussian_samples(n_test, 1, rng))(0)),
            bound);
}

TEST(Kcca, RefusesBadInput) {
  std::mt19937 rng(1);
  const Eigen::MatrixXd x = gaussian_samples(10, 2, rng), y = gaussian_samples(10, 1, rng);
  const auto fit_with = [&](auto change) {
    KccaOptions o;
    change(o);
    return fit_kcca(x, y, o);
  };
  EXPECT_THROW(fit_with([](KccaOptions& o) { o.kappa = 0.0; }), InvalidArgument);
  EXPECT_THROW(fit_with([](KccaOptions& o) { o.kappa = -1e-3; }), InvalidArgument);
  EXPECT_THROW(fit_with([](KccaOptions& o) { o.n_components = 0; }), InvalidArgument);
  EXPECT_THROW(fit_with([](KccaOptions& o) { o.n_components = 10; }), InvalidArgument);
  EXPECT_THROW(fit_with([](KccaOptions& o) { o.width_x = -1.0; }), InvalidArgument);
  EXPECT_THROW(fit_with([](KccaOptions& o) { o.width_y = std::nan(""); }), InvalidArgument);
  EXPECT_THROW(fit_kcca(x.topRows(2), y.topRows(2)), InvalidArgument);
  EXPECT_THROW(fit_kcca(x, y.topRows(9)), InvalidArgument);
  Eigen::MatrixXd bad = x;
  bad(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_kcca(bad, y), InvalidArgument);
  bad(3, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fit_kcca(x, bad.col(1)), InvalidArgument);
  EXPECT_THROW(fit_kcca(Eigen::MatrixXd::Ones(10, 1), y), InvalidArgument);  // median width 0
  const KccaModel model = fit_kcca(x, y);
  EXPECT_THROW(transform(model, y, y), InvalidArgument);  // wrong number of columns
  EXPECT_THROW(heldout_correlation(model, x.topRows(2), y.topRows(2)), InvalidArgument);
  try {
    fit_with([](KccaOptions& o) { o.kappa = 0.0; });
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("canonical correlation is 1 for any data"), std::string::npos);
  }
}

}  // namespace
}  // namespace pi2kcca
