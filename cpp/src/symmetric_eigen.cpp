#include "pi2kcca/symmetric_eigen.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pi2kcca/errors.hpp"
#include "tridiagonal_eigenvectors.hpp"

namespace pi2kcca {
namespace {

// A vector of m doubles in place.
Eigen::Map<const Eigen::VectorXd> column(const double* data, Eigen::Index m) { return {data, m}; }

// The column loops below start at a row index divisible by 4 (the first row the step
// needs, rounded down) and run to the end of columns padded with zero rows to a multiple
// of 4, with the vectors zero in the rows added: every loop's length is then a multiple
// of 4, without the scalar remainder loops that at these lengths cost about as much as
// the arithmetic.
Eigen::Index aligned_start(Eigen::Index first) { return first & ~Eigen::Index(3); }

// Σ_i a_i b_i over a length divisible by 4, in four partial sums (one vector register).
double dot4(const double* __restrict a, const double* __restrict b, Eigen::Index length) {
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  for (Eigen::Index i = 0; i < length; i += 4)
    for (int l = 0; l < 4; ++l) s[l] += a[i + l] * b[i + l];
  return (s[0] + s[1]) + (s[2] + s[3]);
}

// Householder reduction A = Q T Qᵀ (GVL 8.3.1). Step k reflects A(k+1:, k) onto α e₁ with
// H = I − β v vᵀ and updates the trailing block as A ← A − v wᵀ − w vᵀ with p = β A v,
// w = p − (β pᵀv / 2) v, on both triangles (the rows added above the block are entries
// above the diagonal that no later step reads). v is kept in A(k+1:, k), β in `beta`.
void tridiagonalize(Eigen::MatrixXd& a, Eigen::VectorXd& diag, Eigen::VectorXd& sub, Eigen::VectorXd& beta) {
  const Eigen::Index n = a.cols(), rows = a.rows();
  Eigen::VectorXd vbuf = Eigen::VectorXd::Zero(rows), p(rows), w = Eigen::VectorXd::Zero(rows);
  for (Eigen::Index k = 0; k + 2 < n; ++k) {
    const Eigen::Index m = n - k - 1, start = aligned_start(k + 1);
    double* v = a.col(k).data() + k + 1;
    const double norm = std::sqrt(column(v, m).squaredNorm());
    if (norm == 0.0) {
      beta[k] = 0.0;
      sub[k] = 0.0;
      continue;
    }
    const double alpha = v[0] > 0.0 ? -norm : norm;
    // vᵀv = 2‖x‖(‖x‖ + |x₀|) for v = x − α e₁.
    const double b = 1.0 / (norm * (norm + std::abs(v[0])));
    beta[k] = b;
    v[0] -= alpha;
    sub[k] = alpha;
    double* __restrict vp = vbuf.data();
    double* __restrict pp = p.data();
    double* __restrict wp = w.data();
    for (Eigen::Index i = start; i <= k; ++i) vp[i] = wp[i] = 0.0;
    for (Eigen::Index i = k + 1; i < n; ++i) vp[i] = a(i, k);
    // p = β A v, column by column.
    for (Eigen::Index i = start; i < rows; ++i) pp[i] = 0.0;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      const double* __restrict col = a.col(j).data();
      const double vj = b * vp[j];
      for (Eigen::Index i = start; i < rows; i += 4)
        for (int l = 0; l < 4; ++l) pp[i + l] += col[i + l] * vj;
    }
    const double half = 0.5 * b * column(pp + k + 1, m).dot(column(v, m));
    for (Eigen::Index i = k + 1; i < n; ++i) wp[i] = pp[i] - half * vp[i];
    for (Eigen::Index j = k + 1; j < n; ++j) {
      double* __restrict col = a.col(j).data();
      const double wj = wp[j], vj = vp[j];
      for (Eigen::Index i = start; i < rows; i += 4)
        for (int l = 0; l < 4; ++l) col[i + l] -= wj * vp[i + l] + vj * wp[i + l];
    }
  }
  diag = a.diagonal();
  if (n >= 2) sub[n - 2] = a(n - 1, n - 2);
}

// X ← Q X = H₀ H₁ … H_{n−3} X (the last reflector first), column by column: each column
// gets −β (vᵀx) v from each reflector. X has the padded rows, zero.
void apply_reflectors(const Eigen::MatrixXd& a, const Eigen::VectorXd& beta, Eigen::MatrixXd& x) {
  const Eigen::Index n = a.cols(), rows = a.rows();
  Eigen::VectorXd vbuf = Eigen::VectorXd::Zero(rows);
  for (Eigen::Index k = n - 3; k >= 0; --k) {
    if (beta[k] == 0.0) continue;
    const Eigen::Index start = aligned_start(k + 1), length = rows - start;
    double* __restrict vp = vbuf.data();
    for (Eigen::Index i = start; i <= k; ++i) vp[i] = 0.0;
    for (Eigen::Index i = k + 1; i < n; ++i) vp[i] = a(i, k);
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      double* __restrict col = x.col(j).data() + start;
      const double y = beta[k] * dot4(vp + start, col, length);
      for (Eigen::Index i = 0; i < length; ++i) col[i] -= y * vp[start + i];
    }
  }
}

