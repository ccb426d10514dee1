// Quaternion maps of the orientation DMP (Ude, Nemec, Petrič & Morimoto 2014, eqs. 17–19).
#include "pi2kcca/quaternion.hpp"

#include <cmath>
#include <string>

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

Eigen::Vector3d quaternion_log(const Eigen::Quaterniond& q) {
  // q and −q are one orientation: take the one with w ≥ 0, so that the angle is ≤ π.
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector3d v = sign * q.vec();
  const double s = v.norm();
  if (s == 0.0) return Eigen::Vector3d::Zero();
  // atan2 is accurate for small and for near-π angles alike (acos(w) is not near w = 1).
  return std::atan2(s, sign * q.w()) / s * v;
}

Eigen::Quaterniond quaternion_exp(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  // sin(‖v‖)/‖v‖ tends to 1; below 1e-8 its series 1 − ‖v‖²/6 is exact in doubles.
  const double sinc = angle < 1e-8 ? 1.0 : std::sin(angle) / angle;
  Eigen::Quaterniond q;
  q.w() = std::cos(angle);
  q.vec() = sinc * v;
  return q;
}

Eigen::Vector3d rotation_error(const Eigen::Quaterniond& goal, const Eigen::Quaterniond& current) {
  return 2.0 * quaternion_log(goal * current.conjugate());
}

double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return rotation_error(a, b).norm();
}

Eigen::MatrixXd continuous_quaternions(const Eigen::MatrixXd& quaternions, const std::string& what) {
  require_shape(quaternions, 4, -1, what);
  require_finite(quaternions, what);
  Eigen::MatrixXd q = quaternions;
  for (Eigen::Index n = 0; n < q.cols(); ++n) {
    const double norm = q.col(n).norm();
    if (norm == 0.0) throw InvalidArgument(what + ": quaternion " + std::to_string(n) + " is zero");
    q.col(n) /= norm;
    if (n > 0 && q.col(n).dot(q.col(n - 1)) < 0.0) q.col(n) = -q.col(n);
  }
  return q;
}

}  // namespace pi2kcca
