#pragma once
// The pseudo covariance matrix (PCM, paper eq. 9) of the recorded exploration noise: a
// KCCA fit (eqs. 10–14) between the reference joint and each other joint, with a held-out
// test of whether the coupling generalises (docs/design.md §2 "PCM and guidance").
//
// Split: the recorded rollouts with even id train, those with odd id test. Training keeps
// the multiplicities of the resampling (they carry the PI² probabilities); the test uses
// each odd rollout once, so its pairs are distinct rollouts and the test's sample size is
// honest (a duplicate on both sides of a split would leak). The model that is tested is
// the model that guides: it is not refitted on all the data afterwards.
//
// Dependence diagnostic: the held-out correlation of a coupling is compared with the same
// fit after joint j's recorded noise was permuted among the samples of each update. The
// permutation keeps every marginal (and each update's spread) and breaks only the pairing,
// so the permuted values show what the held-out correlation is without any dependence.
#include <Eigen/Core>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "pi2kcca/kcca.hpp"
#include "pi2kcca/recorded_noise.hpp"

namespace pi2kcca {

/// Minimum distinct rollouts on each side of the split: KCCA needs 3 samples, Fisher's
/// z needs n > 3.
inline constexpr int pcm_min_train_rollouts = 3;
inline constexpr int pcm_min_test_rollouts = 4;

/// One-sided test that the held-out canonical correlation r is positive: Fisher's
/// z = atanh(r)·√(n − 3) against the standard normal quantile z_{1−α}. Under independence
/// of the held-out pairs' variates z is approximately N(0, 1). Negative r is never
/// significant: a dependence that generalises shows as r > 0 (ρ ≥ 0 on the training set).
struct CouplingTest {
  double heldout_correlation = 0.0;
  int n_test = 0;           ///< distinct held-out rollouts
  double z = 0.0;
  double critical = 0.0;    ///< z_{1−α}
  double level = 0.0;       ///< α
  bool significant = false;

  /// e.g. "held-out correlation 0.12 over 9 rollouts: Fisher z 0.32 <= 1.64 (level 0.05)".
  std::string describe() const;
};

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1 (bisection on erfc to double precision).
double normal_quantile(double p);

/// Fisher-z test of a held-out correlation from n distinct pairs (n ≥ 4).
CouplingTest fisher_z_test(double heldout_correlation, int n, double level);

/// KCCA of the reference joint's noise (view x) against joint j's (view y), first component.
struct JointCoupling {
  int joint = 0;
  KccaModel model;
  CouplingTest test;
  /// Linear pre-image direction of joint j (unit K-vector): least squares of the training
  /// ε_j on the training variates v (centred) gives b = E_jᵀv / vᵀv; any ridge would only
  /// rescale b, and guidance fixes the scale by its calibration, so only b̂ = b/‖b‖ is
  /// kept. Zero when v is zero.
  Eigen::VectorXd direction;
};

/// The PCM in force and the couplings behind it.
struct PseudoCovariance {
  int reference_joint = 0;
  /// M × M, symmetric. Diagonal: kernel variance Γ(ε_i, ε_i) = trace(K̃_i)/n, the mean of
  /// the centred Gaussian kernel's diagonal over the n training pairs = the total variance
  /// of the centred feature map Φ(ε_i); with k(x, x) = 1 it equals 1 − 1ᵀK_i1/n², in
  /// [0, 1 − 1/n]. Off the diagonal in the reference row and column: Θ(ref, j) = ρ_j, the
  /// regularised canonical correlation of the fit, in [0, 1). Between two non-reference
  /// joints: NaN (not estimated; the paper's "*" entries).
  Eigen::MatrixXd matrix;
  std::vector<std::optional<JointCoupling>> couplings;  ///< per joint; none for the reference

  /// Held-out correlation per joint (NaN for the reference joint).
  Eigen::VectorXd heldout_correlations() const;
};

/// Fits the PCM on `recorded`; nullopt when either side of the split has fewer distinct
/// rollouts than pcm_min_train_rollouts / pcm_min_test_rollouts. `kcca.width_x` is the
/// reference joint's kernel width and `kcca.width_y` the other joint's; 0 selects the
/// median heuristic over the distinct training rollouts (duplicates would pull the
/// median towards 0). Only the first canonical component is used (n_components must be 1).
std::optional<PseudoCovariance> fit_pseudo_covariance(const RecordedNoise& recorded, int reference_joint,
                                                      const KccaOptions& kcca, double level);

/// The dependence diagnostic of one coupling of one PCM fit.
struct DependenceCheck {
  int update = 0;                    ///< the update whose recording fitted the PCM
  int joint = 0;                     ///< joint j (the other view is the reference joint)
  double heldout_correlation = 0.0;  ///< of the real pairs (the coupling's test)
  bool significant = false;          ///< whether the real coupling passed the held-out test
  Eigen::VectorXd permuted;          ///< held-out correlation of each permuted fit
};

/// For every coupling of `pcm` (fitted on `recorded` with `kcca`): `permutations` refits
/// with joint j's noise permuted among the samples of each update (uniform permutations
/// from `rng`), each fitted and tested exactly as fit_pseudo_covariance does. `update` tags
/// the checks. Throws InvalidArgument for permutations < 1.
std::vector<DependenceCheck> dependence_diagnostic(const RecordedNoise& recorded, const PseudoCovariance& pcm,
                                                   const KccaOptions& kcca, int permutations, int update,
                                                   std::mt19937_64& rng);

}  // namespace pi2kcca
