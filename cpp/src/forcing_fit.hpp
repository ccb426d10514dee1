#pragma once
// Inside the core: the weighted least-squares fit of forcing weights shared by the
// position DMP (dmp_fit.cpp) and the orientation DMP (orientation_dmp.cpp).
#include <Eigen/Core>

#include "pi2kcca/dmp.hpp"

namespace pi2kcca::detail {

/// The sufficient statistics of one DOF's fit, summed over stacked targets (of several
/// demonstrations), so that N copies of one demonstration give the fit to it and the fit
/// to several is the fit to all their samples at once.
class ForcingFit {
 public:
  ForcingFit(int n_basis, FitMethod method);
  /// Adds the targets f (per step of `grid`) with regressor ξ (f ≈ Σψw/Σψ·ξ).
  void add(const PhaseGrid& grid, const Eigen::ArrayXd& xi, const Eigen::ArrayXd& f);
  /// The weights (K); a basis function without excitation (ξ ≡ 0 near it) gets zero.
  Eigen::VectorXd solve() const;

 private:
  FitMethod method_;
  Eigen::VectorXd numerator_, denominator_;
  Eigen::MatrixXd normal_;
  Eigen::VectorXd rhs_;
};

}  // namespace pi2kcca::detail
