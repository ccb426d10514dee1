#pragma once
// A one-DOF movement with three basis functions and 51 steps, for learner tests that
// compare a run with a computation written out by hand. Its only cost is terminal
// (w_goal·(y_N − g)²), so the cost-to-go S_{i,k} is the same at every step i and a huge
// eliteness h makes P one-hot on the cheapest rollout at every step: the update then
// follows that one rollout, which the tests can reconstruct from the History.
#include <Eigen/Core>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/learner.hpp"
#include "pi2kcca/task.hpp"

namespace pi2kcca::testing {

inline Dmp toy_dmp() {
  DmpOptions o;
  o.n_basis = 3;
  Dmp dmp(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 0.5, o);
  Eigen::MatrixXd w(1, 3);
  w << 30.0, -20.0, 10.0;  // nonzero, so that θ's own control cost is not 0
  dmp.set_weights(w);
  return dmp;
}

inline Task toy_terminal_task(double control = 0.0) {
  CostWeights w;
  w.acceleration = 0.0;
  w.goal = 1.0;
  w.control = control;
  return Task({}, w);
}

inline LearnerOptions toy_options(Method method, int updates) {
  LearnerOptions o;
  o.method = method;
  o.dt = 0.01;
  o.updates = updates;
  o.sigma = Eigen::VectorXd::Constant(1, 50.0);
  o.h = 1e9;  // P one-hot: exp(−1e9·x) is exactly 0 unless x < 1e-6 of the cost range
  return o;
}

/// g_t = ψ(t)/Σψ(t) from the raw activations (not the grid's own basis_t).
inline Eigen::VectorXd normalised_basis(const PhaseGrid& grid, int n) {
  const Eigen::Index k = grid.activations.cols();
  Eigen::VectorXd g(k);
  double sum = 0.0;
  for (Eigen::Index j = 0; j < k; ++j) sum += grid.activations(n, j);
  for (Eigen::Index j = 0; j < k; ++j) g[j] = grid.activations(n, j) / sum;
  return g;
}

/// M_t = g_t g_tᵀ/(g_tᵀg_t) as an explicit K × K matrix.
inline Eigen::MatrixXd projection_matrix(const PhaseGrid& grid, int n) {
  const Eigen::VectorXd g = normalised_basis(grid, n);
  return g * g.transpose() / g.squaredNorm();
}

/// The PI² update (eq. 6 and the time average) of one DOF from each step's
/// probability-weighted noise eps_at(i) = Σ_k P_{i,k} ε_{i,k} (K each; one rollout's noise
/// where the probabilities are one-hot on it): δθ_j = Σ_i (N−i)ψ_j(t_i)[M_{t_i} eps_at(i)]_j
/// / Σ_i (N−i)ψ_j(t_i), by explicit loops over explicit K × K projections.
template <typename NoiseAt>
Eigen::VectorXd explicit_pi2_update(const PhaseGrid& grid, NoiseAt&& eps_at) {
  const int steps = grid.n_steps();
  const Eigen::Index k = grid.activations.cols();
  Eigen::VectorXd numerator = Eigen::VectorXd::Zero(k), denominator = Eigen::VectorXd::Zero(k);
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd projected = projection_matrix(grid, i) * eps_at(i);
    for (Eigen::Index j = 0; j < k; ++j) {
      const double weight = (steps - i) * grid.activations(i, j);
      numerator[j] += weight * projected[j];
      denominator[j] += weight;
    }
  }
  return numerator.cwiseQuotient(denominator);
}

/// The same map for noise constant in time, as a K × K matrix B: δθ = B ε.
inline Eigen::MatrixXd explicit_pi2_map(const PhaseGrid& grid) {
  const Eigen::Index k = grid.activations.cols();
  Eigen::MatrixXd b(k, k);
  for (Eigen::Index l = 0; l < k; ++l) {
    const Eigen::VectorXd unit = Eigen::VectorXd::Unit(k, l);
    b.col(l) = explicit_pi2_update(grid, [&](int) { return unit; });
  }
  return b;
}

}  // namespace pi2kcca::testing
