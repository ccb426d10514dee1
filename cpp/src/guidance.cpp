// PI²-KCCA's recording and guided exploration (paper §3.3, Fig. 2; see guidance.hpp for
// the sampling and its calibration).
#include "pi2kcca/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

std::string mode_name(ExplorationMode mode) {
  switch (mode) {
    case ExplorationMode::random: return "random";
    case ExplorationMode::record: return "record";
    case ExplorationMode::guided: return "guided";
  }
  return "?";
}

void KccaGuidanceOptions::validate(int dofs) const {
  if (dofs < 2) throw InvalidArgument("pi2-kcca needs at least 2 DOFs: a reference joint and one to guide");
  if (std::isnan(trate_max) || std::isnan(trate_min) || trate_min > trate_max)
    throw InvalidArgument("kcca.trate_min must be <= kcca.trate_max, got " + std::to_string(trate_min) +
                          " and " + std::to_string(trate_max));
  const int min_pairs = pcm_min_train_rollouts + pcm_min_test_rollouts;
  if (n_max < min_pairs)
    throw InvalidArgument("kcca.n_max must be >= " + std::to_string(min_pairs) + " (the held-out test needs " +
                          std::to_string(pcm_min_train_rollouts) + " training and " +
                          std::to_string(pcm_min_test_rollouts) + " test rollouts), got " +
                          std::to_string(n_max));
  if (reference_joint < 0 || reference_joint >= dofs)
    throw InvalidArgument("kcca.reference_joint must be in [0, " + std::to_string(dofs) + "), got " +
                          std::to_string(reference_joint));
  try {
    pi2kcca::validate(kcca);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("kcca.") + e.what());
  }
  if (kcca.n_components != 1)
    throw InvalidArgument("kcca.n_components must be 1: guidance uses the first canonical component");
  if (!(significance > 0.0 && significance < 1.0))
    throw InvalidArgument("kcca.significance must be in (0, 1), got " + std::to_string(significance));
  if (recorded_steps < 1)
    throw InvalidArgument("kcca.recorded_steps must be >= 1, got " + std::to_string(recorded_steps));
  if (diagnostic_permutations < 0 || diagnostic_permutations > 1000)
    throw InvalidArgument("kcca.diagnostic_permutations must be in [0, 1000], got " +
                          std::to_string(diagnostic_permutations));
}

std::vector<int> recorded_step_indices(int n_steps, int count) {
  if (n_steps < 1 || count < 1) throw InvalidArgument("recorded_step_indices needs n_steps and count >= 1");
  if (count >= n_steps) {
    std::vector<int> all(n_steps);
    for (int n = 0; n < n_steps; ++n) all[n] = n;
    return all;
  }
  std::vector<int> steps(count);
  for (int i = 0; i < count; ++i)
    steps[i] = static_cast<int>((2 * static_cast<long>(i) + 1) * n_steps / (2 * static_cast<long>(count)));
  return steps;
}

GuidanceOutcome guide_noise(const PseudoCovariance& pcm, const Exploration& exploration,
                            Eigen::MatrixXd& eps, std::mt19937_64* shuffle) {
  const int dofs = exploration.n_dofs(), ref = pcm.reference_joint;
  require_shape(eps, exploration.n_basis(), -1, "noise to guide");
  const Eigen::Index rollouts = eps.cols() / dofs;
  Eigen::MatrixXd reference(rollouts, exploration.n_basis());
  for (Eigen::Index r = 0; r < rollouts; ++r) reference.row(r) = eps.col(r * dofs + ref).transpose();
  GuidanceOutcome outcome;
  for (int j = 0; j < dofs; ++j) {
    if (j == ref) continue;
    const JointCoupling& c = *pcm.couplings[j];
    if (!c.test.significant) {
      outcome.unguided.emplace_back(j, "not significant: " + c.test.describe());
      continue;
    }
    if (c.direction.squaredNorm() == 0.0) {
      outcome.unguided.emplace_back(j, "the training variates give no pre-image direction");
      continue;
    }
    const Eigen::VectorXd u = transform_x(c.model, reference).col(0);
    Eigen::ArrayXd centred = u.array() - u.mean();
    if (shuffle) std::shuffle(centred.begin(), centred.end(), *shuffle);
    const double rms = std::sqrt(centred.square().mean());
    const Eigen::ArrayXd train_u = c.model.train_u.col(0).array();
    const double train_rms = std::sqrt((train_u - train_u.mean()).square().mean());
    // A batch far from every recorded sample has (near) constant kernel rows: standardising
    // its variates would only amplify rounding.
    if (!(rms > 1e-6 * train_rms)) {
      outcome.unguided.emplace_back(j, "the batch's reference noise is outside the recorded samples "
                                       "(its canonical variates are constant)");
      continue;
    }
    const double rho = c.model.correlations[0];
    const double predicted = rho * std::sqrt(exploration.covariance(j).trace());
    const double residual = std::sqrt(1.0 - rho * rho);
    for (Eigen::Index r = 0; r < rollouts; ++r) {
      auto e = eps.col(r * dofs + j);
      e = residual * e + (predicted * centred[r] / rms) * c.direction;
    }
    outcome.guided.push_back(j);
  }
  return outcome;
}

