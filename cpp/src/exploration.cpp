#include "pi2kcca/exploration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <utility>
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

// The covariance checked and symmetrised, 0.5·(Σ + Σᵀ) entry by entry, in its own storage
// (each pair's sum is the same either way round).
Eigen::MatrixXd symmetrised(Eigen::MatrixXd covariance) {
  if (covariance.rows() == 0 || covariance.rows() != covariance.cols())
    throw InvalidArgument("covariance must be a non-empty square matrix, got (" +
                          std::to_string(covariance.rows()) + ", " +
                          std::to_string(covariance.cols()) + ")");
  require_finite(covariance, "covariance");
  const Eigen::Index n = covariance.rows();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j; i < n; ++i)
      covariance(i, j) = covariance(j, i) = 0.5 * (covariance(i, j) + covariance(j, i));
  return covariance;
}

// The clamp's change to Σ over the eigenvalues that move, Σ_i (λ'_i − λ_i) v_i v_iᵀ =
// scaled·vᵀ, whose eigenvectors alone are formed (fewer products than the whole rebuild
// VΛ'Vᵀ). No columns where none moves.
struct Correction {
  Eigen::MatrixXd v, scaled;
};

Correction correction_of(const SymmetricEigen& eig, const EigenvalueBounds& bounds) {
  const Eigen::VectorXd& lambda = eig.values();
  const double floor = std::max(bounds.relative_min * std::max(lambda.maxCoeff(), 0.0),
                                bounds.absolute_min);
  const double ceiling = std::max(bounds.absolute_max, floor);
  std::vector<Eigen::Index> moved;
  moved.reserve(static_cast<std::size_t>(lambda.size()));
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (lambda[i] < floor || lambda[i] > ceiling) moved.push_back(i);
  if (moved.empty()) return {};
  Correction c{eig.vectors(moved), Eigen::MatrixXd(lambda.size(), static_cast<Eigen::Index>(moved.size()))};
  for (Eigen::Index j = 0; j < c.v.cols(); ++j) {
    const double l = lambda[moved[j]];
    c.scaled.col(j) = (std::min(std::max(l, floor), ceiling) - l) * c.v.col(j);
  }
  return c;
}

// Σ plus the correction, in Σ's own storage: the correction is symmetric, so its lower
// triangle alone (half the product), mirrored. Σ itself where nothing moved.
Eigen::MatrixXd corrected(Eigen::MatrixXd symmetric, const Correction& c) {
  if (c.v.cols() == 0) return symmetric;
  symmetric.triangularView<Eigen::Lower>() += c.scaled * c.v.transpose();
  symmetric.triangularView<Eigen::StrictlyUpper>() = symmetric.transpose();
  return symmetric;
}

// VΛ'Vᵀ of a symmetric Σ, the eigenvalues clamped to the bounds. The decomposition is
// freed before Σ is corrected: of pi2-coupled's 60 × 60 temporaries, one fewer is alive at
// once (below the heap's top pad, so that glibc no longer gives the top back and faults it
// in again at every update; docs/design.md §6).
Eigen::MatrixXd clamped(Eigen::MatrixXd symmetric, const EigenvalueBounds& bounds) {
  Correction c;
  {
    const SymmetricEigen eig(symmetric);
    c = correction_of(eig, bounds);
  }
  return corrected(std::move(symmetric), c);
}

// Often no eigenvalue is out of bounds, which is proved without the eigendecomposition
// (the costly part): if Σ − f·I has a Cholesky factor with f = max(relative_min·trace,
// absolute_min), every λ > f > 0, so λ_max ≤ trace, the floor max(relative_min·λ_max,
// absolute_min) ≤ f < λ_min, and trace ≤ absolute_max bounds λ_max. (Σ − f·I is formed
// once and factored in place.)
bool proved_within_bounds(const Eigen::MatrixXd& symmetric, const EigenvalueBounds& bounds) {
  const double trace = symmetric.trace();
  if (!(trace <= bounds.absolute_max)) return false;
  const double sure_floor = std::max(bounds.relative_min * trace, bounds.absolute_min);
  thread_local Eigen::MatrixXd shifted;  // (its storage kept for the next covariance of the size)
  shifted = symmetric;
  shifted.diagonal().array() -= sure_floor;
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> factor(shifted);
  return factor.info() == Eigen::Success;
}

}  // namespace

Eigen::MatrixXd clamp_eigenvalues(Eigen::MatrixXd covariance, const EigenvalueBounds& bounds) {
  Eigen::MatrixXd symmetric = symmetrised(std::move(covariance));
  if (proved_within_bounds(symmetric, bounds)) return symmetric;
  return clamped(std::move(symmetric), bounds);
}

std::vector<Eigen::MatrixXd> clamp_eigenvalues(std::vector<Eigen::MatrixXd> covariances,
                                               const EigenvalueBounds& bounds) {
  std::vector<Eigen::MatrixXd> result;
  result.reserve(covariances.size());
  std::vector<Eigen::MatrixXd> undecided;  // those not proved within bounds, decomposed together
  std::vector<std::size_t> where;
  undecided.reserve(covariances.size());
  where.reserve(covariances.size());
  for (std::size_t i = 0; i < covariances.size(); ++i) {
    result.push_back(symmetrised(std::move(covariances[i])));
    if (!proved_within_bounds(result.back(), bounds)) {
      undecided.push_back(std::move(result.back()));
      where.push_back(i);
    }
  }
  const std::vector<SymmetricEigen> eigs = SymmetricEigen::of_each(undecided);
  for (std::size_t j = 0; j < where.size(); ++j)
    result[where[j]] = corrected(std::move(undecided[j]), correction_of(eigs[j], bounds));
  return result;
}

Eigen::MatrixXd clamp_eigenvalues_by_decomposition(Eigen::MatrixXd covariance, const EigenvalueBounds& bounds) {
  return clamped(symmetrised(std::move(covariance)), bounds);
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
  thread_local Eigen::LLT<Eigen::MatrixXd> llt;  // (its storage kept for the next covariance of the size)
  llt.compute(covariance);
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
