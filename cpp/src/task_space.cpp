// Task space to joints: IK per step, warm-started from the previous step.
#include "pi2kcca/task_space.hpp"

#include <Eigen/Geometry>
#include <sstream>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/quaternion.hpp"

namespace pi2kcca {

TrajectoryBatch joints_along_poses(const Robot& robot, const Eigen::MatrixXd& positions,
                                   const Eigen::MatrixXd& quaternions, double dt,
                                   const Eigen::VectorXd& seed, const IkOptions& options) {
  require_shape(positions, 3, -1, "positions");
  require_finite(positions, "positions");
  require_shape(quaternions, 4, positions.cols(), "quaternions");
  require_positive(dt, "dt");
  if (positions.cols() < 2) throw InvalidArgument("a pose trajectory needs at least 2 steps");
  const Eigen::MatrixXd q = continuous_quaternions(quaternions, "quaternions");
  const Eigen::Index steps = positions.cols();
  TrajectoryBatch out;
  out.resize(1, robot.n_joints(), static_cast<int>(steps));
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
      throw IkError(where.str());
    }
    out.position.col(n) = previous;
  }
  out.velocity = finite_difference(out.position, dt);
  out.acceleration = finite_difference(out.velocity, dt);
  return out;
}

}  // namespace pi2kcca
