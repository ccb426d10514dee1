#pragma once
// Unit quaternions as orientations (Ude, Nemec, Petrič & Morimoto 2014): the logarithmic
// and exponential maps between unit quaternions and rotation vectors, the angle between
// two orientations, and sign continuity along a sampled orientation trajectory.
//
// Convention: a quaternion in a matrix column or a 4-vector is (x, y, z, w), scalar last,
// as in Eigen's coeffs(), ROS geometry_msgs and SciPy.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace pi2kcca {

/// log(q) of a unit quaternion, as a 3-vector: θ/2 · axis for a rotation by θ about
/// `axis`. The quaternion's sign is chosen so that θ ∈ [0, π] (q and −q are the same
/// orientation), so 2·log(q) is the shortest rotation vector.
Eigen::Vector3d quaternion_log(const Eigen::Quaterniond& q);

/// exp(v) for a 3-vector v (a pure quaternion): the unit quaternion (v̂·sin‖v‖, cos‖v‖);
/// exp(log(q)) = ±q.
Eigen::Quaterniond quaternion_exp(const Eigen::Vector3d& v);

/// The rotation vector 2·log(goal · current⁻¹): the orientation error of Ude et al.'s
/// DMP, the shortest rotation that takes `current` to `goal`, in the base frame.
Eigen::Vector3d rotation_error(const Eigen::Quaterniond& goal, const Eigen::Quaterniond& current);

/// Angle (rad, in [0, π]) of the relative rotation between two orientations.
double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// A 4 × steps matrix of quaternion columns (x, y, z, w), each flipped in sign where
/// needed so that neighbours are never antipodal (q_n · q_{n−1} ≥ 0) and normalised.
/// Throws InvalidArgument for a wrong shape, NaN/inf or a zero column.
Eigen::MatrixXd continuous_quaternions(const Eigen::MatrixXd& quaternions, const std::string& what);

/// Column n of a (x, y, z, w) quaternion matrix as an Eigen quaternion.
inline Eigen::Quaterniond quaternion_at(const Eigen::MatrixXd& quaternions, Eigen::Index n) {
  return Eigen::Quaterniond(quaternions(3, n), quaternions(0, n), quaternions(1, n), quaternions(2, n));
}

}  // namespace pi2kcca
