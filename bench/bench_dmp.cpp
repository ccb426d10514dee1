// A batch of 10 rollouts × 6 DOF × 10 basis functions × 500 steps (docs/design.md §6).
#include <cstdio>

#include "pi2kcca/dmp.hpp"
#include "timing.hpp"

int main() {
  using namespace pi2kcca;
  const int dofs = 6, rollouts = 10, steps = 500;
  const double dt = 0.5 / (steps - 1);
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(dofs);
  const Eigen::VectorXd goal = Eigen::VectorXd::LinSpaced(dofs, 0.2, 1.2);
  const Dmp dmp = Dmp::fit(minimum_jerk(start, goal, 0.5, dt), dt);
  const PhaseGrid grid = dmp.grid(dt, steps);
  const Eigen::MatrixXd weights = Eigen::MatrixXd::Random(dmp.n_basis(), rollouts * dofs) * 100.0;
  TrajectoryBatch out;
  const double per_batch = bench::best_seconds_per_call(
      [&] { dmp.rollout_batch(grid, weights, out); }, 2000);
  std::printf("dmp_rollout_batch  10 rollouts x 6 DOF x 10 basis x 500 steps: %.2f us per batch"
              " (%.2f us per rollout)\n",
              per_batch * 1e6, per_batch * 1e6 / rollouts);
  std::printf("checksum %.6f\n", out.position.sum());
  return 0;
}
