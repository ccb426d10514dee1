#include "pi2kcca/pi2.hpp"

#include <algorithm>
#include <array>

#include "fixed_dofs.hpp"
#include "pi2kcca/checks.hpp"

namespace pi2kcca {

Eigen::MatrixXd cost_to_go(const Eigen::MatrixXd& per_step_costs) {
  Eigen::MatrixXd s(per_step_costs.rows(), per_step_costs.cols());
  const Eigen::Index n = per_step_costs.rows(), rollouts = per_step_costs.cols();
  // S_i = S_{i+1} + cost_i, every rollout's sum carried together step by step: one sum
  // after the other would wait on each addition's latency, while the rollouts' additions
  // are independent (the same additions, in the same order per rollout).
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(rollouts);
  for (Eigen::Index i = n - 1; i >= 0; --i)
    for (Eigen::Index k = 0; k < rollouts; ++k) s(i, k) = sum[k] += per_step_costs(i, k);
  return s;
}

Eigen::MatrixXd path_probabilities(const Eigen::MatrixXd& cost_to_go, double h) {
  require_positive(h, "h");
  if (cost_to_go.rows() == 0 || cost_to_go.cols() == 0)
    throw InvalidArgument("probabilities need at least one step and one rollout");
  require_finite(cost_to_go, "costs");
  // Column by column (contiguous, vectorised): the row minimum and range, then
  // P = exp(−h (S − min)/(max − min)) and the row sums.
  const Eigen::Index steps = cost_to_go.rows(), rollouts = cost_to_go.cols();
  Eigen::ArrayXd lo = cost_to_go.col(0).array(), hi = lo;
  for (Eigen::Index k = 1; k < rollouts; ++k) {
    lo = lo.min(cost_to_go.col(k).array());
    hi = hi.max(cost_to_go.col(k).array());
  }
  // Rows where every rollout costs the same get equal weights: exp(0) everywhere.
  const Eigen::ArrayXd range = hi - lo;
  const Eigen::ArrayXd scale = (range > 0.0).select(-h / range, 0.0);
  Eigen::MatrixXd p(steps, rollouts);
  Eigen::ArrayXd total = Eigen::ArrayXd::Zero(steps);
  for (Eigen::Index k = 0; k < rollouts; ++k) {
    p.col(k) = ((cost_to_go.col(k).array() - lo) * scale).exp().matrix();
    total += p.col(k).array();
  }
  const Eigen::ArrayXd inverse = total.inverse();
  for (Eigen::Index k = 0; k < rollouts; ++k) p.col(k).array() *= inverse;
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
  const Eigen::VectorXd& gg = grid.basis_norms;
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
  const Eigen::ArrayXd gg = grid.basis_norms.array();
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

namespace {

// c_{i,d} = Σ_k P_{i,k} g_iᵀε_{k,d} / (g_iᵀg_i) into c (D × steps, zero on entry), step by
// step: a step's projections are one contiguous column, read once. With the DOF count a
// compile-time constant (Dofs > 0) the D sums stay in registers; through memory each
// addition would wait on the store of the one before. The sums are the same either way.
template <int Dofs>
void sum_over_rollouts(const Eigen::MatrixXd& probabilities, const Eigen::MatrixXd& projections,
                       const Eigen::VectorXd& gg, Eigen::MatrixXd& c) {
  const Eigen::Index dofs = c.rows(), rollouts = probabilities.cols();
  for (Eigen::Index i = 0; i < c.cols(); ++i) {
    const double* __restrict projection = projections.col(i).data();
    double* __restrict c_i = c.col(i).data();
    if constexpr (Dofs > 0) {
      std::array<double, Dofs> sum{};
      for (Eigen::Index k = 0; k < rollouts; ++k)
        for (int d = 0; d < Dofs; ++d) sum[d] = detail::multiply_add(probabilities(i, k), projection[k * Dofs + d], sum[d]);
      std::copy(sum.begin(), sum.end(), c_i);
    } else {
      for (Eigen::Index k = 0; k < rollouts; ++k)
        for (Eigen::Index d = 0; d < dofs; ++d)
          c_i[d] = detail::multiply_add(probabilities(i, k), projection[k * dofs + d], c_i[d]);
    }
    for (Eigen::Index d = 0; d < dofs; ++d) c_i[d] /= gg[i];
  }
}

}  // namespace

Eigen::MatrixXd pi2_parameter_updates(const PhaseGrid& grid, const Eigen::MatrixXd& probabilities,
                                      const Eigen::MatrixXd& projections, int dofs) {
  const Eigen::Index steps = grid.n_steps(), rollouts = probabilities.cols();
  require_shape(probabilities, steps, rollouts, "probabilities");
  require_shape(projections, rollouts * dofs, steps, "projections");
  // c_{i,d} = Σ_k P_{i,k} a_{i,k,d} = (Σ_k P_{i,k} g_iᵀε_{k,d}) / (g_iᵀg_i): one division
  // per step and DOF instead of one per rollout.
  const Eigen::VectorXd& gg = grid.basis_norms;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(dofs, steps);
  detail::with_fixed_dofs(dofs, [&](auto fixed) {
    sum_over_rollouts<decltype(fixed)::value>(probabilities, projections, gg, c);
  });
  Eigen::MatrixXd delta;
  delta.noalias() = grid.averaging * c.transpose();
  return delta;
}

Eigen::VectorXd time_averaged_probabilities(const Eigen::MatrixXd& probabilities) {
  const Eigen::VectorXd w = remaining_steps(static_cast<int>(probabilities.rows()));
  return probabilities.transpose() * w / w.sum();
}

Eigen::MatrixXd weighted_covariance(const Eigen::MatrixXd& eps, const Eigen::VectorXd& weights) {
  return eps * weights.asDiagonal() * eps.transpose();
}

}  // namespace pi2kcca
