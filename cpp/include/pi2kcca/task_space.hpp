#pragma once
// From task space to joints: a tool pose trajectory (e.g. a PoseDmp rollout) becomes a
// joint trajectory through the robot's inverse kinematics, solved step by step from the
// previous step's joints, so the arm follows one IK branch.
#include <Eigen/Core>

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

}  // namespace pi2kcca
