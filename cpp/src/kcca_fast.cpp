// Fast solver of the regularised KCCA problem (paper eq. 14 with D_κ; docs/design.md §2
// "KCCA", §6).
//
// With a = (K̃x + rI)α and b = (K̃y + rI)β the problem is: maximise aᵀ Rx Ry b over unit
// a, b, with R = K̃(K̃ + rI)⁻¹, i.e. the top singular triplets of A = Rx Ry; then
// α = (K̃x + rI)⁻¹a and β = (K̃y + rI)⁻¹b. Two ways to find them, by the views' forms
// (kcca_view.hpp):
// - both low rank: Rx Ry = Ux (Dx Uxᵀ Uy Dy) Uyᵀ, so only the small core
//   M = Dx Uxᵀ Uy Dy needs its singular triplets (a dense eigensolve of M Mᵀ);
// - otherwise: Lanczos (Spectra) for the m largest eigenvalues of A Aᵀ = Rx Ry Ry Rx,
//   applied as four projections per vector, never formed.
#include <Spectra/SymEigsSolver.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <utility>

#include "kcca_solvers.hpp"
#include "kcca_view.hpp"
#include "pi2kcca/errors.hpp"

namespace pi2kcca::detail {
namespace {

struct SingularTriplets {
  Eigen::MatrixXd left, right;  // unit columns, zero beyond the numerical rank
  Eigen::VectorXd values;       // descending
};

// σ² at rounding level of the largest one counts as 0: that component has no correlation.
double rounding_floor(Eigen::Index size, double largest_squared) {
  return static_cast<double>(size) * std::numeric_limits<double>::epsilon() * std::max(largest_squared, 0.0);
}

Eigen::MatrixXd gram_of_rows(const Eigen::MatrixXd& a) {
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(a.rows(), a.rows());
  gram.selfadjointView<Eigen::Lower>().rankUpdate(a);
  return gram;
}

// Top k singular triplets of a wide (or square) matrix from the eigendecomposition of
// A Aᵀ: a symmetric eigensolver is several times cheaper than an SVD. σ² is accurate to
// ε‖A‖², ample for the leading correlations.
SingularTriplets top_triplets_of_wide(const Eigen::MatrixXd& a, Eigen::Index k) {
  SingularTriplets t{Eigen::MatrixXd::Zero(a.rows(), k), Eigen::MatrixXd::Zero(a.cols(), k), Eigen::VectorXd::Zero(k)};
  // A constant view has a zero centred kernel and rank 0: no correlation to find.
  if (a.rows() == 0 || a.cols() == 0) return t;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram_of_rows(a));
  const Eigen::Index size = a.rows();
  const double floor = rounding_floor(size, eigen.eigenvalues().maxCoeff());
  for (Eigen::Index j = 0; j < std::min(k, size); ++j) {
    const double sigma_squared = eigen.eigenvalues()(size - 1 - j);
    if (!(sigma_squared > floor)) break;
    t.values(j) = std::sqrt(sigma_squared);
    t.left.col(j) = eigen.eigenvectors().col(size - 1 - j);
    t.right.col(j).noalias() = a.transpose() * t.left.col(j) / t.values(j);
  }
  return t;
}

SingularTriplets top_singular_triplets(const Eigen::MatrixXd& a, Eigen::Index k) {
  if (a.rows() <= a.cols()) return top_triplets_of_wide(a, k);
  SingularTriplets t = top_triplets_of_wide(a.transpose(), k);
  std::swap(t.left, t.right);
  return t;
}

// Both views low rank: the triplets of A from those of the core M (kcca_view.hpp's B = UΛ^½,
// so D Λ^-½ = Λ^½/(Λ + r) turns Bᵀ into D Uᵀ).
SingularTriplets triplets_from_core(const KccaView& x, const KccaView& y, double ridge, Eigen::Index k) {
  const Eigen::ArrayXd core_x = x.eigenvalues().sqrt() / (x.eigenvalues() + ridge);
  const Eigen::ArrayXd core_y = y.eigenvalues().sqrt() / (y.eigenvalues() + ridge);
  const Eigen::MatrixXd core =
      core_x.matrix().asDiagonal() * (x.basis().transpose() * y.basis()) * core_y.matrix().asDiagonal();
  SingularTriplets t = top_singular_triplets(core, k);
  // a = Ux P = B Λ^-½ P, and likewise b.
  t.left = x.basis() * (x.eigenvalues().rsqrt().matrix().asDiagonal() * t.left);
  t.right = y.basis() * (y.eigenvalues().rsqrt().matrix().asDiagonal() * t.right);
  return t;
}

// A Aᵀ = Rx Ry Ry Rx as Spectra's operator: y_out = A Aᵀ x_in, by four projections.
class CrossProjection {
 public:
  using Scalar = double;
  CrossProjection(const KccaView& x, const KccaView& y, Eigen::Index n) : x_(x), y_(y), n_(n), work_(n) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void perform_op(const double* in, double* out) const {
    Eigen::Map<const Eigen::VectorXd> v(in, n_);
    Eigen::Map<Eigen::VectorXd> result(out, n_);
    x_.project(v, work_);
    y_.project(work_, result);
    y_.project(result, work_);
    x_.project(work_, result);
  }
  // b = Aᵀa = Ry Rx a.
  Eigen::VectorXd right_of(const Eigen::VectorXd& a) const {
    Eigen::VectorXd rx_a(n_), b(n_);
    x_.project(a, rx_a);
    y_.project(rx_a, b);
    return b;
  }

