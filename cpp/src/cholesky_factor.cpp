#include "cholesky_factor.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "packets.hpp"
#include "pi2kcca/errors.hpp"

namespace pi2kcca::detail {
namespace {

using packets::load;
using packets::Packet;
using packets::store;

constexpr Eigen::Index lanes = 4;

// Rows [i0, i0 + 4P) of columns j … j + C − 1 of A less the columns before them,
// A(:, j) − Σ_k<j L(:, k) L(j, k) (the left-looking form of A = LLᵀ): each row packet of
// L(:, k) is loaded once for the C columns, whose sums stay in registers along k.
template <int C, int P>
void subtract_earlier(double* w, Eigen::Index ld, Eigen::Index j, Eigen::Index i0, const double* const (&row)[C]) {
  Packet acc[C][P];
  for (int c = 0; c < C; ++c)
    for (int p = 0; p < P; ++p) acc[c][p] = load(w + (j + c) * ld + i0 + lanes * p);
  for (Eigen::Index k = 0; k < j; ++k) {
    const double* column = w + k * ld + i0;
    Packet x[P];
    for (int p = 0; p < P; ++p) x[p] = load(column + lanes * p);
    for (int c = 0; c < C; ++c)
      for (int p = 0; p < P; ++p) acc[c][p] -= row[c][k] * x[p];
  }
  for (int c = 0; c < C; ++c)
    for (int p = 0; p < P; ++p) store(w + (j + c) * ld + i0 + lanes * p, acc[c][p]);
}

// Rows from j, rounded down to a multiple of 4, to the end (the rows above j come out
// meaningless and are zeroed by the caller); the last n mod 4 one by one.
template <int C>
void subtract_earlier_rows(double* w, Eigen::Index n, Eigen::Index j, const double* const (&row)[C]) {
  const Eigen::Index whole = n & ~(lanes - 1);
  Eigen::Index i0 = j & ~(lanes - 1);
  for (; i0 + 4 * lanes <= whole; i0 += 4 * lanes) subtract_earlier<C, 4>(w, n, j, i0, row);
  switch ((whole - i0) / lanes) {
    case 3: subtract_earlier<C, 3>(w, n, j, i0, row); break;
    case 2: subtract_earlier<C, 2>(w, n, j, i0, row); break;
    case 1: subtract_earlier<C, 1>(w, n, j, i0, row); break;
    default: break;
  }
  for (Eigen::Index i = std::max(whole, j); i < n; ++i)
    for (int c = 0; c < C; ++c) {
      double acc = w[(j + c) * n + i];
      for (Eigen::Index k = 0; k < j; ++k) acc -= row[c][k] * w[k * n + i];
      w[(j + c) * n + i] = acc;
    }
}

// Column j of L from column j of A less the earlier columns (rows j on): false where the
// pivot is not positive or not finite.
bool finish_column(double* column, Eigen::Index n, Eigen::Index j) {
  if (!(column[j] > 0.0) || !std::isfinite(column[j])) return false;
  const double pivot = std::sqrt(column[j]), inverse = 1.0 / pivot;
  column[j] = pivot;
  for (Eigen::Index i = j + 1; i < n; ++i) column[i] *= inverse;
  return true;
}

}  // namespace

bool lower_cholesky(const Eigen::MatrixXd& a, Eigen::MatrixXd& lower) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n)
    throw InvalidArgument("a Cholesky factor needs a square matrix, got (" + std::to_string(n) + ", " +
                          std::to_string(a.cols()) + ")");
  lower = a;  // factored in place, column pair by column pair; the upper triangle zeroed as they go
  double* const w = lower.data();
  // L's rows j and j + 1 so far (their first j entries), contiguous; kept with the thread.
  thread_local std::vector<double> rows;
  rows.resize(static_cast<std::size_t>(2 * n));
  double* const r0 = rows.data();
  double* const r1 = r0 + n;
  for (Eigen::Index j = 0; j < n; j += 2) {
    double* column = w + j * n;
    for (Eigen::Index k = 0; k < j; ++k) r0[k] = w[k * n + j];
    if (j + 1 < n) {
      double* next = column + n;
      for (Eigen::Index k = 0; k < j; ++k) r1[k] = w[k * n + j + 1];
      const double* const pair[2] = {r0, r1};
      subtract_earlier_rows<2>(w, n, j, pair);
      if (!finish_column(column, n, j)) return false;
      // Column j + 1 less column j, now final.
      const double l = column[j + 1];
      for (Eigen::Index i = j + 1; i < n; ++i) next[i] -= column[i] * l;
      if (!finish_column(next, n, j + 1)) return false;
      for (Eigen::Index i = 0; i <= j; ++i) next[i] = 0.0;
    } else {
      const double* const one[1] = {r0};
      subtract_earlier_rows<1>(w, n, j, one);
      if (!finish_column(column, n, j)) return false;
    }
    for (Eigen::Index i = 0; i < j; ++i) column[i] = 0.0;
  }
  return true;
}

}  // namespace pi2kcca::detail
