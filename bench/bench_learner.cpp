// One PI²-CMA update (10 rollouts, UR5, 500 steps, Cartesian via-point): its rollouts with
// costs, its update step, and whole 100-update PI²-CMA and PI²-KCCA runs (docs/design.md §6
// targets: update step ≤ 25 µs, rollouts + costs ≤ 40 µs, a PI²-CMA run ≤ 10 ms).
#include <algorithm>
#include <cstdio>
#include <utility>

#include "pi2kcca/learner.hpp"
#include "pi2kcca/pi2.hpp"
#include "pi2kcca/robot.hpp"
#include "timing.hpp"

int main() {
  using namespace pi2kcca;
  const Robot robot = Robot::from_urdf_file(PI2KCCA_ROBOTS_DIR "/ur5.urdf");
  const int steps = 500;
  const double dt = 0.5 / (steps - 1);
  Eigen::VectorXd start(6), goal(6);
  start << 0.3, -1.2, 1.1, -1.5, -1.4, 0.2;
  goal << -0.6, -0.8, 1.6, -0.9, -1.6, 0.5;
  const Dmp dmp = Dmp::fit(minimum_jerk(start, goal, 0.5, dt), dt);
  ViaPoint via;
  via.time = 0.25;
  via.target = robot.fk_position(0.5 * (start + goal)) + Eigen::Vector3d(0.05, -0.05, 0.05);
  CostWeights w;
  w.acceleration = 0.01;
  w.goal = 1e4;
  via.weight = 1e6;
  const Task task({via}, w, tool_position(robot));
  LearnerOptions o;
  o.method = Method::pi2_cma;
  o.dt = dt;
  o.n_steps = steps;
  o.sigma = Eigen::VectorXd::Constant(1, 20.0);

  // The hot path of one update: 10 rollouts and their per-step costs.
  const PhaseGrid grid = dmp.grid(dt, steps);
  const Eigen::MatrixXd weights =
      dmp.weights().transpose().replicate(1, 10) + Eigen::MatrixXd::Random(dmp.n_basis(), 60) * 20.0;
  TrajectoryBatch rollouts;
  CostBatch costs;
  const double per_stored_batch = bench::best_seconds_per_call(
      [&] {
        dmp.rollout_batch(grid, weights, rollouts);
        task.evaluate(rollouts, grid, dmp.goal(), costs);
      },
      2000);
  // What the learner does: stream the rollouts into the costs, keeping no trajectory.
  const double per_batch = bench::best_seconds_per_call(
      [&] {
        Task::CostStream stream(task, 10, 6, grid, dmp.goal(), costs);
        dmp.stream_batch(grid, weights, [&](int n, const double* p, const double* v, const double* a) {
          stream.step(n, p, v, a);
        });
      },
      2000);
  std::printf("rollouts+costs  UR5, 10 rollouts x 6 DOF x 500 steps, Cartesian via: %.1f us per batch"
              " stored then evaluated\n", per_stored_batch * 1e6);
  std::printf("rollouts+costs  UR5, 10 rollouts x 6 DOF x 500 steps, Cartesian via: %.1f us per batch"
              " streamed (the learner's path)\n", per_batch * 1e6);

  // The update step alone, as the learner calls it for per-rollout noise: probabilities
  // (eq. 5), every DOF's projected and time-averaged δθ (eq. 6) from the noise's
  // projections (formed once per update for the rollouts' mixture, so not counted here),
  // then per DOF the weighted covariance, the blend and the eigenvalue clamp (PI²-CMA).
  const Eigen::MatrixXd eps = weights - dmp.weights().transpose().replicate(1, 10);
  const Eigen::MatrixXd projections = eps.transpose() * grid.basis_t;
  const Eigen::MatrixXd per_step_costs = costs.per_step;
  Eigen::MatrixXd theta = dmp.weights().transpose();
  const auto update_step = [&](GaussianExploration& exploration) {
    const Eigen::MatrixXd p = path_probabilities(cost_to_go(per_step_costs), o.h);
    const Eigen::VectorXd p_rollout = time_averaged_probabilities(p);
    theta += pi2_parameter_updates(grid, p, projections, 6);
    Eigen::MatrixXd eps_d(dmp.n_basis(), 10);
    for (int d = 0; d < 6; ++d) {
      for (int r = 0; r < 10; ++r) eps_d.col(r) = eps.col(r * 6 + d);
      const double eta = o.cma.learning_rate;
      const Eigen::MatrixXd blended =
          (1.0 - eta) * exploration.covariance(d) + eta * weighted_covariance(eps_d, p_rollout);
      exploration.set_covariance(d, clamp_eigenvalues(blended, o.cma.bounds));
    }
  };
  // At the first update Σ = σ²I blends into a covariance with no eigenvalue out of bounds;
  // after a few tens of updates the directions the rollouts do not explore have decayed
  // and the clamp binds (in about 70% of a 100-update run's covariance updates).
  const GaussianExploration initial(o.sigma.replicate(6, 1), dmp.n_basis());
  GaussianExploration decayed = initial;
  for (int u = 0; u < 30; ++u) update_step(decayed);
  using Start = std::pair<const char*, const GaussianExploration*>;
  for (const auto& [label, state] : {Start{"first update, no eigenvalue clamped", &initial},
                                     Start{"after 30 updates, eigenvalues clamped", &decayed}}) {
    GaussianExploration exploration = *state;
    const double seconds = bench::best_seconds_per_call(
        [&] {
          exploration = *state;
          update_step(exploration);
        },
        2000);
    std::printf("pi2_update_step UR5, 10 rollouts x 6 DOF x 10 basis x 500 steps, %s: %.1f us\n", label,
                seconds * 1e6);
  }
  const double projecting = bench::best_seconds_per_call(
      [&] { Eigen::MatrixXd m = eps.transpose() * grid.basis_t; }, 2000);
  std::printf("noise projections g^T eps, shared by the rollouts' mixture and the update: %.1f us\n",
              projecting * 1e6);

  o.updates = 1;
  const Learner one(dmp, task, o);
  const double per_update = bench::best_seconds_per_call([&] { one.run(1); }, 200);
  o.updates = 100;
  const Learner hundred(dmp, task, o);
  const double per_run = bench::best_seconds_per_call([&] { hundred.run(1); }, 5, 5);
  std::printf("learner_update  UR5 PI2-CMA, 10 rollouts x 500 steps, Cartesian via: %.1f us per"
              " update (incl. 2 noise-free rollouts)\n", (per_update) * 1e6 / 1.0);
  std::printf("learner_run     UR5 PI2-CMA, 100 updates: %.2f ms per run (%.1f us per update)\n",
              per_run * 1e3, per_run * 1e6 / 100);

  // PI²-KCCA with the paper's thresholds, and with one threshold 0.1 for both (every
  // update records or guides) as the KCCA-heavy case; each line says how often it fitted.
  o.method = Method::pi2_kcca;
  for (const auto& [trate_max, trate_min] : {std::pair{0.4, 0.2}, std::pair{0.1, 0.1}}) {
    o.kcca.trate_max = trate_max;
    o.kcca.trate_min = trate_min;
    const Learner kcca(dmp, task, o);
    const History h = kcca.run(1);
    const auto count = [&](ExplorationMode m) { return std::count(h.mode.begin(), h.mode.end(), m); };
    const double seconds = bench::best_seconds_per_call([&] { kcca.run(1); }, 3, 5);
    std::printf("learner_run     UR5 PI2-KCCA, 100 updates, Trate %.2g/%.2g: %.2f ms per run"
                " (%ld record, %ld guided updates)\n", o.kcca.trate_max, o.kcca.trate_min, seconds * 1e3,
                static_cast<long>(count(ExplorationMode::record)), static_cast<long>(count(ExplorationMode::guided)));
  }
  return 0;
}
