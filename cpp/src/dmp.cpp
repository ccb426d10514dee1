#include "pi2kcca/dmp.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>
#include <utility>

#include "basis_product.hpp"
#include "fixed_dofs.hpp"
#include "pi2kcca/checks.hpp"

namespace pi2kcca {

double DmpOptions::alpha_s() const { return -std::log(phase_end); }

void DmpOptions::validate() const {
  if (n_basis < 1)
    throw InvalidArgument("DmpOptions.n_basis must be >= 1, got " + std::to_string(n_basis));
  require_positive(alpha_z, "DmpOptions.alpha_z");
  require_positive(beta_z, "DmpOptions.beta_z");
  if (!(phase_end > 0.0 && phase_end < 1.0))
    throw InvalidArgument("DmpOptions.phase_end must be in (0, 1), got " + show(phase_end));
}

void TrajectoryBatch::resize(int rollouts, int dofs, int steps) {
  n_rollouts = rollouts;
  n_dofs = dofs;
  const Eigen::Index channels = static_cast<Eigen::Index>(rollouts) * dofs;
  position.resize(channels, steps);
  velocity.resize(channels, steps);
  acceleration.resize(channels, steps);
}

int steps_covering(double duration, double dt) {
  // Checked in floating point first: a tiny dt would overflow the integer step count.
  const double steps = std::round(duration / dt) + 1.0;
  if (!(steps <= static_cast<double>(max_steps)))
    throw InvalidArgument("duration/dt = " + show(duration / dt) + " is more than " +
                          std::to_string(max_steps) + " steps");
  return static_cast<int>(steps);
}

Dmp::Dmp(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, double tau,
         const DmpOptions& options)
    : options_(options), start_(start), goal_(goal), tau_(tau) {
  options_.validate();
  if (start.size() == 0) throw InvalidArgument("start is empty: a DMP needs at least one DOF");
  require_shape(goal, start.size(), 1, "goal");
  require_finite(start, "start");
  require_finite(goal, "goal");
  require_positive(tau, "tau");
  basis_ = BasisFunctions::evenly_spaced_in_time(options_.n_basis, options_.alpha_s());
  weights_ = Eigen::MatrixXd::Zero(start.size(), options_.n_basis);
}

void Dmp::set_goal(const Eigen::VectorXd& goal) {
  require_shape(goal, n_dofs(), 1, "goal");
  require_finite(goal, "goal");
  goal_ = goal;
}

void Dmp::set_tau(double tau) {
  require_positive(tau, "tau");
  tau_ = tau;
}

void Dmp::set_weights(const Eigen::MatrixXd& weights) {
  require_shape(weights, n_dofs(), n_basis(), "weights");
  require_finite(weights, "weights");
  weights_ = weights;
}

int Dmp::default_steps(double dt) const {
  require_positive(dt, "dt");
  return steps_covering(tau_, dt);
}

PhaseGrid Dmp::grid(double dt, int n_steps) const {
  return PhaseGrid::make(basis_, options_.alpha_s(), tau_, dt,
                         n_steps == -1 ? default_steps(dt) : n_steps);
}

Eigen::VectorXd Dmp::forcing_scale() const {
  if (options_.forcing_scaling == ForcingScaling::none)
    return Eigen::VectorXd::Ones(n_dofs());
  return goal_ - start_;
}

void Dmp::check_grid(const PhaseGrid& grid) const {
  if (grid.n_basis() != n_basis())
    throw InvalidArgument("grid has " + std::to_string(grid.n_basis()) +
                          " basis functions, the DMP " + std::to_string(n_basis()));
  if (grid.tau != tau_)
    throw InvalidArgument("grid was made for tau = " + show(grid.tau) + ", the DMP has tau = " + show(tau_));
  // Semi-implicit Euler on τż = α_z(β_z(g − y) − z), τẏ = z is stable iff, with h = dt/τ
  // and x = h·α_z, x < 2 and x·(2 + h·β_z) < 4 (Jury's conditions on the step's 2 × 2
  // matrix, trace 2 − x − x·h·β_z, determinant 1 − x); beyond, every rollout diverges.
  const double h = grid.dt / tau_, x = h * options_.alpha_z;
  if (!(x < 2.0 && x * (2.0 + h * options_.beta_z) < 4.0))
    throw InvalidArgument("dt = " + show(grid.dt) + " is too large for alpha_z = " + show(options_.alpha_z) +
                          ", beta_z = " + show(options_.beta_z) + " and tau = " + show(tau_) +
                          ": the integration diverges (needs dt/tau·alpha_z < 2 and "
                          "dt/tau·alpha_z·(2 + dt/tau·beta_z) < 4)");
}

TrajectoryBatch Dmp::rollout(const PhaseGrid& grid) const {
  TrajectoryBatch out;
  const Eigen::MatrixXd stacked = weights_.transpose();  // K × D: one rollout
  rollout_batch(grid, stacked, out);
  return out;
}

int Dmp::check_weights(const Eigen::Ref<const Eigen::MatrixXd>& weights, const PhaseGrid& grid) const {
  const int d = n_dofs();
  if (weights.rows() != n_basis() || weights.cols() == 0 || weights.cols() % d != 0)
    throw InvalidArgument("weights have shape (" + std::to_string(weights.rows()) + ", " +
                          std::to_string(weights.cols()) + "), expected (" +
                          std::to_string(n_basis()) + ", R·" + std::to_string(d) + ")");
  require_finite(weights, "weights");
  check_batch_size(weights.cols(), grid);
  return static_cast<int>(weights.cols() / d);
}

void check_batch_size(Eigen::Index channels, const PhaseGrid& grid) {
  if (static_cast<double>(channels) * grid.n_steps() > static_cast<double>(max_batch_values))
    throw InvalidArgument("a batch of " + std::to_string(channels) + " rollout channels × " +
                          std::to_string(grid.n_steps()) + " steps is more than the " +
                          std::to_string(max_batch_values) + " values a trajectory buffer may hold");
}

namespace {

// Where one step's results go; a null position or velocity is not wanted at that step.
struct StepColumns {
  double* position;
  double* velocity;
  double* acceleration;
};

// Step n's forcing mixture of every channel: `part` alone, or part + repeated_mean (θ's
// part of the learner's split, repeated for every rollout) when that is not null.
struct StepMixture {
  const double* part;
  const double* repeated_mean;
};

// Mixture Σ_i w_i·(ψ_i/Σψ)(t_n) of every channel and step, from one matrix product for
// the whole grid (one large product is far cheaper than a small one per step).
struct WeightMixture {
  Eigen::MatrixXd all;  // (R·D) × steps

  WeightMixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights) {
    detail::transposed_product(weights, grid.basis_t, grid.basis_support, all);
  }
  StepMixture operator()(int n) const { return {all.col(n).data(), nullptr}; }
};

// Where each step goes when the whole trajectory is kept: the step's columns.
auto stored_columns(TrajectoryBatch& out) {
  return [&out](int n) {
    return StepColumns{out.position.col(n).data(), out.velocity.col(n).data(), out.acceleration.col(n).data()};
  };
}

void nothing_after(int, const double*, const StepColumns&) {}

}  // namespace

void Dmp::rollout_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                        TrajectoryBatch& out) const {
  check_grid(grid);
  const int rollouts = check_weights(weights, grid);
  out.resize(rollouts, n_dofs(), grid.n_steps());
  integrate(grid, rollouts, WeightMixture(grid, weights), stored_columns(out),
            nothing_after);
}

void Dmp::stream_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                       const StepVisitor& visit, StreamedVelocity velocity) const {
  check_grid(grid);
  const int rollouts = check_weights(weights, grid);  // before the mixture's product
  stream_steps(grid, rollouts, WeightMixture(grid, weights), visit, velocity);
}

template <typename MixtureAt>
void Dmp::stream_steps(const PhaseGrid& grid, int rollouts, MixtureAt&& mixture_at, const StepVisitor& visit,
                       StreamedVelocity velocity) const {
  // The velocity and acceleration of an even and of an odd step (the steps come in
  // pairs), overwritten pair after pair; the position is the state the step starts from,
  // handed over in place. The velocity is formed only at the steps the visitor needs it
  // (a store per channel and step saved elsewhere).
  Eigen::MatrixXd step(static_cast<Eigen::Index>(rollouts) * n_dofs(), 4);
  const int last = grid.n_steps() - 1;
  integrate(
      grid, rollouts, std::forward<MixtureAt>(mixture_at),
      [&](int n) {
        const bool with_velocity = velocity == StreamedVelocity::every_step || n == last;
        const Eigen::Index parity = n % 2;
        return StepColumns{nullptr, with_velocity ? step.col(parity).data() : nullptr, step.col(2 + parity).data()};
      },
      [&](int n, const double* position, const StepColumns& columns) {
        visit(n, position, columns.velocity, columns.acceleration);
      });
}

