#pragma once
// Shared by the robot tests: the packaged URDFs and independent closed-form kinematics
// of the SCARA and the UR5 (written from docs/design.md §5, not from the URDFs).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "pi2kcca/robot.hpp"

namespace pi2kcca::test {

inline std::string robot_file(const std::string& name) {
  return std::string(PI2KCCA_ROBOTS_DIR) + "/" + name + ".urdf";
}
inline Robot scara() { return Robot::from_urdf_file(robot_file("scara")); }
inline Robot ur5() { return Robot::from_urdf_file(robot_file("ur5")); }

/// SCARA tool point: planar two-link arm, tool roll q3 about the vertical, lift q4 down.
inline Eigen::Vector3d scara_tool_point(const Eigen::Vector4d& q) {
  const double l1 = 0.10, l2 = 0.10;
  return {l1 * std::cos(q[0]) + l2 * std::cos(q[0] + q[1]),
          l1 * std::sin(q[0]) + l2 * std::sin(q[0] + q[1]), -q[3]};
}

/// UR5 tool frame as the product of standard DH transforms
/// A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
inline Eigen::Matrix4d ur5_dh_frame(const Eigen::VectorXd& q) {
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Matrix4d frame = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, a[i] * ct,  //
        st, ct * ca, -ct * sa, a[i] * st,   //
        0, sa, ca, d[i],                    //
        0, 0, 0, 1;
    frame = frame * A;
  }
  return frame;
}

/// Uniform random joint vector within [lower, upper] per entry (Eigen's Random is
/// uniform in [-1, 1]).
inline Eigen::VectorXd random_joints(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const Eigen::ArrayXd unit = (Eigen::ArrayXd::Random(lower.size()) + 1.0) / 2.0;
  return (lower.array() + unit * (upper - lower).array()).matrix();
}

}  // namespace pi2kcca::test
