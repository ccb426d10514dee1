// The pose DMP: a position DMP and an orientation DMP on one phase.
#include "pi2kcca/pose_dmp.hpp"

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

PoseDmp::PoseDmp(Dmp position, OrientationDmp orientation)
    : position_(std::move(position)), orientation_(std::move(orientation)) {
  if (position_.n_dofs() != 3)
    throw InvalidArgument("the position DMP of a pose DMP needs 3 DOFs, has " + std::to_string(position_.n_dofs()));
  if (position_.tau() != orientation_.tau())
    throw InvalidArgument("position and orientation DMP differ in tau (" + std::to_string(position_.tau()) +
                          " and " + std::to_string(orientation_.tau()) + ")");
  const DmpOptions &a = position_.options(), &b = orientation_.options();
  if (a.n_basis != b.n_basis || a.alpha_z != b.alpha_z || a.beta_z != b.beta_z || a.phase_end != b.phase_end)
    throw InvalidArgument("position and orientation DMP differ in their options (n_basis, alpha_z, beta_z or phase_end)");
}

PoseDmp PoseDmp::fit(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& quaternions, double dt,
                     const DmpOptions& options) {
  require_shape(positions, 3, -1, "positions");
  require_shape(quaternions, 4, positions.cols(), "quaternions");
  return PoseDmp(Dmp::fit(positions, dt, options), OrientationDmp::fit(quaternions, dt, options));
}

Eigen::MatrixXd PoseDmp::weights() const {
  Eigen::MatrixXd w(n_dofs, n_basis());
  w << position_.weights(), orientation_.weights();
  return w;
}

void PoseDmp::set_weights(const Eigen::MatrixXd& weights) {
  require_shape(weights, n_dofs, n_basis(), "weights");
  position_.set_weights(weights.topRows(3));
  orientation_.set_weights(weights.bottomRows(3));
}

void PoseDmp::set_goal(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  position_.set_goal(position);
  orientation_.set_goal(orientation);
}

void PoseDmp::set_tau(double tau) {
  position_.set_tau(tau);
  orientation_.set_tau(tau);
}

PoseBatch PoseDmp::rollout(const PhaseGrid& grid) const {
  PoseBatch out;
  rollout_batch(grid, weights().transpose(), out);
  return out;
}

void PoseDmp::rollout_batch(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                            PoseBatch& out) const {
  if (weights.rows() != n_basis() || weights.cols() == 0 || weights.cols() % n_dofs != 0)
    throw InvalidArgument("weights have shape (" + std::to_string(weights.rows()) + ", " +
                          std::to_string(weights.cols()) + "), expected (" + std::to_string(n_basis()) +
                          ", R·6)");
  const Eigen::Index rollouts = weights.cols() / n_dofs;
  // Split each rollout's six columns into the two parts' K × (3R) layouts.
  Eigen::MatrixXd position(n_basis(), 3 * rollouts), orientation(n_basis(), 3 * rollouts);
  for (Eigen::Index r = 0; r < rollouts; ++r) {
    position.middleCols(3 * r, 3) = weights.middleCols(n_dofs * r, 3);
    orientation.middleCols(3 * r, 3) = weights.middleCols(n_dofs * r + 3, 3);
  }
  position_.rollout_batch(grid, position, out.position);
  orientation_.rollout_batch(grid, orientation, out.orientation);
}

void PoseDmp::rollout_mixture(const PhaseGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& mixture,
                              PoseBatch& out) const {
  if (mixture.rows() == 0 || mixture.rows() % n_dofs != 0)
    throw InvalidArgument("mixture has " + std::to_string(mixture.rows()) + " rows, expected R·6");
  const Eigen::Index rollouts = mixture.rows() / n_dofs;
  // Split each rollout's six rows into the two parts' (3R) × steps layouts.
  Eigen::MatrixXd position(3 * rollouts, mixture.cols()), orientation(3 * rollouts, mixture.cols());
  for (Eigen::Index r = 0; r < rollouts; ++r) {
    position.middleRows(3 * r, 3) = mixture.middleRows(n_dofs * r, 3);
    orientation.middleRows(3 * r, 3) = mixture.middleRows(n_dofs * r + 3, 3);
  }
  position_.rollout_mixture(grid, position, out.position);
  orientation_.rollout_mixture(grid, orientation, out.orientation);
}

}  // namespace pi2kcca
