#pragma once
// Reinforcement learning of DMP weights: PI², PI²-CMA, PI^BB, PI²-KCCA (docs/design.md §2). One call runs
// a whole learning run in C++; the History holds everything a report needs.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pi2kcca/coupled_exploration.hpp"
#include "pi2kcca/dmp.hpp"
#include "pi2kcca/evolution_path.hpp"
#include "pi2kcca/exploration.hpp"
#include "pi2kcca/guidance.hpp"
#include "pi2kcca/movement.hpp"
#include "pi2kcca/task.hpp"

namespace pi2kcca {

/// pi2: PI² with exploration decay. pi2_cma: PI² mean update, covariance adaptation
/// (Stulp & Sigaud 2012). pi2bb: episodic PI^BB (total cost, θ = Σ P_k θ_k).
/// pi2_kcca: PI²-CMA whose exploration is guided by the KCCA pseudo covariance matrix.
/// pi2_kcca_shuffled: its control, PI²-CMA with the shuffled guidance
/// (KccaGuidanceOptions::shuffle_reference): same guided-noise distribution, no coupling.
/// pi2_coupled: PI² mean update, one covariance over all D·K weights with the PCM's
/// pattern, adapted like PI²-CMA (coupled_exploration.hpp). pi2_block: the same without
/// cross blocks (its control).
enum class Method { pi2, pi2_cma, pi2bb, pi2_kcca, pi2_kcca_shuffled, pi2_coupled, pi2_block };
/// "pi2", "pi2-cma", "pi2bb", "pi2-kcca", "pi2-kcca-shuffled", "pi2-coupled", "pi2-block"
Method parse_method(const std::string& name);
std::string method_name(Method method);
/// Whether the method explores with KCCA guidance (pi2-kcca and its shuffled control).
bool uses_guidance(Method method);

/// KCCA guidance as an exploration strategy of a base learner (pi2, pi2-cma, pi2bb,
/// pi2-coupled, pi2-block): none, the PCM's guidance, or its shuffled control. The methods
/// pi2-kcca and pi2-kcca-shuffled are pi2-cma with kcca and kcca_shuffled.
enum class Guidance { none, kcca, kcca_shuffled };
Guidance parse_guidance(const std::string& name);  ///< "none", "kcca", "kcca-shuffled"
std::string guidance_name(Guidance guidance);

/// How each update changes the exploration covariance.
/// method_default: decay for pi2, adapt for the others.
enum class CovarianceUpdate { method_default, decay, adapt };

/// Covariance adaptation (PI²-CMA, PI^BB, pi2-coupled, pi2-block): Σ ← (1 − η)Σ + η Σ_new,
/// optionally with an evolution path's rank-one term, eigenvalues bounded.
struct CmaOptions {
  double learning_rate = 0.5;  ///< η in (0, 1]; 1 is the plain Stulp & Sigaud update, which
                               ///< follows a 10-sample estimate and can let Σ swing wildly
  EigenvalueBounds bounds;
  EvolutionPathOptions path;   ///< CMA-ES cumulation (off by default)
};

struct LearnerOptions {
  Method method = Method::pi2_cma;
  int rollouts = 10;             ///< K rollouts per update
  int updates = 100;             ///< number of updates
  double dt = 0.001;             ///< integration step (s)
  int n_steps = -1;              ///< steps per rollout; −1: cover [0, τ]
  Eigen::VectorXd sigma = Eigen::VectorXd::Constant(1, 10.0);  ///< initial std per DOF (1 entry: all)
  NoiseMode noise = NoiseMode::per_rollout;
  double h = 10.0;               ///< eliteness h of the probabilities (eq. 5)
  CovarianceUpdate covariance = CovarianceUpdate::method_default;
  double decay = 0.99;           ///< Σ ← decay·Σ per update when the covariance decays
  int reuse = 0;                 ///< best earlier rollouts re-used in each update
  CmaOptions cma;
  Guidance guidance = Guidance::none;  ///< guidance of a base method (not of pi2-kcca*)
  KccaGuidanceOptions kcca;      ///< recording and guidance; used by the guided methods only
  CouplingOptions coupling;      ///< the reference joint of pi2_coupled

  /// Throws InvalidArgument naming the first option out of range for a `dofs`-DOF DMP.
  void validate(int dofs) const;
  /// The guidance of the run: the method's own (pi2-kcca*) or the `guidance` option.
  Guidance effective_guidance() const;
};

/// The record of one learning run. Index 0 of the per-update arrays of size updates + 1
/// is the DMP before learning; the others are after each update.
struct History {
  Method method = Method::pi2_cma;
  std::uint64_t seed = 0;
  int rollouts_per_update = 0;
  Eigen::VectorXd cost;               ///< noise-free cost J_u (updates + 1)
  Eigen::MatrixXd cost_terms;         ///< its terms, (updates + 1) × n_cost_terms
  Eigen::VectorXd rollout_mean_cost;  ///< mean total cost of the update's fresh rollouts (updates)
  Eigen::VectorXd rollout_min_cost;   ///< their minimum (updates)
  Eigen::MatrixXd exploration;        ///< √(trace Σ_d / K) per DOF, (updates + 1) × D
  std::vector<Eigen::MatrixXd> weights;  ///< θ (D × K) per entry (updates + 1)
  Eigen::VectorXd trate;              ///< (J_{u−1} − J_u)/J_{u−1} per update (updates)
  std::vector<ExplorationMode> mode;  ///< per update
  Eigen::MatrixXd correlations;       ///< PI²-KCCA: held-out correlation ref vs joint of the PCM in force after each update, updates × D (NaN: none / the reference)
  std::vector<Eigen::MatrixXd> pcm;   ///< PI²-KCCA: the PCM in force after each update (empty if none yet)
  std::vector<DependenceCheck> dependence;  ///< PI²-KCCA: the dependence diagnostic of every PCM fit
  std::vector<std::string> log;       ///< notable events (e.g. a guidance fallback and why)
  PhaseGrid grid;                     ///< the time grid of every rollout
  TrajectoryBatch final_trajectory;   ///< noise-free rollout of the final weights (joints)
};

/// Learns the weights of a movement (movement.hpp) for its task. Immutable: run() may be
/// called from several threads; each run owns its random generator, seeded by `seed` alone.
class Learner {
 public:
  /// Learns a joint-space DMP's weights for a task on its joints (a JointMovement).
  Learner(Dmp dmp, Task task, LearnerOptions options);
  /// Learns any movement's weights, e.g. a task-space pose DMP followed by IK.
  Learner(std::shared_ptr<const Movement> movement, LearnerOptions options);
  const Movement& movement() const { return *movement_; }
  const LearnerOptions& options() const { return options_; }

  /// A whole run; the same seed gives a bit-identical History.
  History run(std::uint64_t seed) const;

 private:
  std::shared_ptr<const Movement> movement_;
  LearnerOptions options_;
  PhaseGrid grid_;  // the movement's grid for options_.dt and n_steps, the same for every run
};

}  // namespace pi2kcca
