// The learning loop shared by PI², PI²-CMA, PI^BB, PI²-KCCA, pi2-coupled and pi2-block
// (docs/design.md §2).
#include "pi2kcca/learner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <utility>

#include "basis_product.hpp"
#include "pi2kcca/checks.hpp"
#include "pi2kcca/pi2.hpp"

namespace pi2kcca {

namespace {

// A rollout kept for re-use in later updates: its weights and its (deterministic) state cost.
struct Elite {
  Eigen::MatrixXd weights;         // K × D
  Eigen::VectorXd state_per_step;  // steps
  Eigen::RowVectorXd state_terms;  // n_cost_terms
};

// Buffers of one update, reused across updates (the rollouts and costs are written into
// them; a few small per-update temporaries remain, none per time step).
struct Workspace {
  Eigen::MatrixXd eps;                      // K × (R·D), per-rollout noise
  std::vector<Eigen::MatrixXd> eps_steps;   // per-step noise: one K × (R·D) per step
  Eigen::MatrixXd projections;              // (R·D) × steps: g_iᵀε, per-rollout noise
  Eigen::MatrixXd mixture;                  // (R·D) × steps: the forcing mixture g_iᵀ(θ + ε_t), per-step noise
  CostBatch costs;
  std::vector<Eigen::MatrixXd> coefficients;  // per DOF: a_{i,k}, steps × R
  Eigen::MatrixXd control;                    // control cost per step, steps × R (empty without one)
  Eigen::VectorXd probabilities;              // P̄_k of the rollouts the last update used
  Eigen::MatrixXd step_probabilities;         // P(τ_{t,k}) of the last update (per-step guidance)
};

// A run's two workspaces, kept per thread for its next run: allocated afresh for every
// run, their largest block (the noise projections, 264 KB for 11 rollouts × 6 DOF × 500
// steps) was mapped by glibc and faulted in anew at every run, depending on where glibc's
// adaptive thresholds stood (a 1-update run took twice as long; docs/design.md §6). Every
// buffer is sized and written before it is read in an update, so nothing carries over. A
// run started while another holds the thread's (a run inside a movement's callback) gets
// its own.
struct RunWorkspaces {
  Workspace batch, mean;
};

class WorkspaceLease {
 public:
  WorkspaceLease() : owned_(in_use() ? std::make_unique<RunWorkspaces>() : nullptr) {
    if (!owned_) in_use() = true;
  }
  ~WorkspaceLease() {
    if (!owned_) in_use() = false;
  }
  WorkspaceLease(const WorkspaceLease&) = delete;
  WorkspaceLease& operator=(const WorkspaceLease&) = delete;
  RunWorkspaces& get() { return owned_ ? *owned_ : kept(); }

 private:
  static RunWorkspaces& kept() {
    thread_local RunWorkspaces workspaces;
    return workspaces;
  }
  static bool& in_use() {
    thread_local bool taken = false;
    return taken;
  }
  std::unique_ptr<RunWorkspaces> owned_;
};

Eigen::VectorXd per_dof(const Eigen::VectorXd& sigma, int dofs) {
  return sigma.size() == 1 ? Eigen::VectorXd::Constant(dofs, sigma[0]) : sigma;
}

bool is_coupled(Method method) { return method == Method::pi2_coupled || method == Method::pi2_block; }

bool adapts_covariance(const LearnerOptions& o) {
  if (o.covariance != CovarianceUpdate::method_default) return o.covariance == CovarianceUpdate::adapt;
  return o.method != Method::pi2;
}

class Run {
 public:
  Run(const Movement& movement, const LearnerOptions& options, const PhaseGrid& grid, std::uint64_t seed)
      : movement_(movement),
        task_(movement.task()),
        o_(options),
        rng_(seed),
        grid_(grid),
        dofs_(movement.n_dofs()),
        basis_(movement.n_basis()),
        exploration_(per_dof(options.sigma, movement.n_dofs()), movement.n_basis()),
        theta_(movement.weights().transpose()) {
    if (const Guidance g = o_.effective_guidance(); g != Guidance::none) {
      KccaGuidanceOptions k = o_.kcca;
      k.shuffle_reference = k.shuffle_reference || g == Guidance::kcca_shuffled;
      guidance_.emplace(k, dofs_, seed);
    }
    if (is_coupled(o_.method)) {
      coupled_.emplace(per_dof(options.sigma, dofs_), basis_);
      mask_ = coupling_mask(dofs_, basis_, o_.coupling.reference_joint, o_.method == Method::pi2_coupled);
      paths_.assign(1, Eigen::VectorXd::Zero(dofs_ * basis_));
    } else {
      paths_.assign(dofs_, Eigen::VectorXd::Zero(basis_));
    }
    movement_.check(grid_);
    mean_in_batch_ = movement_.noise_free_is_zero_noise_rollout() && !guidance_ &&
                     o_.noise == NoiseMode::per_rollout;
  }

