// SymmetricEigen (symmetric_eigen.hpp) and the eigenvalue clamp built on it
// (clamp_eigenvalues) against Eigen's SelfAdjointEigenSolver and a clamp written here on
// it, an independent implementation: on random matrices, on pi2-coupled's masked blends
// (indefinite, with clusters of near-equal eigenvalues around the floor), on exactly
// repeated eigenvalues, and on the small and degenerate cases.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "differing_bits.hpp"
#include "pi2kcca/coupled_exploration.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/exploration.hpp"
#include "pi2kcca/pi2.hpp"
#include "pi2kcca/symmetric_eigen.hpp"

using namespace pi2kcca;

namespace {

std::vector<Eigen::Index> all_indices(Eigen::Index n) {
  std::vector<Eigen::Index> all(n);
  for (Eigen::Index i = 0; i < n; ++i) all[i] = i;
  return all;
}

Eigen::MatrixXd random_normal(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

// pi2-coupled's update u of a 6-joint, 10-basis covariance: the masked blend of the last
// clamped Σ with a rank-10 estimate, as coupled_covariance_step forms it before the clamp.
std::vector<Eigen::MatrixXd> masked_blends(bool cross, int updates) {
  const int dofs = 6, k = 10, n = dofs * k;
  std::mt19937_64 rng(cross ? 5 : 6);
  const Eigen::MatrixXd mask = coupling_mask(dofs, k, 0, cross);
  Eigen::MatrixXd sigma = 400.0 * Eigen::MatrixXd::Identity(n, n);
  std::vector<Eigen::MatrixXd> out;
  for (int u = 0; u < updates; ++u) {
    const Eigen::MatrixXd eps = 20.0 * random_normal(n, 10, rng);
    const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(10, 1.0, 10.0).normalized().cwiseAbs2();
    const Eigen::MatrixXd blended = mask.cwiseProduct(0.5 * sigma + 0.5 * weighted_covariance(eps, w));
    out.push_back(blended);
    sigma = clamp_eigenvalues(blended, EigenvalueBounds{});
  }
  return out;
}

// The columns that `eig` gives for `which`: orthonormal, each with ‖Av − λv‖ ≤ 10⁻¹³‖A‖.
void expect_eigenvectors(const Eigen::MatrixXd& a, const SymmetricEigen& eig, const std::vector<Eigen::Index>& which,
                         const std::string& what) {
  const Eigen::MatrixXd v = eig.vectors(which);
  const Eigen::Index k = static_cast<Eigen::Index>(which.size());
  ASSERT_EQ(v.rows(), a.rows()) << what;
  ASSERT_EQ(v.cols(), k) << what;
  const double size = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  EXPECT_LT((v.transpose() * v - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-13) << what;
  for (Eigen::Index j = 0; j < k; ++j)
    EXPECT_LT((a * v.col(j) - eig.values()[which[j]] * v.col(j)).norm(), 1e-13 * size) << what << ", column " << j;
}

std::vector<std::pair<std::string, Eigen::MatrixXd>> cases() {
  std::mt19937_64 rng(1);
  std::vector<std::pair<std::string, Eigen::MatrixXd>> c;
  // 16 and 17: either side of the size up to which the QR chain rotates T's eigenvectors.
  for (int n : {1, 2, 3, 7, 16, 17, 60}) {
    const Eigen::MatrixXd a = random_normal(n, n, rng);
    c.emplace_back("random " + std::to_string(n), a + a.transpose());
  }
  const Eigen::MatrixXd low = random_normal(60, 3, rng);
  // 57 equal eigenvalues: the first update of every coupled run (Σ₀ = σ²I) looks like this.
  c.emplace_back("identity plus rank 3", Eigen::MatrixXd::Identity(60, 60) + low * low.transpose());
  c.emplace_back("diagonal", Eigen::VectorXd::LinSpaced(20, -3.0, 5.0).asDiagonal().toDenseMatrix());
  c.emplace_back("zero", Eigen::MatrixXd::Zero(5, 5));
  Eigen::MatrixXd graded = Eigen::MatrixXd::Zero(30, 30);  // eigenvalues over 24 decades
  for (int i = 0; i < 30; ++i) graded(i, i) = std::pow(10.0, -12.0 + 0.8 * i);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(random_normal(30, 30, rng)).householderQ();
  c.emplace_back("graded", q * graded * q.transpose());
  // Repeated eigenvalues whose tridiagonal form splits into blocks with equal eigenvalues.
  const Eigen::VectorXd repeated = (Eigen::VectorXd(9) << 2, -1, 2, 2, 0, -1, 2, 0, 5).finished();
  c.emplace_back("repeated diagonal", repeated.asDiagonal().toDenseMatrix());
  c.emplace_back("repeated diagonal 21",
                 (Eigen::VectorXd(21) << repeated, repeated, 3, 2, 0).finished().asDiagonal().toDenseMatrix());
  const Eigen::MatrixXd b = random_normal(6, 6, rng);
  Eigen::MatrixXd twin = Eigen::MatrixXd::Zero(18, 18);
  for (int i = 0; i < 3; ++i) twin.block(6 * i, 6 * i, 6, 6) = b + b.transpose();
  c.emplace_back("three equal blocks", twin);
  // A cluster of 8 eigenvalues 10⁻¹¹ apart (relative) and another of 5 at 10⁻¹⁴, in a dense basis.
  Eigen::VectorXd spectrum = Eigen::VectorXd::LinSpaced(40, -3.0, 7.0);
  for (int i = 0; i < 8; ++i) spectrum[10 + i] = 1.0 + 1e-11 * i;
  for (int i = 0; i < 5; ++i) spectrum[30 + i] = -2.0 + 1e-14 * i;
  const Eigen::MatrixXd q40 = Eigen::HouseholderQR<Eigen::MatrixXd>(random_normal(40, 40, rng)).householderQ();
  c.emplace_back("clusters", q40 * spectrum.asDiagonal() * q40.transpose());
  // The same at 12 × 12, where the eigenvectors come from the QR chain's rotations.
  Eigen::VectorXd small_spectrum = Eigen::VectorXd::LinSpaced(12, -3.0, 7.0);
  for (int i = 0; i < 4; ++i) small_spectrum[2 + i] = 1.0 + 1e-11 * i;
  for (int i = 0; i < 3; ++i) small_spectrum[8 + i] = -2.0 + 1e-14 * i;
  const Eigen::MatrixXd q12 = Eigen::HouseholderQR<Eigen::MatrixXd>(random_normal(12, 12, rng)).householderQ();
  c.emplace_back("small clusters", q12 * small_spectrum.asDiagonal() * q12.transpose());
  // A PI²-CMA covariance late in a run: three explored directions, seven decayed ones.
  const Eigen::MatrixXd explored = random_normal(10, 3, rng);
  c.emplace_back("rank 3 plus 1e-9", explored * explored.transpose() + 1e-9 * Eigen::MatrixXd::Identity(10, 10));
  const std::vector<Eigen::MatrixXd> coupled = masked_blends(true, 12), block = masked_blends(false, 4);
  for (size_t u = 0; u < coupled.size(); ++u) c.emplace_back("coupled update " + std::to_string(u), coupled[u]);
  for (size_t u = 0; u < block.size(); ++u) c.emplace_back("block update " + std::to_string(u), block[u]);
  return c;
}

}  // namespace

TEST(SymmetricEigen, DecomposesLikeEigensSolver) {
  for (const auto& [what, a] : cases()) {
    const Eigen::Index n = a.rows();
    const SymmetricEigen eig(a);
    const Eigen::VectorXd lambda = eig.values();
    const Eigen::MatrixXd v = eig.vectors(all_indices(n));
    const double size = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
    EXPECT_LT((v.transpose() * v - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-13) << what;
    EXPECT_LT((v * lambda.asDiagonal() * v.transpose() - a).cwiseAbs().maxCoeff(), 1e-13 * size) << what;
    Eigen::VectorXd sorted = lambda;
    std::sort(sorted.data(), sorted.data() + n);
    const Eigen::VectorXd reference = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
    EXPECT_LT((sorted - reference).cwiseAbs().maxCoeff(), 1e-13 * size) << what;
    // Any subset, in any order: orthonormal eigenvectors of the eigenvalues asked for.
    std::vector<Eigen::Index> some;
    for (Eigen::Index i = n - 1; i >= 0; i -= 3) some.push_back(i);
    expect_eigenvectors(a, eig, some, what);
  }
}

// Eigenvectors of the lowest third of the eigenvalues (the clamp's kind of request), where
// equal and clustered eigenvalues are asked for together and apart from their neighbours.
TEST(SymmetricEigen, GivesEigenvectorsOfEqualAndClusteredEigenvalues) {
  for (const auto& [what, a] : cases()) {
    const SymmetricEigen eig(a);
    std::vector<Eigen::Index> order = all_indices(a.rows());
    std::sort(order.begin(), order.end(), [&](Eigen::Index p, Eigen::Index q) { return eig.values()[p] < eig.values()[q]; });
    for (Eigen::Index m : {std::max<Eigen::Index>(a.rows() / 3, 1), a.rows() / 2 + 1})
      expect_eigenvectors(a, eig, std::vector<Eigen::Index>(order.begin(), order.begin() + m), what);
  }
}

TEST(SymmetricEigen, ReadsOnlyTheLowerTriangle) {
  std::mt19937_64 rng(2);
  for (int n : {9, 20}) {  // eigenvectors rotated along the QR chain, and by inverse iteration
    const Eigen::MatrixXd a = random_normal(n, n, rng), sym = a + a.transpose();
    Eigen::MatrixXd lower = sym;
    lower.triangularView<Eigen::StrictlyUpper>().setConstant(1e6);
    const SymmetricEigen e1(sym), e2(lower);
    EXPECT_EQ(e1.values(), e2.values()) << n;
    EXPECT_EQ(e1.vectors(all_indices(n)), e2.vectors(all_indices(n))) << n;
  }
}

// Decomposed together, every case (1 × 1 to 60 × 60, zero, diagonal, clusters, coupled
// blends) is the same bits as alone, eigenvalues and eigenvectors, whichever iterations
// run beside it: the list once in order and once reversed.
TEST(SymmetricEigen, OfEachIsEachAloneBitForBit) {
  std::vector<Eigen::MatrixXd> matrices;
  std::vector<std::string> names;
  for (const auto& [what, a] : cases()) {
    matrices.push_back(a);
    names.push_back(what);
  }
  for (std::size_t i = names.size(); i-- > 0;) {
    matrices.push_back(matrices[i]);
    names.push_back(names[i]);
  }
  const std::vector<SymmetricEigen> together = SymmetricEigen::of_each(matrices);
  ASSERT_EQ(together.size(), matrices.size());
  for (std::size_t i = 0; i < matrices.size(); ++i) {
    const SymmetricEigen alone(matrices[i]);
    const std::vector<Eigen::Index> all = all_indices(matrices[i].rows());
    EXPECT_EQ(pi2kcca::testing::differing_bits(together[i].values(), alone.values()), 0) << names[i];
    EXPECT_EQ(pi2kcca::testing::differing_bits(together[i].vectors(all), alone.vectors(all)), 0) << names[i];
  }
  // Lists of 1 to 7 (the iterations go three at a time, then the two or one left).
  for (std::size_t size = 1; size <= 7; ++size) {
    const std::vector<Eigen::MatrixXd> some(matrices.end() - static_cast<long>(size), matrices.end());
    const std::vector<SymmetricEigen> eigs = SymmetricEigen::of_each(some);
    for (std::size_t i = 0; i < size; ++i)
      EXPECT_EQ(pi2kcca::testing::differing_bits(eigs[i].values(), SymmetricEigen(some[i]).values()), 0)
          << size << ", " << i;
  }
  EXPECT_TRUE(SymmetricEigen::of_each({}).empty());
  EXPECT_THROW(SymmetricEigen::of_each({Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd(2, 3)}), InvalidArgument);
}

// Above 16 × 16 the eigenvectors come from inverse iteration, whose workspace stays with the
// thread between calls: the same bits after calls of other sizes and numbers of vectors, and
// on another thread.
TEST(SymmetricEigen, InverseIterationDoesNotDependOnEarlierCalls) {
  std::mt19937_64 rng(9);
  const auto symmetric = [&](int n) {
    const Eigen::MatrixXd a = random_normal(n, n, rng);
    return Eigen::MatrixXd(a + a.transpose());
  };
  const Eigen::MatrixXd big = symmetric(60), small = symmetric(20), middle = symmetric(33);
  const std::vector<Eigen::Index> some = {0, 5, 7, 11, 19, 30, 41, 59};
  const Eigen::MatrixXd first = SymmetricEigen(big).vectors(some);
  EXPECT_EQ(SymmetricEigen(small).vectors(all_indices(20)).cols(), 20);
  EXPECT_EQ(SymmetricEigen(middle).vectors({3}).cols(), 1);
  EXPECT_EQ(pi2kcca::testing::differing_bits(SymmetricEigen(big).vectors(some), first), 0);
  Eigen::MatrixXd elsewhere;
  std::thread([&] { elsewhere = SymmetricEigen(big).vectors(some); }).join();
  EXPECT_EQ(pi2kcca::testing::differing_bits(elsewhere, first), 0);
}

// Up to 16 × 16 the vectors are turned back in storage kept with the thread, and the
// reflectors' vector too: the same bits after calls of other sizes, more and fewer
// vectors, the large path in between, and on another thread; the lower triangle alone read
// (the upper one garbage).
TEST(SymmetricEigen, SmallVectorsDoNotDependOnEarlierCalls) {
  std::mt19937_64 rng(11);
  const auto symmetric = [&](int n) {
    const Eigen::MatrixXd a = random_normal(n, n, rng);
    return Eigen::MatrixXd(a + a.transpose());
  };
  const Eigen::MatrixXd ten = symmetric(10), sixteen = symmetric(16), three = symmetric(3), big = symmetric(40);
  const Eigen::MatrixXd first = SymmetricEigen(ten).vectors({1, 4, 9});
  EXPECT_EQ(SymmetricEigen(sixteen).vectors(all_indices(16)).cols(), 16);
  EXPECT_EQ(SymmetricEigen(three).vectors({2}).cols(), 1);
  EXPECT_EQ(SymmetricEigen(big).vectors({0, 39}).cols(), 2);
  Eigen::MatrixXd garbage_above = ten;
  garbage_above.triangularView<Eigen::StrictlyUpper>().setConstant(std::nan(""));
  EXPECT_EQ(pi2kcca::testing::differing_bits(SymmetricEigen(garbage_above).vectors({1, 4, 9}), first), 0);
  Eigen::MatrixXd elsewhere;
  std::thread([&] { elsewhere = SymmetricEigen(ten).vectors({1, 4, 9}); }).join();
  EXPECT_EQ(pi2kcca::testing::differing_bits(elsewhere, first), 0);
}

TEST(SymmetricEigen, RejectsBadInput) {
  EXPECT_THROW(SymmetricEigen(Eigen::MatrixXd(3, 2)), InvalidArgument);
  EXPECT_THROW(SymmetricEigen(Eigen::MatrixXd()), InvalidArgument);
  const SymmetricEigen eig(Eigen::MatrixXd::Identity(3, 3));
  EXPECT_THROW(eig.vectors({3}), InvalidArgument);
  EXPECT_THROW(eig.vectors({1, 0, 1}), InvalidArgument);
  Eigen::MatrixXd inf = Eigen::MatrixXd::Identity(4, 4);
  inf(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(SymmetricEigen{inf}, InvalidArgument);
  EXPECT_THROW(eig.vectors({-1}), InvalidArgument);
}

// VΛ'Vᵀ with Eigen's solver, the clamp written out.
Eigen::MatrixXd reference_clamp(const Eigen::MatrixXd& a, const EigenvalueBounds& b) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (a + a.transpose()));
  const Eigen::VectorXd& l = eig.eigenvalues();
  const double floor = std::max(b.relative_min * std::max(l.maxCoeff(), 0.0), b.absolute_min);
  const double ceiling = std::max(b.absolute_max, floor);
  return eig.eigenvectors() * l.cwiseMax(floor).cwiseMin(ceiling).asDiagonal() * eig.eigenvectors().transpose();
}

// The clamp up to rounding, with the default bounds and with floors and a ceiling that move
// many eigenvalues, on 1 × 1 to the joint covariance's 60 × 60.
TEST(EigenvalueClamp, MatchesTheClampOfEigensDecomposition) {
  EigenvalueBounds wide, tight;
  tight.relative_min = 0.05;
  tight.absolute_min = 1e-3;
  tight.absolute_max = 50.0;
  int moved_cases = 0;
  for (const auto& [what, a] : cases()) {
    for (const EigenvalueBounds& b : {wide, tight}) {
      const Eigen::MatrixXd ours = clamp_eigenvalues(a, b), reference = reference_clamp(a, b);
      // Rounding relative to the input's scale: both forms carry errors of ε‖Σ‖.
      const double size = std::max(a.cwiseAbs().maxCoeff(), reference.cwiseAbs().maxCoeff());
      EXPECT_LT((ours - reference).cwiseAbs().maxCoeff(), 1e-12 * size) << what;
      EXPECT_EQ(ours, ours.transpose()) << what;
      EXPECT_EQ(clamp_eigenvalues_by_decomposition(a, b), ours) << what;
      const Eigen::MatrixXd sym = 0.5 * (a + a.transpose());
      if (ours != sym) ++moved_cases;
    }
  }
  EXPECT_GT(moved_cases, 20);  // the clamp acted on most cases, so it was tested
}

// A floor inside a cluster of eigenvalues 10⁻¹⁰ apart: four below it move, four above stay;
// at 12 × 12 (eigenvectors from the QR chain's rotations) and 30 × 30 (inverse iteration).
TEST(EigenvalueClamp, SplitsAClusterAtTheFloor) {
  std::mt19937_64 rng(8);
  for (int n : {12, 30}) {
    Eigen::VectorXd spectrum = Eigen::VectorXd::LinSpaced(n, -4.0, 10.0);
    for (int i = 0; i < 9; ++i) spectrum[(n - 9) / 2 + i] = 1.0 + 1e-10 * (i - 4);
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(random_normal(n, n, rng)).householderQ();
    const Eigen::MatrixXd a = q * spectrum.asDiagonal() * q.transpose();
    EigenvalueBounds b;
    b.relative_min = 0.1;  // floor 0.1 · 10 = 1
    const Eigen::MatrixXd ours = clamp_eigenvalues(a, b), reference = reference_clamp(a, b);
    EXPECT_LT((ours - reference).cwiseAbs().maxCoeff(), 1e-12 * 10.0) << n;
    const Eigen::VectorXd clamped = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(ours).eigenvalues();
    EXPECT_NEAR(clamped[0], 1.0, 1e-12) << n;
    EXPECT_NEAR(clamped[n - 1], 10.0, 1e-12) << n;
  }
}

// Where no eigenvalue is out of bounds the clamp returns the symmetrised input itself,
// whether the Cholesky certificate proves it (a wide floor) or the decomposition does.
TEST(EigenvalueClamp, LeavesAnInBoundsMatrixUnchanged) {
  std::mt19937_64 rng(4);
  const Eigen::MatrixXd a = random_normal(60, 80, rng), spd = a * a.transpose() / 80.0;
  const Eigen::MatrixXd sym = 0.5 * (spd + spd.transpose());
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym).eigenvalues()[0];
  EigenvalueBounds certified, decomposed;
  certified.relative_min = 1e-6;  // below λ_min / trace: the certificate holds
  decomposed.relative_min = 0.5 * smallest / sym.trace() + 0.5 * smallest / sym.norm();
  decomposed.absolute_min = 1e-12;
  EXPECT_EQ(clamp_eigenvalues(spd, certified), sym);
  EXPECT_EQ(clamp_eigenvalues(spd, decomposed), sym);
  // Without the certificate, the decomposition proves the same and returns the same.
  EXPECT_EQ(clamp_eigenvalues_by_decomposition(spd, certified), sym);
}

// PI²-CMA's D per-DOF clamps of one update, clamped together, are each the same bits as
// clamped alone: 40 updates of six 10 × 10 covariances blended with estimates of rank 10
// (the Cholesky test proves most of them in bounds) or of rank 3 (their other directions
// decay until the clamp binds).
TEST(EigenvalueClamp, TogetherIsEachAloneBitForBit) {
  std::mt19937_64 rng(12);
  const EigenvalueBounds b;
  std::vector<Eigen::MatrixXd> sigma(6, 400.0 * Eigen::MatrixXd::Identity(10, 10)), explored;
  for (int d = 0; d < 6; ++d) {  // the directions each DOF's noise spans
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(random_normal(10, 10, rng)).householderQ();
    explored.push_back(d % 2 == 0 ? q : Eigen::MatrixXd(q.leftCols(3)));
  }
  int moved = 0, unmoved = 0;
  for (int u = 0; u < 40; ++u) {
    std::vector<Eigen::MatrixXd> blended;
    for (int d = 0; d < 6; ++d) {
      const Eigen::MatrixXd eps = 20.0 * explored[d] * random_normal(static_cast<int>(explored[d].cols()), 10, rng);
      const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(10, 1.0, 10.0 + d).normalized().cwiseAbs2();
      blended.push_back(0.5 * sigma[d] + 0.5 * weighted_covariance(eps, w));
    }
    const std::vector<Eigen::MatrixXd> together = clamp_eigenvalues(blended, b);
    ASSERT_EQ(together.size(), blended.size());
    for (int d = 0; d < 6; ++d) {
      EXPECT_EQ(pi2kcca::testing::differing_bits(together[d], clamp_eigenvalues(blended[d], b)), 0) << u << ", " << d;
      (together[d] == 0.5 * (blended[d] + blended[d].transpose()) ? unmoved : moved) += 1;
    }
    sigma = together;
  }
  EXPECT_GT(moved, 60);  // both kinds were there
  EXPECT_GT(unmoved, 60);
  EXPECT_TRUE(clamp_eigenvalues(std::vector<Eigen::MatrixXd>{}, b).empty());
  const std::vector<Eigen::MatrixXd> one_bad = {Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd(2, 3)};
  EXPECT_THROW(clamp_eigenvalues(one_bad, b), InvalidArgument);
}

TEST(EigenvalueClamp, RejectsBadInput) {
  const EigenvalueBounds b;
  EXPECT_THROW(clamp_eigenvalues(Eigen::MatrixXd(2, 3), b), InvalidArgument);
  EXPECT_THROW(clamp_eigenvalues_by_decomposition(Eigen::MatrixXd(2, 3), b), InvalidArgument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(3, 3);
  nan(1, 2) = std::nan("");
  EXPECT_THROW(clamp_eigenvalues(nan, b), InvalidArgument);
}

// Far from 1 the sums of squares of the reduction and the QR step would leave the double
// range if the solver did not scale its input.
TEST(SymmetricEigen, DecomposesAtExtremeScales) {
  std::mt19937_64 rng(7);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(random_normal(10, 10, rng)).householderQ();
  const Eigen::MatrixXd a = q * Eigen::VectorXd::LinSpaced(10, 1.0, 9.0).asDiagonal() * q.transpose();
  for (double scale : {1e-200, 1e-20, 1e20, 1e200}) {
    const SymmetricEigen eig(scale * a);
    Eigen::VectorXd l = eig.values();
    const Eigen::MatrixXd v = eig.vectors({0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
    std::sort(l.data(), l.data() + l.size());
    EXPECT_LT((l / scale - Eigen::VectorXd::LinSpaced(10, 1.0, 9.0)).cwiseAbs().maxCoeff(), 1e-13) << scale;
    EXPECT_LT((v.transpose() * v - Eigen::MatrixXd::Identity(10, 10)).cwiseAbs().maxCoeff(), 1e-13) << scale;
  }
}
