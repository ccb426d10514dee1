#pragma once
// Coupled exploration, the linear form of the paper's idea (docs/design.md §2 "Coupled
// exploration"): one Gaussian over all D·K weights whose covariance has the pattern of the
// PCM (paper eq. 9): the D diagonal K × K blocks plus the cross blocks between the
// reference joint and each other joint; the blocks between two other joints stay zero.
// pi2-coupled adapts it like PI²-CMA adapts its per-DOF blocks; pi2-block is the same
// learner without cross blocks, the control that isolates the coupling.
//
// Layout: the stacked noise of a rollout is [ε_0; ε_1; …; ε_{D−1}] (D·K), so block (d, e)
// of the covariance is rows d·K … d·K + K − 1, columns e·K … e·K + K − 1. This is exactly
// the memory of the K × D columns r·D … r·D + D − 1 of the learner's noise matrix.
#include <Eigen/Core>
#include <random>
#include <vector>

#include "pi2kcca/evolution_path.hpp"
#include "pi2kcca/exploration.hpp"

namespace pi2kcca {

/// pi2-coupled's pattern: which joint is coupled to all others.
struct CouplingOptions {
  int reference_joint = 0;  ///< the paper's joint 1 (0-based index)
  /// Throws InvalidArgument unless 0 <= reference_joint < dofs.
  void validate(int dofs) const;
};

/// 1 where the (D·K)² covariance may be nonzero, 0 elsewhere: the diagonal blocks and,
/// with `cross_blocks`, the blocks between `reference_joint` and every other joint.
Eigen::MatrixXd coupling_mask(int dofs, int n_basis, int reference_joint, bool cross_blocks);

/// The noise of R rollouts, K × (R·D) with column r·D + d, seen as R stacked vectors
/// (D·K × R) without a copy.
Eigen::Map<const Eigen::MatrixXd> stacked_noise(const Eigen::MatrixXd& eps, int dofs);

/// One adaptation step of the coupled covariance: the blend of blend_covariance (η, and
/// the evolution path if enabled), masked to the pattern, then made symmetric positive
/// definite by clamp_eigenvalues over the whole matrix. The mask is needed because the
/// clamp fills every block; masking, in turn, can make an SPD matrix indefinite (e.g. the
/// all-ones 3 × 3 matrix masked to one reference row and column has eigenvalue 1 − √2),
/// which the clamp then lifts to its floor.
Eigen::MatrixXd coupled_covariance_step(const Eigen::MatrixXd& covariance, const Eigen::MatrixXd& estimate,
                                        const Eigen::MatrixXd& mask, double eta,
                                        const EvolutionPathOptions& path_options,
                                        const Eigen::VectorXd& path, const EigenvalueBounds& bounds);

/// One Gaussian over all D·K weights, sampled jointly through one Cholesky factor.
class CoupledExploration : public Exploration {
 public:
  /// Σ = blockdiag(sigma_d²·I) (sigma has one entry per DOF).
  CoupledExploration(const Eigen::VectorXd& sigma, int n_basis);

  int n_dofs() const override { return dofs_; }
  int n_basis() const override { return basis_; }
  /// The diagonal block Σ_dd.
  const Eigen::MatrixXd& covariance(int dof) const override { return marginals_[dof]; }
  /// The whole (D·K)² covariance.
  const Eigen::MatrixXd& joint_covariance() const { return covariance_; }
  /// Replaces Σ; it must be symmetric positive definite (NumericalError otherwise).
  void set_joint_covariance(Eigen::MatrixXd covariance);
  void scale(double factor) override;

  /// ε_r = L z_r with Σ = LLᵀ, where z takes the standard normals in the order
  /// GaussianExploration::sample draws them (DOF by DOF, K × R each): with a block-diagonal
  /// Σ both give the same noise from the same generator state.
  void sample(std::mt19937_64& rng, int rollouts, Eigen::MatrixXd& eps) const override;

 private:
  void set_factor(Eigen::MatrixXd covariance);

  int dofs_, basis_;
  Eigen::MatrixXd covariance_, cholesky_;  // Σ = LLᵀ, L lower
  std::vector<Eigen::MatrixXd> marginals_;
};

}  // namespace pi2kcca
