#include "tridiagonal_eigenvectors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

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

// The k × n factors and the iterates x (k × n) and z (n × k) in storage kept with the
// thread for the next call (grown to the largest k·n seen): allocated per call, pi2-coupled's
// 60 × 60 clamps freed about 70 kB at the top of the heap at every update, and glibc gave
// it back to the system and faulted it in again at the next (docs/design.md §6).
struct Workspace {
  ShiftedFactors factors;
  Eigen::Map<Eigen::MatrixXd> x, z;
};

Workspace workspace(Eigen::Index k, Eigen::Index n) {
  thread_local std::vector<double> storage;
  const std::size_t block = static_cast<std::size_t>(k * n);
  if (storage.size() < 7 * block) storage.resize(7 * block);
  double* p = storage.data();
  const auto next = [&](Eigen::Index rows, Eigen::Index cols) {
    Eigen::Map<Eigen::MatrixXd> m(p, rows, cols);
    p += block;
    return m;
  };
  ShiftedFactors f{next(k, n), next(k, n), next(k, n), next(k, n), next(k, n)};
  Eigen::Map<Eigen::MatrixXd> x = next(k, n), z = next(n, k);
  return {f, x, z};
}

// A pivot below `tiny` (an exactly singular T − μI when μ is an eigenvalue of a split T)
// becomes ±tiny: a perturbation of T of the size of its rounding.
double guarded(double pivot, double tiny) { return std::abs(pivot) < tiny ? std::copysign(tiny, pivot) : pivot; }

// Into f, k × n arrays (column n − 1 of all but inverse_pivot is never read).
void factor(const Eigen::VectorXd& d, const Eigen::VectorXd& e, const Eigen::VectorXd& shifts, double tiny,
            ShiftedFactors& f) {
  const Eigen::Index n = d.size(), k = shifts.size();
  // The row being eliminated: its diagonal entry a and the one right of it, c.
  Eigen::VectorXd a = d[0] - shifts.array(), c = Eigen::VectorXd::Constant(k, n > 1 ? e[0] : 0.0);
  double* __restrict ap = a.data();
  double* __restrict cp = c.data();
  const double* __restrict mu = shifts.data();
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double below = e[i], next_diagonal = d[i + 1], next_off = i + 2 < n ? e[i + 1] : 0.0;
    double* __restrict inverse = f.inverse_pivot.col(i).data();
    double* __restrict u1 = f.upper1.col(i).data();
    double* __restrict u2 = f.upper2.col(i).data();
    double* __restrict m = f.multiplier.col(i).data();
    double* __restrict s = f.swapped.col(i).data();
    for (Eigen::Index j = 0; j < k; ++j) {
      const double aj = ap[j], cj = cp[j], dj = next_diagonal - mu[j];
      const bool swap = std::abs(aj) < std::abs(below);
      const double inv = 1.0 / guarded(swap ? below : aj, tiny);
      const double mj = (swap ? aj : below) * inv;
      const double first = swap ? dj : cj, second = swap ? next_off : 0.0;
      ap[j] = (swap ? cj : dj) - mj * first;
      cp[j] = (swap ? 0.0 : next_off) - mj * second;
      inverse[j] = inv;
      u1[j] = first;
      u2[j] = second;
      m[j] = mj;
      s[j] = swap ? 1.0 : 0.0;
    }
  }
  double* __restrict last = f.inverse_pivot.col(n - 1).data();
  for (Eigen::Index j = 0; j < k; ++j) last[j] = 1.0 / guarded(ap[j], tiny);
}

// x ← (T − μ_j I)⁻¹ x for each shift j (row j of the k × n x): P, L, then U.
void solve(const ShiftedFactors& f, Eigen::Map<Eigen::MatrixXd>& x) {
  const Eigen::Index k = x.rows(), n = x.cols();
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    double* __restrict xi = x.col(i).data();
    double* __restrict xn = x.col(i + 1).data();
    const double* __restrict m = f.multiplier.col(i).data();
    const double* __restrict s = f.swapped.col(i).data();
    for (Eigen::Index j = 0; j < k; ++j) {
      const bool swap = s[j] != 0.0;
      const double u = xi[j], v = xn[j], y = swap ? v : u;
      xi[j] = y;
      xn[j] = (swap ? u : v) - m[j] * y;
    }
  }
  x.col(n - 1).array() *= f.inverse_pivot.col(n - 1).array();
  for (Eigen::Index i = n - 2; i >= 0; --i) {
    double* __restrict xi = x.col(i).data();
    const double* __restrict x1 = x.col(i + 1).data();
    const double* __restrict x2 = i + 2 < n ? x.col(i + 2).data() : x1;  // upper2 is 0 there
    const double* __restrict inverse = f.inverse_pivot.col(i).data();
    const double* __restrict u1 = f.upper1.col(i).data();
    const double* __restrict u2 = f.upper2.col(i).data();
    for (Eigen::Index j = 0; j < k; ++j) xi[j] = (xi[j] - u1[j] * x1[j] - u2[j] * x2[j]) * inverse[j];
  }
}

// Fixed pseudo-random starts in [−1, 1) (splitmix64) for the k × n iterates x, entry i of
// shift j at j·n + i of a table computed once: different for every shift, so that equal
// eigenvalues of a split T get independent vectors of their eigenspace. The table's length
// is prime, so two shifts' starts coincide only for shifts 4099 apart.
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
  const std::size_t length = table.size();
  std::size_t index = 0;
  for (Eigen::Index j = 0; j < x.rows(); ++j)
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      x(j, i) = table[index];
      if (++index == length) index = 0;
    }
}

// Each column of z (unit vectors) made orthogonal to the columns before it in its group
// and normalised: modified Gram–Schmidt, repeated once where it cancelled more than 1 % of
// the column (vectors of one eigenspace, which start as independent random vectors of it;
// the columns of well-separated eigenvalues lose only about ε‖T‖/gap and pass once).
void orthonormalize(Eigen::Map<Eigen::MatrixXd>& z, Eigen::Index first, Eigen::Index end) {
  for (Eigen::Index j = first + 1; j < end; ++j) {
    for (int pass = 0; pass < 2; ++pass) {
      for (Eigen::Index i = first; i < j; ++i) z.col(j) -= z.col(i).dot(z.col(j)) * z.col(i);
      const double norm = z.col(j).norm();
      z.col(j) /= norm;
      if (norm > 0.99) break;
    }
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
  factor(diagonal, off_diagonal, shifts, eps * norm, w.factors);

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
  int after_convergence = 0;
  for (int solves = 0; after_convergence < 2; ++solves) {
    if (solves == max_solves)
      throw NumericalError("inverse iteration for " + std::to_string(k) + " eigenvectors of a " +
                           std::to_string(n) + " x " + std::to_string(n) + " tridiagonal did not converge");
    solve(f, x);
    const Eigen::VectorXd growth = x.cwiseAbs().rowwise().maxCoeff();
    if (!growth.allFinite())
      throw NumericalError("inverse iteration overflowed (" + std::to_string(n) + " x " + std::to_string(n) + ")");
    if (after_convergence > 0 || growth.minCoeff() >= needed) ++after_convergence;
    x = growth.cwiseInverse().asDiagonal() * x;
    if (!groups.empty()) {
      z = x.transpose();
      z.colwise().normalize();
      for (const auto& [first, end] : groups) orthonormalize(z, first, end);
      x = z.transpose();
    }
  }
  z = x.transpose();
  z.colwise().normalize();
  for (Eigen::Index j = 0; j < k; ++j) out.col(order[j]).head(n) = z.col(j);
  return out;
}

}  // namespace pi2kcca
