#include "pi2kcca/task.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "fixed_dofs.hpp"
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
  if (rollouts.n_steps() != grid.n_steps())
    throw InvalidArgument("the rollouts have " + std::to_string(rollouts.n_steps()) + " steps, the grid " +
                          std::to_string(grid.n_steps()));
  CostStream stream(*this, rollouts.n_rollouts, rollouts.n_dofs, grid, goal, out);
  for (int n = 0; n < rollouts.n_steps(); ++n)
    stream.step(n, rollouts.position.col(n).data(), rollouts.velocity.col(n).data(),
                rollouts.acceleration.col(n).data());
}

Task::CostStream::CostStream(const Task& task, int rollouts, int dofs, const PhaseGrid& grid,
                             const Eigen::VectorXd& goal, CostBatch& out)
    : task_(task),
      rollouts_(rollouts),
      dofs_(dofs),
      last_(grid.n_steps() - 1),
      acc_gain_(task.weights_.acceleration * grid.dt),
      limit_gain_(task.weights_.joint_limits * grid.dt),
      goal_(goal),
      out_(out),
      state_costs_(detail::with_fixed_dofs(
          dofs, [](auto fixed) { return &CostStream::add_state_costs<decltype(fixed)::value>; })) {
  out.terms.setZero(rollouts, n_cost_terms);
  out.per_step.resize(grid.n_steps(), rollouts);
  by_step_.resize(rollouts, grid.n_steps());
  acceleration_total_.setZero(rollouts);
  limits_total_.setZero(rollouts);
  for (const ViaPoint& via : task.via_points_) via_steps_.emplace_back(task.via_step(via, grid), &via);
  std::stable_sort(via_steps_.begin(), via_steps_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  next_event_ = via_steps_.empty() ? last_ : std::min(via_steps_.front().first, last_);
}

namespace {

// out = inᵀ (out already sized), in blocks of lanes × lanes: a block's columns are loaded
// as packets, transposed in registers and stored as packets of out's columns, where an
// element by element copy reads one of the two a stride apart, an element at a time (the
// R × steps of a batch are 40 kB; the gain is small, within the noise of the rollout
// bench). Entries beyond whole blocks one by one.
void transpose_into(const Eigen::MatrixXd& in, Eigen::MatrixXd& out) {
  namespace simd = Eigen::internal;
  using detail::kLanes;
  using detail::Packet;
  const Eigen::Index rows = in.rows(), cols = in.cols();
  const Eigen::Index row_blocks = rows / kLanes * kLanes, col_blocks = cols / kLanes * kLanes;
  for (Eigen::Index j = 0; j < col_blocks; j += kLanes)
    for (Eigen::Index i = 0; i < row_blocks; i += kLanes) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"  // (as in step below)
      simd::PacketBlock<Packet, kLanes> block;
#pragma GCC diagnostic pop
      for (int q = 0; q < kLanes; ++q) block.packet[q] = simd::ploadu<Packet>(in.col(j + q).data() + i);
      simd::ptranspose(block);
      for (int q = 0; q < kLanes; ++q) simd::pstoreu(out.col(i + q).data() + j, block.packet[q]);
    }
  for (Eigen::Index i = row_blocks; i < rows; ++i) out.col(i).head(col_blocks) = in.row(i).head(col_blocks).transpose();
  out.bottomRows(cols - col_blocks) = in.rightCols(cols - col_blocks).transpose();
}

}  // namespace

