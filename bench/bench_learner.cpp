// One PI²-CMA update (10 rollouts, UR5, 500 steps, Cartesian via-point): its rollouts with
// costs, its update step, and whole 100-update PI²-CMA, PI²-KCCA and pi2-coupled runs
// (docs/design.md §6 targets: update step ≤ 25 µs, rollouts + costs ≤ 40 µs, a PI²-CMA run
// ≤ 10 ms). Cases of the bench protocol (cases.hpp); `--list` names them.
#include <algorithm>
#include <cstdio>
#include <utility>

#include "basis_product.hpp"
#include "cases.hpp"
#include "pi2kcca/learner.hpp"
#include "pi2kcca/pi2.hpp"
#include "pi2kcca/robot.hpp"
#include "timing.hpp"

namespace {

using namespace pi2kcca;

constexpr int kSteps = 500, kRollouts = 10, kDofs = 6;

// The UR5 learning problem of every case. Not copyable: the task's kinematics refer to
// the robot member.
struct Ur5Problem {
  Ur5Problem() : robot(Robot::from_urdf_file(PI2KCCA_ROBOTS_DIR "/ur5.urdf")), dmp(fit_dmp()), task(make_task()) {
    options.method = Method::pi2_cma;
    options.dt = dt;
    options.n_steps = kSteps;
    options.sigma = Eigen::VectorXd::Constant(1, 20.0);
  }
  Ur5Problem(const Ur5Problem&) = delete;
  Ur5Problem& operator=(const Ur5Problem&) = delete;

  static Eigen::VectorXd start() { return (Eigen::VectorXd(kDofs) << 0.3, -1.2, 1.1, -1.5, -1.4, 0.2).finished(); }
  static Eigen::VectorXd goal() { return (Eigen::VectorXd(kDofs) << -0.6, -0.8, 1.6, -0.9, -1.6, 0.5).finished(); }
  Dmp fit_dmp() const { return Dmp::fit(minimum_jerk(start(), goal(), 0.5, dt), dt); }
  Task make_task() const {
    ViaPoint via;
    via.time = 0.25;
    via.target = robot.fk_position(0.5 * (start() + goal())) + Eigen::Vector3d(0.05, -0.05, 0.05);
    via.weight = 1e6;
    CostWeights w;
    w.acceleration = 0.01;
    w.goal = 1e4;
    return Task({via}, w, tool_position(robot));
  }
  // Exploration-sized perturbations of the fitted weights, one column per (rollout, DOF).
  Eigen::MatrixXd perturbed_weights() const {
    return dmp.weights().transpose().replicate(1, kRollouts) + Eigen::MatrixXd::Random(dmp.n_basis(), kRollouts * kDofs) * 20.0;
  }

