#pragma once
// The PI² update (paper eqs. 5–6; Theodorou, Buchli & Schaal 2010, Table 2), the PI²-CMA
// covariance (Stulp & Sigaud 2012) and their episodic black-box forms (PI^BB), as pure
// functions of costs and exploration noise.
#include <Eigen/Core>
#include <vector>

#include "pi2kcca/phase.hpp"

namespace pi2kcca {

/// S_{i,k} = Σ_{j≥i} cost_{j,k}: cost-to-go of each rollout from each step (steps × R).
Eigen::MatrixXd cost_to_go(const Eigen::MatrixXd& per_step_costs);

/// P_{i,k} = exp(−h (S_{i,k} − min_k S_i)/(max_k S_i − min_k S_i)), normalised over k (eq. 5
/// with λ set per step by the cost range). Rows where every rollout costs the same get
/// equal probabilities. Returns steps × R.
Eigen::MatrixXd path_probabilities(const Eigen::MatrixXd& cost_to_go, double h);

/// The same for one cost per rollout (the episodic form): R probabilities.
Eigen::VectorXd episode_probabilities(const Eigen::VectorXd& costs, double h);

/// Time weights N − i of the PI² averaging, i = 0 … N−1.
Eigen::VectorXd remaining_steps(int n_steps);

/// Projection coefficients a_{i,k} = g_iᵀε_{i,k} / (g_iᵀg_i), with g_i the basis
/// activations at step i, so that M_{t_i}ε_{i,k} = a_{i,k}·g_i (R = r·I: the rank-one
/// projection is never formed as a K × K matrix). `eps` is K × R, constant in time.
Eigen::MatrixXd projection_coefficients(const PhaseGrid& grid, const Eigen::MatrixXd& eps);

/// Control cost of eq. 4 per step and rollout, summed over DOFs: Σ_d ½(θ_d + M_tε_{t,k,d})ᵀ
/// R (θ_d + M_tε_{t,k,d}) with R = r·I and M_t = g_t g_tᵀ/(g_tᵀg_t). `theta` is K × D (the
/// current mean), `coefficients[d]` (steps × R) the a_{t,k} of DOF d, so that M_tε = a·g_t
/// (projection_coefficients, or the per-step-noise equivalent). Evaluated without forming
/// M_t: ‖θ_d + a g‖² = ‖θ_d‖² + 2a gᵀθ_d + a² gᵀg. Returns steps × R (zeros when r = 0).
Eigen::MatrixXd control_costs(const PhaseGrid& grid, const Eigen::MatrixXd& theta,
                              const std::vector<Eigen::MatrixXd>& coefficients, double r);

/// δθ of one DOF (K): δθ_{t_i} = Σ_k P_{i,k} M_{t_i} ε_{i,k} (eq. 6), then
/// δθ_j = Σ_i (N−i) ψ_j(t_i) δθ_{t_i,j} / Σ_i (N−i) ψ_j(t_i). `coefficients` are the
/// a_{i,k} of projection_coefficients (or their per-step-noise equivalent).
Eigen::VectorXd pi2_parameter_update(const PhaseGrid& grid, const Eigen::MatrixXd& probabilities,
                                     const Eigen::MatrixXd& coefficients);

/// δθ of every DOF at once (K × D) from the noise's projections onto each step's basis:
/// `projections` is (R·D) × steps with entry (r·D + d, i) = g_iᵀε_{r,d}, the channel layout of
/// rollout batches (the noise's part of the rollouts' forcing mixture, so the learner forms
/// the product once for both). Equals, up to rounding, pi2_parameter_update of each DOF with a_{i,k} =
/// projection/(g_iᵀg_i); the sum over rollouts is taken first, and the division by g_iᵀg_i
/// comes with the time average (PhaseGrid::projected_averaging).
Eigen::MatrixXd pi2_parameter_updates(const PhaseGrid& grid, const Eigen::MatrixXd& probabilities,
                                      const Eigen::Ref<const Eigen::MatrixXd>& projections, int dofs);

/// Per-rollout weight P̄_k = Σ_i (N−i) P_{i,k} / Σ_i (N−i): the time-averaged probability
/// PI²-CMA uses for its covariance (R).
Eigen::VectorXd time_averaged_probabilities(const Eigen::MatrixXd& probabilities);

/// Σ_new = Σ_k w_k ε_k ε_kᵀ (ε: K × R, centred on the old mean): the PI²-CMA / PI^BB
/// covariance estimate before low-pass filtering and eigenvalue bounds.
Eigen::MatrixXd weighted_covariance(const Eigen::MatrixXd& eps, const Eigen::VectorXd& weights);

}  // namespace pi2kcca
