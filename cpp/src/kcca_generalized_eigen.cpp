// Reference solver: the paper's eq. 14, R v = λ D_κ v, written out as 2n × 2n matrices.
#include <Eigen/Eigenvalues>

#include "kcca_solvers.hpp"

namespace pi2kcca::detail {
namespace {

// One view's part of an eigenvector scaled to ‖(K̃ + rI)·part‖ = 1. A part that vanishes
// (a constant view: K̃ = 0, nothing correlates with it) gets zero coefficients, as in the
// fast path, instead of 0/0.
Eigen::VectorXd unit_variate(const Eigen::VectorXd& part, const Eigen::MatrixXd& shifted) {
  const double norm = (shifted * part).norm();
  return norm > 0.0 ? Eigen::VectorXd(part / norm) : Eigen::VectorXd::Zero(part.size());
}

}  // namespace

KccaDual solve_kcca_generalized_eigen(const Eigen::MatrixXd& centred_x,
                                      const Eigen::MatrixXd& centred_y, double ridge,
                                      int n_components) {
  const Eigen::Index n = centred_x.rows();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd shifted_x = centred_x + ridge * identity;
  const Eigen::MatrixXd shifted_y = centred_y + ridge * identity;

  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  r.topRightCorner(n, n) = centred_x * centred_y;
  r.bottomLeftCorner(n, n) = r.topRightCorner(n, n).transpose();  // K̃yK̃x = (K̃xK̃y)ᵀ
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  d.topLeftCorner(n, n) = shifted_x * shifted_x;
  d.bottomRightCorner(n, n) = shifted_y * shifted_y;

  // Eigenvalues come in pairs ±ρ (swap the sign of β); the largest m are the ρ_k.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(
      r, d, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  KccaDual dual;
  dual.alpha.resize(n, n_components);
  dual.beta.resize(n, n_components);
  dual.correlations.resize(n_components);
  for (int k = 0; k < n_components; ++k) {
    const Eigen::Index index = 2 * n - 1 - k;
    const auto v = solver.eigenvectors().col(index);
    // vᵀD_κv = 1 splits evenly between the views; normalise each view to 1 as the fast path.
    dual.alpha.col(k) = unit_variate(v.head(n), shifted_x);
    dual.beta.col(k) = unit_variate(v.tail(n), shifted_y);
    dual.correlations(k) = solver.eigenvalues()(index);
  }
  dual.rank_x = dual.rank_y = static_cast<int>(n - 1);
  return dual;
}

}  // namespace pi2kcca::detail
