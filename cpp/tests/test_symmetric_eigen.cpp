// The clamp's eigendecomposition against Eigen's SelfAdjointEigenSolver (an independent
// implementation): eigenvalues, A = VΛVᵀ and VᵀV = I on the covariances' sizes and on
// the hard cases of the QR iteration (repeated, zero and widely spread eigenvalues,
// already diagonal or tridiagonal input, extreme scales).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "pi2kcca/errors.hpp"
#include "symmetric_eigen.hpp"

using pi2kcca::detail::SymmetricEigen;

namespace {

Eigen::MatrixXd random_orthogonal(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
}

// Q diag(λ) Qᵀ for a random orthogonal Q.
Eigen::MatrixXd with_spectrum(const Eigen::VectorXd& lambda, std::mt19937_64& rng) {
  const Eigen::MatrixXd q = random_orthogonal(static_cast<int>(lambda.size()), rng);
  return q * lambda.asDiagonal() * q.transpose();
}

void expect_decomposes(const Eigen::MatrixXd& a, const std::string& what) {
  const Eigen::Index n = a.rows();
  SymmetricEigen eig;
  eig.compute(a);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> reference(a);
  Eigen::VectorXd sorted = eig.eigenvalues();
  std::sort(sorted.data(), sorted.data() + n);
  const double scale = std::max(n * a.cwiseAbs().maxCoeff(), std::numeric_limits<double>::denorm_min());
  const double tol = 50.0 * n * std::numeric_limits<double>::epsilon();
  EXPECT_LE((sorted - reference.eigenvalues()).cwiseAbs().maxCoeff(), tol * scale) << what;
  const Eigen::MatrixXd& v = eig.eigenvectors();
  EXPECT_LE((v * eig.eigenvalues().asDiagonal() * v.transpose() - a).cwiseAbs().maxCoeff(), tol * scale) << what;
  EXPECT_LE((v.transpose() * v - Eigen::MatrixXd::Identity(n, n)).norm(), tol) << what;
}

}  // namespace

TEST(SymmetricEigen, MatchesEigenOnSpreadSpectraOfTheCovariancesSizes) {
  std::mt19937_64 rng(11);
  for (int n : {1, 2, 3, 4, 7, 10, 16, 30, 60})
    for (int trial = 0; trial < 20; ++trial) {
      // log-uniform eigenvalues over 12 decades, like a covariance whose unexplored
      // directions have decayed
      Eigen::VectorXd lambda(n);
      std::uniform_real_distribution<double> decades(-10.0, 2.0);
      for (int i = 0; i < n; ++i) lambda[i] = std::pow(10.0, decades(rng));
      expect_decomposes(with_spectrum(lambda, rng), "n = " + std::to_string(n));
    }
}

TEST(SymmetricEigen, HandlesRepeatedZeroAndNegativeEigenvalues) {
  std::mt19937_64 rng(12);
  for (int n : {2, 5, 10, 60}) {
    Eigen::VectorXd clustered = Eigen::VectorXd::Constant(n, 1e-4);
    clustered.head(n / 2).setLinSpaced(n / 2, 1.0, 3.0);
    expect_decomposes(with_spectrum(clustered, rng), "clustered");
    expect_decomposes(with_spectrum(Eigen::VectorXd::Constant(n, 2.5), rng), "all equal");
    Eigen::VectorXd rank_one = Eigen::VectorXd::Zero(n);
    rank_one[0] = 7.0;
    expect_decomposes(with_spectrum(rank_one, rng), "rank one");
    expect_decomposes(with_spectrum(Eigen::VectorXd::LinSpaced(n, -3.0, 4.0), rng), "indefinite");
    expect_decomposes(Eigen::MatrixXd::Zero(n, n), "zero");
    expect_decomposes(Eigen::VectorXd::LinSpaced(n, 5.0, -1.0).asDiagonal().toDenseMatrix(), "diagonal");
  }
}

TEST(SymmetricEigen, HandlesTridiagonalInputAndExtremeScales) {
  std::mt19937_64 rng(13);
  for (int n : {3, 10, 60}) {
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) t(i, i) = 2.0;
    for (int i = 0; i + 1 < n; ++i) t(i + 1, i) = t(i, i + 1) = -1.0;
    expect_decomposes(t, "second-difference matrix");
    const Eigen::MatrixXd a = with_spectrum(Eigen::VectorXd::LinSpaced(n, 1.0, 9.0), rng);
    for (double scale : {1e-200, 1e-20, 1e20, 1e200}) expect_decomposes(scale * a, "scaled");
  }
}

TEST(SymmetricEigen, ReadsOnlyTheLowerTriangle) {
  std::mt19937_64 rng(14);
  const Eigen::MatrixXd a = with_spectrum(Eigen::VectorXd::LinSpaced(6, 1.0, 6.0), rng);
  Eigen::MatrixXd garbled = a;
  garbled.triangularView<Eigen::StrictlyUpper>().setConstant(1e30);
  SymmetricEigen from_full, from_lower;
  from_full.compute(a);
  from_lower.compute(garbled);
  EXPECT_EQ(from_full.eigenvalues(), from_lower.eigenvalues());
}

TEST(SymmetricEigen, RejectsNonSquareAndNonFiniteInput) {
  SymmetricEigen eig;
  EXPECT_THROW(eig.compute(Eigen::MatrixXd::Zero(2, 3)), pi2kcca::InvalidArgument);
  EXPECT_THROW(eig.compute(Eigen::MatrixXd()), pi2kcca::InvalidArgument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(3, 3);
  nan(1, 0) = std::nan("");
  EXPECT_THROW(eig.compute(nan), pi2kcca::InvalidArgument);
}
