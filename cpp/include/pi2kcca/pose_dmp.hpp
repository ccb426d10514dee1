#pragma once
// A Cartesian pose DMP of the tool: a 3-DOF position DMP (dmp.hpp) and a unit-quaternion
// orientation DMP (orientation_dmp.hpp) on one phase, so that one weight matrix of
// 6 × K (rows 0–2 position x, y, z; rows 3–5 the rotation-vector axes) is the skill.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/orientation_dmp.hpp"

namespace pi2kcca {

/// R pose rollouts: positions (3R channels) and orientations, on one grid.
struct PoseBatch {
  TrajectoryBatch position;
  OrientationBatch orientation;
  int n_rollouts() const { return position.n_rollouts; }
  int n_steps() const { return position.n_steps(); }
};

class PoseDmp {
 public:
  /// Rows of the weight matrix: 3 position axes, then 3 rotation axes.
  static constexpr int n_dofs = 6;

  /// Joins a 3-DOF position DMP and an orientation DMP of the same τ and options.
  PoseDmp(Dmp position, OrientationDmp orientation);

  /// Fits both parts to a demonstrated pose trajectory: positions (3 × steps) and
  /// quaternions (4 × steps, x, y, z, w; signs made continuous), every `dt`.
  static PoseDmp fit(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& quaternions, double dt,
                     const DmpOptions& options = {});

  const Dmp& position() const { return position_; }
  const OrientationDmp& orientation() const { return orientation_; }
  int n_basis() const { return position_.n_basis(); }
  double tau() const { return position_.tau(); }
  /// 6 × K: position weights over orientation weights.
  Eigen::MatrixXd weights() const;

  void set_weights(const Eigen::MatrixXd& weights);
  void set_goal(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
  void set_tau(double tau);

  PhaseGrid grid(double dt, int n_steps = -1) const { return position_.grid(dt, n_steps); }
  PoseBatch rollout(const PhaseGrid& grid) const;
  /// Rolls out R weight sets given as K × (6R) (column 6r + d: row d of rollout r's
  /// weights, the layout of Dmp::rollout_batch for 6 DOFs).
  void rollout_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                     PoseBatch& out) const;
  /// Rolls out R rollouts whose forcing mixture is given per step, (6R) × steps (row 6r + d:
  /// row d of rollout r's weights), as Dmp::rollout_mixture: what a learner forms.
  void rollout_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                       PoseBatch& out) const;

 private:
  Dmp position_;
  OrientationDmp orientation_;
};

}  // namespace pi2kcca
