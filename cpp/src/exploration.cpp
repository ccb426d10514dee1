#include "pi2kcca/exploration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <vector>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/symmetric_eigen.hpp"
#include "triangular_product.hpp"

namespace pi2kcca {

void EigenvalueBounds::validate() const {
  if (!(relative_min >= 0.0 && relative_min < 1.0))
    throw InvalidArgument("cma.min_relative_eigenvalue must be in [0, 1), got " +
                          std::to_string(relative_min));
  require_positive(absolute_min, "cma.min_eigenvalue");
  if (!(absolute_max > absolute_min))
    throw InvalidArgument("cma.max_eigenvalue must be > cma.min_eigenvalue");
}

namespace {

// The covariance checked and symmetrised, as both clamps take it.
Eigen::MatrixXd symmetrised(const Eigen::MatrixXd& covariance) {
  if (covariance.rows() == 0 || covariance.rows() != covariance.cols())
    throw InvalidArgument("covariance must be a non-empty square matrix, got (" +
                          std::to_string(covariance.rows()) + ", " +
                          std::to_string(covariance.cols()) + ")");
  require_finite(covariance, "covariance");
  return 0.5 * (covariance + covariance.transpose());
}

// VΛ'Vᵀ of a symmetric Σ from its decomposition, the eigenvalues clamped to the bounds.
Eigen::MatrixXd clamp_by(const Eigen::MatrixXd& symmetric, const SymmetricEigen& eig, const EigenvalueBounds& bounds) {
  const Eigen::VectorXd& lambda = eig.values();
  const double floor = std::max(bounds.relative_min * std::max(lambda.maxCoeff(), 0.0),
                                bounds.absolute_min);
  const double ceiling = std::max(bounds.absolute_max, floor);
  std::vector<Eigen::Index> moved;
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (lambda[i] < floor || lambda[i] > ceiling) moved.push_back(i);
  if (moved.empty()) return symmetric;
  // VΛ'Vᵀ = Σ + Σ_i (λ'_i − λ_i) v_i v_iᵀ over the moved eigenvalues only, whose
  // eigenvectors alone are formed: fewer products than the whole rebuild.
  const Eigen::MatrixXd v = eig.vectors(moved);
  Eigen::MatrixXd scaled(v.rows(), v.cols());
  for (Eigen::Index j = 0; j < v.cols(); ++j) {
    const double l = lambda[moved[j]];
    scaled.col(j) = (std::min(std::max(l, floor), ceiling) - l) * v.col(j);
  }
  // The correction is symmetric: its lower triangle alone (half the product), mirrored.
  Eigen::MatrixXd clamped = symmetric;
  clamped.triangularView<Eigen::Lower>() += scaled * v.transpose();
  clamped.triangularView<Eigen::StrictlyUpper>() = clamped.transpose();
  return clamped;
}

// Often no eigenvalue is out of bounds, which is proved without the eigendecomposition
// (the costly part): if Σ − f·I has a Cholesky factor with f = max(relative_min·trace,
// absolute_min), every λ > f > 0, so λ_max ≤ trace, the floor max(relative_min·λ_max,
// absolute_min) ≤ f < λ_min, and trace ≤ absolute_max bounds λ_max.
bool proved_within_bounds(const Eigen::MatrixXd& symmetric, const EigenvalueBounds& bounds) {
  const double trace = symmetric.trace();
  if (!(trace <= bounds.absolute_max)) return false;
  const double sure_floor = std::max(bounds.relative_min * trace, bounds.absolute_min);
  const Eigen::LLT<Eigen::MatrixXd> shifted(
      symmetric - sure_floor * Eigen::MatrixXd::Identity(symmetric.rows(), symmetric.cols()));
  return shifted.info() == Eigen::Success;
}

}  // namespace

Eigen::MatrixXd clamp_eigenvalues(const Eigen::MatrixXd& covariance, const EigenvalueBounds& bounds) {
  const Eigen::MatrixXd symmetric = symmetrised(covariance);
  if (proved_within_bounds(symmetric, bounds)) return symmetric;
  return clamp_by(symmetric, SymmetricEigen(symmetric), bounds);
}

std::vector<Eigen::MatrixXd> clamp_eigenvalues(const std::vector<Eigen::MatrixXd>& covariances,
                                               const EigenvalueBounds& bounds) {
  std::vector<Eigen::MatrixXd> clamped;
  clamped.reserve(covariances.size());
  std::vector<Eigen::MatrixXd> undecided;  // those not proved within bounds, decomposed together
  std::vector<std::size_t> where;
  for (std::size_t i = 0; i < covariances.size(); ++i) {
    clamped.push_back(symmetrised(covariances[i]));
    if (!proved_within_bounds(clamped.back(), bounds)) {
      undecided.push_back(clamped.back());
      where.push_back(i);
    }
  }
  const std::vector<SymmetricEigen> eigs = SymmetricEigen::of_each(undecided);
  for (std::size_t j = 0; j < where.size(); ++j) clamped[where[j]] = clamp_by(undecided[j], eigs[j], bounds);
  return clamped;
}

Eigen::MatrixXd clamp_eigenvalues_by_decomposition(const Eigen::MatrixXd& covariance, const EigenvalueBounds& bounds) {
  const Eigen::MatrixXd symmetric = symmetrised(covariance);
  return clamp_by(symmetric, SymmetricEigen(symmetric), bounds);
}

void standard_normal(std::mt19937_64& rng, Eigen::Ref<Eigen::MatrixXd> z) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index j = 0; j < z.cols(); ++j)
    for (Eigen::Index i = 0; i < z.rows(); ++i) z(i, j) = normal(rng);
}

