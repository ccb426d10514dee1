#include "symmetric_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pi2kcca/checks.hpp"

namespace pi2kcca::detail {

namespace {

// √(x² + z²); std::hypot's care against overflow and underflow only where the squares
// would leave the double range (it costs as much as the rest of a rotation).
double plane_norm(double x, double z) {
  const double r = std::sqrt(x * x + z * z);
  return r < 1e150 && r > 1e-150 ? r : std::hypot(x, z);
}

}  // namespace

void SymmetricEigen::compute(const Eigen::MatrixXd& a) {
  if (a.rows() == 0 || a.rows() != a.cols())
    throw InvalidArgument("eigendecomposition needs a non-empty square matrix, got (" + std::to_string(a.rows()) +
                          ", " + std::to_string(a.cols()) + ")");
  require_finite(a, "symmetric matrix");
  // Scaled by a power of two (exact) to a largest entry in [0.5, 1), so that no sum of
  // squares below overflows or underflows whatever the input's magnitude.
  double largest = 0.0;
  for (Eigen::Index j = 0; j < a.cols(); ++j) largest = std::max(largest, a.col(j).tail(a.rows() - j).cwiseAbs().maxCoeff());
  int exponent = 0;
  if (largest > 0.0) std::frexp(largest, &exponent);
  tridiagonalize(a, std::ldexp(1.0, -exponent));
  accumulate_reflectors();
  diagonalize();
  values_ *= std::ldexp(1.0, exponent);
}

// A = Q T Qᵀ with Q = H_0 ⋯ H_{n−3}: reflector k zeroes column k below its sub-diagonal
// and is applied to the trailing block as the rank-2 update B − v wᵀ − w vᵀ with
// p = βBv, w = p − (β pᵀv / 2) v (Golub & Van Loan §8.3.1).
void SymmetricEigen::tridiagonalize(const Eigen::MatrixXd& a, double scale) {
  const Eigen::Index n = a.rows();
  work_ = a.triangularView<Eigen::Lower>();
  work_ *= scale;
  work_.triangularView<Eigen::StrictlyUpper>() = work_.transpose();
  betas_.setZero(n);
  values_.resize(n);
  offdiag_.setZero(n > 1 ? n - 1 : 0);
  scratch_.resize(n);
  for (Eigen::Index k = 0; k + 2 < n; ++k) {
    const Eigen::Index m = n - k - 1;
    double* __restrict v = work_.col(k).data() + k + 1;
    double tail = 0.0;
    for (Eigen::Index i = 1; i < m; ++i) tail += v[i] * v[i];
    values_[k] = work_(k, k);
    if (tail == 0.0) {  // already tridiagonal in this column
      offdiag_[k] = v[0];
      continue;
    }
    const double norm = std::sqrt(v[0] * v[0] + tail);
    // α = −sign(x₀)‖x‖, so that v₀ = x₀ − α adds magnitudes instead of cancelling.
    const double alpha = v[0] > 0.0 ? -norm : norm;
    v[0] -= alpha;
    const double beta = 2.0 / (v[0] * v[0] + tail);
    betas_[k] = beta;
    offdiag_[k] = alpha;
    double* __restrict p = scratch_.data();
    for (Eigen::Index i = 0; i < m; ++i) p[i] = 0.0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double* __restrict b = work_.col(k + 1 + j).data() + k + 1;
      const double vj = v[j];
      for (Eigen::Index i = 0; i < m; ++i) p[i] += b[i] * vj;
    }
    double pv = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) {
      p[i] *= beta;
      pv += p[i] * v[i];
    }
    const double half = 0.5 * beta * pv;
    for (Eigen::Index i = 0; i < m; ++i) p[i] -= half * v[i];  // p is now w
    for (Eigen::Index j = 0; j < m; ++j) {
      double* __restrict b = work_.col(k + 1 + j).data() + k + 1;
      const double vj = v[j], wj = p[j];
      for (Eigen::Index i = 0; i < m; ++i) b[i] -= v[i] * wj + p[i] * vj;
    }
  }
  if (n >= 2) {
    values_[n - 2] = work_(n - 2, n - 2);
    offdiag_[n - 2] = work_(n - 1, n - 2);
  }
  values_[n - 1] = work_(n - 1, n - 1);
}

