#pragma once
// Regularised kernel canonical correlation analysis (paper §3.2, eqs. 10–14; docs/design.md §2).
//
// Two views X (n × p) and Y (n × q) of n paired samples (rows). Each view gets a Gaussian
// kernel with its own width and is centred (K̃ = HKH). The paper's eq. 14 is degenerate
// (Gaussian Gram matrices are invertible, so ρ = 1 for any data), so the problem solved
// is the regularised one
//
//     R v = λ D_κ v,   R   = [[0, K̃x K̃y], [K̃y K̃x, 0]],
//                      D_κ = blockdiag((K̃x + r I)², (K̃y + r I)²),   r = n · kappa,
//
// i.e. maximise αᵀ K̃x K̃y β subject to ‖(K̃x + rI) α‖ = ‖(K̃y + rI) β‖ = 1. The ridge r
// is kappa scaled by the number of samples n because the eigenvalues of K̃ grow like n;
// a given kappa therefore means the same relative shrinkage at every n.
// ρ_k = λ_k is the k-th singular value of R_x R_y with R = K̃ (K̃ + rI)⁻¹; it lies in
// [0, 1) and is a shrunk ("regularised") correlation, below the Pearson correlation of
// the training variates. Report held-out or leave-one-out correlations for evidence.
#include <Eigen/Core>

#include "pi2kcca/gaussian_kernel.hpp"

namespace pi2kcca {

/// How the regularised eigenproblem is solved. Both give the same ρ and variates.
enum class KccaSolver {
  /// The leading components only (docs/design.md §6). Each centred kernel is tried as a
  /// pivoted Cholesky factor of low rank k (trace tolerance tied to the ridge; kernels of
  /// low-dimensional samples need k ≈ 20); a kernel needing more than about n/4 columns
  /// is kept as the Cholesky factor of K̃ + rI instead. Both views of low rank: the top
  /// singular triplets of the small matrix Dx Uxᵀ Uy Dy (D = Λ(Λ + rI)⁻¹), O(n² p + n k²
  /// + k³). Otherwise: Lanczos (Spectra) for the m largest eigenvalues of A Aᵀ with
  /// A = K̃x(K̃x + rI)⁻¹ K̃y(K̃y + rI)⁻¹, applied by triangular solves, O(n³/3) per
  /// full-rank view for the factor plus O(n²) per Lanczos step. ρ agrees with
  /// generalized_eigen to 10⁻⁸ (tested).
  fast,
  /// The paper's eq. 14 with D_κ by Eigen's GeneralizedSelfAdjointEigenSolver on the
  /// 2n × 2n problem: O(n³) with a large constant; the reference.
  generalized_eigen,
};

/// Options of a KCCA fit; every default is a documented choice.
struct KccaOptions {
  /// Regularisation, > 0. The ridge added to each centred kernel is r = n · kappa.
  double kappa = 1e-2;
  /// Gaussian width σ of the X (Y) kernel; 0 selects the median heuristic. Otherwise
  /// within [min_kernel_width, max_kernel_width] (gaussian_kernel.hpp).
  double width_x = 0.0;
  double width_y = 0.0;
  /// Number of canonical components m, 1 ≤ m ≤ n − 1 (the centred kernels have rank
  /// at most n − 1).
  int n_components = 1;
  KccaSolver solver = KccaSolver::fast;
};

/// Throws InvalidArgument naming the first option that is out of range (sample-size
/// dependent checks happen in fit_kcca).
void validate(const KccaOptions& options);

/// A fitted KCCA model (immutable): what transform needs, and a summary of the fit.
struct KccaModel {
  KccaOptions options;
  Eigen::MatrixXd x_train, y_train;     ///< training views, n × p and n × q
  double width_x = 0.0, width_y = 0.0;  ///< widths used (given or median heuristic)
  double ridge = 0.0;                   ///< r = n · kappa
  KernelCentring centring_x, centring_y;
  Eigen::MatrixXd alpha, beta;  ///< dual coefficients, n × m, ‖(K̃ + rI) α_k‖ = 1
  Eigen::VectorXd correlations;  ///< regularised canonical correlations ρ, descending, m
  Eigen::MatrixXd train_u, train_v;  ///< training canonical variates K̃x α, K̃y β (n × m)
  /// Numerical ranks of the centred kernels the solver worked with (fast path: the
  /// kernel eigen-directions kept, or n − 1 for a kernel kept whole; generalized_eigen:
  /// n − 1). Components beyond min(rank_x, rank_y) have ρ = 0 and zero coefficients.
  int rank_x = 0, rank_y = 0;

  int n_samples() const { return static_cast<int>(x_train.rows()); }
};

/// Canonical variates u = K̃x(new, train) α and v = K̃y(new, train) β, t × m each.
struct CanonicalVariates {
  Eigen::MatrixXd u, v;
};

/// Fits KCCA on paired rows of x and y. Throws InvalidArgument for n < 3, different n,
/// NaN/inf, an option out of range, or a median-heuristic width of 0.
KccaModel fit_kcca(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                   const KccaOptions& options = {});

/// Canonical variates of new paired samples, centred with the training statistics.
CanonicalVariates transform(const KccaModel& model, const Eigen::MatrixXd& x,
                            const Eigen::MatrixXd& y);

/// Canonical variates u = K̃x(new, train) α of x samples alone (t × m), e.g. to predict
/// the partner view from x (PI²-KCCA guidance, paper §3.3).
Eigen::MatrixXd transform_x(const KccaModel& model, const Eigen::MatrixXd& x);

/// Pearson correlation of each column of u with the same column of v (0 where a column
/// has zero variance).
Eigen::VectorXd columnwise_pearson(const Eigen::MatrixXd& u, const Eigen::MatrixXd& v);

/// Held-out canonical correlation per component: Pearson correlation of the transformed
/// test pairs (at least 3).
Eigen::VectorXd heldout_correlation(const KccaModel& model, const Eigen::MatrixXd& x_test,
                                    const Eigen::MatrixXd& y_test);

/// Leave-one-out canonical correlation per component. For each i the model is refitted
/// without sample i (same widths, kappa, solver and m; ridge (n − 1)·kappa), each
/// component's sign is aligned with the full model (refit variates · full variates on the
/// shared samples > 0), sample i is transformed, and the n left-out variate pairs are
/// correlated. Costs n refits (the kernels are computed once); needs n ≥ 4 and
/// m ≤ n − 2. Component order is the refit's, so near-equal ρ may swap.
Eigen::VectorXd loo_correlation(const KccaModel& model);

}  // namespace pi2kcca