  const double dt = 0.5 / (kSteps - 1);
  const Robot robot;
  const Dmp dmp;
  const Task task;
  LearnerOptions options;
};

// The hot path of one update: 10 rollouts and their per-step costs, either stored and
// then evaluated, or streamed into the costs keeping no trajectory (the learner's path).
double rollouts_costs_seconds(bool streamed) {
  const Ur5Problem p;
  const PhaseGrid grid = p.dmp.grid(p.dt, kSteps);
  const Eigen::MatrixXd weights = p.perturbed_weights();
  TrajectoryBatch rollouts;
  CostBatch costs;
  const double seconds = bench::best_seconds_per_call(
      [&] {
        if (streamed) {
          Task::CostStream stream(p.task, kRollouts, kDofs, grid, p.dmp.goal(), costs);
          p.dmp.stream_batch(
              grid, weights,
              [&](int n, const double* pos, const double* vel, const double* acc) { stream.step(n, pos, vel, acc); },
              Dmp::StreamedVelocity::last_step);
        } else {
          p.dmp.rollout_batch(grid, weights, rollouts);
          p.task.evaluate(rollouts, grid, p.dmp.goal(), costs);
        }
      },
      500);
  bench::keep(costs.per_step.sum());
  return seconds;
}

// The update step alone, as the learner calls it for per-rollout noise: probabilities
// (eq. 5), every DOF's projected and time-averaged δθ (eq. 6) from the noise's
// projections (formed once per update for the rollouts' mixture, so not counted here),
// then per DOF the weighted covariance, the blend and the eigenvalue clamp (PI²-CMA).
// At the first update Σ = σ²I blends into a covariance with no eigenvalue out of bounds;
// after a few tens of updates the directions the rollouts do not explore have decayed
// and the clamp binds (in about 70% of a 100-update run's covariance updates).
double update_step_seconds(int updates_before) {
  const Ur5Problem p;
  const LearnerOptions& o = p.options;
  const PhaseGrid grid = p.dmp.grid(p.dt, kSteps);
  const Eigen::MatrixXd weights = p.perturbed_weights();
  TrajectoryBatch rollouts;
  CostBatch costs;
  p.dmp.rollout_batch(grid, weights, rollouts);
  p.task.evaluate(rollouts, grid, p.dmp.goal(), costs);
  const Eigen::MatrixXd eps = weights - p.dmp.weights().transpose().replicate(1, kRollouts);
  const Eigen::MatrixXd projections = eps.transpose() * grid.basis_t;
  Eigen::MatrixXd theta = p.dmp.weights().transpose();
  const auto update_step = [&](GaussianExploration& exploration) {
    const Eigen::MatrixXd probabilities = path_probabilities(cost_to_go(costs.per_step), o.h);
    const Eigen::VectorXd p_rollout = time_averaged_probabilities(probabilities);
    theta += pi2_parameter_updates(grid, probabilities, projections, kDofs);
    Eigen::MatrixXd eps_d(p.dmp.n_basis(), kRollouts);
    std::vector<Eigen::MatrixXd> blended;
    for (int d = 0; d < kDofs; ++d) {
      for (int r = 0; r < kRollouts; ++r) eps_d.col(r) = eps.col(r * kDofs + d);
      const double eta = o.cma.learning_rate;
      blended.push_back((1.0 - eta) * exploration.covariance(d) + eta * weighted_covariance(eps_d, p_rollout));
    }
    // The D clamps together, as the learner does (their eigendecompositions side by side).
    const std::vector<Eigen::MatrixXd> clamped = clamp_eigenvalues(std::move(blended), o.cma.bounds);
    for (int d = 0; d < kDofs; ++d) exploration.set_covariance(d, clamped[d]);
  };
  GaussianExploration state(o.sigma.replicate(kDofs, 1), p.dmp.n_basis());
  for (int u = 0; u < updates_before; ++u) update_step(state);
  GaussianExploration exploration = state;
  const double seconds = bench::best_seconds_per_call(
      [&] {
        exploration = state;
        update_step(exploration);
      },
      1000);
  bench::keep(theta.sum());
  return seconds;
}

// The noise projections by the core's basis product, or by Eigen's general product (the
// same bits, basis_product.hpp).
double projections_seconds(bool by_eigen) {
  const Ur5Problem p;
  const PhaseGrid grid = p.dmp.grid(p.dt, kSteps);
  const Eigen::MatrixXd eps = p.perturbed_weights() - p.dmp.weights().transpose().replicate(1, kRollouts);
  Eigen::MatrixXd projections;
  const double seconds = bench::best_seconds_per_call(
      [&] {
        if (by_eigen)
          projections.noalias() = eps.transpose() * grid.basis_t;
        else
          detail::transposed_product(eps, grid.basis_t, grid.basis_support, projections);
      },
      1000);
  bench::keep(projections.sum());
  return seconds;
}

// A whole learning run (seed 1) of `updates` updates; PI²-KCCA with thresholds Trate
// max/min, and an INFO line of how often it recorded or guided.
double run_seconds(Method method, int updates, std::pair<double, double> trate = {0.4, 0.2}) {
  const Ur5Problem p;
  LearnerOptions o = p.options;
  o.method = method;
  o.updates = updates;
  o.kcca.trate_max = trate.first;
  o.kcca.trate_min = trate.second;
  const Learner learner(p.dmp, p.task, o);
  if (uses_guidance(method)) {
    const History h = learner.run(1);
    const auto count = [&](ExplorationMode m) { return std::count(h.mode.begin(), h.mode.end(), m); };
    std::printf("INFO %s Trate %.2g/%.2g: %ld record, %ld guided updates of %d\n", method_name(method).c_str(),
                trate.first, trate.second, static_cast<long>(count(ExplorationMode::record)),
                static_cast<long>(count(ExplorationMode::guided)), updates);
  }
  return bench::best_seconds_per_call([&] { learner.run(1); }, updates == 1 ? 100 : 1, 5);
}

}  // namespace

int main(int argc, char** argv) {
  const char* batch = "UR5, 10 rollouts x 6 DOF x 500 steps, Cartesian via";
  return bench::run_cases(
      argc, argv,
      {{"rollouts_costs.cpp", std::string(batch) + ": rollouts + per-step costs streamed (the learner's path), s per batch",
        [] { return rollouts_costs_seconds(true); }},
       {"rollouts_costs_stored.cpp", std::string(batch) + ": rollouts stored, then costs evaluated, s per batch",
        [] { return rollouts_costs_seconds(false); }},
       {"update_step.first.cpp", "PI2-CMA update step, 10 rollouts x 6 DOF x 10 basis x 500 steps, first update (no eigenvalue clamped), s",
        [] { return update_step_seconds(0); }},
       {"update_step.clamped.cpp", "PI2-CMA update step, 10 rollouts x 6 DOF x 10 basis x 500 steps, after 30 updates (eigenvalues clamped), s",
        [] { return update_step_seconds(30); }},
       {"projections.cpp", "noise projections g^T eps shared by the rollouts' mixture and the update, s",
        [] { return projections_seconds(false); }},
       {"projections_eigen.cpp", "the same by Eigen's general product (the same bits), s",
        [] { return projections_seconds(true); }},
       {"update.pi2_cma.cpp", "a 1-update UR5 PI2-CMA run (10 rollouts + 2 noise-free rollouts), s per run",
        [] { return run_seconds(Method::pi2_cma, 1); }},
       {"run.pi2_cma.cpp", "100-update UR5 PI2-CMA run, s per run", [] { return run_seconds(Method::pi2_cma, 100); }},
       {"run.pi2_kcca.cpp", "100-update UR5 PI2-KCCA run, paper thresholds Trate 0.4/0.2, s per run",
        [] { return run_seconds(Method::pi2_kcca, 100); }},
       {"run.pi2_kcca_trate01.cpp", "100-update UR5 PI2-KCCA run, Trate 0.1/0.1 (KCCA-heavy), s per run",
        [] { return run_seconds(Method::pi2_kcca, 100, {0.1, 0.1}); }},
       {"run.pi2_coupled.cpp", "100-update UR5 pi2-coupled run (one 60 x 60 covariance), s per run",
        [] { return run_seconds(Method::pi2_coupled, 100); }}});
}
