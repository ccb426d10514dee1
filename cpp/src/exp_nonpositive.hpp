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
/// Below kLowestExponent e^x rounds to 0, as e^kLowestExponent does, and below
/// kLowestNormalExponent e^x is subnormal: exp_nonpositive first raises every argument
/// below the one to it, and takes the slower path of subnormal results only if one is
/// below the other.
inline constexpr double kLowestExponent = -746.0, kLowestNormalExponent = -708.0;

/// values[i] ← max(values[i], kLowestExponent); true if one is below kLowestNormalExponent.
bool raise_to_lowest(double* values, Eigen::Index n) noexcept;

/// Eq. 5's normalised exponentials of a column-major rows × cols array whose values are
/// already raised (raise_to_lowest, `subnormal` its answer): each e(i, j) as
/// exp_nonpositive gives it, then divided by its row's sum, as (e(i, 0) + e(i, 1) + …)
/// added in column order, by a product with that sum's inverse. In tiles of rows across
/// all the columns, so that the array is read and written once.
void exp_normalised_rows(double* values, Eigen::Index rows, Eigen::Index cols, bool subnormal) noexcept;

}  // namespace pi2kcca::detail
