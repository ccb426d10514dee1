#include "pi2kcca/evolution_path.hpp"

#include <cmath>
#include <string>

#include "pi2kcca/errors.hpp"

namespace pi2kcca {

void EvolutionPathOptions::validate(double cma_learning_rate) const {
  if (!enabled) return;
  if (!(learning_rate > 0.0 && learning_rate < 1.0))
    throw InvalidArgument("cma.evolution_path.learning_rate must be in (0, 1), got " +
                          std::to_string(learning_rate));
  if (!(decay >= 0.0 && decay < 1.0))
    throw InvalidArgument("cma.evolution_path.decay must be in [0, 1), got " + std::to_string(decay));
  if (cma_learning_rate + learning_rate > 1.0)
    throw InvalidArgument("cma.learning_rate + cma.evolution_path.learning_rate must be <= 1 (the old "
                          "covariance's weight 1 - eta - c1 may not be negative), got " +
                          std::to_string(cma_learning_rate) + " + " + std::to_string(learning_rate));
}

double effective_samples(const Eigen::VectorXd& weights) {
  const double sum = weights.sum(), squares = weights.squaredNorm();
  if (!(squares > 0.0) || !std::isfinite(sum))
    throw InvalidArgument("effective samples need finite weights, not all zero");
  return sum * sum / squares;
}

void advance_path(Eigen::VectorXd& path, const Eigen::VectorXd& mean_step, double mu_eff, double decay) {
  if (path.size() != mean_step.size())
    throw InvalidArgument("evolution path has " + std::to_string(path.size()) + " entries, the step " +
                          std::to_string(mean_step.size()));
  path = decay * path + std::sqrt((1.0 - decay * decay) * mu_eff) * mean_step;
}

Eigen::MatrixXd blend_covariance(const Eigen::MatrixXd& covariance, const Eigen::MatrixXd& estimate,
                                 double eta, const EvolutionPathOptions& path_options,
                                 const Eigen::VectorXd& path) {
  if (!path_options.enabled) return (1.0 - eta) * covariance + eta * estimate;
  const double c1 = path_options.learning_rate;
  return (1.0 - eta - c1) * covariance + eta * estimate + c1 * path * path.transpose();
}

}  // namespace pi2kcca
