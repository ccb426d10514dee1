#include "tridiagonal_eigenvectors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "fixed_dofs.hpp"
#include "packets.hpp"
#include "wide_vector_clones.hpp"
#include "pi2kcca/errors.hpp"

namespace pi2kcca {
namespace {

// LU factors with partial pivoting of T − μ_j I for all the shifts μ_j at once. Column i of
// each k × n array is elimination step i for every shift, so that a step is one loop over
// the shifts: each shift's elimination is a chain of dependent divisions, but the shifts'
// chains are independent and run side by side in vector registers. Row i of U holds
// 1/pivot, upper1 and upper2 on columns i, i + 1, i + 2 (upper2 is the fill-in of a row
// exchange); `swapped` (1 or 0) says whether step i exchanged rows i and i + 1, and
// `multiplier` is L's entry.
struct ShiftedFactors {
  Eigen::Map<Eigen::MatrixXd> inverse_pivot, upper1, upper2, multiplier, swapped;
};

// The k × n factors, the iterates x (k × n) and z (n × k) and the row being eliminated (two
// k-vectors) in storage kept with the thread for the next call (grown to the largest k·n
// seen): allocated per call, pi2-coupled's 60 × 60 clamps freed about 70 kB at the top of
// the heap at every update, and glibc gave it back to the system and faulted it in again at
// the next (docs/design.md §6).
struct Workspace {
  ShiftedFactors factors;
  Eigen::Map<Eigen::MatrixXd> x, z;
  double* row;  // 2k entries
};

Workspace workspace(Eigen::Index k, Eigen::Index n) {
  thread_local std::vector<double> storage;
  const std::size_t block = static_cast<std::size_t>(k * n), size = 7 * block + 2 * static_cast<std::size_t>(k);
  if (storage.size() < size) storage.resize(size);
  double* p = storage.data();
  const auto next = [&](Eigen::Index rows, Eigen::Index cols) {
    Eigen::Map<Eigen::MatrixXd> m(p, rows, cols);
    p += block;
    return m;
  };
  ShiftedFactors f{next(k, n), next(k, n), next(k, n), next(k, n), next(k, n)};
  Eigen::Map<Eigen::MatrixXd> x = next(k, n), z = next(n, k);
  return {f, x, z, p};
}

// A pivot below `tiny` (an exactly singular T − μI when μ is an eigenvalue of a split T)
// becomes ±tiny: a perturbation of T of the size of its rounding.
double guarded(double pivot, double tiny) { return std::abs(pivot) < tiny ? std::copysign(tiny, pivot) : pivot; }

}  // namespace

namespace detail {

// The elimination and the solve below are element by element across the shifts, each
// multiply-add explicit, so that they are compiled for AVX-512 too (wide_vector_clones.hpp;
// hence external linkage): the same bits in 8 lanes as in 4.

// Into the k × n arrays of ShiftedFactors (column n − 1 of all but inverse_pivot is never
// read); a and c (k entries each) are the row being eliminated: its diagonal entry and the
// one right of it.
PI2KCCA_WIDE_VECTOR_CLONES void factor_shifted(const double* __restrict d, const double* __restrict e, Eigen::Index n,
                                               const double* __restrict mu, Eigen::Index k, double tiny,
                                               double* __restrict a, double* __restrict c,
                                               double* __restrict inverse_pivot, double* __restrict upper1,
                                               double* __restrict upper2, double* __restrict multiplier,
                                               double* __restrict swapped) noexcept {
  for (Eigen::Index j = 0; j < k; ++j) {
    a[j] = d[0] - mu[j];
    c[j] = n > 1 ? e[0] : 0.0;
  }
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double below = e[i], next_diagonal = d[i + 1], next_off = i + 2 < n ? e[i + 1] : 0.0;
    double* __restrict inverse = inverse_pivot + i * k;
    double* __restrict u1 = upper1 + i * k;
    double* __restrict u2 = upper2 + i * k;
    double* __restrict m = multiplier + i * k;
    double* __restrict s = swapped + i * k;
    for (Eigen::Index j = 0; j < k; ++j) {
      const double aj = a[j], cj = c[j], dj = next_diagonal - mu[j];
      const bool swap = std::abs(aj) < std::abs(below);
      const double inv = 1.0 / guarded(swap ? below : aj, tiny);
      const double mj = (swap ? aj : below) * inv;
      const double first = swap ? dj : cj, second = swap ? next_off : 0.0;
      a[j] = multiply_add(-mj, first, swap ? cj : dj);
      c[j] = multiply_add(-mj, second, swap ? 0.0 : next_off);
      inverse[j] = inv;
      u1[j] = first;
      u2[j] = second;
      m[j] = mj;
      s[j] = swap ? 1.0 : 0.0;
    }
  }
  double* __restrict last = inverse_pivot + (n - 1) * k;
  for (Eigen::Index j = 0; j < k; ++j) last[j] = 1.0 / guarded(a[j], tiny);
}

// x ← (T − μ_j I)⁻¹ x for each shift j (row j of the k × n x): P, L, then U; `growth`
// (k entries) gets each new iterate's ∞-norm, NaN where it has one.
PI2KCCA_WIDE_VECTOR_CLONES void solve_shifted(const double* __restrict inverse_pivot, const double* __restrict upper1,
                                              const double* __restrict upper2, const double* __restrict multiplier,
                                              const double* __restrict swapped, Eigen::Index k, Eigen::Index n,
                                              double* __restrict x, double* __restrict growth) noexcept {
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    double* __restrict xi = x + i * k;
    double* __restrict xn = xi + k;
    const double* __restrict m = multiplier + i * k;
    const double* __restrict s = swapped + i * k;
    for (Eigen::Index j = 0; j < k; ++j) {
      const bool swap = s[j] != 0.0;
      const double u = xi[j], v = xn[j], y = swap ? v : u;
      xi[j] = y;
      xn[j] = multiply_add(-m[j], y, swap ? u : v);
    }
  }
  const double* __restrict last = inverse_pivot + (n - 1) * k;
  for (Eigen::Index j = 0; j < k; ++j) {
    x[(n - 1) * k + j] *= last[j];
    growth[j] = std::abs(x[(n - 1) * k + j]);
  }
  const auto larger = [](double g, double x) {
    const double a = std::abs(x);
    return a > g || a != a ? a : g;  // (a NaN stays)
  };
  for (Eigen::Index i = n - 2; i >= 0; --i) {
    double* __restrict xi = x + i * k;
    const double* __restrict x1 = xi + k;
    const double* __restrict x2 = i + 2 < n ? xi + 2 * k : x1;  // upper2 is 0 there
    const double* __restrict inverse = inverse_pivot + i * k;
    const double* __restrict u1 = upper1 + i * k;
    const double* __restrict u2 = upper2 + i * k;
    for (Eigen::Index j = 0; j < k; ++j) {
      xi[j] = multiply_add(-u2[j], x2[j], multiply_add(-u1[j], x1[j], xi[j])) * inverse[j];
      growth[j] = larger(growth[j], xi[j]);
    }
  }
}

}  // namespace detail

