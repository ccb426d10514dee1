#pragma once
// Pivoted (incomplete) Cholesky factorisation of a symmetric positive semi-definite
// matrix: the low-rank factor behind the fast KCCA path.
#include <Eigen/Core>

namespace pi2kcca::detail {

/// Returns G (n × r) with A ≈ GGᵀ, choosing each next pivot as the largest remaining
/// diagonal entry. Stops once trace(A − GGᵀ) ≤ trace_tolerance (so ‖A − GGᵀ‖₂ is at most
/// that, the residual being positive semi-definite) or the largest remaining diagonal
/// entry is at rounding level, or r reaches max_rank. Cost O(n r²); A is read column by
/// column.
Eigen::MatrixXd pivoted_cholesky(const Eigen::MatrixXd& a, double trace_tolerance, Eigen::Index max_rank);

}  // namespace pi2kcca::detail
