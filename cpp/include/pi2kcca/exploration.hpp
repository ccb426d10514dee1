#pragma once
// Per-DOF Gaussian exploration of the DMP weights (PI², docs/design.md §2): ε_d ~ N(0, Σ_d),
// drawn once per rollout (default) or afresh at every time step (the paper's ε_{t,k}).
#include <Eigen/Core>
#include <random>
#include <vector>

namespace pi2kcca {

/// Whether a rollout keeps one ε for its whole duration or draws one per time step.
enum class NoiseMode { per_rollout, per_step };

/// Bounds on the eigenvalues of an adapted covariance (PI²-CMA): clamped to
/// [max(relative_min·λ_max, absolute_min), absolute_max], which keeps Σ SPD.
struct EigenvalueBounds {
  double relative_min = 1e-3;  ///< floor relative to the largest eigenvalue
  double absolute_min = 1e-10; ///< absolute floor (> 0)
  double absolute_max = 1e12;  ///< absolute ceiling
  void validate() const;
};

/// Σ rebuilt as VΛVᵀ with its eigenvalues clamped to `bounds` (input symmetrised first);
/// Σ itself when a Cholesky test proves that no eigenvalue is out of bounds.
Eigen::MatrixXd clamp_eigenvalues(const Eigen::MatrixXd& covariance, const EigenvalueBounds& bounds);

/// The exploration distribution of every DOF: one K × K covariance each.
class GaussianExploration {
 public:
  /// Σ_d = sigma_d²·I for each DOF (sigma has one entry per DOF).
  GaussianExploration(const Eigen::VectorXd& sigma, int n_basis);

  int n_dofs() const { return static_cast<int>(covariances_.size()); }
  int n_basis() const { return static_cast<int>(covariances_.front().rows()); }
  const Eigen::MatrixXd& covariance(int dof) const { return covariances_[dof]; }
  /// Replaces Σ_d; it must be symmetric positive definite.
  void set_covariance(int dof, const Eigen::MatrixXd& covariance);
  /// Multiplies every Σ_d by `factor` (the exploration decay of plain PI²).
  void scale(double factor);
  /// √(trace(Σ_d)/K) per DOF: the exploration magnitude in weight units.
  Eigen::VectorXd magnitude() const;

  /// Draws ε for R rollouts into `eps` (K × (R·D), column r·D + d), DOF by DOF.
  void sample(std::mt19937_64& rng, int rollouts, Eigen::MatrixXd& eps) const;
  /// Draws ε_d for one DOF into each column of `eps` (K × n).
  void sample_dof(std::mt19937_64& rng, int dof, Eigen::Ref<Eigen::MatrixXd> eps) const;

 private:
  std::vector<Eigen::MatrixXd> covariances_;
  std::vector<Eigen::MatrixXd> cholesky_;  // lower factors L_d, Σ_d = L_d L_dᵀ
};

/// Fills `z` with independent standard normal numbers from `rng`.
void standard_normal(std::mt19937_64& rng, Eigen::Ref<Eigen::MatrixXd> z);

}  // namespace pi2kcca
