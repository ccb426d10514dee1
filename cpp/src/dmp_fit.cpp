// Learning a DMP from one or several demonstrations (paper eqs. 2–3).
#include <algorithm>
#include <cmath>

#include "forcing_fit.hpp"
#include "pi2kcca/checks.hpp"
#include "pi2kcca/dmp.hpp"

namespace pi2kcca {

namespace {

void check_demonstration(const Eigen::MatrixXd& demo, double dt, const DmpOptions& options,
                         const std::string& what = "demonstration") {
  options.validate();
  require_positive(dt, "dt");
  if (demo.size() == 0) throw InvalidArgument(what + " is empty");
  require_finite(demo, what);
  if (demo.cols() < options.n_basis || demo.cols() < 3)
    throw InvalidArgument(what + " has " + std::to_string(demo.cols()) +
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

// A demonstration on the DMP's time grid: positions, velocities, accelerations (D × steps).
struct Kinematics {
  Eigen::MatrixXd y, yd, ydd;
};

// Fits the weights of `dmp` (its τ and options) to demonstrations on `grid`, each with its
// own start and goal in the forcing target and in the regressor.
Eigen::MatrixXd fit_weights(const Dmp& dmp, const PhaseGrid& grid, const std::vector<Kinematics>& demos) {
  const DmpOptions& options = dmp.options();
  const double tau = dmp.tau(), az = options.alpha_z, bz = options.beta_z;
  Eigen::MatrixXd weights(dmp.n_dofs(), dmp.n_basis());
  for (int d = 0; d < dmp.n_dofs(); ++d) {
    detail::ForcingFit sums(dmp.n_basis(), options.fit_method);
    for (const Kinematics& k : demos) {
      const Eigen::Index last = k.y.cols() - 1;
      const double y0 = k.y(d, 0), g = k.y(d, last);
      // eq. 1 solved for the forcing term: f_target = τ²ÿ − α_z(β_z(g − y) − τẏ).
      const Eigen::ArrayXd f_target = tau * tau * k.ydd.row(d).transpose().array() -
                                      az * (bz * (g - k.y.row(d).transpose().array()) -
                                            tau * k.yd.row(d).transpose().array());
      // Regressor of the forcing term: ξ = s·(g − y0) (or s). A demonstration whose DOF
      // has ξ ≡ 0 adds nothing to that DOF's fit.
      const double scale = options.forcing_scaling == ForcingScaling::goal_minus_start ? g - y0 : 1.0;
      sums.add(grid, grid.phase.array() * scale, f_target);
    }
    weights.row(d) = sums.solve().transpose();
  }
  return weights;
}

// Linear interpolation of the columns of `samples` at fractional column index `at`.
Eigen::VectorXd interpolate_column(const Eigen::MatrixXd& samples, double at) {
  const Eigen::Index last = samples.cols() - 1;
  const Eigen::Index i = std::min<Eigen::Index>(static_cast<Eigen::Index>(at), last - 1);
  const double u = at - static_cast<double>(i);
  if (u == 0.0) return samples.col(i);
  return (1.0 - u) * samples.col(i) + u * samples.col(i + 1);
}

// One demonstration, time-normalised onto `steps` steps of dt: its velocities and
// accelerations by finite differences on its own grid, scaled by the change of duration
// (ẏ·T/τ, ÿ·(T/τ)²), then all three interpolated linearly at the new times.
Kinematics time_normalise(const Eigen::MatrixXd& demo, double dt, int steps) {
  const Eigen::MatrixXd yd = finite_difference(demo, dt);
  const Eigen::MatrixXd ydd = finite_difference(yd, dt);
  const double source_intervals = static_cast<double>(demo.cols() - 1);
  const double ratio = source_intervals / static_cast<double>(steps - 1);  // T/τ
  Kinematics k{Eigen::MatrixXd(demo.rows(), steps), Eigen::MatrixXd(demo.rows(), steps),
               Eigen::MatrixXd(demo.rows(), steps)};
  for (int n = 0; n < steps; ++n) {
    // The exact source index when the lengths agree (n·m/m = n in floating point).
    const double at = static_cast<double>(n) * source_intervals / static_cast<double>(steps - 1);
    k.y.col(n) = interpolate_column(demo, at);
    k.yd.col(n) = ratio * interpolate_column(yd, at);
    k.ydd.col(n) = ratio * ratio * interpolate_column(ydd, at);
  }
  return k;
}

void check_demonstrations(const std::vector<Eigen::MatrixXd>& demos, double dt, const DmpOptions& options) {
  if (demos.empty()) throw InvalidArgument("no demonstrations given");
  for (size_t n = 0; n < demos.size(); ++n) {
    const std::string what = "demonstrations[" + std::to_string(n) + "]";
    check_demonstration(demos[n], dt, options, what);
    if (demos[n].rows() != demos[0].rows())
      throw InvalidArgument(what + " has " + std::to_string(demos[n].rows()) +
                            " DOFs, demonstrations[0] " + std::to_string(demos[0].rows()));
  }
}

// Steps of the common grid: the demonstrations' mean number of intervals, rounded, + 1.
int common_steps(const std::vector<Eigen::MatrixXd>& demos) {
  double intervals = 0.0;
  for (const Eigen::MatrixXd& demo : demos) intervals += static_cast<double>(demo.cols() - 1);
  return static_cast<int>(std::lround(intervals / static_cast<double>(demos.size()))) + 1;
}

}  // namespace

Dmp Dmp::fit(const Eigen::MatrixXd& demo, double dt, const DmpOptions& options,
             const Eigen::MatrixXd& velocities, const Eigen::MatrixXd& accelerations) {
  check_demonstration(demo, dt, options);
  const Eigen::Index steps = demo.cols();
  Kinematics k{demo, given_or_differenced(velocities, demo, dt, "velocities"), {}};
  k.ydd = given_or_differenced(accelerations, k.yd, dt, "accelerations");
  Dmp dmp(demo.col(0), demo.col(steps - 1), dt * static_cast<double>(steps - 1), options);
  dmp.weights_ = fit_weights(dmp, dmp.grid(dt, static_cast<int>(steps)), {k});
  return dmp;
}

Dmp Dmp::fit_demonstrations(const std::vector<Eigen::MatrixXd>& demos, double dt,
                            const DmpOptions& options) {
  check_demonstrations(demos, dt, options);
  const int steps = common_steps(demos);
  std::vector<Kinematics> normalised;
  Eigen::VectorXd start = Eigen::VectorXd::Zero(demos[0].rows()), goal = start;
  for (const Eigen::MatrixXd& demo : demos) {
    normalised.push_back(time_normalise(demo, dt, steps));
    start += demo.col(0);
    goal += demo.col(demo.cols() - 1);
  }
  const double count = static_cast<double>(demos.size());
  Dmp dmp(start / count, goal / count, dt * static_cast<double>(steps - 1), options);
  dmp.weights_ = fit_weights(dmp, dmp.grid(dt, steps), normalised);
  return dmp;
}

std::vector<Eigen::MatrixXd> time_normalised(const std::vector<Eigen::MatrixXd>& demos, double dt,
                                             const DmpOptions& options) {
  check_demonstrations(demos, dt, options);
  const int steps = common_steps(demos);
  std::vector<Eigen::MatrixXd> positions;
  for (const Eigen::MatrixXd& demo : demos) positions.push_back(time_normalise(demo, dt, steps).y);
  return positions;
}

}  // namespace pi2kcca
