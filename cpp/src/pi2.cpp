#include "pi2kcca/pi2.hpp"

namespace pi2kcca {

Eigen::MatrixXd cost_to_go(const Eigen::MatrixXd& per_step_costs) {
  Eigen::MatrixXd s(per_step_costs.rows(), per_step_costs.cols());
  const Eigen::Index n = per_step_costs.rows();
  if (n == 0) return s;
  s.row(n - 1) = per_step_costs.row(n - 1);
  for (Eigen::Index i = n - 2; i >= 0; --i) s.row(i) = s.row(i + 1) + per_step_costs.row(i);
  return s;
}

namespace {

// exp(−h (c − min)/(max − min)) normalised; equal weights when max = min.
template <typename Row>
Eigen::RowVectorXd softmax_of_range(const Row& c, double h) {
  const double lo = c.minCoeff(), hi = c.maxCoeff();
  const Eigen::Index r = c.size();
  if (!(hi > lo)) return Eigen::RowVectorXd::Constant(r, 1.0 / static_cast<double>(r));
  Eigen::RowVectorXd p = (-h * (c.array() - lo) / (hi - lo)).exp().matrix();
  return p / p.sum();
}

}  // namespace

Eigen::MatrixXd path_probabilities(const Eigen::MatrixXd& cost_to_go, double h) {
  Eigen::MatrixXd p(cost_to_go.rows(), cost_to_go.cols());
  for (Eigen::Index i = 0; i < cost_to_go.rows(); ++i)
    p.row(i) = softmax_of_range(cost_to_go.row(i), h);
  return p;
}

Eigen::VectorXd episode_probabilities(const Eigen::VectorXd& costs, double h) {
  return softmax_of_range(costs.transpose(), h).transpose();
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

Eigen::VectorXd pi2_parameter_update(const PhaseGrid& grid, const Eigen::MatrixXd& probabilities,
                                     const Eigen::MatrixXd& coefficients) {
  // δθ_{t_i} = g_i·c_i with c_i = Σ_k P_{i,k} a_{i,k}.
  const Eigen::VectorXd c = (probabilities.array() * coefficients.array()).rowwise().sum();
  // Weights (N−i)·ψ_j(t_i) of the time averaging: steps × K.
  const Eigen::MatrixXd w =
      grid.activations.array().colwise() * remaining_steps(grid.n_steps()).array();
  const Eigen::VectorXd numerator =
      (w.array() * grid.basis_t.transpose().array()).matrix().transpose() * c;
  return numerator.cwiseQuotient(w.colwise().sum().transpose());
}

Eigen::VectorXd time_averaged_probabilities(const Eigen::MatrixXd& probabilities) {
  const Eigen::VectorXd w = remaining_steps(static_cast<int>(probabilities.rows()));
  return probabilities.transpose() * w / w.sum();
}

Eigen::MatrixXd weighted_covariance(const Eigen::MatrixXd& eps, const Eigen::VectorXd& weights) {
  return eps * weights.asDiagonal() * eps.transpose();
}

}  // namespace pi2kcca
