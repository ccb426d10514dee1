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
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "pi2kcca/exploration.hpp"
#include "pi2kcca/kcca.hpp"
#include "pi2kcca/pcm.hpp"
#include "pi2kcca/recorded_noise.hpp"

namespace pi2kcca {

/// Options of PI²-KCCA's recording and guidance; defaults from the paper (§3.3) and
/// docs/design.md §2.
struct KccaGuidanceOptions {
  double trate_max = 0.4;   ///< record an update's noise when its Trate > trate_max (+inf: never)
  double trate_min = 0.2;   ///< guide the next update when Trate < trate_min (−inf: never)
  int n_max = 100;          ///< resampled pairs kept, newest first (>= 7: 3 train + 4 test)
  int reference_joint = 0;  ///< the joint whose noise stays plain and predicts the others
  /// KCCA of each pair: kappa; width_x is the reference joint's kernel width, width_y the
  /// other joint's (0: median heuristic over the distinct training rollouts).
  KccaOptions kcca;
  double significance = 0.05;  ///< level α of the held-out Fisher-z test, in (0, 1)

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
/// joint whose coupling is significant by its guided noise (see the file comment).
GuidanceOutcome guide_noise(const PseudoCovariance& pcm, const GaussianExploration& exploration,
                            Eigen::MatrixXd& eps);

/// How the exploration noise of an update was produced (History.mode): plain random
/// noise, plain noise then recorded into the PCM, or guided by the PCM.
enum class ExplorationMode { random, record, guided };
std::string mode_name(ExplorationMode mode);  ///< "random", "record", "guided"

/// The state of PI²-KCCA between the updates of one run (Fig. 2).
class KccaGuidance {
 public:
  KccaGuidance(const KccaGuidanceOptions& options, int dofs);

  /// Before update `update`'s rollouts: guides the plain `eps` if the last Trate asked
  /// for it; one `log` line per joint left plain, saying why.
  void explore(int update, const GaussianExploration& exploration, Eigen::MatrixXd& eps,
               std::vector<std::string>& log);

  /// After the update: `trate` is its cost-decrease rate, `eps` and `probabilities` the
  /// noise and P̄_k of the rollouts PI² used. Records them when Trate > trate_max and the
  /// noise was not guided (guided pairs carry the model's own dependence, so recording
  /// them would let the PCM confirm itself), refits the PCM, and decides the next update.
  /// Returns this update's mode: guided if any joint was guided, else record if
  /// recorded, else random.
  ExplorationMode conclude(int update, double trate, const Eigen::MatrixXd& eps,
                           const Eigen::VectorXd& probabilities, std::vector<std::string>& log);

  /// The PCM in force (none before the first fit).
  const std::optional<PseudoCovariance>& pcm() const { return pcm_; }

 private:
  KccaGuidanceOptions options_;
  int dofs_;
  RecordedNoise recorded_;
  std::optional<PseudoCovariance> pcm_;
  bool guide_next_ = false;
  bool guided_now_ = false;
};

}  // namespace pi2kcca
