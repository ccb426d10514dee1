#pragma once
// One view of the fast KCCA path: the regularised projection R = K̃(K̃ + rI)⁻¹ of its
// centred kernel (paper eq. 14 with D_κ; docs/design.md §2 "KCCA", §6), held in whichever
// form is cheaper for that kernel.
//
// - Low rank (the spectrum decays, e.g. one-dimensional samples): K̃ ≈ UΛUᵀ from a pivoted
//   Cholesky factor, so R = U D Uᵀ with D = Λ(Λ + rI)⁻¹ and (K̃ + rI)⁻¹ acts on range(U)
//   as U(Λ + rI)⁻¹Uᵀ. Eigen-directions with λ ≤ τr are dropped (τ = 10⁻¹²).
// - Full rank (high-dimensional samples): the Cholesky factor LLᵀ = K̃ + rI, so that
//   R = I − r(K̃ + rI)⁻¹ costs two triangular solves per vector.
#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace pi2kcca::detail {

class KccaView {
 public:
  /// `factor` holds the full-rank form's Cholesky factor: storage the caller keeps (one
  /// per view alive at a time), so that it can serve the next fit without a fresh n × n
  /// allocation.
  KccaView(const Eigen::MatrixXd& centred_gram, double ridge, Eigen::LLT<Eigen::MatrixXd>& factor);

  bool low_rank() const { return low_rank_; }
  /// Kernel eigen-directions kept (low rank) or n − 1 (full rank: the centred kernel's
  /// rank, its null vector being 1).
  int rank() const;
  /// Low rank only: B = UΛ^½ (n × rank, orthogonal columns) and Λ, ascending.
  const Eigen::MatrixXd& basis() const { return basis_; }
  const Eigen::ArrayXd& eigenvalues() const { return eigenvalues_; }

  /// out = R·in for one vector.
  void project(const Eigen::Ref<const Eigen::VectorXd>& in, Eigen::Ref<Eigen::VectorXd> out) const;
  /// (K̃ + rI)⁻¹·a, column by column (a in range(R) for the low-rank form).
  Eigen::MatrixXd unshift(const Eigen::MatrixXd& a) const;

 private:
  double ridge_;
  bool low_rank_ = false;
  Eigen::MatrixXd basis_;
  Eigen::ArrayXd eigenvalues_;
  Eigen::LLT<Eigen::MatrixXd>& shifted_factor_;
};

}  // namespace pi2kcca::detail
