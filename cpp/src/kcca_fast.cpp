// Fast solver of the regularised KCCA problem (paper eq. 14 with D_κ).
//
// With a = (K̃x + rI)α and b = (K̃y + rI)β the problem is: maximise aᵀ Rx Ry b over unit
// a, b, with R = K̃(K̃ + rI)⁻¹, i.e. the top singular triplets of Rx Ry. Writing
// K̃ = U Λ Uᵀ, R = U D Uᵀ with D = Λ(Λ + rI)⁻¹, so Rx Ry = Ux (Dx Uxᵀ Uy Dy) Uyᵀ and only
// the small core M = Dx Uxᵀ Uy Dy needs an SVD: M = P S Qᵀ gives ρ = S, a = Ux P and
// α = Ux (Λx + rI)⁻¹ P. Gaussian kernels of low-dimensional samples have fast-decaying
// spectra, so U comes from a pivoted Cholesky factor K̃ ≈ GGᵀ of low rank instead of an
// n × n eigendecomposition.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <utility>

#include "kcca_solvers.hpp"
#include "pivoted_cholesky.hpp"

namespace pi2kcca::detail {
namespace {

// Truncation relative to the ridge. A residual of trace ≤ τr moves R = K̃(K̃ + rI)⁻¹ by
// at most τ in norm, and so does dropping eigen-directions with λ ≤ τr (their
// λ/(λ + r) ≤ τ); both views together move each ρ by at most 4τ (Weyl).
constexpr double kTruncation = 1e-12;

// K̃ ≈ B Bᵀ with B = U Λ^½ (orthogonal columns) and the eigenvalues Λ.
struct SpectralFactor {
  Eigen::MatrixXd basis;
  Eigen::ArrayXd eigenvalues;
};

Eigen::MatrixXd gram_of_columns(const Eigen::MatrixXd& g) {
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(g.cols(), g.cols());
  gram.selfadjointView<Eigen::Lower>().rankUpdate(g.transpose());
  return gram;
}

SpectralFactor spectral_factor(const Eigen::MatrixXd& centred_gram, double ridge) {
  const double cut = kTruncation * ridge;
  // Past n/2 columns the factor costs more than it saves: then eigendecompose K̃ itself.
  const Eigen::Index max_rank = centred_gram.rows() / 2;
  const Eigen::MatrixXd g = pivoted_cholesky(centred_gram, cut, max_rank);
  SpectralFactor f;
  // A constant view: K̃ = 0, nothing to factor (and no 0 × 0 eigenproblem to solve).
  if (g.cols() == 0) {
    f.basis.resize(centred_gram.rows(), 0);
    return f;
  }
  const bool low_rank = g.cols() < max_rank;
  // Low rank: GᵀG = VΛVᵀ ⇒ K̃ ≈ (GV)Λ⁻¹(GV)ᵀ with GV = UΛ^½. Eigenvalues ascend.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(low_rank ? gram_of_columns(g) : centred_gram);
  const auto& lambda = eigen.eigenvalues();
  const Eigen::Index kept = (lambda.array() > cut).count();
  f.eigenvalues = lambda.tail(kept).array();
  if (low_rank)
    f.basis.noalias() = g * eigen.eigenvectors().rightCols(kept);
  else
    f.basis = eigen.eigenvectors().rightCols(kept) * f.eigenvalues.sqrt().matrix().asDiagonal();
  return f;
}

struct SingularTriplets {
  Eigen::MatrixXd left, right;  // columns, zero beyond the numerical rank
  Eigen::VectorXd values;       // descending
};

// Top k singular triplets of a wide (or square) matrix from the eigendecomposition of
// A Aᵀ: only the leading ones are needed and a symmetric eigensolver is several times
// cheaper than an SVD of the large cores of high-dimensional views. σ² is accurate to
// ε‖A‖², ample for the leading correlations; σ at rounding level counts as 0.
SingularTriplets top_triplets_of_wide(const Eigen::MatrixXd& a, Eigen::Index k) {
  // A constant view has a zero centred kernel and rank 0: no correlation to find.
  if (a.rows() == 0 || a.cols() == 0)
    return {Eigen::MatrixXd::Zero(a.rows(), k), Eigen::MatrixXd::Zero(a.cols(), k), Eigen::VectorXd::Zero(k)};
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram_of_columns(a.transpose()));
  const Eigen::Index size = a.rows();
  const double floor = static_cast<double>(size) * std::numeric_limits<double>::epsilon() *
                       std::max(eigen.eigenvalues().maxCoeff(), 0.0);
  SingularTriplets t{Eigen::MatrixXd::Zero(a.rows(), k), Eigen::MatrixXd::Zero(a.cols(), k), Eigen::VectorXd::Zero(k)};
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

}  // namespace

KccaDual solve_kcca_fast(const Eigen::MatrixXd& centred_x, const Eigen::MatrixXd& centred_y,
                         double ridge, int n_components) {
  const SpectralFactor fx = spectral_factor(centred_x, ridge);
  const SpectralFactor fy = spectral_factor(centred_y, ridge);
  // D Λ^-½ = Λ^½ / (Λ + r), applied to B = UΛ^½ on each side gives M = Dx Uxᵀ Uy Dy.
  const Eigen::ArrayXd core_x = fx.eigenvalues.sqrt() / (fx.eigenvalues + ridge);
  const Eigen::ArrayXd core_y = fy.eigenvalues.sqrt() / (fy.eigenvalues + ridge);
  const Eigen::MatrixXd core =
      core_x.matrix().asDiagonal() * (fx.basis.transpose() * fy.basis) * core_y.matrix().asDiagonal();
  const SingularTriplets triplets = top_singular_triplets(core, n_components);

  // α = Ux (Λx + r)⁻¹ P = B Λ^-½ (Λ + r)⁻¹ P; zero columns of P give zero coefficients.
  const Eigen::ArrayXd dual_x = 1.0 / (fx.eigenvalues.sqrt() * (fx.eigenvalues + ridge));
  const Eigen::ArrayXd dual_y = 1.0 / (fy.eigenvalues.sqrt() * (fy.eigenvalues + ridge));
  KccaDual dual;
  dual.alpha.noalias() = fx.basis * (dual_x.matrix().asDiagonal() * triplets.left);
  dual.beta.noalias() = fy.basis * (dual_y.matrix().asDiagonal() * triplets.right);
  dual.correlations = triplets.values;
  dual.rank_x = static_cast<int>(fx.eigenvalues.size());
  dual.rank_y = static_cast<int>(fy.eigenvalues.size());
  return dual;
}

}  // namespace pi2kcca::detail
