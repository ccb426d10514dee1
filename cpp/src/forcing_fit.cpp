// Forcing weights by LWR (paper eqs. 2–3) or joint least squares, on stacked targets.
#include "forcing_fit.hpp"

#include <Eigen/Cholesky>

namespace pi2kcca::detail {

ForcingFit::ForcingFit(int n_basis, FitMethod method)
    : method_(method),
      numerator_(Eigen::VectorXd::Zero(n_basis)),
      denominator_(Eigen::VectorXd::Zero(n_basis)),
      normal_(Eigen::MatrixXd::Zero(n_basis, n_basis)),
      rhs_(Eigen::VectorXd::Zero(n_basis)) {}

void ForcingFit::add(const PhaseGrid& grid, const Eigen::ArrayXd& xi, const Eigen::ArrayXd& f) {
  if (method_ == FitMethod::lwr) {
    // eqs. 2–3: per basis i, Σψ_i ξ f and Σψ_i ξ² (w_i is their ratio).
    for (int i = 0; i < grid.n_basis(); ++i) {
      const Eigen::ArrayXd psi = grid.activations.col(i).array();
      numerator_[i] += (psi * xi * f).sum();
      denominator_[i] += (psi * xi * xi).sum();
    }
  } else {
    // Joint least squares on the regressors ξ·ψ_i/Σψ: normal equations.
    const Eigen::MatrixXd a = grid.basis_t * xi.matrix().asDiagonal();  // K × steps
    normal_.noalias() += a * a.transpose();
    rhs_.noalias() += a * f.matrix();
  }
}

Eigen::VectorXd ForcingFit::solve() const {
  if (method_ == FitMethod::lwr) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(numerator_.size());
    for (Eigen::Index i = 0; i < w.size(); ++i)
      if (denominator_[i] > 0.0) w[i] = numerator_[i] / denominator_[i];
    return w;
  }
  // A tiny ridge so that a basis function the demonstrations barely excite gets a weight
  // near zero.
  if (normal_.trace() <= 0.0) return Eigen::VectorXd::Zero(rhs_.size());
  Eigen::MatrixXd regularised = normal_;
  regularised.diagonal().array() += 1e-10 * normal_.trace();
  return regularised.ldlt().solve(rhs_);
}

}  // namespace pi2kcca::detail