int Dmp::check_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture) const {
  check_grid(grid);
  const int d = n_dofs();
  if (mixture.cols() != grid.n_steps() || mixture.rows() == 0 || mixture.rows() % d != 0)
    throw InvalidArgument("mixture has shape (" + std::to_string(mixture.rows()) + ", " +
                          std::to_string(mixture.cols()) + "), expected (R·" + std::to_string(d) +
                          ", " + std::to_string(grid.n_steps()) + ")");
  check_batch_size(mixture.rows(), grid);
  return static_cast<int>(mixture.rows() / d);
}

namespace {

// Step n's mixture is column n of a given (R·D) × steps matrix.
auto given_mixture(const Eigen::Ref<const Eigen::MatrixXd>& mixture) {
  return [&mixture](int n) { return StepMixture{mixture.col(n).data(), nullptr}; };
}

// Step n's mixture is column n of the noise's part plus θ's part (D × steps) repeated for
// every rollout, copied into a step's buffer (one for even and one for odd steps, which
// are integrated in pairs): the sum is formed in the integration step, so no (R·D) ×
// steps matrix of it is written and read back.
class SplitMixture {
 public:
  SplitMixture(const Eigen::Ref<const Eigen::MatrixXd>& noise, const Eigen::Ref<const Eigen::MatrixXd>& mean)
      : noise_(noise), mean_(mean), repeated_(noise.rows(), 2), period_(std::lcm(mean.rows(), Eigen::Index(kLanes))) {}
  StepMixture operator()(int n) {
    namespace simd = Eigen::internal;
    double* repeated = repeated_.col(n % 2).data();
    const double* mean = mean_.col(n).data();
    const Eigen::Index dofs = mean_.rows(), channels = repeated_.rows();
    // One period of lcm(D, lanes) channels entry by entry (both it and R·D are multiples of
    // D), then each of its packets loaded once and stored a period, two, … on: the pattern
    // repeats every D channels. Entries beyond the whole packets from a period back.
    const Eigen::Index first = std::min(period_, channels), packed = channels / kLanes * kLanes;
    for (Eigen::Index c0 = 0; c0 < first; c0 += dofs)
      for (Eigen::Index d = 0; d < dofs; ++d) repeated[c0 + d] = mean[d];
    for (Eigen::Index p = 0; p + kLanes <= first; p += kLanes) {
      const Packet x = simd::ploadu<Packet>(repeated + p);
      for (Eigen::Index c = p + period_; c + kLanes <= channels; c += period_) simd::pstoreu(repeated + c, x);
    }
    for (Eigen::Index c = std::max(packed, first); c < channels; ++c) repeated[c] = repeated[c - period_];
    return {noise_.col(n).data(), repeated};
  }

 private:
  using Packet = detail::Packet;
  static constexpr int kLanes = detail::kLanes;
  const Eigen::Ref<const Eigen::MatrixXd>& noise_;
  const Eigen::Ref<const Eigen::MatrixXd>& mean_;
  Eigen::MatrixXd repeated_;  // R·D × 2: step n's θ part of every channel, column n mod 2
  Eigen::Index period_;       // lcm(D, lanes): the copy's distance
};

}  // namespace

void Dmp::rollout_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                          TrajectoryBatch& out) const {
  const int rollouts = check_mixture(grid, mixture);
  out.resize(rollouts, n_dofs(), grid.n_steps());
  integrate(grid, rollouts, given_mixture(mixture), stored_columns(out), nothing_after);
}

void Dmp::stream_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                         const StepVisitor& visit, StreamedVelocity velocity) const {
  stream_steps(grid, check_mixture(grid, mixture), given_mixture(mixture), visit, velocity);
}