  History execute() {
    History h;
    h.method = o_.method;
    h.rollouts_per_update = o_.rollouts;
    const int u_count = o_.updates;
    h.cost.resize(u_count + 1);
    h.cost_terms.resize(u_count + 1, n_cost_terms);
    h.rollout_mean_cost.resize(u_count);
    h.rollout_min_cost.resize(u_count);
    h.exploration.resize(u_count + 1, dofs_);
    h.trate.resize(u_count);
    h.correlations = Eigen::MatrixXd::Constant(u_count, dofs_, std::nan(""));
    // θ_u's noise-free rollout runs alone unless update u + 1's batch takes it.
    const auto alone = [&](int u) { return !mean_in_batch_ || u == u_count; };
    if (alone(0)) roll_out_mean(h, 0);
    for (int u = 1; u <= u_count; ++u) {
      const int fresh = sample_and_evaluate(u, h);
      update(u, fresh, h);
      if (alone(u)) roll_out_mean(h, u);
      conclude_guidance(u, h);
    }
    if (guidance_) h.dependence = guidance_->dependence();
    h.grid = grid_;
    notes_.clear();  // the notes of this rollout were logged with the last update
    movement_.joint_rollout(grid_, theta_, h.final_trajectory, notes_);
    return h;
  }

 private:
  // Noise-free rollout of θ on its own (where it does not go with the next batch).
  void roll_out_mean(History& h, int u) {
    notes_.clear();
    detail::transposed_product(theta_, grid_.basis_t, grid_.basis_support, theta_mixture_);
    movement_.noise_free_costs(grid_, theta_mixture_, mean_.costs, notes_);
    log_notes(u, h.log);
    record_mean(h, u);
  }

  // The noise-free rollout of θ_u, whose costs are in mean_: the learning-curve cost J_u,
  // its terms and T_rate of update u.
  void record_mean(History& h, int u) {
    // With ε = 0 (all coefficients zero) the control cost is ½ r Σ_d θ_dᵀθ_d at every step
    // (and the costs' control column is already 0 without a control cost).
    if (const double r = task_.weights().control; r != 0.0) {
      const std::vector<Eigen::MatrixXd> no_noise(dofs_, Eigen::MatrixXd::Zero(grid_.n_steps(), 1));
      mean_.costs.terms(0, control_term) = control_costs(grid_, theta_, no_noise, r).sum();
    }
    check_finite(mean_.costs.terms, u, "the noise-free rollout");
    h.cost_terms.row(u) = mean_.costs.terms.row(0);
    h.cost[u] = mean_.costs.terms.row(0).sum();
    h.exploration.row(u) = explorer().magnitude().transpose();
    Eigen::MatrixXd w = theta_.transpose();
    h.weights.push_back(std::move(w));
    if (u > 0) {
      const double before = h.cost[u - 1];
      h.trate[u - 1] = before != 0.0 ? (before - h.cost[u]) / before : 0.0;
    }
  }

  // PI²-KCCA (Fig. 2): this update's mode, and the PCM and correlations in force after it.
  void conclude_guidance(int u, History& h) {
    if (!guidance_) {
      h.mode.push_back(ExplorationMode::random);
      return;
    }
    const Workspace& w = batch_;
    if (o_.noise == NoiseMode::per_rollout) {
      h.mode.push_back(guidance_->conclude(u, h.trate[u - 1], w.eps, w.probabilities, h.log));
    } else {
      std::vector<const Eigen::MatrixXd*> steps;
      for (const Eigen::MatrixXd& e : w.eps_steps) steps.push_back(&e);
      h.mode.push_back(guidance_->conclude(u, h.trate[u - 1], steps, w.step_probabilities, h.log));
    }
    const std::optional<PseudoCovariance>& pcm = guidance_->pcm();
    h.pcm.push_back(pcm ? pcm->matrix : Eigen::MatrixXd());
    if (pcm) h.correlations.row(u - 1) = pcm->heldout_correlations().transpose();
  }

