// The unit-quaternion orientation DMP (Ude, Nemec, Petrič & Morimoto 2014).
#include "pi2kcca/orientation_dmp.hpp"

#include <cmath>

#include "forcing_fit.hpp"
#include "pi2kcca/checks.hpp"

namespace pi2kcca {

namespace {

Eigen::Quaterniond checked_unit(const Eigen::Quaterniond& q, const std::string& what) {
  if (!q.coeffs().allFinite()) throw InvalidArgument(what + " contains NaN or inf");
  const double norm = q.norm();
  if (norm == 0.0) throw InvalidArgument(what + " is the zero quaternion");
  return Eigen::Quaterniond(q.coeffs() / norm);
}

}  // namespace

void OrientationBatch::resize(int rollouts, int steps) {
  n_rollouts = rollouts;
  quaternion.resize(4 * static_cast<Eigen::Index>(rollouts), steps);
  angular_velocity.resize(3 * static_cast<Eigen::Index>(rollouts), steps);
  angular_acceleration.resize(3 * static_cast<Eigen::Index>(rollouts), steps);
}

OrientationDmp::OrientationDmp(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                               double tau, const DmpOptions& options)
    : options_(options),
      start_(checked_unit(start, "start")),
      goal_(checked_unit(goal, "goal")),
      tau_(tau) {
  options_.validate();
  require_positive(tau, "tau");
  basis_ = BasisFunctions::evenly_spaced_in_time(options_.n_basis, options_.alpha_s());
  weights_ = Eigen::MatrixXd::Zero(3, options_.n_basis);
}

void OrientationDmp::set_goal(const Eigen::Quaterniond& goal) { goal_ = checked_unit(goal, "goal"); }

void OrientationDmp::set_tau(double tau) {
  require_positive(tau, "tau");
  tau_ = tau;
}

void OrientationDmp::set_weights(const Eigen::MatrixXd& weights) {
  require_shape(weights, 3, n_basis(), "weights");
  require_finite(weights, "weights");
  weights_ = weights;
}

PhaseGrid OrientationDmp::grid(double dt, int n_steps) const {
  require_positive(dt, "dt");
  return PhaseGrid::make(basis_, options_.alpha_s(), tau_, dt,
                         n_steps == -1 ? steps_covering(tau_, dt) : n_steps);
}

Eigen::Vector3d OrientationDmp::forcing_scale() const {
  if (options_.forcing_scaling == ForcingScaling::none) return Eigen::Vector3d::Ones();
  return rotation_error(goal_, start_);
}

OrientationBatch OrientationDmp::rollout(const PhaseGrid& grid) const {
  OrientationBatch out;
  rollout_batch(grid, weights_.transpose(), out);
  return out;
}

void OrientationDmp::check_grid(const PhaseGrid& grid) const {
  if (grid.n_basis() != n_basis() || grid.tau != tau_)
    throw InvalidArgument("grid was made for tau = " + std::to_string(grid.tau) + " and " +
                          std::to_string(grid.n_basis()) + " basis functions, the DMP has tau = " +
                          std::to_string(tau_) + " and " + std::to_string(n_basis()));
}

void OrientationDmp::rollout_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                                   OrientationBatch& out) const {
  check_grid(grid);
  if (weights.rows() != n_basis() || weights.cols() == 0 || weights.cols() % 3 != 0)
    throw InvalidArgument("weights have shape (" + std::to_string(weights.rows()) + ", " +
                          std::to_string(weights.cols()) + "), expected (" +
                          std::to_string(n_basis()) + ", R·3)");
  require_finite(weights, "weights");
  // Σψw/Σψ of every axis and step, one product for the whole grid.
  rollout_mixture(grid, weights.transpose() * grid.basis_t, out);
}

