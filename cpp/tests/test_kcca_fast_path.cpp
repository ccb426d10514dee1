// The fast KCCA path (docs/design.md §6: a small core when both kernels are of low rank,
// Lanczos on the regularised projections otherwise) against two independent references:
// the dense generalised eigensolver of eq. 14 with D_κ, and the singular values of
// K̃x(K̃x + rI)⁻¹ K̃y(K̃y + rI)⁻¹ written out. Same canonical correlations to 1e-8, the same
// variates up to sign (or the same span where correlations coincide), the leading ones.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "kcca_test_data.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/kcca.hpp"

namespace pi2kcca {
namespace {

using testing::gaussian_samples;
using testing::options_with;
using testing::related_views;
using testing::Views;

constexpr double kTolerance = 1e-8;
// Correlations closer than this count as one eigenspace: there the variates are not
// unique, only their span is.
constexpr double kDegenerate = 1e-4;

struct Case {
  std::string name;
  Views train, test;
  int m;
  double kappa;
};

// Training and test variates of every component, stacked: the columns to compare.
Eigen::MatrixXd stacked_variates(const KccaModel& model, const Views& test) {
  const CanonicalVariates t = transform(model, test.x, test.y);
  Eigen::MatrixXd all(2 * (model.n_samples() + test.x.rows()), model.correlations.size());
  all << model.train_u, model.train_v, t.u, t.v;
  return all;
}

// Largest part of a fast column outside the span of the reference columns [first, last].
double outside_span(const Eigen::VectorXd& column, const Eigen::MatrixXd& reference, Eigen::Index first,
                    Eigen::Index last) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(reference.middleCols(first, last - first + 1));
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(reference.rows(), last - first + 1);
  return (column - q * (q.transpose() * column)).cwiseAbs().maxCoeff();
}

void expect_same_solution(const Case& c) {
  SCOPED_TRACE(c.name);
  const KccaModel fast = fit_kcca(c.train.x, c.train.y, options_with(c.kappa, c.m, KccaSolver::fast));
  // One component more from the reference, to see whether component m − 1 ties with the next.
  const KccaModel dense =
      fit_kcca(c.train.x, c.train.y, options_with(c.kappa, c.m + 1, KccaSolver::generalized_eigen));
  const Eigen::VectorXd& rho = dense.correlations;
  EXPECT_LT((fast.correlations - rho.head(c.m)).cwiseAbs().maxCoeff(), kTolerance);
  const Eigen::MatrixXd fast_variates = stacked_variates(fast, c.test);
  const Eigen::MatrixXd dense_variates = stacked_variates(dense, c.test);
  const double scale = dense_variates.cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < c.m; ++k) {
    Eigen::Index first = k, last = k;
    while (first > 0 && rho(first - 1) - rho(first) < kDegenerate) --first;
    while (last < c.m && rho(last) - rho(last + 1) < kDegenerate) ++last;
    if (first == last)
      EXPECT_LT(testing::distance_up_to_sign(fast_variates.col(k), dense_variates.col(k)), kTolerance * scale)
          << "component " << k;
    else
      EXPECT_LT(outside_span(fast_variates.col(k), dense_variates, first, last), kTolerance * scale)
          << "component " << k << " in the eigenspace of components " << first << ".." << last;
  }
}

TEST(KccaFastPath, MatchesTheDenseSolverOnLowAndFullRankViews) {
  std::mt19937 rng(13);
  std::vector<Case> cases;
  // Both kernels of low rank (the core path), both of full rank (Lanczos), and one of each.
  cases.push_back({"1-D views", related_views(150, 1, 1, rng), related_views(40, 1, 1, rng), 3, 1e-2});
  cases.push_back({"10-D views", related_views(150, 10, 10, rng), related_views(40, 10, 10, rng), 3, 1e-2});
  cases.push_back({"1-D with 10-D", related_views(150, 1, 10, rng), related_views(40, 1, 10, rng), 2, 1e-2});
  cases.push_back({"3-D with 2-D", related_views(200, 3, 2, rng), related_views(40, 3, 2, rng), 4, 1e-3});
  cases.push_back({"10-D, strong ridge", related_views(120, 10, 10, rng), related_views(40, 10, 10, rng), 2, 0.5});
  // Independent 10-D views: a flat canonical spectrum with small gaps, Lanczos' hard case.
  cases.push_back({"independent 10-D", {gaussian_samples(120, 10, rng), gaussian_samples(120, 10, rng)},
                   {gaussian_samples(40, 10, rng), gaussian_samples(40, 10, rng)}, 4, 1e-2});
  for (const Case& c : cases) expect_same_solution(c);
}

