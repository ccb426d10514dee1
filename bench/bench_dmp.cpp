// A batch of 10 rollouts × 6 DOF × 10 basis functions × 500 steps (docs/design.md §6).
// Cases of the bench protocol (cases.hpp): rollouts.cpp.
#include "cases.hpp"
#include "pi2kcca/dmp.hpp"
#include "timing.hpp"

namespace {

double rollout_batch_seconds() {
  using namespace pi2kcca;
  const int dofs = 6, rollouts = 10, steps = 500;
  const double dt = 0.5 / (steps - 1);
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(dofs);
  const Eigen::VectorXd goal = Eigen::VectorXd::LinSpaced(dofs, 0.2, 1.2);
  const Dmp dmp = Dmp::fit(minimum_jerk(start, goal, 0.5, dt), dt);
  const PhaseGrid grid = dmp.grid(dt, steps);
  const Eigen::MatrixXd weights = Eigen::MatrixXd::Random(dmp.n_basis(), rollouts * dofs) * 100.0;
  TrajectoryBatch out;
  const double seconds = bench::best_seconds_per_call([&] { dmp.rollout_batch(grid, weights, out); }, 1000);
  bench::keep(out.position.sum());
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  return pi2kcca::bench::run_cases(
      argc, argv,
      {{"rollouts.cpp", "10 rollouts x 6 DOF x 10 basis x 500 steps, Dmp::rollout_batch, s per batch",
        rollout_batch_seconds}});
}
