#pragma once
// The Cholesky factor of pi2-coupled's joint covariance (60 × 60 on the UR5), which its
// exploration recomputes at every update for sampling (ε = L z): Eigen's LLT took about
// 6 µs there, blocking a matrix this small into panels of 8 columns; this one takes each
// pair of columns in one pass over the columns before them, their rows in vector
// registers (docs/design.md §6).
#include <Eigen/Core>

namespace pi2kcca::detail {

/// The lower Cholesky factor L of a symmetric positive definite matrix from its lower
/// triangle (A = L Lᵀ), into `lower` (resized to A's shape, zero above the diagonal).
/// Returns false, `lower` unspecified, where a pivot is not positive or not finite (A not
/// numerically positive definite, or not finite); throws InvalidArgument if A is not square.
bool lower_cholesky(const Eigen::MatrixXd& a, Eigen::MatrixXd& lower);

}  // namespace pi2kcca::detail
