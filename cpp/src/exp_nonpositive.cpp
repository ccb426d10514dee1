#include "exp_nonpositive.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "wide_vector_clones.hpp"

namespace pi2kcca::detail {
namespace {

// Adding 1.5·2^52 rounds a double of magnitude below 2^51 to an integer k and leaves k in
// the low bits of the sum's significand.
constexpr double kShift = 0x1.8p52;

// 2^k (−1022 ≤ k ≤ 1023) from shifted = k + kShift: the low bits of shifted hold k, which
// plus the exponent bias, moved into the exponent field, is 2^k.
double power_of_two(double shifted) {
  std::uint64_t bits;
  std::memcpy(&bits, &shifted, sizeof bits);
  bits = (bits + 1023) << 52;
  double power;
  std::memcpy(&power, &bits, sizeof power);
  return power;
}

// e^x = 2^k e^r with k = round(x/ln 2) and r = x − k ln 2 (|r| ≤ ln 2 / 2), ln 2 in two
// parts so that k ln 2 is subtracted without rounding (Cody & Waite); e^r by its Taylor
// polynomial of degree 13 (remainder below 10⁻¹⁷ relative), each step a fused
// multiply-add. 2^k is one factor where every result is normal (x ≥ −708); below, 2^k =
// 2^(k−j)·2^j with j = round(k/2), both factors normal down to k = −1076, so that results
// in the subnormal range are rounded once, at the end. Where both apply they give the same
// bits (a product by a power of two is exact while it stays normal).
template <bool Subnormal>
[[gnu::always_inline]] inline double exp_of_clamped(double x) {
  constexpr double kLog2e = 0x1.71547652b82fep+0;
  constexpr double kLn2High = 0x1.62e42feep-1, kLn2Low = 0x1.a39ef35793c76p-33;
  constexpr double kInverseFactorials[] = {
      0x1.6124613a86d09p-33, 0x1.1eed8eff8d898p-29, 0x1.ae64567f544e4p-26, 0x1.27e4fb7789f5cp-22,
      0x1.71de3a556c734p-19, 0x1.a01a01a01a01ap-16, 0x1.a01a01a01a01ap-13, 0x1.6c16c16c16c17p-10,
      0x1.1111111111111p-7,  0x1.5555555555555p-5,  0x1.5555555555555p-3,  0.5,
      1.0,                   1.0};  // 1/13!, 1/12!, …, 1/1!, 1/0!
  const double shifted = std::fma(x, kLog2e, kShift);
  const double k = shifted - kShift;
  const double r = std::fma(-k, kLn2Low, std::fma(-k, kLn2High, x));
  double p = kInverseFactorials[0];
#pragma GCC unroll 16  // (a loop left would keep the exponentials' loops from being vectorised)
  for (int j = 1; j < 14; ++j) p = std::fma(p, r, kInverseFactorials[j]);
  if constexpr (Subnormal) {
    const double half = std::fma(k, 0.5, kShift);
    const double rest = (k - (half - kShift)) + kShift;
    return p * power_of_two(half) * power_of_two(rest);
  } else {
    return p * power_of_two(shifted);
  }
}

// The exponentials of a column-major rows × cols array in place, column by column.
template <bool Subnormal>
void exp_columns(double* values, Eigen::Index rows, Eigen::Index cols) {
  for (Eigen::Index j = 0; j < cols; ++j) {
    double* __restrict column = values + j * rows;
    for (Eigen::Index i = 0; i < rows; ++i) column[i] = exp_of_clamped<Subnormal>(column[i]);
  }
}

// Rows [i0, i0 + Rows) of exp_normalised_rows (Rows a compile-time count, so that a tile's
// row sums stay in registers; 0: `rows_in_tile` of them, through memory).
template <bool Subnormal, int Rows>
void exp_normalised_tile(double* values, Eigen::Index rows, Eigen::Index cols, Eigen::Index i0,
                         Eigen::Index rows_in_tile) {
  constexpr int kMaxTile = 8;
  const Eigen::Index m = Rows > 0 ? Rows : rows_in_tile;
  double sums[kMaxTile] = {};
  for (Eigen::Index j = 0; j < cols; ++j) {
    double* __restrict column = values + j * rows + i0;
    for (Eigen::Index i = 0; i < m; ++i) {
      const double e = exp_of_clamped<Subnormal>(column[i]);
      column[i] = e;
      sums[i] = j == 0 ? e : sums[i] + e;
    }
  }
  for (Eigen::Index i = 0; i < m; ++i) sums[i] = 1.0 / sums[i];
  for (Eigen::Index j = 0; j < cols; ++j) {
    double* __restrict column = values + j * rows + i0;
    for (Eigen::Index i = 0; i < m; ++i) column[i] *= sums[i];
  }
}

template <bool Subnormal>
void exp_normalised_tiles(double* values, Eigen::Index rows, Eigen::Index cols) {
  Eigen::Index i0 = 0;
  for (; i0 + 8 <= rows; i0 += 8) exp_normalised_tile<Subnormal, 8>(values, rows, cols, i0, 8);
  if (i0 < rows) exp_normalised_tile<Subnormal, 0>(values, rows, cols, i0, rows - i0);
}

}  // namespace

// Every argument is raised in one pass before the exponentials, whose loops, with a branch
// in them, would not be vectorised with their std::fma calls.
PI2KCCA_WIDE_VECTOR_CLONES bool raise_to_lowest(double* __restrict values, Eigen::Index n) noexcept {
  Eigen::Index subnormal = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v = values[i];
    values[i] = v < kLowestExponent ? kLowestExponent : v;
    subnormal += v < kLowestNormalExponent;  // (v below −708 is its raised value below −708)
  }
  return subnormal > 0;
}

PI2KCCA_WIDE_VECTOR_CLONES void exp_nonpositive(double* values, Eigen::Index n) {
  if (raise_to_lowest(values, n))
    exp_columns<true>(values, n, 1);
  else
    exp_columns<false>(values, n, 1);
}

PI2KCCA_WIDE_VECTOR_CLONES void exp_normalised_rows(double* values, Eigen::Index rows, Eigen::Index cols,
                                                      bool subnormal) noexcept {
  if (subnormal)
    exp_normalised_tiles<true>(values, rows, cols);
  else
    exp_normalised_tiles<false>(values, rows, cols);
}

}  // namespace pi2kcca::detail