// A QR step's bulge being chased down the unreduced block [lo, hi] of T (GVL 8.3.2,
// eigenvalues only): the next rotation, on (k, k+1), turns the bulge z against x. It also
// carries d[k] and e[k], which the rotation before wrote, so that its chain of dependent
// operations never waits for a store to be read back.
struct Bulge {
  Eigen::Index k;
  double x, z, z2, dk, ek;
};

Bulge start_step(const Eigen::VectorXd& d, const Eigen::VectorXd& e, Eigen::Index lo, double shift) {
  return {lo, d[lo] - shift, e[lo], e[lo] * e[lo], d[lo], e[lo]};
}

// One rotation G on (k, k+1) with c = x/r, s = −z/r (r = √(x² + z²)): T ← Gᵀ T G moves the
// bulge one row down. The rotations form a chain, so T's entries are updated from x², xz,
// z² and q = 1/r² (c² = x²q, cs = −xzq, s² = z²q) and the next bulge's square from z²
// too: along the chain one division per rotation, the square root (for the next bulge and
// the new off-diagonal entry) beside it. False once the step is done. Inlined, so that two
// steps' chains interleave in qr_steps.
[[gnu::always_inline]] inline bool chase(double* __restrict d, double* __restrict e, Eigen::Index lo, Eigen::Index hi,
                                         Bulge& b) {
  const Eigen::Index k = b.k;
  if (k >= hi || b.z == 0.0) return false;
  double x = b.x, z = b.z, z2 = b.z2;
  // x, z scaled by a power of two where their squares would underflow (c, s, c², cs and
  // s² do not change; r does, hence `unscale`).
  double unscale = 1.0;
  if (std::abs(x) + std::abs(z) < 1e-140) {
    x *= 0x1p500;
    z *= 0x1p500;
    z2 = z * z;
    unscale = 0x1p-500;
  }
  const double x2 = x * x, xz = x * z, r2 = x2 + z2;
  const double inv_r2 = 1.0 / r2, r = std::sqrt(r2), inv_r = r * inv_r2;
  const double dk = b.dk, dk1 = d[k + 1], ek = b.ek;
  const double new_dk1 = inv_r2 * (z2 * dk - 2.0 * xz * ek + x2 * dk1);
  const double new_ek = inv_r2 * ((x2 - z2) * ek - xz * (dk - dk1));
  d[k] = inv_r2 * (x2 * dk + 2.0 * xz * ek + z2 * dk1);
  d[k + 1] = new_dk1;
  e[k] = new_ek;
  if (k > lo) e[k - 1] = r * unscale;
  if (k + 1 < hi) {
    const double ek1 = e[k + 1];
    b.z = z * inv_r * ek1;
    b.z2 = (z2 * inv_r2) * (ek1 * ek1);
    b.ek = x * inv_r * ek1;
    e[k + 1] = b.ek;
  }
  b.x = new_ek;
  b.dk = new_dk1;
  b.k = k + 1;
  return true;
}

