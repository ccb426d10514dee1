#pragma once
// Eigendecomposition of a dense symmetric matrix for the eigenvalue clamp of the covariances
// (docs/design.md §6): Householder reduction to tridiagonal form T on full storage, the
// eigenvalues from the implicit symmetric QR algorithm with Wilkinson shifts on T alone
// (Golub & Van Loan, Matrix Computations, algorithms 8.3.1 and 8.3.3), and only the
// eigenvectors asked for, by inverse iteration on T turned back by the reflectors; up to
// 16 × 16 (a DOF's covariance) T's eigenvectors are instead rotated along the QR chain,
// which is faster there. Written for the latency of the 60 × 60 case: the reduction's loops
// carry no remainder, the QR chain holds one division per rotation, and the inverse
// iterations for all the asked-for eigenvectors run side by side.
#include <Eigen/Core>
#include <vector>

namespace pi2kcca {

/// Σ = V diag(λ) Vᵀ for a symmetric Σ (only its lower triangle is read). The eigenvalues
/// come at construction (with T's eigenvectors up to 16 × 16), V's columns only for those
/// asked for (the clamp needs those it moves).
class SymmetricEigen {
 public:
  /// Throws InvalidArgument for a non-square, empty or non-finite matrix and NumericalError if the QR
  /// iteration does not converge (30 steps per eigenvalue).
  explicit SymmetricEigen(const Eigen::MatrixXd& symmetric);
  /// SymmetricEigen(m) of each matrix, bit for bit, with their QR iterations run side by
  /// side (one rotation of each in turn): each iteration is a chain of dependent divisions
  /// and square roots that leaves the CPU idle while it waits, so several independent ones
  /// fill that time (PI²-CMA's D per-DOF covariances). Throws as the constructor does.
  static std::vector<SymmetricEigen> of_each(const std::vector<Eigen::MatrixXd>& symmetric);
  /// λ, in no particular order.
  const Eigen::VectorXd& values() const { return values_; }
  /// Orthonormal eigenvectors of values()[which[0]], values()[which[1]], … as columns
  /// (equal eigenvalues get an orthonormal basis of their eigenspace). Throws
  /// InvalidArgument for an index out of range or asked for twice, NumericalError if the
  /// inverse iteration (above 16 × 16) fails.
  Eigen::MatrixXd vectors(const std::vector<Eigen::Index>& which) const;

 private:
  class QrIteration;  // the QR iteration on T (symmetric_eigen.cpp)
  struct Unreduced {};
  // Validation and scaling; the reduction to T (reduce_each) and the QR iteration are left
  // to the caller.
  SymmetricEigen(const Eigen::MatrixXd& symmetric, Unreduced);
  // The reductions to T of these (constructed Unreduced), one step of each in turn.
  static void reduce_each(const std::vector<SymmetricEigen*>& eigs);
  // values_ from the QR iteration's eigenvalues of T.
  void set_values();

  Eigen::Index n_;
  double scale_;               // a power of two: Σ / scale_ has entries of at most 1 (below 2 beyond 2¹⁰²³); T is that one's
  Eigen::MatrixXd reduced_;    // v_k below the diagonal of column k; rows padded to a multiple of 4
  Eigen::VectorXd beta_, values_;
  // T (the off-diagonal with a 0 after it) and its eigenvalues; up to 16 × 16, where vectors()
  // does not need T, the QR iteration takes T's storage over.
  Eigen::VectorXd diagonal_, off_diagonal_, tridiagonal_values_;
  Eigen::MatrixXd tridiagonal_vectors_;  // T's eigenvectors, rotated along the QR chain (small Σ only)
};

}  // namespace pi2kcca
