#include "pi2kcca/coupled_exploration.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "cholesky_factor.hpp"
#include "pi2kcca/checks.hpp"
#include "triangular_product.hpp"

namespace pi2kcca {

void CouplingOptions::validate(int dofs) const {
  if (reference_joint < 0 || reference_joint >= dofs)
    throw InvalidArgument("coupling.reference_joint must be in [0, " + std::to_string(dofs) + "), got " +
                          std::to_string(reference_joint));
}

Eigen::MatrixXd coupling_mask(int dofs, int n_basis, int reference_joint, bool cross_blocks) {
  if (dofs < 1 || n_basis < 1) throw InvalidArgument("coupling mask needs dofs >= 1 and n_basis >= 1");
  CouplingOptions{reference_joint}.validate(dofs);
  Eigen::MatrixXd mask = Eigen::MatrixXd::Zero(dofs * n_basis, dofs * n_basis);
  for (int d = 0; d < dofs; ++d)
    for (int e = 0; e < dofs; ++e)
      if (d == e || (cross_blocks && (d == reference_joint || e == reference_joint)))
        mask.block(d * n_basis, e * n_basis, n_basis, n_basis).setOnes();
  return mask;
}

Eigen::Map<const Eigen::MatrixXd> stacked_noise(const Eigen::MatrixXd& eps, int dofs) {
  if (dofs < 1 || eps.cols() % dofs != 0)
    throw InvalidArgument("noise has " + std::to_string(eps.cols()) + " columns, not a multiple of " +
                          std::to_string(dofs) + " DOFs");
  return {eps.data(), eps.rows() * dofs, eps.cols() / dofs};
}

Eigen::MatrixXd coupled_covariance_step(const Eigen::MatrixXd& covariance, const Eigen::MatrixXd& estimate,
                                        const Eigen::MatrixXd& mask, double eta,
                                        const EvolutionPathOptions& path_options,
                                        const Eigen::VectorXd& path, const EigenvalueBounds& bounds) {
  require_shape(estimate, covariance.rows(), covariance.cols(), "covariance estimate");
  require_shape(mask, covariance.rows(), covariance.cols(), "coupling mask");
  // The masked blend, in the blend's own storage. It is seldom positive definite (on the
  // UR5 never: the clamp binds at every update), so clamp_eigenvalues' Cholesky test would
  // only cost.
  Eigen::MatrixXd masked = blend_covariance(covariance, estimate, eta, path_options, path);
  masked.array() *= mask.array();
  return clamp_eigenvalues_by_decomposition(std::move(masked), bounds);
}

CoupledExploration::CoupledExploration(const Eigen::VectorXd& sigma, int n_basis)
    : dofs_(static_cast<int>(sigma.size())), basis_(n_basis) {
  if (sigma.size() == 0) throw InvalidArgument("sigma is empty");
  if (n_basis < 1) throw InvalidArgument("n_basis must be >= 1");
  Eigen::VectorXd variances(dofs_ * basis_);
  for (int d = 0; d < dofs_; ++d) {
    require_positive(sigma[d], "sigma[" + std::to_string(d) + "]");
    variances.segment(d * basis_, basis_).setConstant(sigma[d] * sigma[d]);
  }
  set_factor(variances.asDiagonal());
}

void CoupledExploration::set_joint_covariance(Eigen::MatrixXd covariance) {
  require_shape(covariance, dofs_ * basis_, dofs_ * basis_, "joint covariance");
  require_finite(covariance, "joint covariance");
  set_factor(std::move(covariance));
}

void CoupledExploration::set_factor(Eigen::MatrixXd covariance) {
  Eigen::MatrixXd factor;
  if (!detail::lower_cholesky(covariance, factor))
    throw NumericalError("the joint exploration covariance is not positive definite");
  covariance_.swap(covariance);
  cholesky_.swap(factor);
  marginals_.resize(dofs_);
  for (int d = 0; d < dofs_; ++d) marginals_[d] = covariance_.block(d * basis_, d * basis_, basis_, basis_);
}

void CoupledExploration::scale(double factor) {
  require_positive(factor, "exploration scale factor");
  covariance_ *= factor;
  cholesky_ *= std::sqrt(factor);
  for (Eigen::MatrixXd& m : marginals_) m *= factor;
}

void CoupledExploration::sample(std::mt19937_64& rng, int rollouts, Eigen::MatrixXd& eps) const {
  eps.resize(basis_, static_cast<Eigen::Index>(rollouts) * dofs_);
  Eigen::MatrixXd block(basis_, rollouts);
  for (int d = 0; d < dofs_; ++d) {
    standard_normal(rng, block);
    for (int r = 0; r < rollouts; ++r) eps.col(r * dofs_ + d) = block.col(r);
  }
  Eigen::Map<Eigen::MatrixXd> stacked(eps.data(), static_cast<Eigen::Index>(dofs_) * basis_, rollouts);
  detail::lower_triangular_product(cholesky_, stacked);
}

}  // namespace pi2kcca
