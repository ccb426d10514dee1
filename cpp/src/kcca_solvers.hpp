#pragma once
// The two solvers of the regularised KCCA eigenproblem (paper eq. 14 with D_κ; see
// pi2kcca/kcca.hpp). Both take centred Gram matrices and the ridge r = n · kappa.
#include <Eigen/Core>

namespace pi2kcca::detail {

struct KccaDual {
  Eigen::MatrixXd alpha, beta;   // n × m, normalised so that ‖(K̃ + rI) α_k‖ = 1
  Eigen::VectorXd correlations;  // m, descending
  int rank_x = 0, rank_y = 0;
};

/// Fits of up to this many samples keep their large buffers (the kernels, the views'
/// Cholesky factors, the pivoted Cholesky attempt) with the thread for its next fit:
/// allocated afresh for every fit they arrived as untouched pages, or pages glibc had
/// given back, whose faults were up to a third of a fit (docs/design.md §6). Larger fits
/// use, and free, their own.
inline constexpr Eigen::Index kKeptStorageSamples = 1024;

KccaDual solve_kcca_fast(const Eigen::MatrixXd& centred_x, const Eigen::MatrixXd& centred_y,
                         double ridge, int n_components);

KccaDual solve_kcca_generalized_eigen(const Eigen::MatrixXd& centred_x,
                                      const Eigen::MatrixXd& centred_y, double ridge,
                                      int n_components);

}  // namespace pi2kcca::detail
