#pragma once
// The entries in which two matrices of one shape differ by even one bit (so +0 and −0
// differ, and NaN equals only the same NaN): the measure of a "bit for bit" test.
#include <Eigen/Core>
#include <cstring>

namespace pi2kcca::testing {

inline long differing_bits(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  long count = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) count += std::memcmp(x.data() + i, y.data() + i, sizeof(double)) != 0;
  return count;
}

}  // namespace pi2kcca::testing
