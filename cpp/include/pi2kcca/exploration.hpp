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

/// Σ with its eigenvalues clamped to `bounds` (input symmetrised first): VΛ'Vᵀ, formed as
/// Σ + Σ_i (λ'_i − λ_i) v_i v_iᵀ over the eigenvalues that move (symmetric_eigen); Σ itself
/// when none moves, proved without the eigendecomposition where a Cholesky test can. Taken
/// by value: a covariance handed over (std::move, a temporary) is clamped in its own storage.
Eigen::MatrixXd clamp_eigenvalues(Eigen::MatrixXd covariance, const EigenvalueBounds& bounds);
/// clamp_eigenvalues of each covariance, bit for bit, with the eigendecompositions of those
/// the Cholesky test does not settle run together (SymmetricEigen::of_each): PI²-CMA's D
/// per-DOF covariances of one update. Taken by value, as the single clamp is.
std::vector<Eigen::MatrixXd> clamp_eigenvalues(std::vector<Eigen::MatrixXd> covariances,
                                               const EigenvalueBounds& bounds);
/// The same clamp without the Cholesky test: for matrices that it never proves in bounds
/// (pi2-coupled's masked blends are indefinite), where it only costs; on those the result
/// is clamp_eigenvalues' bit for bit. (Where the test does hold, an eigenvalue within
/// rounding of the floor may still move here by that rounding.)
Eigen::MatrixXd clamp_eigenvalues_by_decomposition(Eigen::MatrixXd covariance, const EigenvalueBounds& bounds);

/// What the learner and the guidance need of an exploration distribution over the D × K
/// weights: per-DOF Gaussian (GaussianExploration) or one joint Gaussian over all of them
/// (CoupledExploration).
class Exploration {
 public:
  virtual ~Exploration() = default;
  virtual int n_dofs() const = 0;
  virtual int n_basis() const = 0;
  /// The marginal covariance Σ_d of DOF d (K × K).
  virtual const Eigen::MatrixXd& covariance(int dof) const = 0;
  /// Multiplies the covariance by `factor` (the exploration decay of plain PI²).
  virtual void scale(double factor) = 0;
  /// Draws ε for R rollouts into `eps` (K × (R·D), column r·D + d).
  virtual void sample(std::mt19937_64& rng, int rollouts, Eigen::MatrixXd& eps) const = 0;
  /// √(trace(Σ_d)/K) per DOF: the exploration magnitude in weight units.
  Eigen::VectorXd magnitude() const;
};

/// The exploration distribution of every DOF: one K × K covariance each.
class GaussianExploration : public Exploration {
 public:
  /// Σ_d = sigma_d²·I for each DOF (sigma has one entry per DOF).
  GaussianExploration(const Eigen::VectorXd& sigma, int n_basis);

  int n_dofs() const override { return static_cast<int>(covariances_.size()); }
  int n_basis() const override { return static_cast<int>(covariances_.front().rows()); }
  const Eigen::MatrixXd& covariance(int dof) const override { return covariances_[dof]; }
  /// Replaces Σ_d; it must be symmetric positive definite.
  void set_covariance(int dof, const Eigen::MatrixXd& covariance);
  void scale(double factor) override;

  /// DOF by DOF: for each d, K × R standard normals (column by column) times L_d.
  void sample(std::mt19937_64& rng, int rollouts, Eigen::MatrixXd& eps) const override;
  /// Draws ε_d for one DOF into each column of `eps` (K × n).
  void sample_dof(std::mt19937_64& rng, int dof, Eigen::Ref<Eigen::MatrixXd> eps) const;

 private:
  std::vector<Eigen::MatrixXd> covariances_;
  std::vector<Eigen::MatrixXd> cholesky_;  // lower factors L_d, Σ_d = L_d L_dᵀ
};

/// Fills `z` with independent standard normal numbers from `rng`.
void standard_normal(std::mt19937_64& rng, Eigen::Ref<Eigen::MatrixXd> z);

}  // namespace pi2kcca
