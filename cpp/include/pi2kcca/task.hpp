#pragma once
// Via-point tasks and their costs (paper eq. 4; docs/design.md §2 "Task cost").
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "pi2kcca/dmp.hpp"

namespace pi2kcca {

/// Where a via-point's target lives: the joint vector, or the tool point by forward kinematics.
enum class ViaSpace { joint, cartesian };

/// Pass `target` at `time` (seconds from the start of the movement).
struct ViaPoint {
  double time = 0.0;
  Eigen::VectorXd target;       ///< joints (DOFs) or tool position (3)
  ViaSpace space = ViaSpace::cartesian;
  double weight = 1.0;          ///< w_via: cost w_via·‖x(t_v) − x_v‖²
};

/// Weights of the cost terms; every one is a user setting (the configs state theirs).
struct CostWeights {
  double acceleration = 1.0;    ///< w_acc: q_j = w_acc·Σ_dof ÿ²·dt per step
  double goal = 1.0;            ///< terminal w_goal·‖y_N − g‖²
  double goal_velocity = 0.0;   ///< terminal w_goal_vel·‖ẏ_N‖²
  double control = 0.0;         ///< r in R = r·I: control cost ½(θ + Mε)ᵀR(θ + Mε) per step
  double joint_limits = 0.0;    ///< w_lim·Σ_dof (violation of [lower, upper])²·dt per step
};

/// Indices of the cost terms in CostBatch::terms and History.
enum CostTerm : int { acceleration_term = 0, via_term, goal_term, control_term, limits_term };
inline constexpr int n_cost_terms = 5;
inline const std::array<std::string, n_cost_terms> cost_term_names = {
    "acceleration", "via", "goal", "control", "limits"};

/// Tool positions of joint configurations, one per row (n × DOFs → n × 3): the Robot's FK,
/// or any function for tests. Batched so that a robot sets up its solver once per call.
using PositionKinematics = std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>;

class Robot;
/// The Robot's tool-point FK as task kinematics (safe to call from several threads).
PositionKinematics tool_position(const Robot& robot);

/// Per-step costs of a batch of rollouts and each rollout's total per term.
struct CostBatch {
  Eigen::MatrixXd per_step;  ///< steps × R: every term that a step incurs (terminal at the last)
  Eigen::MatrixXd terms;     ///< R × n_cost_terms: totals per term
  Eigen::VectorXd total() const { return terms.rowwise().sum(); }
};

/// A via-point task for a D-DOF movement.
class Task {
 public:
  /// `kinematics` is required when a via-point is Cartesian. `lower`/`upper` are joint
  /// limits (D each, or empty) used when weights.joint_limits > 0.
  Task(std::vector<ViaPoint> via_points, CostWeights weights,
       PositionKinematics kinematics = nullptr, Eigen::VectorXd lower = {},
       Eigen::VectorXd upper = {});

  const std::vector<ViaPoint>& via_points() const { return via_points_; }
  const CostWeights& weights() const { return weights_; }

  /// Throws InvalidArgument unless the task fits a movement of `dofs` DOFs on `grid`.
  void check(int dofs, const PhaseGrid& grid) const;

  /// State costs of every rollout (acceleration, via-points, terminal, joint limits) into
  /// `out.per_step` and `out.terms`; the control column is zeroed (the learner adds it,
  /// since it depends on the exploration noise, not on the trajectory).
  void evaluate(const TrajectoryBatch& rollouts, const PhaseGrid& grid,
                const Eigen::VectorXd& goal, CostBatch& out) const;

  /// The same costs fed one time step at a time, e.g. by Dmp::stream_batch: step(n, …)
  /// takes step n's position, velocity and acceleration of all R·D channels (channel
  /// r·D + d), for n = 0 … steps−1 in order; `out` is complete after the last step. Only
  /// the last step's velocity is read (it may be null before: Dmp::StreamedVelocity).
  class CostStream {
   public:
    CostStream(const Task& task, int rollouts, int dofs, const PhaseGrid& grid,
               const Eigen::VectorXd& goal, CostBatch& out);
    void step(int n, const double* position, const double* velocity, const double* acceleration) {
      // This runs once per time step of every rollout (inline, so that the stream's
      // visitor calls the state costs directly): it allocates nothing, and it looks at the
      // via-points and the terminal cost only at their steps.
      double* costs = by_step_.col(n).data();
      (this->*state_costs_)(costs, position, acceleration);
      if (n == next_event_) add_event_costs(n, position, velocity, costs);
    }

   private:
    // Every step's acceleration and joint-limit costs into `costs`, for a DOF count fixed at
    // compile time (0: dofs_).
    template <int Dofs>
    void add_state_costs(double* costs, const double* position, const double* acceleration);
    // The via-point and terminal costs of step n, which is next_event_; then the next one.
    // Out of line, so that step() keeps no frame for what it seldom calls.
    [[gnu::noinline]] void add_event_costs(int n, const double* position, const double* velocity, double* costs);

    const Task& task_;
    const int rollouts_, dofs_, last_;
    const double acc_gain_, limit_gain_;
    const Eigen::VectorXd& goal_;
    CostBatch& out_;
    // add_state_costs for this DOF count, chosen once: the steps pay no dispatch.
    void (CostStream::*state_costs_)(double*, const double*, const double*);
    std::vector<std::pair<int, const ViaPoint*>> via_steps_;  // sorted by step
    size_t next_via_ = 0;
    int next_event_ = 0;       // the next step with a via-point or the terminal cost
    Eigen::MatrixXd by_step_;  // R × steps: each step's costs, a column as the step ends
    Eigen::VectorXd acceleration_total_, limits_total_;  // R each
  };


 private:
  int via_step(const ViaPoint& via, const PhaseGrid& grid) const;
  /// Rows of `joints` (configurations) in the via-point's space: FK or the joints themselves.
  Eigen::MatrixXd positions_in_space(const ViaPoint& via, const Eigen::MatrixXd& joints) const;

  std::vector<ViaPoint> via_points_;
  CostWeights weights_;
  PositionKinematics kinematics_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace pi2kcca