 private:
  const KccaView& x_;
  const KccaView& y_;
  Eigen::Index n_;
  mutable Eigen::VectorXd work_;
};

// Residual tolerance of the Ritz pairs, relative to each eigenvalue: the eigenvalue error is
// at most about its square over the gap, the vector's about tol over the relative gap.
constexpr double kLanczosTolerance = 1e-12;
constexpr Eigen::Index kLanczosRestarts = 1000;

SingularTriplets triplets_by_lanczos(const KccaView& x, const KccaView& y, Eigen::Index n, Eigen::Index k) {
  SingularTriplets t{Eigen::MatrixXd::Zero(n, k), Eigen::MatrixXd::Zero(n, k), Eigen::VectorXd::Zero(k)};
  // A constant view (K̃ = 0) makes A = 0: no correlation to find, and nothing for Lanczos.
  if (x.rank() == 0 || y.rank() == 0) return t;
  CrossProjection op(x, y, n);
  // Subspace size: Spectra needs k < ncv ≤ n; 2k + 1 is its minimum advice, 20 a common
  // floor that makes a well-separated leading pair converge without a restart.
  const Eigen::Index ncv = std::min(n, std::max<Eigen::Index>(2 * k + 1, 20));
  Spectra::SymEigsSolver<CrossProjection> solver(op, k, ncv);
  try {
    solver.init();
    solver.compute(Spectra::SortRule::LargestAlge, kLanczosRestarts, kLanczosTolerance);
  } catch (const std::exception& e) {  // Spectra's inner steps throw std exceptions: type them
    throw NumericalError(std::string("KCCA: the Lanczos iteration failed: ") + e.what());
  }
  if (solver.info() != Spectra::CompInfo::Successful)
    throw NumericalError("KCCA: the Lanczos iteration for the leading canonical correlations did not converge");
  const Eigen::VectorXd sigma_squared = solver.eigenvalues();
  const Eigen::MatrixXd vectors = solver.eigenvectors();
  const double floor = rounding_floor(n, sigma_squared(0));
  for (Eigen::Index j = 0; j < k; ++j) {
    if (!(sigma_squared(j) > floor)) break;
    t.values(j) = std::sqrt(sigma_squared(j));
    t.left.col(j) = vectors.col(j);
    t.right.col(j) = op.right_of(t.left.col(j)).normalized();
  }
  return t;
}

}  // namespace

KccaDual solve_kcca_fast(const Eigen::MatrixXd& centred_x, const Eigen::MatrixXd& centred_y, double ridge,
                         int n_components) {
  // The views' n × n Cholesky factors stay with the thread (kKeptStorageSamples): freed at
  // the end of each fit, they were the larger part of the memory glibc gave back to the
  // system then and faulted in again at the next (about 20 page faults a 10-D fit at
  // n = 100, docs/design.md §6).
  thread_local Eigen::LLT<Eigen::MatrixXd> kept[2];
  Eigen::LLT<Eigen::MatrixXd> own[2];
  Eigen::LLT<Eigen::MatrixXd>* factors = centred_x.rows() <= kKeptStorageSamples ? kept : own;
  const KccaView x(centred_x, ridge, factors[0]);
  const KccaView y(centred_y, ridge, factors[1]);
  const SingularTriplets t = x.low_rank() && y.low_rank()
                                 ? triplets_from_core(x, y, ridge, n_components)
                                 : triplets_by_lanczos(x, y, centred_x.rows(), n_components);
  KccaDual dual;
  dual.alpha = x.unshift(t.left);
  dual.beta = y.unshift(t.right);
  dual.correlations = t.values;
  dual.rank_x = x.rank();
  dual.rank_y = y.rank();
  return dual;
}

}  // namespace pi2kcca::detail