namespace {

void factor(const Eigen::VectorXd& d, const Eigen::VectorXd& e, const Eigen::VectorXd& shifts, double tiny,
            double* row, ShiftedFactors& f) {
  const Eigen::Index k = shifts.size();
  detail::factor_shifted(d.data(), e.data(), d.size(), shifts.data(), k, tiny, row, row + k, f.inverse_pivot.data(),
                         f.upper1.data(), f.upper2.data(), f.multiplier.data(), f.swapped.data());
}

void solve(const ShiftedFactors& f, Eigen::Map<Eigen::MatrixXd>& x, Eigen::VectorXd& growth) {
  detail::solve_shifted(f.inverse_pivot.data(), f.upper1.data(), f.upper2.data(), f.multiplier.data(),
                        f.swapped.data(), x.rows(), x.cols(), x.data(), growth.data());
}

// Fixed pseudo-random starts in [−1, 1) (splitmix64) for the k × n iterates x, entry i of
// shift j at i·k + j of a table computed once (x's own order, so that filling it is one
// pass): different for every shift, so that equal eigenvalues of a split T get independent
// vectors of their eigenspace. The table's length is prime, so two shifts' starts coincide
// only for shifts 4099 apart.
void fill_starts(Eigen::Map<Eigen::MatrixXd>& x) {
  static const std::vector<double> table = [] {
    std::vector<double> t(4099);
    for (std::uint64_t i = 0; i < t.size(); ++i) {
      std::uint64_t z = (i + 1) * 0x9e3779b97f4a7c15ULL;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      z ^= z >> 31;
      t[i] = static_cast<double>(z >> 11) * 0x1p-52 - 1.0;
    }
    return t;
  }();
  const std::size_t size = static_cast<std::size_t>(x.size());
  for (std::size_t done = 0; done < size;) {
    const std::size_t part = std::min(size - done, table.size());
    std::copy(table.begin(), table.begin() + static_cast<std::ptrdiff_t>(part), x.data() + done);
    done += part;
  }
}

// aᵀb over m entries, in two vector accumulators.
double dot(const double* a, const double* b, Eigen::Index m) {
  packets::Packet s0{}, s1{};
  Eigen::Index i = 0;
  for (; i + 8 <= m; i += 8) {
    s0 += packets::load(a + i) * packets::load(b + i);
    s1 += packets::load(a + i + 4) * packets::load(b + i + 4);
  }
  if (i + 4 <= m) {
    s0 += packets::load(a + i) * packets::load(b + i);
    i += 4;
  }
  const packets::Packet s = s0 + s1;
  double sum = (s[0] + s[1]) + (s[2] + s[3]);
  for (; i < m; ++i) sum += a[i] * b[i];
  return sum;
}

// a ← a/‖a‖ over m entries; returns ‖a‖.
double normalize(double* a, Eigen::Index m) {
  const double norm = std::sqrt(dot(a, a, m));
  for (Eigen::Index r = 0; r < m; ++r) a[r] /= norm;
  return norm;
}

// a ← a − (bᵀa) b over m entries.
void subtract_projection(double* __restrict a, const double* __restrict b, Eigen::Index m) {
  const double c = dot(b, a, m);
  for (Eigen::Index r = 0; r < m; ++r) a[r] -= c * b[r];
}

// The columns first … end − 1 of z (unit vectors) made orthonormal, each orthogonal to the
// ones before it: modified Gram–Schmidt, a column taken through once more where it cancelled
// more than 1 % (vectors of one eigenspace, which start as independent random vectors of
// it; the columns of well-separated eigenvalues lose only about ε‖T‖/gap and pass once).
// Each column, once final, is taken out of all the later ones (the same operations in the
// same order as column by column, but the later columns' projections independent of each
// other, so that they overlap instead of each waiting on the one before).
void orthonormalize(Eigen::Map<Eigen::MatrixXd>& z, Eigen::Index first, Eigen::Index end) {
  const Eigen::Index m = z.rows();
  for (Eigen::Index i = first; i < end; ++i) {
    double* zi = z.col(i).data();
    if (i > first && normalize(zi, m) <= 0.99) {
      for (Eigen::Index p = first; p < i; ++p) subtract_projection(zi, z.col(p).data(), m);
      normalize(zi, m);
    }
    for (Eigen::Index j = i + 1; j < end; ++j) subtract_projection(z.col(j).data(), zi, m);
  }
}

}  // namespace

