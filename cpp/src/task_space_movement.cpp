// Learning in task space: pose DMP rollouts → joints by IK per step → costs.
#include "pi2kcca/task_space_movement.hpp"

#include <cmath>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/quaternion.hpp"
#include "pi2kcca/task_space.hpp"

namespace pi2kcca {

IkOptions TaskSpaceMovement::default_ik() {
  IkOptions ik;
  ik.random_restarts = 0;
  return ik;
}

TaskSpaceMovement::TaskSpaceMovement(PoseDmp dmp, Robot robot, Task task, std::vector<ViaPose> via_poses,
                                     Eigen::VectorXd ik_seed, Eigen::VectorXd joint_goal, IkOptions ik)
    : dmp_(std::move(dmp)),
      robot_(std::move(robot)),
      task_(std::move(task)),
      via_poses_(std::move(via_poses)),
      ik_seed_(std::move(ik_seed)),
      joint_goal_(std::move(joint_goal)),
      ik_(ik) {
  require_shape(ik_seed_, robot_.n_joints(), 1, "ik_seed");
  require_finite(ik_seed_, "ik_seed");
  require_shape(joint_goal_, robot_.n_joints(), 1, "joint_goal");
  require_finite(joint_goal_, "joint_goal");
  for (size_t v = 0; v < via_poses_.size(); ++v) {
    ViaPose& via = via_poses_[v];
    const std::string name = "via_poses[" + std::to_string(v) + "]";
    require_positive(via.time, name + ".time");
    require_finite(via.position, name + ".position");
    if (!via.orientation.coeffs().allFinite() || via.orientation.norm() == 0.0)
      throw InvalidArgument(name + ".orientation must be a finite, non-zero quaternion");
    via.orientation.normalize();
    if (!(via.weight >= 0.0) || !std::isfinite(via.weight) || !(via.orientation_weight >= 0.0) ||
        !std::isfinite(via.orientation_weight))
      throw InvalidArgument(name + ": weight and orientation_weight must be >= 0 and finite");
  }
}

void TaskSpaceMovement::check(const PhaseGrid& grid) const {
  task_.check(robot_.n_joints(), grid);
  for (size_t v = 0; v < via_poses_.size(); ++v)
    if (!(via_poses_[v].time <= grid.time[grid.n_steps() - 1] + 0.5 * grid.dt))
      throw InvalidArgument("via_poses[" + std::to_string(v) + "].time = " + show(via_poses_[v].time) +
                            " s is after the end of the movement (" + show(grid.time[grid.n_steps() - 1]) + " s)");
}

void TaskSpaceMovement::follow(const PhaseGrid& grid, const PoseBatch& poses, int r, TrajectoryBatch& joints,
                               const std::string& label, std::vector<std::string>& notes) const {
  const PoseFollowing one = follow_poses(robot_, poses.position.position_of(r), poses.orientation.quaternion_of(r),
                                         grid.dt, ik_seed_, ik_);
  const Eigen::Index rows = robot_.n_joints(), first = static_cast<Eigen::Index>(r) * rows;
  joints.position.middleRows(first, rows) = one.joints.position;
  joints.velocity.middleRows(first, rows) = one.joints.velocity;
  joints.acceleration.middleRows(first, rows) = one.joints.acceleration;
  if (one.unreachable_steps > 0)
    notes.push_back(label + ": " + std::to_string(one.unreachable_steps) + " of " +
                    std::to_string(grid.n_steps()) + " steps held (the arm stops at the first unreachable one): " +
                    one.first_unreachable);
}

void TaskSpaceMovement::add_via_poses(const PhaseGrid& grid, const TrajectoryBatch& joints, CostBatch& out) const {
  const int joints_per = robot_.n_joints();
  for (const ViaPose& via : via_poses_) {
    // The step of the via time, rounded as the task's via-points are.
    const int n = static_cast<int>(std::lround(via.time / grid.dt));
    for (int r = 0; r < joints.n_rollouts; ++r) {
      const Eigen::Matrix4d frame =
          robot_.fk_frame(joints.position.block(static_cast<Eigen::Index>(r) * joints_per, n, joints_per, 1));
      const Eigen::Quaterniond orientation(Eigen::Matrix3d(frame.topLeftCorner<3, 3>()));
      const double angle = rotation_angle(orientation, via.orientation);
      // w_via·‖p(t_v) − p_v‖² + w_rot·θ², θ the angle of the relative rotation.
      const double c = via.weight * (frame.topRightCorner<3, 1>() - via.position).squaredNorm() +
                       via.orientation_weight * angle * angle;
      out.per_step(n, r) += c;
      out.terms(r, via_term) += c;
    }
  }
}

void TaskSpaceMovement::evaluate(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                                 CostBatch& out, std::vector<std::string>& notes) const {
  PoseBatch poses;
  dmp_.rollout_mixture(grid, mixture, poses);
  TrajectoryBatch joints;
  joints.resize(poses.n_rollouts(), robot_.n_joints(), grid.n_steps());
  for (int r = 0; r < poses.n_rollouts(); ++r) follow(grid, poses, r, joints, "rollout " + std::to_string(r), notes);
  trajectory_costs(grid, joints, out);
}

void TaskSpaceMovement::joint_rollout(const PhaseGrid& grid, const Eigen::MatrixXd& theta, TrajectoryBatch& out,
                                      std::vector<std::string>& notes) const {
  follow_noise_free(grid, theta.transpose() * grid.basis_t, out, notes);
}

void TaskSpaceMovement::noise_free_costs(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture,
                                         CostBatch& out, std::vector<std::string>& notes) const {
  TrajectoryBatch joints;
  follow_noise_free(grid, theta_mixture, joints, notes);
  trajectory_costs(grid, joints, out);
}

void TaskSpaceMovement::follow_noise_free(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture,
                                          TrajectoryBatch& out, std::vector<std::string>& notes) const {
  PoseBatch poses;
  dmp_.rollout_mixture(grid, theta_mixture, poses);
  out.resize(1, robot_.n_joints(), grid.n_steps());
  follow(grid, poses, 0, out, "the noise-free rollout", notes);
}

void TaskSpaceMovement::trajectory_costs(const PhaseGrid& grid, const TrajectoryBatch& joints, CostBatch& out) const {
  task_.evaluate(joints, grid, joint_goal_, out);
  add_via_poses(grid, joints, out);
}

}  // namespace pi2kcca
