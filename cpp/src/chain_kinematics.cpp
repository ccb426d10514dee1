#include "chain_kinematics.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace pi2kcca::detail {
namespace {

bool is_prismatic(KDL::Joint::JointType type) {
  return type == KDL::Joint::TransAxis || type == KDL::Joint::TransX ||
         type == KDL::Joint::TransY || type == KDL::Joint::TransZ;
}

// A rotation whose third column is the unit vector `axis`. The helper axis is the
// coordinate axis after the largest component's, so a coordinate axis (the common case)
// gives a matrix of exact zeros and ones, and the identity for +z.
Eigen::Matrix3d frame_along(const Eigen::Vector3d& axis) {
  Eigen::Index largest = 0;
  axis.cwiseAbs().maxCoeff(&largest);
  const Eigen::Vector3d helper = Eigen::Vector3d::Unit((largest + 2) % 3);
  const Eigen::Vector3d x = helper.cross(axis).normalized();
  Eigen::Matrix3d frame;
  frame << x, axis.cross(x), axis;
  return frame;
}

}  // namespace

ChainKinematics::ChainKinematics(const KDL::Chain& chain) {
  // `pending` is the fixed transform from the last moving joint's frame (after its
  // motion) to the current segment's base. A KDL segment with joint origin o and unit
  // axis a is Trans(o)·Motion(a, q)·Trans(−o)·pose(0); with B a rotation taking z to a,
  // Motion(a, q) = B·Motion(z, q)·Bᵀ, so the joint contributes `pending`·Trans(o)·B
  // before its motion and Bᵀ·Trans(−o)·pose(0) after it.
  Transform pending;
  const auto then = [](const Transform& first, const Eigen::Matrix3d& rotation,
                       const Eigen::Vector3d& translation) {
    return Transform{first.rotation * rotation, first.translation + first.rotation * translation};
  };
  for (const KDL::Segment& segment : chain.segments) {
    const KDL::Frame rest = segment.pose(0.0);
    const Eigen::Matrix3d rest_rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rest.M.data);
    const Eigen::Vector3d rest_translation(rest.p.x(), rest.p.y(), rest.p.z());
    const KDL::Joint& joint = segment.getJoint();
    if (joint.getType() == KDL::Joint::Fixed) {
      pending = then(pending, rest_rotation, rest_translation);
      continue;
    }
    const KDL::Vector o = joint.JointOrigin(), a = joint.JointAxis();
    const Eigen::Vector3d origin(o.x(), o.y(), o.z());
    const Eigen::Matrix3d along = frame_along(Eigen::Vector3d(a.x(), a.y(), a.z()).normalized());
    joints_.push_back({then(pending, along, origin), is_prismatic(joint.getType())});
    pending = then(Transform{along.transpose(), -(along.transpose() * origin)}, rest_rotation,
                   rest_translation);
  }
  tip_ = pending;
}

template <typename AtJoint>
void ChainKinematics::walk(const JointView& q, Eigen::Matrix3d& rotation,
                           Eigen::Vector3d& position, AtJoint&& at) const {
  rotation.setIdentity();
  position.setZero();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& joint = joints_[i];
    position += rotation * joint.before.translation;
    rotation = rotation * joint.before.rotation;
    at(static_cast<Eigen::Index>(i), rotation, position);
    const double value = q[static_cast<Eigen::Index>(i)];
    if (joint.prismatic) {
      position += value * rotation.col(2);
    } else {
      // Rotation by `value` about the frame's z axis: only its x and y columns turn.
      const double c = std::cos(value), s = std::sin(value);
      const Eigen::Vector3d x = rotation.col(0);
      rotation.col(0) = c * x + s * rotation.col(1);
      rotation.col(1) = c * rotation.col(1) - s * x;
    }
  }
}

void ChainKinematics::tip_frame(const JointView& q, Eigen::Matrix3d& rotation,
                                Eigen::Vector3d& position) const {
  walk(q, rotation, position, [](Eigen::Index, const Eigen::Matrix3d&, const Eigen::Vector3d&) {});
  position += rotation * tip_.translation;
  rotation = rotation * tip_.rotation;
}

Eigen::Vector3d ChainKinematics::tip_position(const JointView& q) const {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d position;
  walk(q, rotation, position, [](Eigen::Index, const Eigen::Matrix3d&, const Eigen::Vector3d&) {});
  return position + rotation * tip_.translation;
}

Eigen::Vector3d ChainKinematics::jacobian(const JointView& q, MatrixView out) const {
  // The forward pass leaves each joint's position (a point on its axis) in the upper and
  // its axis in the lower half of the joint's column; the tool point then completes them.
  Eigen::Matrix3d rotation;
  Eigen::Vector3d position;
  walk(q, rotation, position, [&out](Eigen::Index i, const Eigen::Matrix3d& r, const Eigen::Vector3d& p) {
    out.col(i).head<3>() = p;
    out.col(i).tail<3>() = r.col(2);
  });
  const Eigen::Vector3d tool = position + rotation * tip_.translation;
  for (Eigen::Index i = 0; i < out.cols(); ++i) {
    const Eigen::Vector3d axis = out.col(i).tail<3>();
    if (joints_[static_cast<std::size_t>(i)].prismatic) {
      out.col(i).head<3>() = axis;
      out.col(i).tail<3>().setZero();
    } else {
      out.col(i).head<3>() = axis.cross(tool - out.col(i).head<3>());
    }
  }
  return tool;
}

}  // namespace pi2kcca::detail