Eigen::MatrixXd tridiagonal_eigenvectors(const Eigen::VectorXd& diagonal, const Eigen::VectorXd& off_diagonal,
                                         const std::vector<double>& values, Eigen::Index rows) {
  const Eigen::Index n = diagonal.size(), k = static_cast<Eigen::Index>(values.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(rows, k);
  if (k == 0) return out;
  // The shifts in increasing order, so that close eigenvalues are neighbours.
  std::vector<Eigen::Index> order(k);
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index p, Eigen::Index q) { return values[p] < values[q]; });
  Eigen::VectorXd shifts(k);
  for (Eigen::Index j = 0; j < k; ++j) shifts[j] = values[order[j]];
  double norm = 0.0;  // ‖T‖∞
  for (Eigen::Index i = 0; i < n; ++i)
    norm = std::max(norm, std::abs(diagonal[i]) + (i > 0 ? std::abs(off_diagonal[i - 1]) : 0.0) +
                              (i + 1 < n ? std::abs(off_diagonal[i]) : 0.0));
  norm = std::max(norm, std::numeric_limits<double>::min());
  constexpr double eps = std::numeric_limits<double>::epsilon();
  Workspace w = workspace(k, n);
  const ShiftedFactors& f = w.factors;
  factor(diagonal, off_diagonal, shifts, eps * norm, w.row, w.factors);

  // Eigenvectors of eigenvalues closer than 10⁻³‖T‖ lose orthogonality of about ε‖T‖/gap
  // to each other: within such runs of neighbours they are orthogonalised after every
  // solve (as LAPACK's dstein does), so that the solve after it removes what the
  // orthogonalisation amplified of the other eigenvectors' components.
  std::vector<std::pair<Eigen::Index, Eigen::Index>> groups;
  for (Eigen::Index first = 0, j = 1; j <= k; ++j)
    if (j == k || shifts[j] - shifts[j - 1] > 1e-3 * norm) {
      if (j - first > 1) groups.emplace_back(first, j);
      first = j;
    }
  Eigen::Map<Eigen::MatrixXd>& x = w.x;
  Eigen::Map<Eigen::MatrixXd>& z = w.z;
  fill_starts(x);
  // From a start x of ∞-norm at most 1 and 2-norm at most √n, the iterate y = (T − μI)⁻¹x
  // has residual ‖(T − μI) y/‖y‖‖ ≤ ‖x‖₂/‖y‖₂ ≤ √n/‖y‖∞: converged once
  // ‖y‖∞ ≥ √n/(64·n·ε·‖T‖). One more solve after the converging one refines the direction
  // to the accuracy of μ (as dstein).
  const double needed = std::sqrt(static_cast<double>(n)) / (64.0 * static_cast<double>(n) * eps * norm);
  constexpr int max_solves = 8;
  Eigen::VectorXd growth(k);
  int after_convergence = 0;
  for (int solves = 0; after_convergence < 2; ++solves) {
    if (solves == max_solves)
      throw NumericalError("inverse iteration for " + std::to_string(k) + " eigenvectors of a " +
                           std::to_string(n) + " x " + std::to_string(n) + " tridiagonal did not converge");
    solve(f, x, growth);
    if (!growth.allFinite())
      throw NumericalError("inverse iteration overflowed (" + std::to_string(n) + " x " + std::to_string(n) + ")");
    if (after_convergence > 0 || growth.minCoeff() >= needed) ++after_convergence;
    // The iterates as unit columns of z, the groups' orthonormalised; back into x for
    // another solve (after the last, z holds the eigenvectors). Without groups, the next
    // solve's start is the iterate scaled to ∞-norm 1 instead.
    if (groups.empty() && after_convergence < 2) {
      x = growth.cwiseInverse().asDiagonal() * x;
      continue;
    }
    z = x.transpose();
    for (Eigen::Index j = 0; j < k; ++j) normalize(z.col(j).data(), n);
    for (const auto& [first, end] : groups) orthonormalize(z, first, end);
    if (after_convergence < 2) x = z.transpose();
  }
  for (Eigen::Index j = 0; j < k; ++j) out.col(order[j]).head(n) = z.col(j);
  return out;
}

}  // namespace pi2kcca