void Dmp::stream_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& noise,
                         const Eigen::Ref<const Eigen::MatrixXd>& mean, const StepVisitor& visit,
                         StreamedVelocity velocity) const {
  const int rollouts = check_mixture(grid, noise);
  if (mean.rows() != n_dofs() || mean.cols() != grid.n_steps())
    throw InvalidArgument("mean mixture has shape (" + std::to_string(mean.rows()) + ", " +
                          std::to_string(mean.cols()) + "), expected (" + std::to_string(n_dofs()) + ", " +
                          std::to_string(grid.n_steps()) + ")");
  stream_steps(grid, rollouts, SplitMixture(noise, mean), visit, velocity);
}

namespace {

// Constants of the transformation system for one integration (eq. 1).
struct SpringConstants {
  double az, azbz, inv_tau, inv_tau2, z_gain, y_gain;
};

// One step of a channel from (y, z) with forcing mixture·gate·scale: returns ÿ and leaves
// (y, z) advanced. One expression, as the compiler fuses its multiply-adds.
[[gnu::always_inline]] inline double advance(const SpringConstants& k, double goal, double mixture, double gate,
                                             double scale, double& y, double& z) {
  const double a = (k.azbz * (goal - y) - k.az * z + mixture * gate * scale) * k.inv_tau2;
  z = z + k.z_gain * a;
  y = y + k.y_gain * z;
  return a;
}

// One semi-implicit Euler step of every channel: τż = α_z(β_z(g − y) − z) + f(s) with
// f = mixture·s·scale, ẏ = z/τ, ÿ = ż/τ; velocity first, then position with the new
// velocity. kSteps = 2 takes two steps per pass, the state between them in registers:
// per channel and pair 6 loads (8 with the mixture in two parts) and 5 stores, against
// 10 and 6 for two single steps (the pass is load- and store-bound), the same operations
// in the same order. The state (y, z) is read from one pair of buffers and written to
// another; y after the first of two steps goes to y_mid (the second step's position), and
// the position and velocity columns are written only where asked for (kPosition: the
// first step's position, as y_mid holds the second's; kVelocity: both steps').
// Restrict-qualified buffers never overlap, so the loop vectorises.
template <int kSteps, bool kPosition, bool kVelocity, bool kSplit>
void step_channels(Eigen::Index channels, const SpringConstants& k, double gate0, double gate1,
                   const double* __restrict goal, const double* __restrict scale, const double* __restrict part0,
                   const double* __restrict mean0, const double* __restrict part1, const double* __restrict mean1,
                   const double* __restrict y, const double* __restrict z, double* __restrict y_mid,
                   double* __restrict y_next, double* __restrict z_next, double* __restrict pos,
                   double* __restrict vel0, double* __restrict vel1, double* __restrict acc0,
                   double* __restrict acc1) {
  for (Eigen::Index c = 0; c < channels; ++c) {
    double yc = y[c], zc = z[c];
    const double m0 = kSplit ? part0[c] + mean0[c] : part0[c];
    if constexpr (kPosition) pos[c] = yc;
    if constexpr (kVelocity) vel0[c] = zc * k.inv_tau;
    acc0[c] = advance(k, goal[c], m0, gate0, scale[c], yc, zc);
    if constexpr (kSteps == 2) {
      const double m1 = kSplit ? part1[c] + mean1[c] : part1[c];
      y_mid[c] = yc;
      if constexpr (kVelocity) vel1[c] = zc * k.inv_tau;
      acc1[c] = advance(k, goal[c], m1, gate1, scale[c], yc, zc);
    }
    z_next[c] = zc;
    y_next[c] = yc;
  }
}

}  // namespace