  // The movement's notes on update u's rollouts.
  void log_notes(int u, std::vector<std::string>& log) const {
    for (const std::string& note : notes_) log.push_back("update " + std::to_string(u) + ": " + note);
  }

  void check_finite(const Eigen::MatrixXd& terms, int u, const std::string& what) const {
    for (int t = 0; t < n_cost_terms; ++t)
      for (Eigen::Index r = 0; r < terms.rows(); ++r)
        if (!std::isfinite(terms(r, t)))
          throw NumericalError("update " + std::to_string(u) + ": cost term '" +
                               cost_term_names[t] + "' is NaN or inf in " + what +
                               (what == "the noise-free rollout" ? "" : " " + std::to_string(r)));
  }

  // Draws the update's noise, rolls out, evaluates state and control costs, appends the
  // re-used elites. Returns the number of fresh rollouts. With the noise-free rollout in
  // the batch, it is rolled out too, as the batch's last (noise zero), and recorded as
  // update u − 1's.
  int sample_and_evaluate(int u, History& h) {
    std::vector<std::string>& log = h.log;
    const int r_fresh = o_.rollouts;
    const int r_total = r_fresh + static_cast<int>(elites_.size());
    Workspace& w = batch_;
    if (o_.noise == NoiseMode::per_rollout) {
      explorer().sample(rng_, r_fresh, w.eps);
      if (guidance_) guidance_->explore(u, explorer(), w.eps, log);
      if (mean_in_batch_) detail::transposed_product(theta_, grid_.basis_t, grid_.basis_support, theta_mixture_);
      // The noise's projections g_iᵀε onto every step's basis are both its part of the
      // rollouts' forcing mixture g_iᵀθ + g_iᵀε and what PI²'s update projects (eq. 6):
      // the one large product of an update serves both. The movement adds θ's part as it
      // rolls out.
      detail::transposed_product(w.eps, grid_.basis_t, grid_.basis_support, w.projections, mean_in_batch_ ? dofs_ : 0);
      notes_.clear();
      movement_.evaluate_parts(grid_, w.projections, theta_mixture_, w.costs, notes_);
      if (mean_in_batch_) {
        take_batched_mean(r_fresh);
        record_mean(h, u - 1);
      }
    } else {
      sample_per_step(u, r_fresh, log);
      notes_.clear();
      movement_.evaluate(grid_, w.mixture, w.costs, notes_);
    }
    log_notes(u, log);
    check_finite(w.costs.terms, u, "rollout");
    if (!elites_.empty()) append_elites(r_fresh, r_total);
    compute_coefficients(r_total);
    add_control_cost();
    check_finite(w.costs.terms, u, "rollout");
    return r_fresh;
  }

  // The batch's last rollout, the noise-free one: its cost terms into mean_, the batch cut
  // to the fresh rollouts (the projections keep its zero rows below theirs: every later
  // use reads the rows of the rollouts it has).
  void take_batched_mean(int r_fresh) {
    Workspace& w = batch_;
    mean_.costs.terms = w.costs.terms.row(r_fresh);
    w.costs.per_step.conservativeResize(Eigen::NoChange, r_fresh);
    w.costs.terms.conservativeResize(r_fresh, Eigen::NoChange);
  }

  // ε_{t,k} for every step (eqs. 4–6), guided step by step when PI²-KCCA asks for it,
  // then the basis mixture of θ + ε_t at each step.
  void sample_per_step(int u, int r_fresh, std::vector<std::string>& log) {
    Workspace& w = batch_;
    const int steps = grid_.n_steps();
    w.eps_steps.resize(steps);
    w.mixture.resize(static_cast<Eigen::Index>(r_fresh) * dofs_, steps);
    for (int n = 0; n < steps; ++n) explorer().sample(rng_, r_fresh, w.eps_steps[n]);
    if (guidance_) {
      std::vector<Eigen::MatrixXd*> batches;
      for (Eigen::MatrixXd& e : w.eps_steps) batches.push_back(&e);
      guidance_->explore(u, explorer(), batches, log);
    }
    const Eigen::MatrixXd theta_rep = theta_.replicate(1, r_fresh);
    for (int n = 0; n < steps; ++n)
      w.mixture.col(n).noalias() = (theta_rep + w.eps_steps[n]).transpose() * grid_.basis_t.col(n);
  }

