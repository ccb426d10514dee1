// A batch of 10 UR5 rollouts of 500 steps in task space (pose DMP, then IK per step,
// warm-started from the previous step) against the same batch in joint space (a 6-DOF
// joint DMP), as the task-space skills cost per update (docs/design.md §6).
#include <cstdio>
#include <string>

#include "pi2kcca/pose_dmp.hpp"
#include "pi2kcca/task_space.hpp"
#include "timing.hpp"

int main() {
  using namespace pi2kcca;
  const int rollouts = 10, steps = 500;
  const double dt = 0.5 / (steps - 1);
  const Robot robot = Robot::from_urdf_file(std::string(PI2KCCA_ROBOTS_DIR) + "/ur5.urdf");
  Eigen::VectorXd a(6), b(6);
  a << 0.3, -1.2, 1.4, -1.5, -1.4, 0.2;
  b << 1.1, -0.8, 0.9, -1.9, -1.7, 0.9;
  const Eigen::MatrixXd joints = minimum_jerk(a, b, 0.5, dt);
  Eigen::MatrixXd positions(3, steps), quaternions(4, steps);
  for (int n = 0; n < steps; ++n) {
    const Eigen::Matrix4d frame = robot.fk_frame(joints.col(n));
    positions.col(n) = frame.topRightCorner<3, 1>();
    quaternions.col(n) = Eigen::Quaterniond(Eigen::Matrix3d(frame.topLeftCorner<3, 3>())).coeffs();
  }
  const PoseDmp pose = PoseDmp::fit(positions, quaternions, dt);
  const Dmp joint = Dmp::fit(joints, dt);
  const PhaseGrid grid = joint.grid(dt, steps);
  // Small perturbations of the fitted weights, as exploration would make them.
  const Eigen::MatrixXd noise = Eigen::MatrixXd::Random(pose.n_basis(), rollouts * 6);
  const Eigen::MatrixXd pose_weights = pose.weights().transpose().replicate(1, rollouts) + 0.5 * noise;
  const Eigen::MatrixXd joint_weights = joint.weights().transpose().replicate(1, rollouts) + 0.5 * noise;

  PoseBatch poses;
  const double pose_only = bench::best_seconds_per_call([&] { pose.rollout_batch(grid, pose_weights, poses); }, 200);
  IkOptions ik;
  ik.random_restarts = 0;  // warm starts alone: a failure would end the benchmark
  double checksum = 0.0;
  const double task_space = bench::best_seconds_per_call(
      [&] {
        pose.rollout_batch(grid, pose_weights, poses);
        for (int r = 0; r < rollouts; ++r)
          checksum += joints_along_poses(robot, poses.position.position_of(r), poses.orientation.quaternion_of(r),
                                         dt, a, ik)
                          .position(0, steps - 1);
      },
      3, 3);
  TrajectoryBatch joint_out;
  const double joint_space = bench::best_seconds_per_call([&] { joint.rollout_batch(grid, joint_weights, joint_out); }, 2000);
  std::printf("task_space_batch   10 UR5 rollouts x 500 steps, pose DMP + IK per step: %.2f ms per batch"
              " (pose DMP alone %.1f us, IK %.2f us per step)\n",
              task_space * 1e3, pose_only * 1e6, (task_space - pose_only) * 1e6 / (rollouts * steps));
  std::printf("joint_space_batch  10 UR5 rollouts x 500 steps, 6-DOF joint DMP: %.2f us per batch"
              " (task space costs %.0fx)\n",
              joint_space * 1e6, task_space / joint_space);
  std::printf("checksum %.6f\n", checksum + joint_out.position.sum());
  return 0;
}
