// The two forms of one view's regularised projection R = K̃(K̃ + rI)⁻¹ (kcca_view.hpp).
#include "kcca_view.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "kcca_solvers.hpp"
#include "pi2kcca/checks.hpp"
#include "pivoted_cholesky.hpp"

namespace pi2kcca::detail {
namespace {

// Truncation relative to the ridge. A residual of trace ≤ τr moves R by at most τ in
// norm, and so does dropping eigen-directions with λ ≤ τr (their λ/(λ + r) ≤ τ); both
// views together move each ρ by at most 4τ (Weyl).
constexpr double kTruncation = 1e-12;

// The low-rank form is tried up to n/4 factor columns (at least 32, at most n/2); a kernel
// that needs more is factored whole. The attempt costs n·k²/2 and is lost for a full-rank
// kernel. Measured (bench_kcca, n = 1000): two-dimensional samples (rank below n/4) fit
// 2.5× faster in the low-rank form than whole, while the lost attempt adds under 10 % to
// a ten-dimensional fit; a cap of n/2 loses more than it gains (docs/design.md §6).
Eigen::Index low_rank_cap(Eigen::Index n) { return std::min(n / 2, std::max<Eigen::Index>(32, n / 4)); }

Eigen::MatrixXd gram_of_columns(const Eigen::Ref<const Eigen::MatrixXd>& g) {
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(g.cols(), g.cols());
  gram.selfadjointView<Eigen::Lower>().rankUpdate(g.transpose());
  return gram;
}

}  // namespace

KccaView::KccaView(const Eigen::MatrixXd& centred_gram, double ridge, Eigen::LLT<Eigen::MatrixXd>& factor)
    : ridge_(ridge), shifted_factor_(factor) {
  const double cut = kTruncation * ridge;
  const Eigen::Index n = centred_gram.rows(), cap = low_rank_cap(n);
  // The attempt's n × cap columns: this thread's for the next view and fit
  // (kKeptStorageSamples, 4 MB at most), else the view's own. Allocated afresh, they were
  // mapped anew and faulted in at every fit (docs/design.md §6).
  thread_local Eigen::VectorXd kept;
  Eigen::VectorXd own;
  Eigen::VectorXd& storage = n <= kKeptStorageSamples ? kept : own;
  if (storage.size() < n * cap) storage.resize(n * cap);
  Eigen::Map<Eigen::MatrixXd> attempt(storage.data(), n, cap);
  const auto g = attempt.leftCols(pivoted_cholesky(centred_gram, cut, attempt));
  low_rank_ = g.cols() < cap;
  if (low_rank_) {
    // GᵀG = VΛVᵀ ⇒ K̃ ≈ (GV)Λ⁻¹(GV)ᵀ with GV = UΛ^½. A constant view has K̃ = 0 and no
    // columns: nothing to decompose.
    if (g.cols() == 0) {
      basis_.resize(centred_gram.rows(), 0);
      return;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram_of_columns(g));
    const Eigen::Index kept = (eigen.eigenvalues().array() > cut).count();
    eigenvalues_ = eigen.eigenvalues().tail(kept).array();
    basis_.noalias() = g * eigen.eigenvectors().rightCols(kept);
    return;
  }
  shifted_factor_.compute(centred_gram + ridge * Eigen::MatrixXd::Identity(centred_gram.rows(), centred_gram.rows()));
  // K̃ is positive semi-definite, so K̃ + rI has every eigenvalue ≥ r > 0.
  if (shifted_factor_.info() != Eigen::Success)
    throw NumericalError("KCCA: the regularised kernel K + r I has no Cholesky factor (r = " + show(ridge) + ")");
}

int KccaView::rank() const {
  return static_cast<int>(low_rank_ ? eigenvalues_.size() : shifted_factor_.rows() - 1);
}

void KccaView::project(const Eigen::Ref<const Eigen::VectorXd>& in, Eigen::Ref<Eigen::VectorXd> out) const {
  if (low_rank_) {
    // R = U D Uᵀ = B (Λ + rI)⁻¹ Bᵀ with B = UΛ^½.
    const Eigen::VectorXd coefficients = (basis_.transpose() * in).array() / (eigenvalues_ + ridge_);
    out.noalias() = basis_ * coefficients;
    return;
  }
  out = in;
  shifted_factor_.solveInPlace(out);
  out = in - ridge_ * out;
}

Eigen::MatrixXd KccaView::unshift(const Eigen::MatrixXd& a) const {
  if (low_rank_) {
    // U (Λ + rI)⁻¹ Uᵀ = B Λ⁻¹(Λ + rI)⁻¹ Bᵀ.
    const Eigen::ArrayXd scale = 1.0 / (eigenvalues_ * (eigenvalues_ + ridge_));
    Eigen::MatrixXd out;
    out.noalias() = basis_ * (scale.matrix().asDiagonal() * (basis_.transpose() * a));
    return out;
  }
  return shifted_factor_.solve(a);
}

}  // namespace pi2kcca::detail