  void append_elites(int r_fresh, int r_total) {
    Workspace& w = batch_;
    const int steps = grid_.n_steps();
    w.eps.conservativeResize(basis_, static_cast<Eigen::Index>(r_total) * dofs_);
    w.costs.per_step.conservativeResize(steps, r_total);
    w.costs.terms.conservativeResize(r_total, n_cost_terms);
    for (size_t e = 0; e < elites_.size(); ++e) {
      const int r = r_fresh + static_cast<int>(e);
      w.eps.middleCols(static_cast<Eigen::Index>(r) * dofs_, dofs_) = elites_[e].weights - theta_;
      w.costs.per_step.col(r) = elites_[e].state_per_step;
      w.costs.terms.row(r) = elites_[e].state_terms;
    }
    const Eigen::Index fresh = static_cast<Eigen::Index>(r_fresh) * dofs_;
    const Eigen::Index reused = static_cast<Eigen::Index>(r_total - r_fresh) * dofs_;
    w.projections.conservativeResize(fresh + reused, steps);
    w.projections.bottomRows(reused).noalias() = w.eps.rightCols(reused).transpose() * grid_.basis_t;
  }

  // a_{i,k} per DOF (see projection_coefficients): with per-step noise for the control
  // cost and the update; with per-rollout noise the update works on the projections, and
  // only a control cost needs the coefficients.
  void compute_coefficients(int r_total) {
    Workspace& w = batch_;
    w.coefficients.resize(dofs_);
    const bool per_rollout = o_.noise == NoiseMode::per_rollout;
    if (per_rollout && task_.weights().control == 0.0) return;
    for (int d = 0; d < dofs_; ++d) {
      if (per_rollout) {
        Eigen::MatrixXd& a = w.coefficients[d];
        a.resize(grid_.n_steps(), r_total);
        for (int r = 0; r < r_total; ++r)
          a.col(r) = w.projections.row(static_cast<Eigen::Index>(r) * dofs_ + d).transpose().cwiseQuotient(grid_.basis_norms);
      } else {
        Eigen::MatrixXd& a = w.coefficients[d];
        a.resize(grid_.n_steps(), r_total);
        for (int n = 0; n < grid_.n_steps(); ++n)
          for (int r = 0; r < r_total; ++r)
            a(n, r) = grid_.basis_t.col(n).dot(w.eps_steps[n].col(r * dofs_ + d)) / grid_.basis_norms[n];
      }
    }
  }

  // eq. 4's control cost of every rollout (control_costs), kept in w.control so that
  // keep_elites can take it out again.
  void add_control_cost() {
    Workspace& w = batch_;
    // Without a control cost the coefficients may be unset; the control term stays 0, and
    // w.control stays empty (keep_elites has nothing to take out).
    if (task_.weights().control == 0.0) {
      w.control.resize(0, 0);
      return;
    }
    w.control = control_costs(grid_, theta_, w.coefficients, task_.weights().control);
    w.costs.per_step += w.control;
    w.costs.terms.col(control_term) = w.control.colwise().sum().transpose();
  }

  void update(int u, int r_fresh, History& h) {
    Workspace& w = batch_;
    const Eigen::MatrixXd s = cost_to_go(w.costs.per_step);
    const Eigen::VectorXd totals = s.row(0).transpose();
    h.rollout_mean_cost[u - 1] = totals.head(r_fresh).mean();
    h.rollout_min_cost[u - 1] = totals.head(r_fresh).minCoeff();
    const bool episodic = o_.method == Method::pi2bb;
    const Eigen::MatrixXd p = episodic ? Eigen::MatrixXd() : path_probabilities(s, o_.h);
    const Eigen::VectorXd p_rollout =
        episodic ? episode_probabilities(totals, o_.h) : time_averaged_probabilities(p);
    const int r_total = static_cast<int>(totals.size());
    w.probabilities = p_rollout;
    if (guidance_ && o_.noise == NoiseMode::per_step) w.step_probabilities = p;
    keep_elites(totals, r_total);

    const bool per_rollout = o_.noise == NoiseMode::per_rollout;
    // δθ per DOF (K × D; in memory the stacked δθ, D·K). PI²: eq. 6 with projection and time
    // averaging, every DOF at once for per-rollout noise.
    Eigen::MatrixXd deltas = !episodic && per_rollout ? pi2_parameter_updates(grid_, p, w.projections.topRows(static_cast<Eigen::Index>(r_total) * dofs_), dofs_)
                                                      : Eigen::MatrixXd(basis_, dofs_);
    Eigen::MatrixXd eps_d(basis_, r_total);
    const bool per_dof_covariances = adapts_covariance(o_) && !coupled_;
    std::vector<Eigen::MatrixXd> blended;  // per DOF, clamped together below
    for (int d = 0; d < dofs_; ++d) {
      if (per_rollout)
        for (int r = 0; r < r_total; ++r) eps_d.col(r) = w.eps.col(r * dofs_ + d);
      // PI^BB: θ_new = Σ_k P_k θ_k.
      if (episodic)
        deltas.col(d) = episodic_delta(d, eps_d, p_rollout);
      else if (!per_rollout)
        deltas.col(d) = pi2_parameter_update(grid_, p, w.coefficients[d]);
      if (per_dof_covariances) blended.push_back(blended_covariance(d, eps_d, p, p_rollout, deltas.col(d)));
      theta_.col(d) += deltas.col(d);
    }
    if (per_dof_covariances) {
      const std::vector<Eigen::MatrixXd> clamped = clamp_eigenvalues(std::move(blended), o_.cma.bounds);
      for (int d = 0; d < dofs_; ++d) exploration_.set_covariance(d, clamped[d]);
    } else if (!adapts_covariance(o_))
      explorer().scale(o_.decay);
    else if (coupled_)
      adapt_coupled(p, p_rollout, deltas);
  }