template <int Dofs>
void Task::CostStream::add_state_costs(double* costs, const double* position, const double* acceleration) {
  // Plain loops over the step's channels (channel r·D + d).
  const Eigen::Index dofs = Dofs > 0 ? Dofs : dofs_;
  // q_j = w_acc·Σ_dof ÿ²·dt (eq. 4's state cost): each rollout's sum a chain of fused
  // multiply-adds over its DOFs in order. A packet of rollouts at a time: their rows of
  // DOFs (r·D + d) are loaded a packet of DOFs each and transposed, so that each lane
  // carries one rollout's chain (DOFs beyond whole packets gathered at stride D); the
  // rollouts left over one by one.
  namespace simd = Eigen::internal;
  using detail::kLanes;
  using detail::Packet;
  int r = 0;
  for (; r + kLanes <= rollouts_; r += kLanes) {
    const double* rows = acceleration + r * dofs;
    Packet squares = simd::pset1<Packet>(0.0);
    Eigen::Index d = 0;
    for (; d + kLanes <= dofs; d += kLanes) {
      // (A block of SIMD registers: GCC notes that a template argument drops the vector
      // type's alignment attribute, which Eigen's own kernels do too.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
      simd::PacketBlock<Packet, kLanes> block;
#pragma GCC diagnostic pop
      for (int q = 0; q < kLanes; ++q) block.packet[q] = simd::ploadu<Packet>(rows + q * dofs + d);
      simd::ptranspose(block);
      for (int l = 0; l < kLanes; ++l) squares = simd::pmadd(block.packet[l], block.packet[l], squares);
    }
    for (; d < dofs; ++d) {
      const Packet a = simd::pgather<double, Packet>(rows + d, dofs);
      squares = simd::pmadd(a, a, squares);
    }
    const Packet step_cost = simd::pmul(simd::pset1<Packet>(acc_gain_), squares);
    simd::pstoreu(costs + r, step_cost);
    simd::pstoreu(acceleration_total_.data() + r,
                  simd::padd(simd::ploadu<Packet>(acceleration_total_.data() + r), step_cost));
  }
  for (; r < rollouts_; ++r) {
    double squares = 0.0;
    for (Eigen::Index d = 0; d < dofs; ++d) {
      const double a = acceleration[r * dofs + d];
      squares = detail::multiply_add(a, a, squares);
    }
    costs[r] = acc_gain_ * squares;
    acceleration_total_[r] += costs[r];
  }
  if (limit_gain_ <= 0.0) return;
  for (r = 0; r < rollouts_; ++r) {
    // Squared distance outside [lower, upper] per DOF, summed, times w_lim·dt.
    const double* q = position + r * dofs;
    double outside = 0.0;
    for (Eigen::Index d = 0; d < dofs; ++d) {
      const double beyond = std::max({q[d] - task_.upper_[d], task_.lower_[d] - q[d], 0.0});
      outside = detail::multiply_add(beyond, beyond, outside);
    }
    costs[r] += limit_gain_ * outside;
    limits_total_[r] += limit_gain_ * outside;
  }
}

void Task::CostStream::add_event_costs(int n, const double* position, const double* velocity, double* costs) {
  using Channels = Eigen::Map<const Eigen::MatrixXd>;  // D × R: a column per rollout
  const Channels pos(position, dofs_, rollouts_);
  for (; next_via_ < via_steps_.size() && via_steps_[next_via_].first == n; ++next_via_) {
    const ViaPoint& via = *via_steps_[next_via_].second;
    const Eigen::MatrixXd x = task_.positions_in_space(via, pos.transpose());
    for (int r = 0; r < rollouts_; ++r) {
      const double c = via.weight * (x.row(r).transpose() - via.target).squaredNorm();
      costs[r] += c;
      out_.terms(r, via_term) += c;
    }
  }
  if (n == last_) {
    // Terminal cost φ_N = w_goal·‖y_N − g‖² + w_goal_vel·‖ẏ_N‖², charged at the last step.
    const Channels vel(velocity, dofs_, rollouts_);
    for (int r = 0; r < rollouts_; ++r) {
      const double terminal = task_.weights_.goal * (pos.col(r) - goal_).squaredNorm() +
                              task_.weights_.goal_velocity * vel.col(r).squaredNorm();
      costs[r] += terminal;
      out_.terms(r, goal_term) = terminal;
    }
    out_.terms.col(acceleration_term) = acceleration_total_;
    out_.terms.col(limits_term) = limits_total_;
    // The steps × R costs in one transposed copy at the end: row n of them, written as
    // step n ends, would be R stores a row apart, which cost each step more.
    transpose_into(by_step_, out_.per_step);
  }
  next_event_ = next_via_ < via_steps_.size() ? std::min(via_steps_[next_via_].first, last_) : last_;
}

}  // namespace pi2kcca
