#pragma once
// From task space to joints: a tool pose trajectory (e.g. a PoseDmp rollout) becomes a
// joint trajectory through the robot's inverse kinematics, solved step by step from the
// previous step's joints, so the arm follows one IK branch.
#include <Eigen/Core>
#include <string>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/robot.hpp"

namespace pi2kcca {

/// Joint trajectory (one rollout of `robot.n_joints()` DOFs) whose tool frame follows the
/// poses: positions (3 × steps) and quaternions (4 × steps, x, y, z, w), sampled every dt.
/// Step 0 is solved from `seed`, every later step from the previous step's joints
/// (options.random_restarts applies to each step and may change the IK branch; 0 keeps
/// the warm start alone). Velocities and accelerations are finite differences.
/// Throws IkError naming the first unreachable step (its index, time and pose);
/// InvalidArgument for bad shapes.
TrajectoryBatch joints_along_poses(const Robot& robot, const Eigen::MatrixXd& positions,
                                   const Eigen::MatrixXd& quaternions, double dt,
                                   const Eigen::VectorXd& seed, const IkOptions& options = {});

/// What the arm does along poses it may not all reach: it follows them by IK as
/// joints_along_poses does until the first unreachable step, and from there stops, holding
/// the last reachable joints (step 0 unreachable: the seed) to the end.
struct PoseFollowing {
  TrajectoryBatch joints;        ///< one rollout; velocities, accelerations by finite differences
  int unreachable_steps = 0;     ///< steps held: from the first unreachable step to the end
  std::string first_unreachable; ///< that step (index, time, pose, IK's reason); empty if none
};

/// joints_along_poses that stops the arm at the first unreachable step instead of throwing.
PoseFollowing follow_poses(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& positions,
                           const Eigen::Ref<const Eigen::MatrixXd>& quaternions, double dt,
                           const Eigen::VectorXd& seed, const IkOptions& options = {});

}  // namespace pi2kcca