  Eigen::VectorXd episodic_delta(int d, const Eigen::MatrixXd& eps_d, const Eigen::VectorXd& p) const {
    if (o_.noise == NoiseMode::per_rollout) return eps_d * p;
    // Per-step noise: the episode's mean perturbation of each rollout, weighted by P_k.
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(basis_);
    for (const Eigen::MatrixXd& e : batch_.eps_steps)
      for (Eigen::Index r = 0; r < p.size(); ++r) delta += p[r] * e.col(r * dofs_ + d);
    return delta / static_cast<double>(batch_.eps_steps.size());
  }

  // Σ_new from the noise of this update, low-pass filtered (PI²-CMA; the caller bounds its
  // eigenvalues).
  Eigen::MatrixXd blended_covariance(int d, const Eigen::MatrixXd& eps_d, const Eigen::MatrixXd& p,
                                     const Eigen::VectorXd& p_rollout, const Eigen::VectorXd& delta) {
    const Eigen::MatrixXd estimate =
        o_.noise == NoiseMode::per_rollout ? weighted_covariance(eps_d, p_rollout)
                                           : per_step_estimate(basis_, p, p_rollout, [&](int n, Eigen::MatrixXd& e) {
                                               for (int r = 0; r < o_.rollouts; ++r)
                                                 e.col(r) = batch_.eps_steps[n].col(r * dofs_ + d);
                                             });
    advance_path(d, delta, p_rollout);
    return blend_covariance(exploration_.covariance(d), estimate, o_.cma.learning_rate, o_.cma.path, paths_[d]);
  }

  // pi2-coupled / pi2-block: the same estimate over the stacked noise of all DOFs, then
  // the masked blend and the clamp of the whole matrix (coupled_covariance_step).
  void adapt_coupled(const Eigen::MatrixXd& p, const Eigen::VectorXd& p_rollout, const Eigen::MatrixXd& deltas) {
    const int n = dofs_ * basis_;
    const Eigen::MatrixXd estimate =
        o_.noise == NoiseMode::per_rollout
            ? weighted_covariance(stacked_noise(batch_.eps, dofs_), p_rollout)
            : per_step_estimate(n, p, p_rollout,
                                [&](int s, Eigen::MatrixXd& e) { e = stacked_noise(batch_.eps_steps[s], dofs_); });
    advance_path(0, Eigen::Map<const Eigen::VectorXd>(deltas.data(), n), p_rollout);
    coupled_->set_joint_covariance(coupled_covariance_step(coupled_->joint_covariance(), estimate, mask_,
                                                           o_.cma.learning_rate, o_.cma.path, paths_[0],
                                                           o_.cma.bounds));
  }

  // Per-step noise: Σ_i (N−i) Σ_k P_{i,k} ε_{i,k} ε_{i,k}ᵀ / Σ_i (N−i) (PI^BB: P̄_k for every
  // step). `noise_at(n, e)` writes step n's noise of the fresh rollouts into e (rows × R).
  template <typename NoiseAt>
  Eigen::MatrixXd per_step_estimate(int rows, const Eigen::MatrixXd& p, const Eigen::VectorXd& p_rollout,
                                    NoiseAt&& noise_at) const {
    const Eigen::VectorXd time_w = remaining_steps(grid_.n_steps());
    Eigen::MatrixXd estimate = Eigen::MatrixXd::Zero(rows, rows);
    Eigen::MatrixXd e(rows, o_.rollouts);
    for (int n = 0; n < grid_.n_steps(); ++n) {
      noise_at(n, e);
      const Eigen::VectorXd weights = p.size() ? Eigen::VectorXd(p.row(n).transpose()) : p_rollout;
      estimate.noalias() += time_w[n] * (e * weights.asDiagonal() * e.transpose());
    }
    return estimate / time_w.sum();
  }

