// One PI²-CMA update (10 rollouts, UR5, 500 steps, Cartesian via-point) and whole
// 100-update PI²-CMA and PI²-KCCA runs (targets in docs/design.md §6: ≤ 40 µs per batch
// with costs, ≤ 10 ms per run).
#include <algorithm>
#include <cstdio>
#include <utility>

#include "pi2kcca/learner.hpp"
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
