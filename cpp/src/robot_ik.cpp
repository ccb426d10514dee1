// Inverse kinematics: KDL's Levenberg–Marquardt solver, judged by its residual (never
// by its return code alone) and restarted from random joint vectors when it stalls.
#include <kdl/chainiksolverpos_lma.hpp>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "kdl_eigen.hpp"
#include "pi2kcca/checks.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/robot.hpp"
#include "robot_workspace.hpp"

namespace pi2kcca {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// A seed this close to the target (m, rad) is tried with Gauss-Newton steps alone first.
constexpr double kNearSeedPosition = 0.01;
constexpr double kNearSeedAngle = 0.1;

void check_options(const IkOptions& options) {
  require_positive(options.position_tolerance, "IkOptions::position_tolerance");
  require_positive(options.orientation_tolerance, "IkOptions::orientation_tolerance");
  if (options.max_iterations < 1) throw InvalidArgument("IkOptions::max_iterations must be >= 1");
  if (options.random_restarts < 0) throw InvalidArgument("IkOptions::random_restarts must be >= 0");
}

void check_pose(const Eigen::Matrix4d& pose) {
  require_finite(pose, "target pose");
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  const bool rigid = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
                     r.determinant() > 0 && pose.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1));
  if (!rigid) throw InvalidArgument("target pose is not a rigid transform (rotation and last row 0 0 0 1)");
}

// Rotary joints are equivalent modulo whole turns: move each into its limits where a
// whole number of turns does it (continuous joints into [-pi, pi]).
void turn_into_limits(const std::vector<JointType>& types, const JointLimits& limits,
                      Eigen::VectorXd& q) {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const JointType type = types[static_cast<std::size_t>(i)];
    if (type == JointType::Prismatic) continue;
    const double lower = type == JointType::Continuous ? -M_PI : limits.lower[i];
    const double upper = type == JointType::Continuous ? M_PI : limits.upper[i];
    if (q[i] < lower) q[i] += kTwoPi * std::ceil((lower - q[i]) / kTwoPi);
    if (q[i] > upper) q[i] -= kTwoPi * std::ceil((q[i] - upper) / kTwoPi);
  }
}

Eigen::VectorXd random_within_limits(const JointLimits& limits, std::mt19937_64& rng) {
  Eigen::VectorXd q(limits.lower.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const bool bounded = std::isfinite(limits.lower[i]) && std::isfinite(limits.upper[i]);
    std::uniform_real_distribution<double> draw(bounded ? limits.lower[i] : -M_PI,
                                                bounded ? limits.upper[i] : M_PI);
    q[i] = draw(rng);
  }
  return q;
}

// Error of the tip frame reached at q against the target, in the base frame: position
// difference (3) then the rotation vector of R_target R_reached^T (3), so that a step
// J dq = error moves towards the target. Unchecked: a diverged q gives a NaN error.
Eigen::Matrix<double, 6, 1> pose_error(const detail::ChainKinematics& kinematics,
                                       const Eigen::VectorXd& q, const Eigen::Matrix4d& target) {
  Eigen::Matrix3d reached_rotation;
  Eigen::Vector3d reached_position;
  kinematics.tip_frame(q, reached_rotation, reached_position);
  const Eigen::AngleAxisd rotation(target.topLeftCorner<3, 3>() * reached_rotation.transpose());
  Eigen::Matrix<double, 6, 1> error;
  error.head<3>() = target.topRightCorner<3, 1>() - reached_position;
  error.tail<3>() = rotation.angle() * rotation.axis();
  return error;
}

bool reached(const Eigen::Matrix<double, 6, 1>& error, bool position_only, const IkOptions& options) {
  return error.head<3>().norm() <= options.position_tolerance &&
         (position_only || error.tail<3>().norm() <= options.orientation_tolerance);
}