// Implicit QR steps on the unreduced block [lo, hi]; returns how many. One step has the
// Wilkinson shift (the eigenvalue of T's trailing 2 × 2 nearer d[hi]). On blocks of four
// or more rows, a second step with the 2 × 2's other eigenvalue follows three rows behind
// the first: the two chains of dependent divisions are independent there (each rotation
// touches rows k − 1 … k + 2 only, and the second step finds the rows it turns final), so
// they run side by side, at about the time of one. Both eigenvalues of the 2 × 2 deflate
// the block's last two rows together, as a Francis double step does.
int qr_steps(Eigen::VectorXd& d, Eigen::VectorXd& e, Eigen::Index lo, Eigen::Index hi) {
  const double half_gap = 0.5 * (d[hi - 1] - d[hi]);
  const double off = e[hi - 1];
  double near = d[hi], far = d[hi - 1];
  if (half_gap == 0.0) {
    near -= std::abs(off);
    far += std::abs(off);
  } else {
    const double root = std::hypot(half_gap, off);
    const double denominator = half_gap + (half_gap > 0.0 ? root : -root);
    // off² / denominator without underflowing off².
    const double pull = off * (off / denominator);
    near -= pull;
    far += pull;
  }
  double* dp = d.data();
  double* ep = e.data();
  Bulge first = start_step(d, e, lo, near);
  if (hi - lo < 3) {
    while (chase(dp, ep, lo, hi, first)) {
    }
    return 1;
  }
  for (int i = 0; i < 3; ++i) chase(dp, ep, lo, hi, first);
  Bulge second = start_step(d, e, lo, far);
  for (bool busy = true; busy;) {
    const bool ahead = chase(dp, ep, lo, hi, first);
    busy = chase(dp, ep, lo, hi, second) || ahead;
  }
  return 2;
}

}  // namespace

SymmetricEigen::SymmetricEigen(const Eigen::MatrixXd& symmetric) : n_(symmetric.rows()) {
  if (n_ == 0 || symmetric.cols() != n_)
    throw InvalidArgument("SymmetricEigen needs a non-empty square matrix, got (" +
                          std::to_string(symmetric.rows()) + ", " + std::to_string(symmetric.cols()) + ")");
  const Eigen::Index n = n_;
  reduced_ = Eigen::MatrixXd::Zero(aligned_start(n + 3), n);
  reduced_.topRows(n).triangularView<Eigen::Lower>() = symmetric;
  beta_ = Eigen::VectorXd::Zero(n);
  // Scaled to entries of at most 1, so that no square below over- or underflows.
  scale_ = reduced_.cwiseAbs().maxCoeff();
  if (scale_ == 0.0) {
    values_.setZero(n);
    return;
  }
  reduced_ /= scale_;
  for (Eigen::Index j = 1; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i) reduced_(i, j) = reduced_(j, i);
  off_diagonal_.resize(n);
  tridiagonalize(reduced_, diagonal_, off_diagonal_, beta_);
  off_diagonal_.conservativeResize(n - 1);
  // Deflate from the bottom: drop negligible off-diagonal entries, then run QR steps on
  // the last unreduced block until it is diagonal. T itself is kept for vectors().
  tridiagonal_values_ = diagonal_;
  Eigen::VectorXd sub(n);
  sub << off_diagonal_, 0.0;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  constexpr double tiny = std::numeric_limits<double>::min();
  Eigen::Index hi = n - 1;
  long steps = 0;
  const long max_steps = 30L * n;
  Eigen::VectorXd& d = tridiagonal_values_;
  while (hi > 0) {
    for (Eigen::Index i = 0; i < hi; ++i)
      if (std::abs(sub[i]) <= eps * (std::abs(d[i]) + std::abs(d[i + 1])) || std::abs(sub[i]) < tiny) sub[i] = 0.0;
    while (hi > 0 && sub[hi - 1] == 0.0) --hi;
    if (hi == 0) break;
    if (steps > max_steps)
      throw NumericalError("symmetric eigendecomposition did not converge (" + std::to_string(n) + " x " +
                           std::to_string(n) + ")");
    Eigen::Index lo = hi - 1;
    while (lo > 0 && sub[lo - 1] != 0.0) --lo;
    steps += qr_steps(d, sub, lo, hi);
  }
  values_ = scale_ * tridiagonal_values_;
}

Eigen::MatrixXd SymmetricEigen::vectors(const std::vector<Eigen::Index>& which) const {
  std::vector<double> wanted(which.size());
  for (size_t j = 0; j < which.size(); ++j) {
    if (which[j] < 0 || which[j] >= n_)
      throw InvalidArgument("eigenvector index " + std::to_string(which[j]) + " is not in [0, " +
                            std::to_string(n_) + ")");
    if (scale_ != 0.0) wanted[j] = tridiagonal_values_[which[j]];
  }
  const Eigen::Index k = static_cast<Eigen::Index>(which.size());
  if (scale_ == 0.0) {  // Σ = 0: the unit vectors
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(n_, k);
    for (Eigen::Index j = 0; j < k; ++j) unit(which[j], j) = 1.0;
    return unit;
  }
  Eigen::MatrixXd x = tridiagonal_eigenvectors(diagonal_, off_diagonal_, wanted, reduced_.rows());
  apply_reflectors(reduced_, beta_, x);
  return x.topRows(n_);
}

}  // namespace pi2kcca