KccaGuidance::KccaGuidance(const KccaGuidanceOptions& options, int dofs, std::uint64_t seed)
    : options_(options), dofs_(dofs), recorded_(options.n_max) {
  options_.validate(dofs);
  // Generators of their own, so that neither control changes the run's noise stream.
  std::seed_seq shuffle_seed{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 1u};
  std::seed_seq diagnostic_seed{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 2u};
  shuffle_rng_.seed(shuffle_seed);
  diagnostic_rng_.seed(diagnostic_seed);
}

void KccaGuidance::explore(int update, const Exploration& exploration,
                           const std::vector<Eigen::MatrixXd*>& batches, std::vector<std::string>& log) {
  guided_now_ = false;
  if (!guide_next_) return;
  // Per joint left plain: at how many batches, and the first reason.
  std::map<int, std::pair<int, std::string>> unguided;
  for (Eigen::MatrixXd* eps : batches) {
    const GuidanceOutcome outcome =
        guide_noise(*pcm_, exploration, *eps, options_.shuffle_reference ? &shuffle_rng_ : nullptr);
    guided_now_ = guided_now_ || !outcome.guided.empty();
    for (const auto& [joint, why] : outcome.unguided) {
      auto& entry = unguided[joint];
      if (entry.first++ == 0) entry.second = why;
    }
  }
  for (const auto& [joint, entry] : unguided) {
    const std::string where = batches.size() == 1 ? "" : " at " + std::to_string(entry.first) + " of " +
                                                             std::to_string(batches.size()) + " steps";
    log.push_back("update " + std::to_string(update) + ": joint " + std::to_string(joint) +
                  " explores unguided" + where + ": " + entry.second);
  }
}

void KccaGuidance::explore(int update, const Exploration& exploration, Eigen::MatrixXd& eps,
                           std::vector<std::string>& log) {
  explore(update, exploration, std::vector<Eigen::MatrixXd*>{&eps}, log);
}

void KccaGuidance::record(int update, const std::vector<const Eigen::MatrixXd*>& batches,
                          const Eigen::MatrixXd& probabilities) {
  require_shape(probabilities, static_cast<Eigen::Index>(batches.size()), -1, "probabilities of the batches");
  const int n_batches = static_cast<int>(batches.size());
  const std::vector<int> steps =
      n_batches == 1 ? std::vector<int>{0} : recorded_step_indices(n_batches, options_.recorded_steps);
  for (int b : steps) recorded_.record(*batches[b], probabilities.row(b).transpose(), dofs_, update);
}

ExplorationMode KccaGuidance::conclude(int update, double trate, const std::vector<const Eigen::MatrixXd*>& batches,
                                       const Eigen::MatrixXd& probabilities, std::vector<std::string>& log) {
  ExplorationMode mode = guided_now_ ? ExplorationMode::guided : ExplorationMode::random;
  if (!guided_now_ && trate > options_.trate_max) {
    mode = ExplorationMode::record;
    record(update, batches, probabilities);
    if (auto fitted = fit_pseudo_covariance(recorded_, options_.reference_joint, options_.kcca,
                                            options_.significance)) {
      pcm_ = std::move(fitted);
      if (options_.diagnostic_permutations > 0) {
        std::vector<DependenceCheck> checks = dependence_diagnostic(
            recorded_, *pcm_, options_.kcca, options_.diagnostic_permutations, update, diagnostic_rng_);
        dependence_.insert(dependence_.end(), checks.begin(), checks.end());
      }
    } else {
      log.push_back("update " + std::to_string(update) + ": recorded; " +
                    std::to_string(recorded_.rollouts().size()) +
                    " distinct samples so far, too few for the PCM's held-out split (" +
                    std::to_string(pcm_min_train_rollouts) + " training, " +
                    std::to_string(pcm_min_test_rollouts) + " test)");
    }
  }
  guide_next_ = pcm_.has_value() && trate < options_.trate_min;
  return mode;
}

ExplorationMode KccaGuidance::conclude(int update, double trate, const Eigen::MatrixXd& eps,
                                       const Eigen::VectorXd& probabilities, std::vector<std::string>& log) {
  return conclude(update, trate, std::vector<const Eigen::MatrixXd*>{&eps}, probabilities.transpose(), log);
}

}  // namespace pi2kcca
