#include "basis_product.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "fixed_dofs.hpp"
#include "pi2kcca/errors.hpp"

namespace pi2kcca::detail {
namespace {

namespace simd = Eigen::internal;
using HalfPacket = simd::unpacket_traits<Packet>::half;  // two doubles where Packet has four

// The k's [first, end) of a group of B's columns outside which all of the group's entries
// are 0: the union of their supports (an empty one, 0 everywhere, adds nothing), within
// B's `depth` rows (a support that reaches beyond them covers them all, and is never
// read beyond them).
//
// Leaving out the terms of a 0 in B does not change an entry of C: a chain from +0 holds
// the same value with or without a term of exact value 0 (its sum is exact), a term of
// non-zero value rounds the same after a zero of either sign, and C = chain + 0 turns a
// zero of either sign into +0 (A's entries are finite: the callers check).
struct Window {
  Eigen::Index first, end;
};

Window group_window(const Eigen::Ref<const Eigen::Matrix2Xi>& support, Eigen::Index depth, Eigen::Index j0,
                    Eigen::Index columns) {
  Window w{0, 0};
  for (Eigen::Index j = j0; j < j0 + columns; ++j) {
    const Eigen::Index first = std::max<Eigen::Index>(support(0, j), 0);
    const Eigen::Index end = std::min<Eigen::Index>(support(1, j), depth);
    if (first >= end) continue;
    w = w.first < w.end ? Window{std::min(w.first, first), std::max(w.end, end)} : Window{first, end};
  }
  return w;
}

// Rows [i0, i0 + lanes·P) × columns [j0, j0 + Q) of C = Aᵀ B, in packets of type T
// (lanes doubles each), over the k's of the columns' window: `packed` is Aᵀ (rows × k,
// its column kk the k-th weight of every row), B's column j starts at b + j·b_stride.
// With kSplit, even and odd k alternate between two accumulators over the first multiple
// of 8 k's, as Eigen's one-packet kernel (and its half-packet one, the same code on a
// half packet) does; those k's are all taken (zeros among them change nothing either),
// the window applies beyond them.
template <typename T, int P, int Q, bool kSplit>
[[gnu::always_inline]] inline void tile(const double* packed, Eigen::Index rows, const double* b, Eigen::Index b_stride,
                                        Eigen::Index depth, Window window, double* c, Eigen::Index c_stride,
                                        Eigen::Index i0, Eigen::Index j0) {
  constexpr int lanes = simd::unpacket_traits<T>::size;
  T even[P][Q], odd[P][Q];
  for (int r = 0; r < P; ++r)
    for (int q = 0; q < Q; ++q) even[r][q] = odd[r][q] = simd::pset1<T>(0.0);
  const auto multiply_add = [&](Eigen::Index k, T(&acc)[P][Q]) {
    T weights[P];
    for (int r = 0; r < P; ++r) weights[r] = simd::ploadu<T>(packed + k * rows + i0 + lanes * r);
    for (int q = 0; q < Q; ++q) {
      const T basis = simd::pset1<T>(b[(j0 + q) * b_stride + k]);
      for (int r = 0; r < P; ++r) acc[r][q] = simd::pmadd(weights[r], basis, acc[r][q]);
    }
  };
  Eigen::Index k = window.first;
  if constexpr (kSplit) {
    // Whole: cut to the window, these short kernels (4 and 2 rows) lost more to the
    // branches around the alternation than the skipped terms saved (θ's 6-row product
    // took 20 % more instructions).
    for (k = 0; k + 8 <= depth; k += 8)
      for (int s = 0; s < 8; s += 2) {
        multiply_add(k + s, even);
        multiply_add(k + s + 1, odd);
      }
    for (int r = 0; r < P; ++r)
      for (int q = 0; q < Q; ++q) even[r][q] = simd::padd(even[r][q], odd[r][q]);
    k = std::max(k, window.first);
  }
  for (; k < window.end; ++k) multiply_add(k, even);
  const T zero = simd::pset1<T>(0.0);
  for (int q = 0; q < Q; ++q)
    for (int r = 0; r < P; ++r)
      simd::pstoreu(c + (j0 + q) * c_stride + i0 + lanes * r, simd::padd(even[r][q], zero));
}

// Rows [i0, i0 + lanes·P) of C (column j at c + j·c_stride): four columns at a time, then
// one (those chains in order); `windows` holds each group's window in that order.
template <typename T, int P, bool kSplit>
void row_block(const double* packed, Eigen::Index rows, const double* b, Eigen::Index b_stride, Eigen::Index depth,
               const std::vector<Window>& windows, Eigen::Index cols, double* c, Eigen::Index c_stride,
               Eigen::Index i0) {
  Eigen::Index j = 0;
  auto window = windows.begin();
  for (; j + 4 <= cols; j += 4)
    tile<T, P, 4, kSplit>(packed, rows, b, b_stride, depth, *window++, c, c_stride, i0, j);
  for (; j < cols; ++j) tile<T, P, 1, false>(packed, rows, b, b_stride, depth, *window++, c, c_stride, i0, j);
}

// Where Eigen's product is the general one (a matrix, not a matrix-vector or the
// coefficient-wise small product, which sum otherwise) with the kernel above: 4-double
// packets in its 12 × 4 micro kernel (with FMA; without, its blocks are 8 rows), k not
// cut into blocks (each entry one chain; Eigen cuts at a depth set by the cache sizes),
// and row and column blocks, if any, whole multiples of that kernel's.
bool same_sums_as_eigen(Eigen::Index rows, Eigen::Index cols, Eigen::Index depth) {
  using Traits = simd::gebp_traits<double, double>;
  if (!(kLanes == 4 && Traits::mr == 12 && Traits::nr == 4)) return false;
  if (!(rows % 2 == 0 && rows >= 2 && cols >= 2 && depth >= 1 && rows + cols + depth >= 20)) return false;
  Eigen::Index kc = depth, mc = rows, nc = cols;
  simd::computeProductBlockingSizes<double, double, 1, Eigen::Index>(kc, mc, nc, 1);
  return kc >= depth && (mc >= rows || mc % 12 == 0) && (nc >= cols || nc % 4 == 0);
}

}  // namespace

Eigen::Matrix2Xi column_support(const Eigen::Ref<const Eigen::MatrixXd>& b) {
  Eigen::Matrix2Xi support(2, b.cols());
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    Eigen::Index first = 0, end = b.rows();
    while (first < end && b(first, j) == 0.0) ++first;
    while (end > first && b(end - 1, j) == 0.0) --end;
    if (first == end) first = end = 0;
    support.col(j) << static_cast<int>(first), static_cast<int>(end);
  }
  return support;
}

