#pragma once
// Multi-DOF discrete Dynamical Movement Primitive (paper eq. 1; Ijspeert et al. 2013),
// fitted to one demonstration by locally weighted regression (eqs. 2–3).
//
// Layout convention of the C++ core: a trajectory is DOFs × steps (one column per time
// step, contiguous in memory); the Python bindings present it as steps × DOFs.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "pi2kcca/phase.hpp"

namespace pi2kcca {

/// How the forcing term is scaled per DOF: f = (Σψw/Σψ)·s·(g − y0), or without (g − y0).
/// Under goal_minus_start a DOF with g = y0 gets no forcing at all.
enum class ForcingScaling { goal_minus_start, none };

/// How weights are fitted to a demonstration's forcing term.
/// lwr: per basis function, weighted least squares (paper eqs. 2–3; the default).
/// least_squares: one joint least-squares fit of the normalised mixture Σψw/Σψ, which
/// reproduces a demonstration more closely with few basis functions.
enum class FitMethod { lwr, least_squares };

/// Parameters of the transformation and canonical systems.
struct DmpOptions {
  int n_basis = 10;          ///< K basis functions per DOF, centres evenly spaced in time
  double alpha_z = 25.0;     ///< spring–damper gain α_z
  double beta_z = 25.0 / 4;  ///< β_z; α_z/4 makes the system critically damped
  double phase_end = 0.01;   ///< s(τ): fixes α_s = −ln(phase_end)
  ForcingScaling forcing_scaling = ForcingScaling::goal_minus_start;
  FitMethod fit_method = FitMethod::lwr;

  /// α_s such that the phase reaches `phase_end` at t = τ.
  double alpha_s() const;
  /// Throws InvalidArgument naming the first option that is out of range.
  void validate() const;
};

/// Trajectories of R rollouts of a D-DOF system, each (R·D) × steps: rows r·D … r·D+D−1
/// are rollout r. Velocity and acceleration are the DMP's ẏ = z/τ and ÿ = ż/τ.
struct TrajectoryBatch {
  int n_rollouts = 0;
  int n_dofs = 0;
  Eigen::MatrixXd position, velocity, acceleration;

  /// Allocates for `rollouts` × `dofs` channels over `steps` steps (no-op if already so).
  void resize(int rollouts, int dofs, int steps);
  int n_steps() const { return static_cast<int>(position.cols()); }
  auto position_of(int r) const { return position.middleRows(r * n_dofs, n_dofs); }
  auto velocity_of(int r) const { return velocity.middleRows(r * n_dofs, n_dofs); }
  auto acceleration_of(int r) const { return acceleration.middleRows(r * n_dofs, n_dofs); }
};

/// A D-DOF DMP: start y0, goal g, duration τ and weights (D × K).
///
/// Integration is semi-implicit Euler with fixed dt: z ← z + dt·ż, then y ← y + dt·z/τ.
class Dmp {
 public:
  /// A DMP with zero weights (a critically damped spring towards `goal`).
  Dmp(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, double tau,
      const DmpOptions& options = {});

  /// Fits the weights to a demonstration (D × steps, sampled every `dt`) by LWR. Start,
  /// goal and τ are taken from the demonstration. Velocities and accelerations are
  /// computed by finite differences unless given (each D × steps, or empty).
  static Dmp fit(const Eigen::MatrixXd& demo, double dt, const DmpOptions& options = {},
                 const Eigen::MatrixXd& velocities = {},
                 const Eigen::MatrixXd& accelerations = {});
  /// Fits one DMP to N demonstrations of the same skill (each D × steps_n, sampled every
  /// `dt`; their lengths may differ). Each is time-normalised onto the grid of the mean
  /// number of steps (see time_normalised); start and goal are the mean start and goal,
  /// τ the common duration; the weights come from the stacked forcing targets of all
  /// demonstrations (eqs. 2–3 summed over them, each with its own start and goal). N
  /// copies of one demonstration give the fit to it.
  static Dmp fit_demonstrations(const std::vector<Eigen::MatrixXd>& demos, double dt,
                                const DmpOptions& options = {});

  int n_dofs() const { return static_cast<int>(start_.size()); }
  int n_basis() const { return options_.n_basis; }
  const DmpOptions& options() const { return options_; }
  const BasisFunctions& basis() const { return basis_; }
  const Eigen::VectorXd& start() const { return start_; }
  const Eigen::VectorXd& goal() const { return goal_; }
  double tau() const { return tau_; }
  const Eigen::MatrixXd& weights() const { return weights_; }

  void set_goal(const Eigen::VectorXd& goal);
  void set_tau(double tau);
  void set_weights(const Eigen::MatrixXd& weights);

  /// Number of steps that covers [0, τ] with step dt: round(τ/dt) + 1.
  int default_steps(double dt) const;
  /// Phase and basis on the grid of `n_steps` steps of `dt` (−1: default_steps).
  PhaseGrid grid(double dt, int n_steps = -1) const;

