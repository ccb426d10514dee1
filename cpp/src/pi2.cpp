#include "pi2kcca/pi2.hpp"

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

Eigen::MatrixXd cost_to_go(const Eigen::MatrixXd& per_step_costs) {
  Eigen::MatrixXd s(per_step_costs.rows(), per_step_costs.cols());
  const Eigen::Index n = per_step_costs.rows();
  if (n == 0) return s;
  s.row(n - 1) = per_step_costs.row(n - 1);
  for (Eigen::Index i = n - 2; i >= 0; --i) s.row(i) = s.row(i + 1) + per_step_costs.row(i);
  return s;
}

Eigen::MatrixXd path_probabilities(const Eigen::MatrixXd& cost_to_go, double h) {
  require_positive(h, "h");
  if (cost_to_go.rows() == 0 || cost_to_go.cols() == 0)
    throw InvalidArgument("probabilities need at least one step and one rollout");
  require_finite(cost_to_go, "costs");
  // Column by column (contiguous, vectorised exp): P = exp(−h (S − min)/(max − min)).
  const Eigen::ArrayXd lo = cost_to_go.rowwise().minCoeff().array();
  const Eigen::ArrayXd range = cost_to_go.rowwise().maxCoeff().array() - lo;
  // Rows where every rollout costs the same get equal weights: exp(0) everywhere.
  const Eigen::ArrayXd scale = (range > 0.0).select(-h / range, 0.0);
  Eigen::MatrixXd p(cost_to_go.rows(), cost_to_go.cols());
  for (Eigen::Index k = 0; k < cost_to_go.cols(); ++k)
    p.col(k) = ((cost_to_go.col(k).array() - lo) * scale).exp().matrix();
  p.array().colwise() /= p.rowwise().sum().array();
  return p;
}

Eigen::VectorXd episode_probabilities(const Eigen::VectorXd& costs, double h) {
  return path_probabilities(costs.transpose(), h).transpose();
}

Eigen::VectorXd remaining_steps(int n_steps) {
  return Eigen::VectorXd::LinSpaced(n_steps, n_steps, 1);
}

Eigen::MatrixXd projection_coefficients(const PhaseGrid& grid, const Eigen::MatrixXd& eps) {
  // a = (Gᵀε) ./ (gᵀg) with G = basis_t (K × N): steps × R.
  const Eigen::VectorXd gg = grid.basis_t.colwise().squaredNorm().transpose();
  Eigen::MatrixXd a = grid.basis_t.transpose() * eps;
  a.array().colwise() /= gg.array();
  return a;
}

Eigen::MatrixXd control_costs(const PhaseGrid& grid, const Eigen::MatrixXd& theta,
                              const std::vector<Eigen::MatrixXd>& coefficients, double r) {
  const Eigen::Index steps = grid.n_steps(), dofs = theta.cols();
  if (theta.rows() != grid.n_basis())
    throw InvalidArgument("control cost: theta has " + std::to_string(theta.rows()) +
                          " rows, the grid " + std::to_string(grid.n_basis()) + " basis functions");
  if (static_cast<Eigen::Index>(coefficients.size()) != dofs)
    throw InvalidArgument("control cost: " + std::to_string(coefficients.size()) +
                          " coefficient matrices for " + std::to_string(dofs) + " DOFs");
  const Eigen::Index rollouts = dofs > 0 ? coefficients.front().cols() : 0;
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(steps, rollouts);
  if (r == 0.0) return cost;
  const Eigen::ArrayXd gg = grid.basis_t.colwise().squaredNorm().transpose().array();
  for (Eigen::Index d = 0; d < dofs; ++d) {
    require_shape(coefficients[d], steps, rollouts, "control cost coefficients");
    const Eigen::ArrayXd g_theta = (grid.basis_t.transpose() * theta.col(d)).array();
    const Eigen::ArrayXXd a = coefficients[d].array();
    cost.array() += theta.col(d).squaredNorm() + 2.0 * (a.colwise() * g_theta) +
                    (a.square().colwise() * gg);
  }
  return 0.5 * r * cost;
}

Eigen::VectorXd pi2_parameter_update(const PhaseGrid& grid, const Eigen::MatrixXd& probabilities,
                                     const Eigen::MatrixXd& coefficients) {
  // δθ_{t_i} = g_i·c_i with c_i = Σ_k P_{i,k} a_{i,k}; the (N−i)ψ_j(t_i) time average of
  // these is the grid's precomputed linear map.
  const Eigen::VectorXd c = (probabilities.array() * coefficients.array()).rowwise().sum();
  return grid.averaging * c;
}

Eigen::VectorXd time_averaged_probabilities(const Eigen::MatrixXd& probabilities) {
  const Eigen::VectorXd w = remaining_steps(static_cast<int>(probabilities.rows()));
  return probabilities.transpose() * w / w.sum();
}

Eigen::MatrixXd weighted_covariance(const Eigen::MatrixXd& eps, const Eigen::VectorXd& weights) {
  return eps * weights.asDiagonal() * eps.transpose();
}

}  // namespace pi2kcca
