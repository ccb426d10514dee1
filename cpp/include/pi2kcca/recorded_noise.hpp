#pragma once
// The perturbations PI²-KCCA records (paper §3.2; docs/design.md §2 "PCM and guidance"):
// when an update lowered the cost fast (Trate > Trate_max), the noise of its rollouts is
// kept, resampled in proportion to the PI² probabilities so that the set reflects what
// worked. With per-rollout noise one sample is one rollout's ε (weighted by P̄_k); with
// per-step noise one sample is one rollout's ε_{t,k} at one time step t (weighted by that
// step's P(τ_{t,k}), eq. 5): the paper's "n time samples" of ε̃ ∈ ℝ^{k×n}.
#include <Eigen/Core>
#include <deque>
#include <vector>

namespace pi2kcca {

/// Largest-remainder allocation of `total` copies in proportion to `probabilities`
/// (normalised here): floor(total·p_k) each, then one more to the largest fractional
/// parts, ties to the lower index. Deterministic, so recording draws nothing from the
/// run's random generator and a run that only records stays equal to PI²-CMA.
std::vector<int> proportional_allocation(const Eigen::VectorXd& probabilities, int total);

/// One recorded rollout: the noise of every joint and how many resampled pairs it stands for.
struct RecordedRollout {
  long id = 0;            ///< sequential over the run; distinct rollouts have distinct ids
  int update = 0;         ///< the update it came from (the dependence diagnostic permutes within one)
  int copies = 0;         ///< its multiplicity in the resampled set (> 0)
  Eigen::MatrixXd noise;  ///< K × D: column d is ε_d of that rollout
};

/// The newest `capacity` resampled pairs (ε_ref, ε_j), stored as distinct rollouts with
/// multiplicities; the oldest copies are dropped first.
class RecordedNoise {
 public:
  explicit RecordedNoise(int capacity);

  /// Records one update: `eps` is K × (R·D) (column r·D + d = DOF d of rollout r) and
  /// `probabilities` the R per-rollout probabilities P̄_k PI² gave them. Each update adds
  /// R pairs, allocated by proportional_allocation. `update` tags the samples (one
  /// update may add several batches: one per recorded time step with per-step noise).
  void record(const Eigen::MatrixXd& eps, const Eigen::VectorXd& probabilities, int dofs, int update = 0);

  int capacity() const { return capacity_; }
  int n_pairs() const { return n_pairs_; }  ///< Σ copies, ≤ capacity
  const std::deque<RecordedRollout>& rollouts() const { return rollouts_; }

 private:
  int capacity_;
  int n_pairs_ = 0;
  long next_id_ = 0;
  std::deque<RecordedRollout> rollouts_;
};

}  // namespace pi2kcca
