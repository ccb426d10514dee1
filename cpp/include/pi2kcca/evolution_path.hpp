#pragma once
// The evolution path of CMA-ES (cumulation; Hansen, "The CMA Evolution Strategy: A
// Tutorial", 2016, eqs. 24 and 30) as an option of every covariance-adapting learner
// (docs/design.md §2): the mean steps are smoothed into a path p, and the covariance gets
// a rank-one update c₁ppᵀ along it besides PI²-CMA's η-blended estimate. Successive steps
// in the same direction lengthen p, so exploration grows along a direction the mean keeps
// moving in, which the sample estimate alone (centred on the old mean) does not see.
#include <Eigen/Core>

namespace pi2kcca {

/// The path's own learning rate and decay (off by default).
struct EvolutionPathOptions {
  bool enabled = false;
  double learning_rate = 0.1;  ///< c₁ in (0, 1): weight of ppᵀ in the blend; η + c₁ ≤ 1
  double decay = 0.7;          ///< 1 − c_c in [0, 1): how much of the old path is kept per update

  /// Throws InvalidArgument naming the first option out of range; `cma_learning_rate` is η.
  void validate(double cma_learning_rate) const;
};

/// μ_eff = (Σ_k w_k)² / Σ_k w_k²: the effective number of samples behind a weighted mean.
double effective_samples(const Eigen::VectorXd& weights);

/// p ← decay·p + √((1 − decay²)·μ_eff)·step (Hansen's c_c(2 − c_c) = 1 − decay²). The
/// factor makes p as long as one draw from Σ when the steps are weighted means of
/// unselected draws, so that c₁ppᵀ is on the scale of Σ.
void advance_path(Eigen::VectorXd& path, const Eigen::VectorXd& mean_step, double mu_eff, double decay);

/// The low-pass blend of the covariance adaptation: (1 − η)Σ + ηΣ_new without a path,
/// (1 − η − c₁)Σ + ηΣ_new + c₁ppᵀ with one (Hansen eq. 30 with c_μ = η).
Eigen::MatrixXd blend_covariance(const Eigen::MatrixXd& covariance, const Eigen::MatrixXd& estimate,
                                 double eta, const EvolutionPathOptions& path_options,
                                 const Eigen::VectorXd& path);

}  // namespace pi2kcca
