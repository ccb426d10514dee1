#pragma once
// PI²-KCCA (paper §3.3, Fig. 2; docs/design.md §2 "PCM and guidance"): after each update the
// cost-decrease rate Trate decides whether the update's noise is recorded into the PCM
// (Trate > Trate_max), whether the next update's noise is guided by it (Trate < Trate_min
// and a PCM exists), or neither.
//
// Guided noise of joint j given the reference joint's plain draw ε_ref (per rollout r of
// a batch of R):
//   u_r  = first canonical variate of ε_ref,r (KCCA transform, training centring);
//   ẑ_r  = (u_r − ū)/√(Σ_r (u_r − ū)²/R), the batch-standardised score; in standardised
//          canonical units the predicted partner is v̂ = ρ·ẑ (eq. 16: K̃_jβ = λK̃_iα);
//   ε_j,r ← √(1 − ρ²)·z_j,r + ρ·√(tr Σ_j)·ẑ_r·b̂,
// with z_j,r ~ N(0, Σ_j) the plain draw of joint j and b̂ the coupling's unit pre-image
// direction. Calibration: the predicted part is centred over the batch and has
// Σ_r ‖ρ√(tr Σ_j) ẑ_r b̂‖²/R = ρ² tr Σ_j exactly; z_j is independent of ε_ref with
// E‖z_j‖² = tr Σ_j, so E ε_j = 0 and E‖ε_j‖² = ρ² tr Σ_j + (1 − ρ²) tr Σ_j = tr Σ_j: the
// guided noise has zero mean and the covariance trace of Σ_j (exploration does not
// collapse), and ρ² of it is explained by ε_ref, as v | u in a standardised pair with
// correlation ρ. The guided noise starts from the plain draw, so a guided update consumes
// exactly the random numbers an unguided one would.
//
// Per-step noise (the paper's ε_{t,k}, eqs. 4–6): every time step's batch of R noise
// vectors is guided in the same way, at every step; recording keeps the noise of
// `recorded_steps` evenly spaced steps, each weighted by that step's P(τ_{t,k}).
//
// Shuffled control: with `shuffle_reference` the standardised scores ẑ_r are permuted
// among the batch's rollouts before they predict joint j. The guided noise keeps its
// distribution and its batch sum of squares exactly (a permutation changes neither the
// mean nor the spread of ẑ), but loses its link to the reference joint's own noise. Its
// permutations, and those of the dependence diagnostic, come from generators of their own
// (seeded from the run's seed), so the run's noise stream is the one PI²-KCCA draws.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "pi2kcca/exploration.hpp"
#include "pi2kcca/kcca.hpp"
#include "pi2kcca/pcm.hpp"
#include "pi2kcca/recorded_noise.hpp"

namespace pi2kcca {

/// Options of PI²-KCCA's recording and guidance; defaults from the paper (§3.3) and
/// docs/design.md §2 (what the paper leaves open: Trate is the relative decrease of the
/// noise-free cost; the pre-image of eq. 16 is a linear direction; what is recorded is the
/// noise of the rollouts PI² just used, resampled by their probabilities).
struct KccaGuidanceOptions {
  double trate_max = 0.4;   ///< record an update's noise when its Trate > trate_max (+inf: never)
  double trate_min = 0.2;   ///< guide the next update when Trate < trate_min (−inf: never)
  int n_max = 100;          ///< resampled pairs kept, newest first (>= 7: 3 train + 4 test)
  int reference_joint = 0;  ///< the joint whose noise stays plain and predicts the others
  /// KCCA of each pair: kappa; width_x is the reference joint's kernel width, width_y the
  /// other joint's (0: median heuristic over the distinct training rollouts).
  KccaOptions kcca;
  double significance = 0.05;  ///< level α of the held-out Fisher-z test, in (0, 1)
  /// Per-step noise only: the evenly spaced time steps whose noise a recorded update adds
  /// (R samples each, by that step's probabilities). 10 with R = 10 fills n_max = 100 with
  /// one update's samples spread over the whole movement.
  int recorded_steps = 10;
  /// The shuffled control (method pi2-kcca-shuffled): permute the reference joint's
  /// canonical variates among the batch's rollouts before they predict joint j.
  bool shuffle_reference = false;
  /// Dependence diagnostic: permuted refits per coupling at every PCM fit (0: none).
  int diagnostic_permutations = 10;

