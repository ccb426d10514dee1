#include "triangular_product.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "fixed_dofs.hpp"
#include "packets.hpp"

namespace pi2kcca::detail {
namespace {

// Where Eigen's triangular product is one panel of the kernels described in the header:
// 4-double packets in a 12 × 4 micro kernel, K ≤ 12 rows and k's not cut into blocks
// (Eigen's triangular products take their blocking with a k factor of 4), and column
// blocks, if any, whole multiples of the 4-column tiles.
bool same_sums_as_eigen(Eigen::Index k, Eigen::Index cols) {
  using Traits = Eigen::internal::gebp_traits<double, double>;
  if (!(kLanes == 4 && Traits::mr == 12 && Traits::nr == 4 && k >= 1 && k <= 12 && cols >= 1)) return false;
  Eigen::Index kc = k, mc = k, nc = cols;
  Eigen::internal::computeProductBlockingSizes<double, double, 4, Eigen::Index>(kc, mc, nc, 1);
  return kc >= k && mc >= k && (nc >= cols || nc % 4 == 0);
}

// Row i of L z for the columns of one lane each (a packet of the 4 columns of a whole tile,
// or a double for a column past the tiles), in the order the header describes. l is L
// (column-major, k × k), t[kk] row kk of z for those columns.
template <typename T, typename MultiplyAdd, typename Add>
T row_sum(const double* l, Eigen::Index k, Eigen::Index i, const T* t, bool in_order, bool single_last_row,
          MultiplyAdd&& multiply_add, Add&& add, T zero) {
  const auto term = [&](Eigen::Index kk, T sum) { return multiply_add(l[kk * k + i], t[kk], sum); };
  T sum = zero;
  Eigen::Index kk = 0;
  if (!in_order && single_last_row) {
    const Eigen::Index by_fours = k / 4 * 4;
    T part[4] = {zero, zero, zero, zero};
    for (; kk < by_fours && kk <= i; ++kk) part[kk % 4] = term(kk, part[kk % 4]);
    sum = add(add(part[0], part[1]), add(part[2], part[3]));
    kk = by_fours;
  } else if (!in_order) {
    const Eigen::Index by_eights = k / 8 * 8;
    T even = zero, odd = zero;
    for (; kk + 1 < by_eights && kk + 1 <= i; kk += 2) {
      even = term(kk, even);
      odd = term(kk + 1, odd);
    }
    if (kk < by_eights && kk <= i) even = term(kk, even), ++kk;
    sum = add(even, odd);
    kk = std::max(kk, by_eights);
  }
  for (; kk <= i; ++kk) sum = term(kk, sum);
  return add(sum, zero);
}

// Above 12 rows (pi2-coupled's 60 × 60 factor): up to 8 columns of z at a time, their rows
// in packets of 4 from the bottom up, in place (a packet's sums read z's rows at and above
// it only, which the packets after it do not change), each sum a chain of multiply-adds in
// k order in a register; in a packet's own 4 × 4 block of L the entries above the
// diagonal are left out. Eigen's product took 1.6 µs for 10 rollouts (its packing and
// blocking); this about half.
template <int C>
void large_product_columns(const double* l, Eigen::Index k, double* z, Eigen::Index stride) {
  using packets::Packet;
  using Lanes = long long __attribute__((vector_size(32)));
  const Lanes lane{0, 1, 2, 3};
  Eigen::Index i0 = k - 4;
  for (; i0 >= 0; i0 -= 4) {
    Packet sum[C];
    for (int c = 0; c < C; ++c) sum[c] = Packet{};
    for (Eigen::Index kk = 0; kk < i0; ++kk) {
      const Packet column = packets::load(l + kk * k + i0);
      for (int c = 0; c < C; ++c) sum[c] += column * z[kk + c * stride];
    }
    for (int j = 0; j < 4; ++j) {
      const Eigen::Index kk = i0 + j;
      const Packet loaded = packets::load(l + kk * k + i0);
      const Packet column = lane >= Lanes{j, j, j, j} ? loaded : Packet{};
      for (int c = 0; c < C; ++c) sum[c] += column * z[kk + c * stride];
    }
    for (int c = 0; c < C; ++c) packets::store(z + i0 + c * stride, sum[c]);
  }
  for (Eigen::Index i = i0 + 3; i >= 0; --i)  // the k mod 4 rows left at the top
    for (int c = 0; c < C; ++c) {
      double sum = 0.0;
      for (Eigen::Index kk = 0; kk <= i; ++kk) sum += l[kk * k + i] * z[kk + c * stride];
      z[i + c * stride] = sum;
    }
}

void large_lower_product(const Eigen::MatrixXd& lower, Eigen::Ref<Eigen::MatrixXd> z) {
  const Eigen::Index k = lower.rows(), cols = z.cols(), stride = z.outerStride();
  for (Eigen::Index c0 = 0; c0 < cols; c0 += 8) {
    double* block = z.data() + c0 * stride;
    switch (std::min<Eigen::Index>(8, cols - c0)) {
      case 8: large_product_columns<8>(lower.data(), k, block, stride); break;
      case 7: large_product_columns<7>(lower.data(), k, block, stride); break;
      case 6: large_product_columns<6>(lower.data(), k, block, stride); break;
      case 5: large_product_columns<5>(lower.data(), k, block, stride); break;
      case 4: large_product_columns<4>(lower.data(), k, block, stride); break;
      case 3: large_product_columns<3>(lower.data(), k, block, stride); break;
      case 2: large_product_columns<2>(lower.data(), k, block, stride); break;
      default: large_product_columns<1>(lower.data(), k, block, stride); break;
    }
  }
}

}  // namespace

void lower_triangular_product(const Eigen::MatrixXd& lower, Eigen::Ref<Eigen::MatrixXd> z) {
  const Eigen::Index k = lower.rows(), cols = z.cols();
  if (lower.cols() != k || z.rows() != k) {
    z = lower.triangularView<Eigen::Lower>() * z;  // (Eigen's own checks)
    return;
  }
  if (k > 12) {
    large_lower_product(lower, z);
    return;
  }
  if (!same_sums_as_eigen(k, cols)) {
    z = lower.triangularView<Eigen::Lower>() * z;
    return;
  }
  namespace simd = Eigen::internal;
  const Eigen::Index whole_rows = k >= 12 ? 12 : k >= 8 ? 8 : 0;  // Eigen's 12- and 8-row blocks
  const bool single_last_row = (k - whole_rows) % 2 == 1;
  const double* l = lower.data();
  const Eigen::Index stride = z.outerStride();
  // Whole 4-column tiles: the tile's rows as packets (lane q: column j + q), each lane the
  // same chain a double would be.
  Eigen::Index j = 0;
  for (; j + 4 <= cols; j += 4) {
    Packet t[12], result[12];
    double* tile = z.col(j).data();
    for (Eigen::Index kk = 0; kk < k; ++kk) t[kk] = simd::pgather<double, Packet>(tile + kk, stride);
    for (Eigen::Index i = 0; i < k; ++i)
      result[i] = row_sum(
          l, k, i, t, i < whole_rows, single_last_row && i == k - 1,
          [](double a, const Packet& b, const Packet& c) { return simd::pmadd(simd::pset1<Packet>(a), b, c); },
          [](const Packet& a, const Packet& b) { return simd::padd(a, b); }, simd::pset1<Packet>(0.0));
    for (Eigen::Index i = 0; i < k; ++i) simd::pscatter<double, Packet>(tile + i, result[i], stride);
  }
  // Columns past the tiles: every entry in order.
  for (; j < cols; ++j) {
    double* x = z.col(j).data();
    double column[12];
    std::copy(x, x + k, column);
    for (Eigen::Index i = 0; i < k; ++i)
      x[i] = row_sum(
          l, k, i, column, true, false, [](double a, double b, double c) { return std::fma(a, b, c); },
          [](double a, double b) { return a + b; }, 0.0);
  }
}

}  // namespace pi2kcca::detail
