#pragma once
// What a learner learns and scores (docs/design.md §2): a movement primitive of D × K
// weights whose rollouts, given their forcing mixtures, become joint trajectories with
// per-step task costs. The learner forms the mixtures (θ and the exploration noise) and
// runs PI² on the costs; a Movement turns one update's batch of mixtures into costs. The
// joint-space DMP is one Movement (JointMovement); the task-space pose DMP followed by IK
// is another (task_space_movement.hpp).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/task.hpp"

namespace pi2kcca {

class Movement {
 public:
  virtual ~Movement() = default;

  /// Rows D of the weight matrix (the learner's DOFs).
  virtual int n_dofs() const = 0;
  virtual int n_basis() const = 0;
  /// The weights learning starts from, D × K.
  virtual Eigen::MatrixXd weights() const = 0;
  /// The rollouts' time grid (−1 steps: cover [0, τ]).
  virtual PhaseGrid grid(double dt, int n_steps) const = 0;
  /// The joint-space costs (their weights give the learner its control cost r).
  virtual const Task& task() const = 0;
  /// Throws InvalidArgument unless the task fits the movement on `grid`.
  virtual void check(const PhaseGrid& grid) const = 0;

  /// State costs of R rollouts whose forcing mixture Σψw/Σψ is given per step, (R·D) ×
  /// steps (channel r·D + d), into `out` (control column zero: the learner adds it).
  /// Events worth recording (e.g. a rollout the robot cannot follow) are appended to
  /// `notes`, one line each.
  virtual void evaluate(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture, CostBatch& out,
                        std::vector<std::string>& notes) const = 0;
  /// evaluate() of the mixture noise + θ's part given apart, as the learner forms them with
  /// per-rollout noise: `noise` (R·D) × steps, `theta_mixture` D × steps, the same for every
  /// rollout. This default forms the sum and calls evaluate(); a movement that can add the
  /// parts as it integrates saves writing that matrix and reading it back.
  virtual void evaluate_parts(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& noise,
                              const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture, CostBatch& out,
                              std::vector<std::string>& notes) const;
  /// The joint trajectory of one rollout of weights θ (K × D, constant along the movement);
  /// notes as for evaluate.
  virtual void joint_rollout(const PhaseGrid& grid, const Eigen::MatrixXd& theta, TrajectoryBatch& out,
                             std::vector<std::string>& notes) const = 0;
  /// State costs of the noise-free rollout of θ (the trajectory joint_rollout gives), as
  /// evaluate gives them, from θ's mixture g_iᵀθ per step (D × steps); notes as for
  /// evaluate. The learning curve's cost J_u.
  virtual void noise_free_costs(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture,
                                CostBatch& out, std::vector<std::string>& notes) const = 0;
  /// True when noise_free_costs gives, bit for bit, the costs that evaluate_parts gives a
  /// rollout whose noise rows are zero, and neither notes anything: the learner may then
  /// roll the noise-free rollout out as one more rollout of a batch.
  virtual bool noise_free_is_zero_noise_rollout() const { return false; }
};

/// A joint-space DMP with a Task on its joints: the DMP's rollouts are the joint trajectories.
class JointMovement final : public Movement {
 public:
  JointMovement(Dmp dmp, Task task) : dmp_(std::move(dmp)), task_(std::move(task)) {}
  const Dmp& dmp() const { return dmp_; }

  int n_dofs() const override { return dmp_.n_dofs(); }
  int n_basis() const override { return dmp_.n_basis(); }
  Eigen::MatrixXd weights() const override { return dmp_.weights(); }
  PhaseGrid grid(double dt, int n_steps) const override { return dmp_.grid(dt, n_steps); }
  const Task& task() const override { return task_; }
  void check(const PhaseGrid& grid) const override { task_.check(dmp_.n_dofs(), grid); }
  void evaluate(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture, CostBatch& out,
                std::vector<std::string>& notes) const override;
  void evaluate_parts(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& noise,
                      const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture, CostBatch& out,
                      std::vector<std::string>& notes) const override;
  void joint_rollout(const PhaseGrid& grid, const Eigen::MatrixXd& theta, TrajectoryBatch& out,
                     std::vector<std::string>& notes) const override;
  void noise_free_costs(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& theta_mixture,
                        CostBatch& out, std::vector<std::string>& notes) const override {
    evaluate(grid, theta_mixture, out, notes);  // a batch of one rollout
  }
  // θ's mixture + 0 is θ's, and each rollout of a batch is integrated and costed on its
  // own channels by the same arithmetic (tested against noise_free_costs bit for bit).
  bool noise_free_is_zero_noise_rollout() const override { return true; }

 private:
  Dmp dmp_;
  Task task_;
};

}  // namespace pi2kcca
