#pragma once
// Private to the core: forward kinematics and the geometric Jacobian of a serial chain in
// one pass over its moving joints (docs/design.md §6), without KDL's solvers. The chain
// is re-expressed once, at construction, as a fixed transform before each moving joint
// whose frame is turned so that the joint's axis is its z axis; a revolute joint is then
// a plane rotation of two columns and a prismatic one a shift along the third. Fixed
// joints are folded into the transform of the next moving joint (or the tip).
#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <vector>

namespace pi2kcca::detail {

class ChainKinematics {
 public:
  using JointView = Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;
  using MatrixView = Eigen::Ref<Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

  /// Reads the chain's segments. Its joints must have KDL's default scale 1 and offset 0
  /// (urdf_chain builds them so), since KDL does not expose either.
  explicit ChainKinematics(const KDL::Chain& chain);
  /// A chain without joints (the tip is the base).
  ChainKinematics() = default;

  int n_joints() const { return static_cast<int>(joints_.size()); }
  /// Tip frame for joint values q (n_joints entries): rotation and position in the base.
  void tip_frame(const JointView& q, Eigen::Matrix3d& rotation, Eigen::Vector3d& position) const;
  /// Tool point (the tip frame's origin) for q.
  Eigen::Vector3d tip_position(const JointView& q) const;
  /// Geometric Jacobian (6 x n_joints) at the tool point in the base frame into `out`:
  /// revolute column [z × (p_tip − p_joint); z], prismatic column [z; 0]. Returns the
  /// tool point it refers to.
  Eigen::Vector3d jacobian(const JointView& q, MatrixView out) const;

 private:
  // A rigid transform x ↦ rotation·x + translation.
  struct Transform {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  };
  struct Joint {
    Transform before;  // from the previous joint's frame (or the base) to this joint's
    bool prismatic = false;
  };
  // Walks the joints: after the fixed transform of joint i, `at(i, rotation, position)`
  // sees that joint's frame before its own motion (its axis is rotation.col(2)); the
  // tip's fixed transform is left to the caller.
  template <typename AtJoint>
  void walk(const JointView& q, Eigen::Matrix3d& rotation, Eigen::Vector3d& position,
            AtJoint&& at) const;

  std::vector<Joint> joints_;
  Transform tip_;
};

}  // namespace pi2kcca::detail
