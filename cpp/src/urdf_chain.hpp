#pragma once
// Private to the core: the kinematic chain of a URDF model as KDL sees it. The
// conversion from urdfdom to KDL is the project's own (kdl_parser would pull in ROS).
#include <kdl/chain.hpp>
#include <string>
#include <vector>

#include "chain_kinematics.hpp"
#include "pi2kcca/robot.hpp"

namespace pi2kcca::detail {

/// A KDL chain from `base` to `tip` with the URDF facts of its moving joints, in
/// chain order (fixed joints are segments of the chain but have no entry here).
struct UrdfChain {
  KDL::Chain chain;
  std::string base;
  std::string tip;
  std::vector<std::string> joint_names;
  std::vector<JointType> joint_types;
  JointLimits limits;
  /// The chain's own forward pass (FK and Jacobian); KDL's solvers serve IK only.
  ChainKinematics kinematics;
};

/// Parses URDF text and extracts the chain; empty base/tip pick the defaults described
/// at Robot::from_urdf_file. `source` names the file or "URDF string" in messages.
/// Throws UrdfError.
UrdfChain chain_from_urdf(const std::string& xml, const std::string& base,
                          const std::string& tip, const std::string& source);

}  // namespace pi2kcca::detail