GaussianExploration::GaussianExploration(const Eigen::VectorXd& sigma, int n_basis) {
  if (sigma.size() == 0) throw InvalidArgument("sigma is empty");
  if (n_basis < 1) throw InvalidArgument("n_basis must be >= 1");
  for (Eigen::Index d = 0; d < sigma.size(); ++d) {
    require_positive(sigma[d], "sigma[" + std::to_string(d) + "]");
    covariances_.push_back(sigma[d] * sigma[d] * Eigen::MatrixXd::Identity(n_basis, n_basis));
    cholesky_.push_back(sigma[d] * Eigen::MatrixXd::Identity(n_basis, n_basis));
  }
}

void GaussianExploration::set_covariance(int dof, const Eigen::MatrixXd& covariance) {
  require_shape(covariance, n_basis(), n_basis(), "covariance");
  require_finite(covariance, "covariance");
  Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success)
    throw NumericalError("covariance of DOF " + std::to_string(dof) +
                         " is not positive definite");
  covariances_[dof] = covariance;
  cholesky_[dof] = llt.matrixL();
}

void GaussianExploration::scale(double factor) {
  require_positive(factor, "exploration scale factor");
  const double root = std::sqrt(factor);
  for (int d = 0; d < n_dofs(); ++d) {
    covariances_[d] *= factor;
    cholesky_[d] *= root;
  }
}

Eigen::VectorXd Exploration::magnitude() const {
  Eigen::VectorXd m(n_dofs());
  for (int d = 0; d < n_dofs(); ++d) m[d] = std::sqrt(covariance(d).trace() / n_basis());
  return m;
}

void GaussianExploration::sample_dof(std::mt19937_64& rng, int dof,
                                     Eigen::Ref<Eigen::MatrixXd> eps) const {
  standard_normal(rng, eps);
  detail::lower_triangular_product(cholesky_[dof], eps);
}

void GaussianExploration::sample(std::mt19937_64& rng, int rollouts, Eigen::MatrixXd& eps) const {
  const int d_count = n_dofs(), k = n_basis();
  eps.resize(k, static_cast<Eigen::Index>(rollouts) * d_count);
  Eigen::MatrixXd block(k, rollouts);
  for (int d = 0; d < d_count; ++d) {
    sample_dof(rng, d, block);
    for (int r = 0; r < rollouts; ++r) eps.col(r * d_count + d) = block.col(r);
  }
}

}  // namespace pi2kcca