void OrientationDmp::rollout_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                                     OrientationBatch& out) const {
  check_grid(grid);
  if (mixture.cols() != grid.n_steps() || mixture.rows() == 0 || mixture.rows() % 3 != 0)
    throw InvalidArgument("mixture has shape (" + std::to_string(mixture.rows()) + ", " +
                          std::to_string(mixture.cols()) + "), expected (R·3, " + std::to_string(grid.n_steps()) +
                          ")");
  require_finite(mixture, "mixture");
  const int rollouts = static_cast<int>(mixture.rows() / 3);
  const int steps = grid.n_steps();
  out.resize(rollouts, steps);
  const Eigen::Vector3d scale = forcing_scale();
  const double az = options_.alpha_z, bz = options_.beta_z, inv_tau = 1.0 / tau_;
  for (int r = 0; r < rollouts; ++r) {
    Eigen::Quaterniond q = start_;
    Eigen::Vector3d eta = Eigen::Vector3d::Zero();  // η = τω
    for (int n = 0; n < steps; ++n) {
      // ω̇ = η̇/τ with τη̇ = α_z(β_z·2log(g ∗ q̄) − η) + D·mixture·s.
      const Eigen::Vector3d forcing = grid.phase[n] * scale.cwiseProduct(mixture.block<3, 1>(3 * r, n));
      const Eigen::Vector3d omega_dot = (az * (bz * rotation_error(goal_, q) - eta) + forcing) * inv_tau * inv_tau;
      out.quaternion.block<4, 1>(4 * r, n) = q.coeffs();
      out.angular_velocity.block<3, 1>(3 * r, n) = eta * inv_tau;
      out.angular_acceleration.block<3, 1>(3 * r, n) = omega_dot;
      // Semi-implicit Euler on the sphere: η first, then q rotated by the new ω·dt.
      eta += grid.dt * tau_ * omega_dot;
      q = quaternion_exp(0.5 * grid.dt * inv_tau * eta) * q;
    }
  }
}

Eigen::MatrixXd angular_velocities(const Eigen::MatrixXd& quaternions, double dt) {
  require_positive(dt, "dt");
  const Eigen::Index n = quaternions.cols();
  if (n < 2) throw InvalidArgument("angular velocities need at least 2 orientations");
  Eigen::MatrixXd omega(3, n);
  const auto rotation = [&](Eigen::Index to, Eigen::Index from) {
    return rotation_error(quaternion_at(quaternions, to), quaternion_at(quaternions, from));
  };
  omega.col(0) = rotation(1, 0) / dt;
  omega.col(n - 1) = rotation(n - 1, n - 2) / dt;
  for (Eigen::Index i = 1; i + 1 < n; ++i) omega.col(i) = rotation(i + 1, i - 1) / (2.0 * dt);
  return omega;
}

OrientationDmp OrientationDmp::fit(const Eigen::MatrixXd& quaternions, double dt, const DmpOptions& options) {
  options.validate();
  require_positive(dt, "dt");
  const Eigen::MatrixXd q = continuous_quaternions(quaternions, "orientation demonstration");
  const Eigen::Index steps = q.cols();
  if (steps < options.n_basis || steps < 3)
    throw InvalidArgument("orientation demonstration has " + std::to_string(steps) +
                          " steps, fewer than needed (at least 3 and n_basis = " +
                          std::to_string(options.n_basis) + ")");
  OrientationDmp dmp(quaternion_at(q, 0), quaternion_at(q, steps - 1), dt * static_cast<double>(steps - 1),
                     options);
  const PhaseGrid grid = dmp.grid(dt, static_cast<int>(steps));
  const Eigen::MatrixXd omega = angular_velocities(q, dt);
  const Eigen::MatrixXd omega_dot = finite_difference(omega, dt);
  Eigen::MatrixXd error(3, steps);
  for (Eigen::Index n = 0; n < steps; ++n) error.col(n) = rotation_error(dmp.goal_, quaternion_at(q, n));
  const double tau = dmp.tau_, az = options.alpha_z, bz = options.beta_z;
  const Eigen::Vector3d scale = dmp.forcing_scale();
  for (int a = 0; a < 3; ++a) {
    // The transformation system solved for the forcing: f = τ²ω̇ − α_z(β_z·e − τω).
    const Eigen::ArrayXd f = tau * tau * omega_dot.row(a).transpose().array() -
                             az * (bz * error.row(a).transpose().array() - tau * omega.row(a).transpose().array());
    detail::ForcingFit fit(options.n_basis, options.fit_method);
    fit.add(grid, grid.phase.array() * scale[a], f);
    dmp.weights_.row(a) = fit.solve().transpose();
  }
  return dmp;
}

}  // namespace pi2kcca
