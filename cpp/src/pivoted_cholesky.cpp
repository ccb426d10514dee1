// Pivoted Cholesky (Harbrecht, Peters & Schneider 2012, Algorithm 1), left-looking so
// each new column costs one matrix-vector product.
#include "pivoted_cholesky.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pi2kcca::detail {

Eigen::Index pivoted_cholesky(const Eigen::MatrixXd& a, double trace_tolerance, Eigen::Ref<Eigen::MatrixXd> g) {
  const Eigen::Index n = a.rows();
  Eigen::VectorXd residual = a.diagonal();
  // Below this a "pivot" is rounding noise (e.g. the centred kernels' null vector 1).
  const double rounding_floor =
      static_cast<double>(n) * std::numeric_limits<double>::epsilon() * residual.cwiseAbs().maxCoeff();
  const Eigen::Index max_rank = std::min(g.cols(), n);
  Eigen::VectorXd pivot_row(n);  // contiguous copy of G(i, 0:rank) for the product below
  Eigen::Index rank = 0;
  for (; rank < max_rank; ++rank) {
    if (residual.sum() <= trace_tolerance) break;
    Eigen::Index i = 0;
    const double pivot = residual.maxCoeff(&i);
    if (pivot <= rounding_floor) break;
    pivot_row.head(rank) = g.row(i).head(rank).transpose();
    auto column = g.col(rank);
    column = a.col(i);
    column.noalias() -= g.leftCols(rank) * pivot_row.head(rank);
    column /= std::sqrt(pivot);
    residual -= column.cwiseAbs2();
    residual = residual.cwiseMax(0.0);
    residual(i) = 0.0;
  }
  return rank;
}

}  // namespace pi2kcca::detail