// KDL's frame difference (KDL::diff, Rotation::GetRot) rounds small rotations to zero
// (measured with KDL 1.5.1: zero for a true error of 5e-7 rad), so LMA alone stops short
// of tight orientation tolerances. A few Gauss-Newton steps on the exact error finish.
void refine(const Eigen::Matrix4d& target, bool position_only, const IkOptions& options,
            RobotWorkspace::Impl& ws, Eigen::VectorXd& q) {
  const Eigen::Index rows = position_only ? 3 : 6;
  for (int step = 0; step < 5; ++step) {
    const detail::ChainKinematics& kinematics = ws.model->kinematics;
    const Eigen::Matrix<double, 6, 1> error = pose_error(kinematics, q, target);
    if (reached(error, position_only, options)) return;
    kinematics.jacobian(q, ws.jacobian);
    q += ws.jacobian.topRows(rows).completeOrthogonalDecomposition().solve(error.head(rows));
  }
}

}  // namespace

Eigen::VectorXd Robot::ik_position(const Eigen::Vector3d& position, const Eigen::VectorXd& seed,
                                   const IkOptions& options) const {
  require_finite(position, "target position");
  Eigen::Matrix4d target = Eigen::Matrix4d::Identity();
  target.topRightCorner<3, 1>() = position;
  return solve_ik(target, true, seed, options);
}

Eigen::VectorXd Robot::ik_pose(const Eigen::Matrix4d& pose, const Eigen::VectorXd& seed,
                               const IkOptions& options) const {
  check_pose(pose);
  return solve_ik(pose, false, seed, options);
}

Eigen::VectorXd Robot::solve_ik(const Eigen::Matrix4d& target, bool position_only,
                                const Eigen::VectorXd& seed, const IkOptions& options) const {
  check_joint_vector(seed, "IK seed");
  check_options(options);
  // This thread's workspace: a solve per step of a trajectory must not copy the chain
  // each time.
  RobotWorkspace::Impl& ws = checked(thread_workspace());

  // A seed whose tool is already within kNearSeed of the target (a warm start from the
  // previous step of a trajectory) needs only the Gauss-Newton steps: try them before
  // LMA, which costs hundreds of iterations at tight tolerances. Farther seeds go to LMA
  // alone, as before, so configs' IK answers do not change.
  const Eigen::Matrix<double, 6, 1> seed_error = pose_error(model_->kinematics, seed, target);
  if (seed_error.head<3>().norm() < kNearSeedPosition &&
      (position_only || seed_error.tail<3>().norm() < kNearSeedAngle)) {
    Eigen::VectorXd near = seed;
    refine(target, position_only, options, ws, near);
    if (near.allFinite()) {
      turn_into_limits(model_->joint_types, model_->limits, near);
      if (reached(pose_error(model_->kinematics, near, target), position_only, options) && within_limits(near))
        return near;
    }
  }

  // Weights (1,1,1,0,0,0) leave the orientation free. LMA stops when the weighted
  // error twist is below eps, so eps is the tightest tolerance that matters.
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, (position_only ? 0 : 1), (position_only ? 0 : 1), (position_only ? 0 : 1);
  const double eps = position_only ? options.position_tolerance
                                   : std::min(options.position_tolerance, options.orientation_tolerance);
  KDL::ChainIkSolverPos_LMA solver(ws.chain, weights, eps, options.max_iterations);
  const KDL::Frame goal = detail::to_kdl_frame(target);

  std::mt19937_64 rng(options.restart_seed);
  KDL::JntArray start(ws.chain.getNrOfJoints()), solution(ws.chain.getNrOfJoints());
  double closest = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt <= options.random_restarts; ++attempt) {
    start.data = attempt == 0 ? seed : random_within_limits(model_->limits, rng);
    solver.CartToJnt(start, goal, solution);  // the residual below is the verdict
    Eigen::VectorXd q = solution.data;
    if (!q.allFinite()) continue;
    refine(target, position_only, options, ws, q);
    if (!q.allFinite()) continue;
    turn_into_limits(model_->joint_types, model_->limits, q);
    const Eigen::Matrix<double, 6, 1> error = pose_error(model_->kinematics, q, target);
    closest = std::min(closest, error.head<3>().norm());
    if (reached(error, position_only, options) && within_limits(q)) return q;
  }
  const Eigen::Vector3d p = target.topRightCorner<3, 1>();
  throw IkError("IK found no joint vector within limits reaching (" + std::to_string(p.x()) + ", " +
                std::to_string(p.y()) + ", " + std::to_string(p.z()) + ") in " +
                std::to_string(options.random_restarts + 1) + " solves (best tool point " +
                std::to_string(closest) + " m away)");
}

}  // namespace pi2kcca