  /// Throws InvalidArgument naming the first option out of range for a `dofs`-DOF DMP.
  void validate(int dofs) const;
};

/// What guidance did to one batch: the joints it guided and, for each joint it left
/// plain, the reason.
struct GuidanceOutcome {
  std::vector<int> guided;
  std::vector<std::pair<int, std::string>> unguided;
};

/// Replaces, in `eps` (K × (R·D), plain draws from `exploration`), the noise of every
/// joint whose coupling is significant by its guided noise (see the file comment). With
/// `shuffle` the scores are permuted by it first (the shuffled control).
GuidanceOutcome guide_noise(const PseudoCovariance& pcm, const Exploration& exploration,
                            Eigen::MatrixXd& eps, std::mt19937_64* shuffle = nullptr);

/// How the exploration noise of an update was produced (History.mode): plain random
/// noise, plain noise then recorded into the PCM, or guided by the PCM.
enum class ExplorationMode { random, record, guided };
std::string mode_name(ExplorationMode mode);  ///< "random", "record", "guided"

/// The state of PI²-KCCA between the updates of one run (Fig. 2).
class KccaGuidance {
 public:
  /// `seed` seeds the generators of the shuffled control and of the diagnostic.
  KccaGuidance(const KccaGuidanceOptions& options, int dofs, std::uint64_t seed = 0);

  /// Before update `update`'s rollouts: guides the plain noise batches (one per rollout
  /// set, or one per time step with per-step noise) if the last Trate asked for it; one
  /// `log` line per joint left plain, saying why (and at how many steps).
  void explore(int update, const Exploration& exploration, const std::vector<Eigen::MatrixXd*>& batches,
               std::vector<std::string>& log);
  void explore(int update, const Exploration& exploration, Eigen::MatrixXd& eps,
               std::vector<std::string>& log);

  /// After the update: `trate` is its cost-decrease rate, `batches` the noise of the
  /// rollouts PI² used and row b of `probabilities` the probabilities of batch b (P̄_k
  /// per rollout; P(τ_{t,k}) per step). Records them when Trate > trate_max and the
  /// noise was not guided (guided pairs carry the model's own dependence, so recording
  /// them would let the PCM confirm itself), refits the PCM, runs the diagnostic, and
  /// decides the next update. Returns this update's mode: guided if any joint was guided,
  /// else record if recorded, else random.
  ExplorationMode conclude(int update, double trate, const std::vector<const Eigen::MatrixXd*>& batches,
                           const Eigen::MatrixXd& probabilities, std::vector<std::string>& log);
  ExplorationMode conclude(int update, double trate, const Eigen::MatrixXd& eps,
                           const Eigen::VectorXd& probabilities, std::vector<std::string>& log);

  /// The PCM in force (none before the first fit).
  const std::optional<PseudoCovariance>& pcm() const { return pcm_; }
  /// The dependence diagnostic of every PCM fit so far.
  const std::vector<DependenceCheck>& dependence() const { return dependence_; }
  /// The recorded samples the PCM is fitted on.
  const RecordedNoise& recorded() const { return recorded_; }

 private:
  void record(int update, const std::vector<const Eigen::MatrixXd*>& batches, const Eigen::MatrixXd& probabilities);

  KccaGuidanceOptions options_;
  int dofs_;
  RecordedNoise recorded_;
  std::optional<PseudoCovariance> pcm_;
  std::vector<DependenceCheck> dependence_;
  std::mt19937_64 shuffle_rng_, diagnostic_rng_;
  bool guide_next_ = false;
  bool guided_now_ = false;
};

/// The time steps recorded out of `n_steps`: `count` evenly spaced ones, the middles of
/// equal parts (all steps when count ≥ n_steps).
std::vector<int> recorded_step_indices(int n_steps, int count);

}  // namespace pi2kcca