void transposed_product(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                        const Eigen::Ref<const Eigen::Matrix2Xi>& support, Eigen::MatrixXd& c, Eigen::Index zero_rows) {
  const Eigen::Index depth = a.rows(), rows = a.cols(), cols = b.cols();
  if (support.cols() != cols)
    throw InvalidArgument("basis product: the support has " + std::to_string(support.cols()) + " columns, B " +
                          std::to_string(cols));
  c.resize(rows + zero_rows, cols);
  if (zero_rows > 0) c.bottomRows(zero_rows).setZero();  // (a block of no rows still walks every column)
  if (!same_sums_as_eigen(rows, cols, depth) || b.rows() != depth) {
    // (Eigen's sums do not depend on the destination's stride.)
    c.topRows(rows).noalias() = a.transpose() * b;
    return;
  }
  const Eigen::MatrixXd packed = a.transpose();
  const double* p = packed.data();
  const double* bp = b.data();
  const Eigen::Index stride = b.outerStride(), c_stride = c.rows();
  // The column groups' windows, once for every row block.
  std::vector<Window> windows(static_cast<std::size_t>(cols / 4 + cols % 4));
  auto window = windows.begin();
  Eigen::Index j = 0;
  for (; j + 4 <= cols; j += 4) *window++ = group_window(support, depth, j, 4);
  for (; j < cols; ++j) *window++ = group_window(support, depth, j, 1);
  Eigen::Index i0 = 0;
  for (; i0 + 12 <= rows; i0 += 12)
    row_block<Packet, 3, false>(p, rows, bp, stride, depth, windows, cols, c.data(), c_stride, i0);
  if (i0 + 8 <= rows)
    row_block<Packet, 2, false>(p, rows, bp, stride, depth, windows, cols, c.data(), c_stride, i0), i0 += 8;
  if (i0 + 4 <= rows)
    row_block<Packet, 1, true>(p, rows, bp, stride, depth, windows, cols, c.data(), c_stride, i0), i0 += 4;
  // Two rows left (θ's mixture of a 6-DOF arm): Eigen's half-packet kernel.
  if (i0 + 2 <= rows)
    row_block<HalfPacket, 1, true>(p, rows, bp, stride, depth, windows, cols, c.data(), c_stride, i0);
}

}  // namespace pi2kcca::detail
