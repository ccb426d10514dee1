// Learning a DMP from one demonstration (paper eqs. 2–3).
#include <Eigen/Cholesky>
#include <cmath>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/dmp.hpp"

namespace pi2kcca {

namespace {

void check_demonstration(const Eigen::MatrixXd& demo, double dt, const DmpOptions& options) {
  options.validate();
  require_positive(dt, "dt");
  if (demo.size() == 0) throw InvalidArgument("demonstration is empty");
  require_finite(demo, "demonstration");
  if (demo.cols() < options.n_basis || demo.cols() < 3)
    throw InvalidArgument("demonstration has " + std::to_string(demo.cols()) +
                          " steps, fewer than needed (at least 3 and n_basis = " +
                          std::to_string(options.n_basis) + ")");
}

Eigen::MatrixXd given_or_differenced(const Eigen::MatrixXd& given, const Eigen::MatrixXd& from,
                                     double dt, const char* what) {
  if (given.size() == 0) return finite_difference(from, dt);
  require_shape(given, from.rows(), from.cols(), what);
  require_finite(given, what);
  return given;
}

// eqs. 2–3: for each basis function i, weighted least squares of f_target on ξ with
// weights ψ_i(t): w_i = Σψ_i ξ f / Σψ_i ξ².
Eigen::VectorXd fit_lwr(const PhaseGrid& grid, const Eigen::ArrayXd& xi,
                        const Eigen::ArrayXd& f_target) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(grid.n_basis());
  for (int i = 0; i < grid.n_basis(); ++i) {
    const Eigen::ArrayXd psi = grid.activations.col(i).array();
    const double denominator = (psi * xi * xi).sum();
    if (denominator > 0.0) w[i] = (psi * xi * f_target).sum() / denominator;
  }
  return w;
}

// Joint least squares of f_target on the regressors ξ·ψ_i/Σψ, with a tiny ridge so a
// basis function the demonstration barely excites gets a weight near zero.
Eigen::VectorXd fit_least_squares(const PhaseGrid& grid, const Eigen::ArrayXd& xi,
                                  const Eigen::ArrayXd& f_target) {
  const Eigen::MatrixXd a = grid.basis_t * xi.matrix().asDiagonal();  // K × steps
  Eigen::MatrixXd normal = a * a.transpose();
  if (normal.trace() <= 0.0) return Eigen::VectorXd::Zero(grid.n_basis());
  normal.diagonal().array() += 1e-10 * normal.trace();
  return normal.ldlt().solve(a * f_target.matrix());
}

}  // namespace

Dmp Dmp::fit(const Eigen::MatrixXd& demo, double dt, const DmpOptions& options,
             const Eigen::MatrixXd& velocities, const Eigen::MatrixXd& accelerations) {
  check_demonstration(demo, dt, options);
  const Eigen::Index steps = demo.cols();
  const Eigen::MatrixXd yd = given_or_differenced(velocities, demo, dt, "velocities");
  const Eigen::MatrixXd ydd = given_or_differenced(accelerations, yd, dt, "accelerations");

  Dmp dmp(demo.col(0), demo.col(steps - 1), dt * static_cast<double>(steps - 1), options);
  const PhaseGrid grid = dmp.grid(dt, static_cast<int>(steps));
  const double tau = dmp.tau_, az = options.alpha_z, bz = options.beta_z;
  const Eigen::VectorXd scale = dmp.forcing_scale();

  for (int d = 0; d < dmp.n_dofs(); ++d) {
    // eq. 1 solved for the forcing term: f_target = τ²ÿ − α_z(β_z(g − y) − τẏ).
    const Eigen::ArrayXd f_target = tau * tau * ydd.row(d).transpose().array() -
                                    az * (bz * (dmp.goal_[d] - demo.row(d).transpose().array()) -
                                          tau * yd.row(d).transpose().array());
    // Regressor of the forcing term: ξ = s·(g − y0) (or s). A DOF with ξ ≡ 0 has no
    // forcing to fit and keeps zero weights.
    const Eigen::ArrayXd xi = grid.phase.array() * scale[d];
    dmp.weights_.row(d) = options.fit_method == FitMethod::lwr
                              ? fit_lwr(grid, xi, f_target).transpose()
                              : fit_least_squares(grid, xi, f_target).transpose();
  }
  // A tiny dt makes the finite differences (and so f_target) overflow.
  if (!dmp.weights_.allFinite())
    throw InvalidArgument("the fitted weights overflow: dt = " + show(dt) +
                          " is too small for the demonstration (or its values too large)");
  return dmp;
}

}  // namespace pi2kcca
