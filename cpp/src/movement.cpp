// The mixture parts summed for any movement, and the joint-space movement: a DMP's
// rollouts scored by the task on their joints.
#include "pi2kcca/movement.hpp"

#include <string>

#include "pi2kcca/errors.hpp"

namespace pi2kcca {

void Movement::evaluate_parts(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& noise,
                              const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture, CostBatch& out,
                              std::vector<std::string>& notes) const {
  const Eigen::Index dofs = theta_mixture.rows();
  if (dofs == 0 || noise.rows() % dofs != 0 || noise.cols() != theta_mixture.cols())
    throw InvalidArgument("noise mixture (" + std::to_string(noise.rows()) + ", " + std::to_string(noise.cols()) +
                          ") does not fit θ's mixture (" + std::to_string(dofs) + ", " +
                          std::to_string(theta_mixture.cols()) + ")");
  // (A movement's own rollouts, task-space IK for one, cost far more than this sum.)
  Eigen::MatrixXd mixture(noise.rows(), noise.cols());
  for (Eigen::Index n = 0; n < noise.cols(); ++n)
    for (Eigen::Index c = 0; c < noise.rows(); c += dofs)
      mixture.col(n).segment(c, dofs) = noise.col(n).segment(c, dofs) + theta_mixture.col(n);
  evaluate(grid, mixture, out, notes);
}

namespace {

// Only the costs are needed: the rollouts streamed into the costs, no trajectory stored
// (and the velocity formed at the last step only, the one the costs read).
template <typename Stream>
void stream_costs(const Dmp& dmp, const Task& task, const PhaseGrid& grid, Eigen::Index channels, CostBatch& out,
                  Stream&& stream) {
  Task::CostStream costs(task, static_cast<int>(channels / dmp.n_dofs()), dmp.n_dofs(), grid, dmp.goal(), out);
  stream([&](int n, const double* p, const double* v, const double* a) { costs.step(n, p, v, a); },
         Dmp::StreamedVelocity::last_step);
}

}  // namespace

void JointMovement::evaluate(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                             CostBatch& out, std::vector<std::string>&) const {
  stream_costs(dmp_, task_, grid, mixture.rows(), out, [&](const Dmp::StepVisitor& visit, auto velocity) {
    dmp_.stream_mixture(grid, mixture, visit, velocity);
  });
}

void JointMovement::evaluate_parts(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& noise,
                                   const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture, CostBatch& out,
                                   std::vector<std::string>&) const {
  stream_costs(dmp_, task_, grid, noise.rows(), out, [&](const Dmp::StepVisitor& visit, auto velocity) {
    dmp_.stream_mixture(grid, noise, theta_mixture, visit, velocity);
  });
}

void JointMovement::joint_rollout(const PhaseGrid& grid, const Eigen::MatrixXd& theta, TrajectoryBatch& out,
                                  std::vector<std::string>&) const {
  dmp_.rollout_batch(grid, theta, out);
}

}  // namespace pi2kcca