  /// Rolls out the DMP's own weights.
  TrajectoryBatch rollout(const PhaseGrid& grid) const;
  /// Rolls out R weight sets given as K × (R·D): column r·D + d holds the K weights of DOF
  /// d in rollout r (the memory layout of a C-ordered R × D × K array). Writes into `out`,
  /// reusing its storage; nothing is allocated per time step.
  void rollout_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                     TrajectoryBatch& out) const;
  /// What a streamed rollout shows after each step n: the step's position, velocity and
  /// acceleration of all R·D channels (channel r·D + d), valid during the call only.
  using StepVisitor = std::function<void(int n, const double* position, const double* velocity,
                                         const double* acceleration)>;
  /// The steps at which a streamed rollout forms the velocity; at the others the
  /// visitor's velocity is null. A consumer that needs it at the end only (the task
  /// costs' terminal term) saves a store per channel and step.
  enum class StreamedVelocity { every_step, last_step };
  /// rollout_batch without storing the trajectories: each step is handed to `visit` and
  /// its buffers are reused two steps later, so a consumer that needs only per-step sums
  /// (the task costs) needs no position, velocity or acceleration buffers of (R·D) × steps
  /// (only the forcing mixture of every step is computed up front, in one product).
  void stream_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                    const StepVisitor& visit, StreamedVelocity velocity = StreamedVelocity::every_step) const;
  /// Rolls out R rollouts whose forcing mixture Σψ_i w_i/Σψ_i is given per step:
  /// `mixture` is (R·D) × steps. This serves weights that change along the movement (PI²
  /// with per-step noise); rollout_batch is the case of constant weights.
  void rollout_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                       TrajectoryBatch& out) const;
  /// rollout_mixture streamed to `visit` step by step, as stream_batch does: for a caller
  /// that has formed the mixture itself (the learner forms θ's and the noise's parts apart,
  /// since PI²'s update needs the noise's part too).
  void stream_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                      const StepVisitor& visit, StreamedVelocity velocity = StreamedVelocity::every_step) const;
  /// stream_mixture of the mixture noise + mean, given apart: `noise` is (R·D) × steps and
  /// `mean` D × steps, the same for every rollout (the learner's g_iᵀε and g_iᵀθ). Each
  /// step's sum is formed as the step is integrated, so no (R·D) × steps matrix of it is
  /// written and read back; the trajectory is the one stream_mixture gives for that sum.
  void stream_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& noise,
                      const Eigen::Ref<const Eigen::MatrixXd>& mean, const StepVisitor& visit,
                      StreamedVelocity velocity = StreamedVelocity::every_step) const;

  /// Forcing scale per DOF: (g − y0) or 1, depending on options().forcing_scaling.
  Eigen::VectorXd forcing_scale() const;

 private:
  void check_grid(const PhaseGrid& grid) const;
  // Checks a K × (R·D) weight batch for `grid` (shape, finite, size); returns R.
  int check_weights(const Eigen::Ref<const Eigen::MatrixXd>& weights, const PhaseGrid& grid) const;
  // Checks an (R·D) × steps mixture on `grid`; returns R.
  int check_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture) const;
  // Integrates, handing each step to `visit` (stream_batch, stream_mixture).
  template <typename MixtureAt>
  void stream_steps(const PhaseGrid& grid, int rollouts, MixtureAt&& mixture_at, const StepVisitor& visit,
                    StreamedVelocity velocity) const;
  // Integrates `channels` = R·D channels, two steps per pass: mixture_at(n) points at
  // step n's mixture (one part, or two summed in the step: StepMixture); columns(n) gives
  // where step n's position, velocity and acceleration go (position or velocity null: not
  // wanted); after(n, position, columns) is called once the pass that holds step n is
  // done, with the position step n started from.
  template <typename MixtureAt, typename Columns, typename After>
  void integrate(const PhaseGrid& grid, int rollouts, MixtureAt&& mixture_at, Columns&& columns,
                 After&& after) const;

  DmpOptions options_;
  BasisFunctions basis_;
  Eigen::VectorXd start_, goal_;
  double tau_;
  Eigen::MatrixXd weights_;  // D × K
};

/// Throws InvalidArgument when `channels` × the grid's steps exceeds max_batch_values.
void check_batch_size(Eigen::Index channels, const PhaseGrid& grid);

/// Steps of `dt` that cover [0, duration]: round(duration/dt) + 1 (at most max_steps).
int steps_covering(double duration, double dt);

/// Minimum-jerk trajectory from `start` to `goal` over `duration`, sampled every `dt`
/// (D × steps, steps = round(duration/dt) + 1): y = y0 + (g − y0)(10u³ − 15u⁴ + 6u⁵).
Eigen::MatrixXd minimum_jerk(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                             double duration, double dt);

/// The demonstrations (each D × steps_n, every `dt`) on the common grid that
/// Dmp::fit_demonstrations fits on: round(mean(steps_n − 1)) + 1 steps, each demonstration
/// stretched in time and interpolated linearly. Checks them as fit_demonstrations does.
std::vector<Eigen::MatrixXd> time_normalised(const std::vector<Eigen::MatrixXd>& demos, double dt,
                                             const DmpOptions& options = {});

/// Derivative along time (columns) by central differences, one-sided at the ends.
Eigen::MatrixXd finite_difference(const Eigen::MatrixXd& samples, double dt);

}  // namespace pi2kcca
