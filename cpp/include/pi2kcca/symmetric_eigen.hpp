#pragma once
// Eigendecomposition of a dense symmetric matrix for the coupled learner's (D·K)² joint
// covariance (docs/design.md §6): Householder reduction to tridiagonal form on full
// storage, then the implicit symmetric QR algorithm with Wilkinson shifts (Golub & Van
// Loan, Matrix Computations, algorithms 8.3.1 and 8.3.3). The same method as Eigen's
// SelfAdjointEigenSolver, written for the latency of the 60 × 60 case (docs/design.md §6):
// the reduction's loops carry no remainder, the QR chain holds one division per rotation
// and no square root, and V's rotations run beside the next QR step's chain.
#include <Eigen/Core>
#include <vector>

namespace pi2kcca {

/// Σ = V diag(λ) Vᵀ for a symmetric Σ (only its lower triangle is read). V = QZ, with Q
/// the reduction's reflectors and Z the QR rotations; columns of V are formed only for
/// the eigenvalues asked for (the coupled clamp needs those it moves).
class SymmetricEigen {
 public:
  /// Throws InvalidArgument for a non-square or empty matrix and NumericalError if the QR
  /// iteration does not converge (30 steps per eigenvalue).
  explicit SymmetricEigen(const Eigen::MatrixXd& symmetric);
  /// λ, in no particular order.
  const Eigen::VectorXd& values() const { return values_; }
  /// The orthonormal eigenvectors of values()[which[0]], values()[which[1]], … as columns.
  Eigen::MatrixXd vectors(const std::vector<Eigen::Index>& which) const;

 private:
  Eigen::Index n_;
  Eigen::MatrixXd reduced_;    // v_k below the diagonal of column k; rows padded to a multiple of 4
  Eigen::VectorXd beta_, values_;
  Eigen::MatrixXd rotations_;  // Z (the same padded rows)
};

}  // namespace pi2kcca
