#pragma once
// Eigenvectors of a symmetric tridiagonal matrix for given eigenvalues, by inverse
// iteration (docs/design.md §6): above 16 × 16 SymmetricEigen's QR iteration gives the
// eigenvalues alone, and the clamp needs the eigenvectors of the few it moves.
#include <Eigen/Core>
#include <vector>

namespace pi2kcca {

/// The orthonormal eigenvectors of T (diagonal `diagonal`, n entries; off-diagonal
/// `off_diagonal`, its first n − 1 entries, any after them not read; both of entries at
/// most about 1 in magnitude) for the
/// eigenvalues `values` (as accurate as a backward-stable solver gives them; equal values
/// get orthogonal vectors of their eigenspace), as the columns of a `rows` × values.size()
/// matrix whose rows from n on are zero (rows ≥ n). Throws NumericalError if an iteration
/// does not converge.
Eigen::MatrixXd tridiagonal_eigenvectors(const Eigen::VectorXd& diagonal, const Eigen::VectorXd& off_diagonal,
                                         const std::vector<double>& values, Eigen::Index rows);

}  // namespace pi2kcca
