// Fast solver of the regularised KCCA problem (paper eq. 14 with D_κ).
//
// With a = (K̃x + rI)α and b = (K̃y + rI)β the problem is: maximise aᵀ Rx Ry b over unit
// a, b, with R = K̃(K̃ + rI)⁻¹, i.e. the top singular triplets of Rx Ry. Writing
// K̃ = U Λ Uᵀ, R = U D Uᵀ with D = Λ(Λ + rI)⁻¹, so Rx Ry = Ux (Dx Uxᵀ Uy Dy) Uyᵀ and only
// the small core M = Dx Uxᵀ Uy Dy needs an SVD: M = P S Qᵀ gives ρ = S, a = Ux P and
// α = Ux (Λx + rI)⁻¹ P. Gaussian kernels have fast-decaying spectra, so U comes from a
// pivoted Cholesky factor K̃ ≈ GGᵀ of low rank instead of an n × n eigendecomposition.
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>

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

SpectralFactor spectral_factor(const Eigen::MatrixXd& centred_gram, double ridge) {
  const double cut = kTruncation * ridge;
  const Eigen::MatrixXd g = pivoted_cholesky(centred_gram, cut);
  Eigen::MatrixXd small_gram = Eigen::MatrixXd::Zero(g.cols(), g.cols());
  small_gram.selfadjointView<Eigen::Lower>().rankUpdate(g.transpose());
  // GᵀG = VΛVᵀ ⇒ K̃ ≈ (GV)Λ⁻¹(GV)ᵀ with GV = UΛ^½. Eigenvalues ascend.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(small_gram);
  const auto& lambda = eigen.eigenvalues();
  const Eigen::Index kept = (lambda.array() > cut).count();
  SpectralFactor f;
  f.eigenvalues = lambda.tail(kept).array();
  f.basis.noalias() = g * eigen.eigenvectors().rightCols(kept);
  return f;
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
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(core, Eigen::ComputeThinU | Eigen::ComputeThinV);

  const Eigen::Index n = centred_x.rows();
  const Eigen::Index found = std::min<Eigen::Index>(n_components, svd.singularValues().size());
  KccaDual dual;
  // Components beyond the numerical rank have ρ = 0 and zero coefficients.
  dual.alpha = Eigen::MatrixXd::Zero(n, n_components);
  dual.beta = Eigen::MatrixXd::Zero(n, n_components);
  dual.correlations = Eigen::VectorXd::Zero(n_components);
  // α = Ux (Λx + r)⁻¹ P = B Λ^-½ (Λ + r)⁻¹ P.
  const Eigen::ArrayXd dual_x = 1.0 / (fx.eigenvalues.sqrt() * (fx.eigenvalues + ridge));
  const Eigen::ArrayXd dual_y = 1.0 / (fy.eigenvalues.sqrt() * (fy.eigenvalues + ridge));
  dual.alpha.leftCols(found).noalias() =
      fx.basis * (dual_x.matrix().asDiagonal() * svd.matrixU().leftCols(found));
  dual.beta.leftCols(found).noalias() =
      fy.basis * (dual_y.matrix().asDiagonal() * svd.matrixV().leftCols(found));
  dual.correlations.head(found) = svd.singularValues().head(found);
  dual.rank_x = static_cast<int>(fx.eigenvalues.size());
  dual.rank_y = static_cast<int>(fy.eigenvalues.size());
  return dual;
}

}  // namespace pi2kcca::detail
