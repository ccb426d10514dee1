#pragma once
// The unit-quaternion orientation DMP (Ude, Nemec, Petrič & Morimoto 2014):
//   τη̇ = α_z(β_z·2log(g ∗ q̄) − η) + f(s),   τq̇ = ½ η ∗ q,   f(s) = D·(Σψw/Σψ)·s,
// with η = τω the scaled angular velocity, 2log(g ∗ q̄) the rotation that takes q to the
// goal g, and D = diag(2log(g ∗ q̄0)) (or I under ForcingScaling::none). It shares the
// phase, basis and options of the position DMP (dmp.hpp) and is integrated on the unit
// sphere, q ← exp(dt/(2τ)·η) ∗ q, so q stays a unit quaternion up to rounding.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/quaternion.hpp"

namespace pi2kcca {

/// R orientation rollouts over `steps` steps: quaternion (4R × steps, rows 4r … 4r+3 are
/// rollout r as x, y, z, w), angular velocity ω and angular acceleration ω̇ (3R × steps,
/// rad/s and rad/s², in the base frame).
struct OrientationBatch {
  int n_rollouts = 0;
  Eigen::MatrixXd quaternion, angular_velocity, angular_acceleration;

  void resize(int rollouts, int steps);
  int n_steps() const { return static_cast<int>(quaternion.cols()); }
  auto quaternion_of(int r) const { return quaternion.middleRows(4 * r, 4); }
  auto angular_velocity_of(int r) const { return angular_velocity.middleRows(3 * r, 3); }
};

/// An orientation DMP: start q0, goal g, duration τ and weights (3 × K, one row per axis
/// of the rotation vector).
class OrientationDmp {
 public:
  /// Zero weights: a critically damped rotation (for β_z = α_z/4) from start to goal.
  OrientationDmp(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal, double tau,
                 const DmpOptions& options = {});

  /// Fits the weights to a demonstrated orientation trajectory (4 × steps quaternion
  /// columns x, y, z, w, every `dt`): signs made continuous, ω and ω̇ by finite
  /// differences of the logarithmic map, then LWR (or least squares, options.fit_method)
  /// on f_target = τ²ω̇ − α_z(β_z·2log(g ∗ q̄) − τω). Start, goal and τ from the demonstration.
  static OrientationDmp fit(const Eigen::MatrixXd& quaternions, double dt, const DmpOptions& options = {});

  int n_basis() const { return options_.n_basis; }
  const DmpOptions& options() const { return options_; }
  const Eigen::Quaterniond& start() const { return start_; }
  const Eigen::Quaterniond& goal() const { return goal_; }
  double tau() const { return tau_; }
  const Eigen::MatrixXd& weights() const { return weights_; }

  void set_goal(const Eigen::Quaterniond& goal);
  void set_tau(double tau);
  void set_weights(const Eigen::MatrixXd& weights);

  /// Phase and basis on `n_steps` steps of `dt` (−1: cover [0, τ]), as Dmp::grid.
  PhaseGrid grid(double dt, int n_steps = -1) const;
  /// Forcing scale D per axis: 2log(g ∗ q̄0) or 1 (options().forcing_scaling).
  Eigen::Vector3d forcing_scale() const;

  /// Rolls out the DMP's own weights.
  OrientationBatch rollout(const PhaseGrid& grid) const;
  /// Rolls out R weight sets given as K × (3R) (column 3r + a: axis a of rollout r, the
  /// layout of Dmp::rollout_batch), into `out` (its storage reused).
  void rollout_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                     OrientationBatch& out) const;
  /// Rolls out R rollouts whose forcing mixture Σψw/Σψ is given per step, (3R) × steps
  /// (row 3r + a: axis a of rollout r), as Dmp::rollout_mixture; rollout_batch is the
  /// case of constant weights.
  void rollout_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                       OrientationBatch& out) const;

 private:
  void check_grid(const PhaseGrid& grid) const;

  DmpOptions options_;
  BasisFunctions basis_;
  Eigen::Quaterniond start_, goal_;
  double tau_;
  Eigen::MatrixXd weights_;  // 3 × K
};

/// Angular velocities (3 × steps, rad/s) of a sign-continuous quaternion trajectory
/// sampled every dt: ω_n = 2log(q_{n+1} ∗ q̄_{n−1})/(2dt), one-sided at the ends.
Eigen::MatrixXd angular_velocities(const Eigen::MatrixXd& quaternions, double dt);

}  // namespace pi2kcca
