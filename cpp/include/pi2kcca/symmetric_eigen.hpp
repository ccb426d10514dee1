#pragma once
// Eigendecomposition of a dense symmetric matrix for the coupled learner's (D·K)² joint
// covariance (docs/design.md §6): Householder reduction to tridiagonal form on full
// storage, then the implicit symmetric QR algorithm with Wilkinson shifts (Golub & Van
// Loan, Matrix Computations, algorithms 8.3.1 and 8.3.3). The same method as Eigen's
// SelfAdjointEigenSolver, written for the latency of the 60 × 60 case (docs/design.md §6):
// the reduction's loops carry no remainder, the QR chain holds one division per rotation
// and no square root, and V's rotations run beside the next QR step's chain.
#include <Eigen/Core>

namespace pi2kcca {

/// Σ = V diag(λ) Vᵀ for a symmetric Σ (only its lower triangle is read): `vectors`
/// receives V (orthonormal columns) and `values` λ, in no particular order. Throws InvalidArgument for a non-square or empty matrix and
/// NumericalError if the QR iteration does not converge (30 sweeps per eigenvalue).
void symmetric_eigen(const Eigen::MatrixXd& symmetric, Eigen::MatrixXd& vectors, Eigen::VectorXd& values);

}  // namespace pi2kcca
