// Task space to joints: IK per step, warm-started from the previous step.
#include "pi2kcca/task_space.hpp"

#include <Eigen/Geometry>
#include <sstream>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/quaternion.hpp"

namespace pi2kcca {

PoseFollowing follow_poses(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& positions,
                           const Eigen::Ref<const Eigen::MatrixXd>& quaternions, double dt,
                           const Eigen::VectorXd& seed, const IkOptions& options) {
  require_shape(positions, 3, -1, "positions");
  require_finite(positions, "positions");
  require_shape(quaternions, 4, positions.cols(), "quaternions");
  require_positive(dt, "dt");
  if (positions.cols() < 2) throw InvalidArgument("a pose trajectory needs at least 2 steps");
  const Eigen::MatrixXd q = continuous_quaternions(quaternions, "quaternions");
  const Eigen::Index steps = positions.cols();
  PoseFollowing out;
  out.joints.resize(1, robot.n_joints(), static_cast<int>(steps));
  Eigen::VectorXd previous = seed;
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  for (Eigen::Index n = 0; n < steps; ++n) {
    pose.topLeftCorner<3, 3>() = quaternion_at(q, n).toRotationMatrix();
    pose.topRightCorner<3, 1>() = positions.col(n);
    try {
      previous = robot.ik_pose(pose, previous, options);
    } catch (const IkError& e) {
      std::ostringstream where;
      where << "pose step " << n << " of " << steps << " (t = " << static_cast<double>(n) * dt
            << " s, position " << positions.col(n).transpose() << ", quaternion xyzw "
            << q.col(n).transpose() << ") is unreachable: " << e.what();
      out.first_unreachable = where.str();
      out.unreachable_steps = static_cast<int>(steps - n);
      // The arm stops: the last reachable joints (step 0: the seed) to the end.
      out.joints.position.rightCols(steps - n).colwise() = previous;
      break;
    }
    out.joints.position.col(n) = previous;
  }
  out.joints.velocity = finite_difference(out.joints.position, dt);
  out.joints.acceleration = finite_difference(out.joints.velocity, dt);
  return out;
}

TrajectoryBatch joints_along_poses(const Robot& robot, const Eigen::MatrixXd& positions,
                                   const Eigen::MatrixXd& quaternions, double dt,
                                   const Eigen::VectorXd& seed, const IkOptions& options) {
  PoseFollowing followed = follow_poses(robot, positions, quaternions, dt, seed, options);
  if (followed.unreachable_steps > 0) throw IkError(followed.first_unreachable);
  return std::move(followed.joints);
}

}  // namespace pi2kcca
