#pragma once
// Private to the core: conversions between KDL frames and Eigen 4x4 transforms.
#include <Eigen/Core>
#include <kdl/frames.hpp>

namespace pi2kcca::detail {

inline Eigen::Matrix4d to_eigen(const KDL::Frame& frame) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = frame.M(r, c);
    m(r, 3) = frame.p(r);
  }
  return m;
}

inline KDL::Frame to_kdl_frame(const Eigen::Matrix4d& m) {
  return KDL::Frame(KDL::Rotation(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0),
                                  m(2, 1), m(2, 2)),
                    KDL::Vector(m(0, 3), m(1, 3), m(2, 3)));
}

}  // namespace pi2kcca::detail
