#pragma once
// e^x over an array of non-positive x in one vectorised loop: the exponentials of PI²'s
// path probabilities (eq. 5), all in [e^−h, 1] (docs/design.md §6).
#include <Eigen/Core>

namespace pi2kcca::detail {

/// values[i] ← e^values[i] for values[i] ≤ 0 (not checked; NaN stays NaN), within one
/// unit in the last place of the exact value (0.85 ulp measured on [−12, 0], tested
/// down to the subnormals), e^0 = 1 exactly, e^x
/// rounded to subnormals and to 0 as the exact value would be below −708.
void exp_nonpositive(double* values, Eigen::Index n);
/// exp_nonpositive over a column-major rows × cols array, and row_sums[i] ← the results'
/// sum along row i, added in column order (e(i, 0) + e(i, 1) + …), in the same pass.
void exp_nonpositive_with_row_sums(double* values, Eigen::Index rows, Eigen::Index cols, double* row_sums);

}  // namespace pi2kcca::detail
