#include "pi2kcca/task.hpp"

#include <algorithm>
#include <cmath>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/robot.hpp"

namespace pi2kcca {

namespace {

void require_non_negative(double value, const std::string& what) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw InvalidArgument(what + " must be >= 0 and finite, got " + std::to_string(value));
}

}  // namespace

PositionKinematics tool_position(const Robot& robot) {
  // The copy shares the immutable model; each call makes its own KDL workspace, so
  // concurrent learning runs never share solver state.
  return [robot](const Eigen::MatrixXd& joints) { return robot.fk_positions(joints); };
}

Task::Task(std::vector<ViaPoint> via_points, CostWeights weights, PositionKinematics kinematics,
           Eigen::VectorXd lower, Eigen::VectorXd upper)
    : via_points_(std::move(via_points)),
      weights_(weights),
      kinematics_(std::move(kinematics)),
      lower_(std::move(lower)),
      upper_(std::move(upper)) {
  require_non_negative(weights_.acceleration, "weights.acceleration");
  require_non_negative(weights_.goal, "weights.goal");
  require_non_negative(weights_.goal_velocity, "weights.goal_velocity");
  require_non_negative(weights_.control, "weights.control");
  require_non_negative(weights_.joint_limits, "weights.joint_limits");
  for (size_t v = 0; v < via_points_.size(); ++v) {
    const ViaPoint& via = via_points_[v];
    const std::string name = "via_points[" + std::to_string(v) + "]";
    require_positive(via.time, name + ".time");
    require_non_negative(via.weight, name + ".weight");
    if (via.target.size() == 0) throw InvalidArgument(name + ".target is empty");
    require_finite(via.target, name + ".target");
    if (via.space == ViaSpace::cartesian) {
      require_shape(via.target, 3, 1, name + ".target");
      if (!kinematics_)
        throw InvalidArgument(name + " is Cartesian but the task has no robot kinematics");
    }
  }
  if (lower_.size() != upper_.size())
    throw InvalidArgument("joint limits: lower has " + std::to_string(lower_.size()) +
                          " entries, upper " + std::to_string(upper_.size()));
  if (lower_.size() != 0) {
    // ±inf is a joint without that limit (continuous); NaN is an error.
    if (lower_.array().isNaN().any() || upper_.array().isNaN().any())
      throw InvalidArgument("joint limits contain NaN");
    if ((lower_.array() > upper_.array()).any())
      throw InvalidArgument("joint limits: a lower limit is above its upper limit");
  }
  if (weights_.joint_limits > 0.0 && lower_.size() == 0)
    throw InvalidArgument("weights.joint_limits > 0 but the task has no joint limits");
}

int Task::via_step(const ViaPoint& via, const PhaseGrid& grid) const {
  return static_cast<int>(std::lround(via.time / grid.dt));
}

void Task::check(int dofs, const PhaseGrid& grid) const {
  for (size_t v = 0; v < via_points_.size(); ++v) {
    const ViaPoint& via = via_points_[v];
    const std::string name = "via_points[" + std::to_string(v) + "]";
    // Compared in time, before rounding to a step, so a huge time cannot overflow the index.
    if (!(via.time <= grid.time[grid.n_steps() - 1] + 0.5 * grid.dt))
      throw InvalidArgument(name + ".time = " + std::to_string(via.time) +
                            " s is after the end of the movement (" +
                            std::to_string(grid.time[grid.n_steps() - 1]) + " s)");
    if (via.space == ViaSpace::joint) require_shape(via.target, dofs, 1, name + ".target");
  }
  if (lower_.size() != 0 && lower_.size() != dofs)
    throw InvalidArgument("joint limits have " + std::to_string(lower_.size()) +
                          " entries, the movement " + std::to_string(dofs) + " DOFs");
}

Eigen::MatrixXd Task::positions_in_space(const ViaPoint& via, const Eigen::MatrixXd& joints) const {
  if (via.space == ViaSpace::joint) return joints;
  Eigen::MatrixXd x = kinematics_(joints);
  if (x.rows() != joints.rows() || x.cols() != 3)
    throw InvalidArgument("task kinematics returned shape (" + std::to_string(x.rows()) + ", " +
                          std::to_string(x.cols()) + ") for " + std::to_string(joints.rows()) +
                          " configurations, expected (n, 3)");
  return x;
}

void Task::evaluate(const TrajectoryBatch& rollouts, const PhaseGrid& grid,
                    const Eigen::VectorXd& goal, CostBatch& out) const {
  const int r_count = rollouts.n_rollouts, dofs = rollouts.n_dofs, steps = rollouts.n_steps();
  out.per_step.resize(steps, r_count);
  out.terms.setZero(r_count, n_cost_terms);
  const double acc_gain = weights_.acceleration * grid.dt;
  // q_j = w_acc·Σ_dof ÿ²·dt (eq. 4's state cost): a step's column holds every rollout's
  // accelerations, D per rollout, contiguous.
  for (int n = 0; n < steps; ++n) {
    const Eigen::Map<const Eigen::MatrixXd> acc(rollouts.acceleration.col(n).data(), dofs, r_count);
    out.per_step.row(n) = acc_gain * acc.colwise().squaredNorm();
  }
  out.terms.col(acceleration_term) = out.per_step.colwise().sum().transpose();
  if (weights_.joint_limits > 0.0) {
    for (int r = 0; r < r_count; ++r) {
      const auto pos = rollouts.position_of(r);
      // Squared distance outside [lower, upper] per DOF, summed, times w_lim·dt.
      const Eigen::VectorXd violation =
          weights_.joint_limits * grid.dt *
          ((pos.colwise() - upper_).cwiseMax(0.0).colwise().squaredNorm() +
           ((-pos).colwise() + lower_).cwiseMax(0.0).colwise().squaredNorm())
              .transpose();
      out.per_step.col(r) += violation;
      out.terms(r, limits_term) = violation.sum();
    }
  }
  for (const ViaPoint& via : via_points_) {
    const int n = via_step(via, grid);
    const Eigen::Map<const Eigen::MatrixXd> q(rollouts.position.col(n).data(), dofs, r_count);
    const Eigen::MatrixXd x = positions_in_space(via, q.transpose());
    for (int r = 0; r < r_count; ++r) {
      const double c = via.weight * (x.row(r).transpose() - via.target).squaredNorm();
      out.per_step(n, r) += c;
      out.terms(r, via_term) += c;
    }
  }
  // Terminal cost φ_N = w_goal·‖y_N − g‖² + w_goal_vel·‖ẏ_N‖², charged at the last step.
  for (int r = 0; r < r_count; ++r) {
    const double terminal =
        weights_.goal * (rollouts.position_of(r).col(steps - 1) - goal).squaredNorm() +
        weights_.goal_velocity * rollouts.velocity_of(r).col(steps - 1).squaredNorm();
    out.per_step(steps - 1, r) += terminal;
    out.terms(r, goal_term) = terminal;
  }
}

}  // namespace pi2kcca
