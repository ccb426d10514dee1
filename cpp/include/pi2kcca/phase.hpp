#pragma once
// The canonical system (paper eq. 1, τṡ = −α_s s) and the Gaussian basis functions of the
// forcing term, evaluated once per time grid and shared by every DOF and every rollout.
#include <Eigen/Core>

namespace pi2kcca {

/// Largest number of steps a time grid may have: 1000 s at 1 ms (8 MB per DOF and
/// buffer at the limit; the grid's basis holds n_basis values per step).
inline constexpr int max_steps = 1'000'000;
/// Largest number of values (channels × steps) one trajectory buffer of a rollout batch
/// may have: 0.8 GB, so that no batch call can exhaust memory.
inline constexpr long long max_batch_values = 100'000'000;

/// Gaussian basis functions ψ_i(s) = exp(−h_i (s − c_i)²) in phase space.
struct BasisFunctions {
  Eigen::VectorXd centers;  ///< c_i = exp(−α_s t_i/τ), t_i evenly spaced over [0, τ]
  Eigen::VectorXd widths;   ///< h_i = 4/(c_{i+1} − c_i)²; the last reuses its neighbour's

  /// `n_basis` functions for a phase that decays as exp(−alpha_s t/τ).
  static BasisFunctions evenly_spaced_in_time(int n_basis, double alpha_s);
};

/// Phase and basis evaluated on a fixed time grid t_n = n·dt, n = 0 … n_steps−1.
struct PhaseGrid {
  double tau = 0.0;
  double dt = 0.0;
  Eigen::VectorXd time;          ///< t_n (n_steps)
  Eigen::VectorXd phase;         ///< s(t_n) = exp(−α_s t_n/τ) (n_steps)
  Eigen::MatrixXd activations;   ///< ψ_i(s(t_n)), unnormalised (n_steps × K)
  Eigen::MatrixXd basis_t;       ///< ψ_i/Σψ, transposed (K × n_steps): the forcing regressors
  Eigen::VectorXd basis_norms;   ///< g_nᵀg_n of each step's column of basis_t (n_steps): eq. 6's M's denominator
  /// For each step, the basis functions [first, end) outside which its column of basis_t
  /// is 0 (2 × n_steps; [0, 0) for a column of zeros): the mixture products skip the rest.
  Eigen::Matrix2Xi basis_support;
  /// PI²'s time averaging as one linear map (K × n_steps): entry (j, i) is
  /// (N−i)ψ_j(t_i)·g_{i,j} / Σ_i (N−i)ψ_j(t_i), so that δθ = averaging·c for the per-step
  /// projected updates δθ_{t_i} = c_i·g_i (see pi2_parameter_update).
  Eigen::MatrixXd averaging;
  /// averaging(j, i)/(g_iᵀg_i) (K × n_steps): the map of the projections' weighted sums
  /// Σ_k P_{i,k} g_iᵀε_k to δθ, eq. 6's division by gᵀg folded in once per grid.
  Eigen::MatrixXd projected_averaging;

  /// Grid of `n_steps` steps of `dt` for duration scale `tau`.
  static PhaseGrid make(const BasisFunctions& basis, double alpha_s, double tau, double dt,
                        int n_steps);
  /// Grid from given time, phase and activations (n_steps × K); the rest is derived.
  static PhaseGrid from_activations(double tau, double dt, Eigen::VectorXd time,
                                    Eigen::VectorXd phase, Eigen::MatrixXd activations);

  int n_steps() const { return static_cast<int>(time.size()); }
  int n_basis() const { return static_cast<int>(basis_t.rows()); }
};

}  // namespace pi2kcca