// Q = H_0 ⋯ H_{n−3}, applied to the identity from the last reflector back, so that each
// touches only the trailing block it acts on.
void SymmetricEigen::accumulate_reflectors() {
  const Eigen::Index n = work_.rows();
  vectors_.setIdentity(n, n);
  for (Eigen::Index k = n - 3; k >= 0; --k) {
    const double beta = betas_[k];
    if (beta == 0.0) continue;
    const Eigen::Index m = n - k - 1;
    const double* __restrict v = work_.col(k).data() + k + 1;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      double* __restrict q = vectors_.col(j).data() + k + 1;
      double dot = 0.0;
      for (Eigen::Index i = 0; i < m; ++i) dot += v[i] * q[i];
      const double t = beta * dot;
      for (Eigen::Index i = 0; i < m; ++i) q[i] -= t * v[i];
    }
  }
}

// Implicit symmetric QR steps with Wilkinson's shift on the unreduced blocks of T, each
// rotation also applied to the columns of Q (Golub & Van Loan algorithm 8.3.3).
void SymmetricEigen::diagonalize() {
  const Eigen::Index n = values_.size();
  double* __restrict d = values_.data();
  double* __restrict e = offdiag_.data();
  constexpr double eps = std::numeric_limits<double>::epsilon();
  constexpr double tiny = std::numeric_limits<double>::min();
  const auto negligible = [&](Eigen::Index i) {
    return std::abs(e[i]) <= eps * (std::abs(d[i]) + std::abs(d[i + 1])) || std::abs(e[i]) < tiny;
  };
  const long max_steps = 30 * static_cast<long>(n);
  long steps = 0;
  for (Eigen::Index high = n - 1; high > 0;) {
    if (negligible(high - 1)) {
      e[high - 1] = 0.0;
      --high;
      continue;
    }
    Eigen::Index low = high - 1;
    while (low > 0 && !negligible(low - 1)) --low;
    if (++steps > max_steps)
      throw NumericalError("symmetric eigendecomposition did not converge in " + std::to_string(max_steps) +
                           " QR steps");
    // Wilkinson's shift: the eigenvalue of the trailing 2 × 2 block nearer its last entry.
    const double delta = 0.5 * (d[high - 1] - d[high]);
    const double b = e[high - 1];
    const double mu = d[high] - b * b / (delta + std::copysign(plane_norm(delta, b), delta));
    double x = d[low] - mu, z = e[low];
    for (Eigen::Index k = low; k < high; ++k) {
      // G = [c s; −s c] in the plane (k, k+1) with Gᵀ(x, z) = (r, 0).
      const double r = plane_norm(x, z);
      const double inverse = r > 0.0 ? 1.0 / r : 0.0;
      const double c = r > 0.0 ? x * inverse : 1.0, s = -z * inverse;
      if (k > low) e[k - 1] = r;
      const double dk = d[k], ek = e[k], dk1 = d[k + 1];
      d[k] = c * c * dk - 2.0 * c * s * ek + s * s * dk1;
      d[k + 1] = s * s * dk + 2.0 * c * s * ek + c * c * dk1;
      e[k] = c * s * (dk - dk1) + (c * c - s * s) * ek;
      if (k + 1 < high) {  // the rotation pushes the bulge one row down
        z = -s * e[k + 1];
        e[k + 1] *= c;
        x = e[k];
      }
      double* __restrict qk = vectors_.col(k).data();
      double* __restrict qk1 = vectors_.col(k + 1).data();
      for (Eigen::Index i = 0; i < n; ++i) {
        const double left = qk[i], right = qk1[i];
        qk[i] = c * left - s * right;
        qk1[i] = s * left + c * right;
      }
    }
  }
}

}  // namespace pi2kcca::detail
