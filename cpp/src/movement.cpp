// The joint-space movement: a DMP's rollouts scored by the task on their joints.
#include "pi2kcca/movement.hpp"

namespace pi2kcca {

void JointMovement::evaluate(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                             CostBatch& out, std::vector<std::string>&) const {
  // Only the costs are needed: stream the rollouts into the costs, store no trajectory.
  const int rollouts = static_cast<int>(mixture.rows() / dmp_.n_dofs());
  Task::CostStream costs(task_, rollouts, dmp_.n_dofs(), grid, dmp_.goal(), out);
  dmp_.stream_mixture(
      grid, mixture, [&](int n, const double* p, const double* v, const double* a) { costs.step(n, p, v, a); },
      Dmp::StreamedVelocity::last_step);
}

void JointMovement::joint_rollout(const PhaseGrid& grid, const Eigen::MatrixXd& theta, TrajectoryBatch& out,
                                  std::vector<std::string>&) const {
  dmp_.rollout_batch(grid, theta, out);
}

}  // namespace pi2kcca
