#include "basis_product.hpp"

#include "fixed_dofs.hpp"

namespace pi2kcca::detail {
namespace {

namespace simd = Eigen::internal;
using HalfPacket = simd::unpacket_traits<Packet>::half;  // two doubles where Packet has four

// Rows [i0, i0 + lanes·P) × columns [j0, j0 + Q) of C = Aᵀ B, in packets of type T
// (lanes doubles each): `packed` is Aᵀ (rows × k, its column kk the k-th weight of every
// row), B's column j starts at b + j·b_stride. With kSplit, even and odd k alternate
// between two accumulators over the first multiple of 8 k's, as Eigen's one-packet kernel
// (and its half-packet one, the same code on a half packet) does.
template <typename T, int P, int Q, bool kSplit>
[[gnu::always_inline]] inline void tile(const double* packed, Eigen::Index rows, const double* b, Eigen::Index b_stride,
                                        Eigen::Index depth, double* c, Eigen::Index c_stride, Eigen::Index i0,
                                        Eigen::Index j0) {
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
  Eigen::Index k = 0;
  if constexpr (kSplit) {
    for (; k + 8 <= depth; k += 8)
      for (int s = 0; s < 8; s += 2) {
        multiply_add(k + s, even);
        multiply_add(k + s + 1, odd);
      }
    for (int r = 0; r < P; ++r)
      for (int q = 0; q < Q; ++q) even[r][q] = simd::padd(even[r][q], odd[r][q]);
  }
  for (; k < depth; ++k) multiply_add(k, even);
  const T zero = simd::pset1<T>(0.0);
  for (int q = 0; q < Q; ++q)
    for (int r = 0; r < P; ++r)
      simd::pstoreu(c + (j0 + q) * c_stride + i0 + lanes * r, simd::padd(even[r][q], zero));
}

// Rows [i0, i0 + lanes·P) of C (column j at c + j·c_stride): four columns at a time, then
// one (those chains in order).
template <typename T, int P, bool kSplit>
void row_block(const double* packed, Eigen::Index rows, const double* b, Eigen::Index b_stride, Eigen::Index depth,
               Eigen::Index cols, double* c, Eigen::Index c_stride, Eigen::Index i0) {
  Eigen::Index j = 0;
  for (; j + 4 <= cols; j += 4) tile<T, P, 4, kSplit>(packed, rows, b, b_stride, depth, c, c_stride, i0, j);
  for (; j < cols; ++j) tile<T, P, 1, false>(packed, rows, b, b_stride, depth, c, c_stride, i0, j);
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

void transposed_product(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                        Eigen::MatrixXd& c, Eigen::Index zero_rows) {
  const Eigen::Index depth = a.rows(), rows = a.cols(), cols = b.cols();
  c.resize(rows + zero_rows, cols);
  c.bottomRows(zero_rows).setZero();
  if (!same_sums_as_eigen(rows, cols, depth) || b.rows() != depth) {
    // (Eigen's sums do not depend on the destination's stride.)
    c.topRows(rows).noalias() = a.transpose() * b;
    return;
  }
  const Eigen::MatrixXd packed = a.transpose();
  const double* p = packed.data();
  Eigen::Index i0 = 0;
  const double* bp = b.data();
  const Eigen::Index stride = b.outerStride(), c_stride = c.rows();
  for (; i0 + 12 <= rows; i0 += 12) row_block<Packet, 3, false>(p, rows, bp, stride, depth, cols, c.data(), c_stride, i0);
  if (i0 + 8 <= rows) row_block<Packet, 2, false>(p, rows, bp, stride, depth, cols, c.data(), c_stride, i0), i0 += 8;
  if (i0 + 4 <= rows) row_block<Packet, 1, true>(p, rows, bp, stride, depth, cols, c.data(), c_stride, i0), i0 += 4;
  // Two rows left (θ's mixture of a 6-DOF arm): Eigen's half-packet kernel.
  if (i0 + 2 <= rows) row_block<HalfPacket, 1, true>(p, rows, bp, stride, depth, cols, c.data(), c_stride, i0);
}

}  // namespace pi2kcca::detail