TEST(KccaFastPath, MatchesTheDenseSolverOnDegenerateSpectra) {
  std::mt19937 rng(17);
  std::vector<Case> cases;
  // Three-fold symmetric views: every sample also with its three coordinates rotated
  // (a, b, c) → (c, a, b) and (b, c, a), in x and y alike. Distances are invariant, so both
  // kernels commute with that order-3 permutation of the samples, and so does A = RxRy:
  // its singular values on the permutation's two-dimensional real eigenspaces come in
  // exactly equal pairs.
  {
    const Views base = related_views(40, 3, 3, rng);
    Views rotated{Eigen::MatrixXd(120, 3), Eigen::MatrixXd(120, 3)};
    for (const auto& [from, to] : {std::pair{&base.x, &rotated.x}, std::pair{&base.y, &rotated.y}}) {
      const Eigen::MatrixXd& s = *from;
      to->topRows(40) = s;
      to->middleRows(40, 40) << s.col(2), s.col(0), s.col(1);
      to->bottomRows(40) << s.col(1), s.col(2), s.col(0);
    }
    cases.push_back({"three-fold symmetric views", rotated, related_views(30, 3, 3, rng), 4, 1e-2});
  }
  // Every 10-D sample twice, 10⁻⁷ apart: half of each kernel's spectrum near 0 in a tight
  // cluster.
  {
    const Views base = related_views(60, 10, 10, rng);
    Views twice{Eigen::MatrixXd(120, 10), Eigen::MatrixXd(120, 10)};
    twice.x << base.x, base.x + 1e-7 * gaussian_samples(60, 10, rng);
    twice.y << base.y, base.y + 1e-7 * gaussian_samples(60, 10, rng);
    cases.push_back({"near-duplicate 10-D samples", twice, related_views(30, 10, 10, rng), 3, 1e-2});
  }
  for (const Case& c : cases) expect_same_solution(c);
  // The symmetric case really has an exact pair among its leading correlations, so the
  // check above compared spans there.
  const KccaModel dense =
      fit_kcca(cases[0].train.x, cases[0].train.y, options_with(1e-2, 5, KccaSolver::generalized_eigen));
  const Eigen::VectorXd gaps = dense.correlations.head(4) - dense.correlations.tail(4);
  EXPECT_LT(gaps.minCoeff(), 1e-10) << dense.correlations.transpose();
}

TEST(KccaFastPath, FindsTheLeadingSingularValuesOfTheRegularisedProjections) {
  std::mt19937 rng(19);
  for (const Eigen::Index q : {1, 10}) {
    SCOPED_TRACE("q=" + std::to_string(q));
    const Views v = related_views(100, 10, q, rng);
    const int m = 4;
    const KccaModel model = fit_kcca(v.x, v.y, options_with(1e-2, m, KccaSolver::fast));
    const Eigen::Index n = v.x.rows();
    const Eigen::MatrixXd shift = model.ridge * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd kx = testing::centred_gram(v.x, model.width_x);
    const Eigen::MatrixXd ky = testing::centred_gram(v.y, model.width_y);
    // R = K̃(K̃ + rI)⁻¹ = ((K̃ + rI)⁻¹K̃)ᵀ, K̃ and (K̃ + rI)⁻¹ commuting.
    const Eigen::MatrixXd rx = (kx + shift).ldlt().solve(kx).transpose();
    const Eigen::MatrixXd ry = (ky + shift).ldlt().solve(ky).transpose();
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(rx * ry).singularValues();
    EXPECT_LT((model.correlations - sigma.head(m)).cwiseAbs().maxCoeff(), kTolerance);
  }
}

TEST(KccaFastPath, IsDeterministic) {
  std::mt19937 rng(23);
  const Views v = related_views(120, 10, 10, rng);
  const KccaOptions o = options_with(1e-2, 2, KccaSolver::fast);
  const KccaModel a = fit_kcca(v.x, v.y, o), b = fit_kcca(v.x, v.y, o);
  EXPECT_EQ(a.correlations, b.correlations);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
}

// A thread keeps its fits' kernels and Cholesky factors for the next fit (up to 1024
// samples): a fit after others of other sizes and kinds (low rank, full rank, one past
// the kept size), or on a fresh thread, is the fit made first.
TEST(KccaFastPath, KeptStorageCarriesNothingIntoTheNextFit) {
  std::mt19937 rng(29);
  const Views full = related_views(90, 10, 10, rng), low = related_views(150, 1, 1, rng),
              large = related_views(1030, 10, 10, rng);
  const KccaOptions o = options_with(1e-2, 2, KccaSolver::fast);
  const KccaModel first = fit_kcca(full.x, full.y, o);
  for (const Views* other : {&low, &large, &full}) {
    fit_kcca(other->x, other->y, o);
    const KccaModel again = fit_kcca(full.x, full.y, o);
    EXPECT_EQ(again.correlations, first.correlations);
    EXPECT_EQ(again.alpha, first.alpha);
    EXPECT_EQ(again.beta, first.beta);
  }
  KccaModel elsewhere;
  std::thread([&] { elsewhere = fit_kcca(full.x, full.y, o); }).join();
  EXPECT_EQ(elsewhere.alpha, first.alpha);
}

TEST(KccaFastPath, ConstantViewBesideAFullRankOneHasNoCorrelation) {
  // A full-rank x kernel takes the Lanczos path; a constant y has K̃y = 0, so A Aᵀ = 0.
  std::mt19937 rng(29);
  KccaOptions o = options_with(1e-2, 2, KccaSolver::fast);
  o.width_y = 1.0;  // the median heuristic refuses a constant view
  const KccaModel model = fit_kcca(gaussian_samples(100, 10, rng), Eigen::MatrixXd::Constant(100, 1, 3.0), o);
  EXPECT_EQ(model.rank_y, 0);
  EXPECT_EQ(model.correlations, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(model.alpha, Eigen::MatrixXd::Zero(100, 2));
  EXPECT_EQ(model.beta, Eigen::MatrixXd::Zero(100, 2));
}

TEST(KccaFastPath, RefusesBadInputOnFullRankViews) {
  std::mt19937 rng(31);
  const Views v = related_views(80, 10, 10, rng);
  EXPECT_THROW(fit_kcca(v.x, v.y, options_with(1e-2, 80, KccaSolver::fast)), InvalidArgument);
  Eigen::MatrixXd bad = v.y;
  bad(5, 7) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fit_kcca(v.x, bad), InvalidArgument);
  EXPECT_THROW(fit_kcca(v.x, v.y.topRows(79)), InvalidArgument);
}

}  // namespace
}  // namespace pi2kcca
