// require_finite against std::isfinite entry by entry: ±inf and NaN (quiet, signalling, and
// with a sign) at every position of arrays whose lengths cover the vector loop's whole
// registers and remainders, in plain matrices and in expressions (a block, a transpose),
// and the finite numbers nearest to them (the largest, subnormals, −0) accepted.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/errors.hpp"

using namespace pi2kcca;

namespace {

bool accepted(const Eigen::MatrixXd& m) {
  try {
    require_finite(m, "m");
    return true;
  } catch (const InvalidArgument&) {
    return false;
  }
}

bool accepted_as_block(const Eigen::MatrixXd& m) {
  try {
    require_finite(m.transpose().topRows(m.cols()), "m");  // an expression, not plain storage
    return true;
  } catch (const InvalidArgument&) {
    return false;
  }
}

}  // namespace

TEST(RequireFinite, ThrowsExactlyWhenAnEntryIsInfOrNaN) {
  using limits = std::numeric_limits<double>;
  const std::vector<double> finite = {limits::max(), -limits::max(), limits::denorm_min(), -limits::min(), -0.0, 1.0};
  const std::vector<double> non_finite = {limits::infinity(), -limits::infinity(), limits::quiet_NaN(),
                                          -limits::quiet_NaN(), limits::signaling_NaN()};
  for (Eigen::Index n : {1, 2, 3, 4, 7, 8, 9, 15, 16, 17, 31, 33, 100}) {
    Eigen::MatrixXd m(n, 2);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = finite[static_cast<std::size_t>(i) % finite.size()];
    ASSERT_TRUE(accepted(m)) << n;
    ASSERT_TRUE(accepted_as_block(m)) << n;
    for (Eigen::Index i = 0; i < m.size(); ++i)
      for (double bad : non_finite) {
        Eigen::MatrixXd with_bad = m;
        with_bad.data()[i] = bad;
        ASSERT_FALSE(std::isfinite(with_bad.data()[i]));
        EXPECT_FALSE(accepted(with_bad)) << bad << " at " << i << " of " << m.size();
        EXPECT_FALSE(accepted_as_block(with_bad)) << bad << " at " << i << " of " << m.size();
      }
  }
  EXPECT_TRUE(accepted(Eigen::MatrixXd(0, 3)));
}

TEST(RequireFinite, NamesTheArgument) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(5);
  v[3] = std::nan("");
  try {
    require_finite(v, "the costs");
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "the costs contains NaN or inf");
  }
}
