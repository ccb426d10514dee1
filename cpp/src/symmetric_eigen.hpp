#pragma once
// Eigendecomposition of a small dense symmetric matrix, for the eigenvalue clamp of
// PI²-CMA's covariances (docs/design.md §2, §6): Householder reduction to tridiagonal form,
// then implicit QR steps with Wilkinson's shift (Golub & Van Loan, Matrix Computations,
// algorithms 8.3.1 and 8.3.3). Eigen's SelfAdjointEigenSolver runs the same two stages,
// but at the covariances' sizes (10 × 10 per DOF, 60 × 60 joint) its general-purpose kernels
// spend most of the time on per-call overhead; these loops are plain and allocate once.
#include <Eigen/Core>

namespace pi2kcca::detail {

/// A = V diag(λ) Vᵀ for a symmetric A (only its lower triangle is read). The eigenvalues
/// come unordered; V's columns are orthonormal to rounding. Reuse one object for many
/// matrices of the same size to keep its buffers.
class SymmetricEigen {
 public:
  /// Throws NumericalError if the QR iteration does not converge (it does for any finite
  /// symmetric input within a few steps per eigenvalue) and InvalidArgument for a
  /// non-square or non-finite input.
  void compute(const Eigen::MatrixXd& a);
  const Eigen::VectorXd& eigenvalues() const { return values_; }
  const Eigen::MatrixXd& eigenvectors() const { return vectors_; }

 private:
  void tridiagonalize(const Eigen::MatrixXd& a, double scale);
  void accumulate_reflectors();
  void diagonalize();

  Eigen::MatrixXd work_;     // the reduced matrix; its columns below the diagonal hold the reflectors
  Eigen::VectorXd betas_;    // reflector k is I − β_k v_k v_kᵀ
  Eigen::VectorXd values_;   // diagonal of T, then the eigenvalues
  Eigen::VectorXd offdiag_;  // sub-diagonal of T
  Eigen::VectorXd scratch_;
  Eigen::MatrixXd vectors_;
};

}  // namespace pi2kcca::detail
