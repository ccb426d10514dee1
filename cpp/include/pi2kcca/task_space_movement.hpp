#pragma once
// Learning in task space (docs/design.md §2): the learner changes a pose DMP's 6 × K
// weights; each rollout's tool poses become joints by IK per step, warm-started from the
// previous step (joints_along_poses), and are scored by the task's joint-space costs on
// those joints plus via poses on the tool frame that FK gives back from them.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pi2kcca/movement.hpp"
#include "pi2kcca/pose_dmp.hpp"
#include "pi2kcca/robot.hpp"

namespace pi2kcca {

/// Pass the tool pose (position and orientation) at `time` seconds.
struct ViaPose {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double weight = 1.0;              ///< w_via: w_via·‖p(t_v) − p_v‖² (per m²)
  double orientation_weight = 1.0;  ///< w_rot: w_rot·θ² with θ the angle of the relative rotation (per rad²)
};

/// A pose DMP whose rollouts the robot follows by IK. Where a rollout leaves the robot's
/// reach (IK fails at a step from the previous step's joints), the arm stops there and
/// holds its last reachable joints to the end (follow_poses): the costs are the task's on
/// that executable joint trajectory, so leaving the reach costs what it makes the arm miss
/// (via poses, goal, the stop's accelerations), and a note names the rollout and its first
/// unreachable step. Nothing throws for unreachable poses.
class TaskSpaceMovement final : public Movement {
 public:
  /// `task` holds the joint-space costs on the IK'd joints (acceleration, terminal against
  /// `joint_goal`, joint limits, any joint or Cartesian via-points); `ik_seed` seeds the
  /// IK of step 0 (usually the demonstration's first joints). `ik.random_restarts` is
  /// applied at each step; 0 (the default here) keeps the warm start alone, so the arm
  /// stays on one IK branch.
  TaskSpaceMovement(PoseDmp dmp, Robot robot, Task task, std::vector<ViaPose> via_poses,
                    Eigen::VectorXd ik_seed, Eigen::VectorXd joint_goal, IkOptions ik = default_ik());

  /// IkOptions with no random restarts: the warm start alone.
  static IkOptions default_ik();

  const PoseDmp& dmp() const { return dmp_; }
  const Robot& robot() const { return robot_; }
  const std::vector<ViaPose>& via_poses() const { return via_poses_; }

  int n_dofs() const override { return PoseDmp::n_dofs; }
  int n_basis() const override { return dmp_.n_basis(); }
  Eigen::MatrixXd weights() const override { return dmp_.weights(); }
  PhaseGrid grid(double dt, int n_steps) const override { return dmp_.grid(dt, n_steps); }
  const Task& task() const override { return task_; }
  void check(const PhaseGrid& grid) const override;
  void evaluate(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture, CostBatch& out,
                std::vector<std::string>& notes) const override;
  void joint_rollout(const PhaseGrid& grid, const Eigen::MatrixXd& theta, TrajectoryBatch& out,
                     std::vector<std::string>& notes) const override;
  void noise_free_costs(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture,
                        CostBatch& out, std::vector<std::string>& notes) const override;

 private:
  // The joints of the noise-free rollout whose mixture is given, into `out`.
  void follow_noise_free(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture,
                         TrajectoryBatch& out, std::vector<std::string>& notes) const;
  // State costs of the rollouts' joint trajectories: the task's, then the via poses'.
  void trajectory_costs(const PhaseGrid& grid, const TrajectoryBatch& joints, CostBatch& out) const;
  // Joints of rollout r of `poses` into rows r·J … of `joints`; a note on `label` if some
  // steps were held.
  void follow(const PhaseGrid& grid, const PoseBatch& poses, int r, TrajectoryBatch& joints,
              const std::string& label, std::vector<std::string>& notes) const;
  // Adds the via poses' costs of every rollout of `joints`.
  // Adds the via poses' costs of the rollouts flagged in `reachable` (all when empty).
  void add_via_poses(const PhaseGrid& grid, const TrajectoryBatch& joints, CostBatch& out) const;

  PoseDmp dmp_;
  Robot robot_;
  Task task_;
  std::vector<ViaPose> via_poses_;
  Eigen::VectorXd ik_seed_, joint_goal_;
  IkOptions ik_;
};

}  // namespace pi2kcca
