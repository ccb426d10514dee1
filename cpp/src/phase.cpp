#include "pi2kcca/phase.hpp"

#include <cmath>

#include "basis_product.hpp"
#include "pi2kcca/checks.hpp"

namespace pi2kcca {

BasisFunctions BasisFunctions::evenly_spaced_in_time(int n_basis, double alpha_s) {
  if (n_basis < 1) throw InvalidArgument("n_basis must be >= 1, got " + std::to_string(n_basis));
  require_positive(alpha_s, "alpha_s");
  BasisFunctions b;
  b.centers.resize(n_basis);
  b.widths.resize(n_basis);
  for (int i = 0; i < n_basis; ++i) {
    const double t_rel = n_basis == 1 ? 0.0 : static_cast<double>(i) / (n_basis - 1);
    b.centers[i] = std::exp(-alpha_s * t_rel);
  }
  // Width from the distance to the next centre, h_i = 4/(c_{i+1} − c_i)², so neighbouring
  // functions cross midway at exp(−1) whatever the spacing. Narrower functions make the
  // per-basis LWR of eqs. 2–3 accurate (each weight sees a nearly constant target);
  // wider ones blur it. A single function gets unit width in phase space.
  for (int i = 0; i + 1 < n_basis; ++i) {
    const double gap = b.centers[i + 1] - b.centers[i];
    b.widths[i] = 4.0 / (gap * gap);
  }
  b.widths[n_basis - 1] = n_basis == 1 ? 1.0 : b.widths[n_basis - 2];
  return b;
}

PhaseGrid PhaseGrid::make(const BasisFunctions& basis, double alpha_s, double tau, double dt,
                          int n_steps) {
  require_positive(tau, "tau");
  require_positive(dt, "dt");
  if (n_steps < 2 || n_steps > max_steps)
    throw InvalidArgument("n_steps must be in [2, " + std::to_string(max_steps) + "], got " +
                          std::to_string(n_steps));
  const Eigen::Index k = basis.centers.size();
  Eigen::VectorXd time = Eigen::VectorXd::LinSpaced(n_steps, 0.0, dt * (n_steps - 1));
  Eigen::VectorXd phase = (-alpha_s / tau * time.array()).exp();
  Eigen::MatrixXd activations(n_steps, k);
  for (Eigen::Index i = 0; i < k; ++i)
    activations.col(i) = (-basis.widths[i] * (phase.array() - basis.centers[i]).square()).exp();
  // Far from its centre a narrow Gaussian underflows into subnormal numbers, and every
  // product with a subnormal costs ~100 cycles on x86. Below 1e-100 of the peak an
  // activation contributes nothing representable to the mixture anyway: make it 0.
  activations = (activations.array() < 1e-100).select(0.0, activations);
  return from_activations(tau, dt, std::move(time), std::move(phase), std::move(activations));
}

PhaseGrid PhaseGrid::from_activations(double tau, double dt, Eigen::VectorXd time,
                                      Eigen::VectorXd phase, Eigen::MatrixXd activations) {
  PhaseGrid g;
  g.tau = tau;
  g.dt = dt;
  g.time = std::move(time);
  g.phase = std::move(phase);
  g.activations = std::move(activations);
  const Eigen::Index steps = g.activations.rows();
  const Eigen::VectorXd total = g.activations.rowwise().sum();
  g.basis_t = (g.activations.array().colwise() / total.array()).matrix().transpose();
  // Each step's mixture is a weighted sum of the normalised basis; a term below 1e-16 of
  // the step's total (which is 1) is below the sum's rounding and is dropped.
  g.basis_t = (g.basis_t.array() < 1e-16).select(0.0, g.basis_t);
  g.basis_norms = g.basis_t.colwise().squaredNorm().transpose();
  g.basis_support = detail::column_support(g.basis_t);
  // (N−i)ψ_j(t_i), normalised per basis function j, times g_{i,j}.
  const Eigen::ArrayXd remaining = Eigen::ArrayXd::LinSpaced(steps, steps, 1);
  Eigen::MatrixXd w = (g.activations.array().colwise() * remaining).matrix();
  // A basis function that is never active on this grid gets no update (its row stays 0).
  const Eigen::ArrayXd totals = w.colwise().sum().array();
  w.array().rowwise() *= (totals > 0.0).select(totals.inverse(), 0.0).transpose();
  g.averaging = (w.array() * g.basis_t.transpose().array()).matrix().transpose();
  g.projected_averaging = (g.averaging.array().rowwise() / g.basis_norms.array().transpose()).matrix();
  return g;
}

}  // namespace pi2kcca
