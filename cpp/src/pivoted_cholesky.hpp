#pragma once
// Pivoted (incomplete) Cholesky factorisation of a symmetric positive semi-definite
// matrix: the low-rank factor behind the fast KCCA path.
#include <Eigen/Core>

namespace pi2kcca::detail {

/// Writes G (n × r) with A ≈ GGᵀ into the first r columns of `g` (n rows; r ≤ its
/// columns, the largest rank allowed) and returns r, choosing each next pivot as the
/// largest remaining diagonal entry. Stops once trace(A − GGᵀ) ≤ trace_tolerance (so
/// ‖A − GGᵀ‖₂ is at most that, the residual being positive semi-definite) or the largest
/// remaining diagonal entry is at rounding level, or r reaches g's columns. Cost O(n r²);
/// A is read column by column; g's other columns are left as they were.
Eigen::Index pivoted_cholesky(const Eigen::MatrixXd& a, double trace_tolerance, Eigen::Ref<Eigen::MatrixXd> g);

}  // namespace pi2kcca::detail