  // The evolution path of the covariance `which` (a DOF, or 0 for the joint covariance)
  // follows this update's mean step, weighted by μ_eff of the rollouts' P̄ (Hansen eq. 24).
  void advance_path(int which, const Eigen::VectorXd& mean_step, const Eigen::VectorXd& p_rollout) {
    if (!o_.cma.path.enabled) return;
    pi2kcca::advance_path(paths_[which], mean_step, effective_samples(p_rollout), o_.cma.path.decay);
  }

  // The `reuse` cheapest rollouts of this update (fresh or re-used) carry over.
  void keep_elites(const Eigen::VectorXd& totals, int r_total) {
    if (o_.reuse == 0) return;
    std::vector<int> order(r_total);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return totals[a] < totals[b]; });
    std::vector<Elite> kept;
    const Workspace& w = batch_;
    for (int i = 0; i < o_.reuse; ++i) {
      const int r = order[i];
      Elite e;
      e.weights = theta_ + w.eps.middleCols(static_cast<Eigen::Index>(r) * dofs_, dofs_);
      // State costs only: the control cost depends on ε relative to the next mean.
      e.state_per_step = w.costs.per_step.col(r);
      if (w.control.size() != 0) e.state_per_step -= w.control.col(r);
      e.state_terms = w.costs.terms.row(r);
      e.state_terms[control_term] = 0.0;
      kept.push_back(std::move(e));
    }
    elites_ = std::move(kept);
  }

  Exploration& explorer() { return coupled_ ? static_cast<Exploration&>(*coupled_) : exploration_; }

  const Movement& movement_;
  const Task& task_;
  const LearnerOptions& o_;
  std::mt19937_64 rng_;
  const PhaseGrid& grid_;  // the learner's
  int dofs_, basis_;
  GaussianExploration exploration_;             // per-DOF methods
  std::optional<CoupledExploration> coupled_;   // pi2-coupled, pi2-block
  Eigen::MatrixXd mask_;                        // their pattern
  std::vector<Eigen::VectorXd> paths_;          // evolution path per covariance (per DOF, or one)
  Eigen::MatrixXd theta_;  // K × D
  // g_iᵀθ per step (D × steps), formed once per θ: the noise-free rollout's mixture and the
  // mean part of the next batch's (roll_out_mean runs between an update and the next, or
  // the batch forms it).
  Eigen::MatrixXd theta_mixture_;
  // The noise-free rollout of θ_u goes with update u + 1's batch (of θ_u + ε), as one more
  // rollout of zero noise, instead of alone: where the movement's noise-free costs are
  // those of such a rollout, per-rollout noise, and no guidance (which needs J_u before it
  // draws the next batch). Alone it cost about a third of a 10-rollout batch.
  bool mean_in_batch_ = false;
  WorkspaceLease workspaces_;
  Workspace& batch_ = workspaces_.get().batch;
  Workspace& mean_ = workspaces_.get().mean;
  std::vector<Elite> elites_;
  std::vector<std::string> notes_;  // the movement's notes on one batch
  std::optional<KccaGuidance> guidance_;  // with guidance (pi2-kcca*, or the guidance option)
};

}  // namespace

Learner::Learner(Dmp dmp, Task task, LearnerOptions options)
    : Learner(std::make_shared<const JointMovement>(std::move(dmp), std::move(task)), std::move(options)) {}

Learner::Learner(std::shared_ptr<const Movement> movement, LearnerOptions options)
    : movement_(std::move(movement)), options_(std::move(options)) {
  if (!movement_) throw InvalidArgument("the learner needs a movement");
  options_.validate(movement_->n_dofs());
  // Once for every run: building it took about a quarter of a 1-update UR5 run.
  grid_ = movement_->grid(options_.dt, options_.n_steps);
}

History Learner::run(std::uint64_t seed) const {
  History h = Run(*movement_, options_, grid_, seed).execute();
  h.seed = seed;
  return h;
}

}  // namespace pi2kcca
