#pragma once
// Private to the core: an Eigen 4x4 transform as a KDL frame (IK's target).
#include <Eigen/Core>
#include <kdl/frames.hpp>

namespace pi2kcca::detail {

inline KDL::Frame to_kdl_frame(const Eigen::Matrix4d& m) {
  return KDL::Frame(KDL::Rotation(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0),
                                  m(2, 1), m(2, 2)),
                    KDL::Vector(m(0, 3), m(1, 3), m(2, 3)));
}

}  // namespace pi2kcca::detail
