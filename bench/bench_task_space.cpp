// A batch of 10 UR5 rollouts of 500 steps in task space (pose DMP, then IK per step,
// warm-started from the previous step) against the same batch in joint space (a 6-DOF
// joint DMP), as the task-space skills cost per update (docs/design.md §6). Cases of the
// bench protocol (cases.hpp): task_space.cpp, pose_dmp.cpp, joint_space.cpp.
#include <optional>
#include <string>

#include "cases.hpp"
#include "pi2kcca/pose_dmp.hpp"
#include "pi2kcca/task_space.hpp"
#include "timing.hpp"

namespace {

using namespace pi2kcca;

constexpr int kRollouts = 10, kSteps = 500;

// A UR5 joint motion, the pose DMP fitted to its tool path, the joint DMP fitted to it,
// and small perturbations of both DMPs' weights, as exploration would make them.
struct Ur5Motion {
  Ur5Motion() : robot(Robot::from_urdf_file(std::string(PI2KCCA_ROBOTS_DIR) + "/ur5.urdf")) {
    start << 0.3, -1.2, 1.4, -1.5, -1.4, 0.2;
    Eigen::VectorXd end(6);
    end << 1.1, -0.8, 0.9, -1.9, -1.7, 0.9;
    const Eigen::MatrixXd joints = minimum_jerk(start, end, 0.5, dt);
    Eigen::MatrixXd positions(3, kSteps), quaternions(4, kSteps);
    for (int n = 0; n < kSteps; ++n) {
      const Eigen::Matrix4d frame = robot.fk_frame(joints.col(n));
      positions.col(n) = frame.topRightCorner<3, 1>();
      quaternions.col(n) = Eigen::Quaterniond(Eigen::Matrix3d(frame.topLeftCorner<3, 3>())).coeffs();
    }
    pose = PoseDmp::fit(positions, quaternions, dt);
    joint = Dmp::fit(joints, dt);
    const Eigen::MatrixXd noise = Eigen::MatrixXd::Random(pose->n_basis(), kRollouts * 6);
    pose_weights = pose->weights().transpose().replicate(1, kRollouts) + 0.5 * noise;
    joint_weights = joint->weights().transpose().replicate(1, kRollouts) + 0.5 * noise;
  }
  PhaseGrid grid() const { return joint->grid(dt, kSteps); }

  const double dt = 0.5 / (kSteps - 1);
  const Robot robot;
  Eigen::VectorXd start = Eigen::VectorXd(6);
  std::optional<PoseDmp> pose;
  std::optional<Dmp> joint;
  Eigen::MatrixXd pose_weights, joint_weights;
};

double task_space_seconds() {
  const Ur5Motion m;
  const PhaseGrid grid = m.grid();
  PoseBatch poses;
  IkOptions ik;
  ik.random_restarts = 0;  // warm starts alone: a failure would end the benchmark
  double checksum = 0.0;
  const double seconds = bench::best_seconds_per_call(
      [&] {
        m.pose->rollout_batch(grid, m.pose_weights, poses);
        for (int r = 0; r < kRollouts; ++r)
          checksum += joints_along_poses(m.robot, poses.position.position_of(r), poses.orientation.quaternion_of(r),
                                         m.dt, m.start, ik)
                          .position(0, kSteps - 1);
      },
      3, 3);
  bench::keep(checksum);
  return seconds;
}

double pose_dmp_seconds() {
  const Ur5Motion m;
  const PhaseGrid grid = m.grid();
  PoseBatch poses;
  const double seconds = bench::best_seconds_per_call([&] { m.pose->rollout_batch(grid, m.pose_weights, poses); }, 100, 5);
  bench::keep(poses.position.position.sum());
  return seconds;
}

double joint_space_seconds() {
  const Ur5Motion m;
  const PhaseGrid grid = m.grid();
  TrajectoryBatch out;
  const double seconds = bench::best_seconds_per_call([&] { m.joint->rollout_batch(grid, m.joint_weights, out); }, 1000, 5);
  bench::keep(out.position.sum());
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::run_cases(
      argc, argv,
      {{"task_space.cpp", "10 UR5 rollouts x 500 steps in task space: pose DMP + warm-started IK per step, s per batch",
        task_space_seconds},
       {"pose_dmp.cpp", "the pose DMP's 10 rollouts alone, s per batch", pose_dmp_seconds},
       {"joint_space.cpp", "10 UR5 rollouts x 500 steps of a 6-DOF joint DMP, s per batch", joint_space_seconds}});
}