template <typename MixtureAt, typename Columns, typename After>
void Dmp::integrate(const PhaseGrid& grid, int rollouts, MixtureAt&& mixture_at, Columns&& columns,
                    After&& after) const {
  // Every channel (rollout, DOF) is an independent 1-D system: integrate all of them at
  // once, two time steps (contiguous columns) at a time, in one fused pass per pair.
  const int steps = grid.n_steps();
  const Eigen::Index channels = static_cast<Eigen::Index>(rollouts) * n_dofs();
  const Eigen::VectorXd scale = forcing_scale().replicate(rollouts, 1);
  const Eigen::VectorXd goal = goal_.replicate(rollouts, 1);
  // Columns y, z of the state a pair starts from, and (the other pair) of the next one;
  // then the y between the two steps when no position column takes it, and the velocity
  // of a step whose velocity is not wanted but formed beside its pair's.
  Eigen::MatrixXd state(channels, 6);
  state.col(0) = start_.replicate(rollouts, 1);
  state.col(1).setZero();
  const double inv_tau = 1.0 / tau_;
  const SpringConstants k{options_.alpha_z, options_.alpha_z * options_.beta_z, inv_tau,
                          inv_tau * inv_tau, grid.dt * tau_, grid.dt * inv_tau};
  for (int n = 0; n < steps; n += 2) {
    const bool pair = n + 1 < steps;
    double* now = state.col(2 * ((n / 2) % 2)).data();
    double* next = state.col(2 * ((n / 2 + 1) % 2)).data();
    const StepColumns out[2] = {columns(n), pair ? columns(n + 1) : StepColumns{}};
    const StepMixture mixture[2] = {mixture_at(n), pair ? mixture_at(n + 1) : StepMixture{}};
    const double gate[2] = {grid.phase[n], pair ? grid.phase[n + 1] : 0.0};
    double* y_mid = out[1].position ? out[1].position : state.col(4).data();
    const bool with_velocity = out[0].velocity || out[1].velocity;
    double* const vel[2] = {out[0].velocity ? out[0].velocity : state.col(5).data(),
                            out[1].velocity ? out[1].velocity : state.col(5).data()};
    double* const acc[2] = {out[0].acceleration, out[1].acceleration};
    const auto kernel = [&](auto two, auto with_position, auto velocity, auto split) {
      step_channels<two.value ? 2 : 1, with_position.value, velocity.value, split.value>(
          channels, k, gate[0], gate[1], goal.data(), scale.data(), mixture[0].part, mixture[0].repeated_mean,
          mixture[1].part, mixture[1].repeated_mean, now, now + channels, y_mid, next, next + channels,
          out[0].position, vel[0], vel[1], acc[0], acc[1]);
    };
    // The kernel's compile-time choices, from run-time flags.
    const auto choose = [](bool flag, auto&& then) {
      flag ? then(std::true_type{}) : then(std::false_type{});
    };
    choose(pair, [&](auto two) {
      choose(out[0].position != nullptr, [&](auto with_position) {
        choose(with_velocity, [&](auto velocity) {
          choose(mixture[0].repeated_mean != nullptr, [&](auto split) { kernel(two, with_position, velocity, split); });
        });
      });
    });
    after(n, now, out[0]);
    if (pair) after(n + 1, y_mid, out[1]);
  }
  // Stable but huge (weights or goal − start near the double range) can still overflow;
  // inf or NaN then reaches the last state, whatever step it arose at.
  const Eigen::Index end = 2 * (((steps + 1) / 2) % 2);
  if (!state.col(end).allFinite() || !state.col(end + 1).allFinite())
    throw NumericalError("the rollout overflowed: weights × (goal − start) too large for doubles");
}

Eigen::MatrixXd minimum_jerk(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                             double duration, double dt) {
  if (start.size() == 0) throw InvalidArgument("start is empty");
  require_shape(goal, start.size(), 1, "goal");
  require_finite(start, "start");
  require_finite(goal, "goal");
  require_positive(duration, "duration");
  require_positive(dt, "dt");
  const int steps = steps_covering(duration, dt);
  Eigen::MatrixXd y(start.size(), steps);
  for (int n = 0; n < steps; ++n) {
    const double u = std::min(1.0, n * dt / duration);
    const double blend = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    y.col(n) = start + blend * (goal - start);
  }
  return y;
}

Eigen::MatrixXd finite_difference(const Eigen::MatrixXd& samples, double dt) {
  require_positive(dt, "dt");
  const Eigen::Index n = samples.cols();
  if (n < 2) throw InvalidArgument("finite differences need at least 2 samples");
  Eigen::MatrixXd d(samples.rows(), n);
  d.col(0) = (samples.col(1) - samples.col(0)) / dt;
  d.col(n - 1) = (samples.col(n - 1) - samples.col(n - 2)) / dt;
  if (n > 2)
    d.middleCols(1, n - 2) = (samples.rightCols(n - 2) - samples.leftCols(n - 2)) / (2.0 * dt);
  return d;
}

}  // namespace pi2kcca
