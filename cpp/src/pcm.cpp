// The pseudo covariance matrix (paper eq. 9) by KCCA between the reference joint and each
// other joint, with a held-out Fisher-z test per coupling.
#include "pi2kcca/pcm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/gaussian_kernel.hpp"

namespace pi2kcca {
namespace {

using Rollouts = std::vector<const RecordedRollout*>;

// Noise of one joint as rows: one per copy (the resampled, P-weighted set) or one per
// distinct rollout.
Eigen::MatrixXd joint_rows(const Rollouts& rollouts, int joint, bool with_copies) {
  Eigen::Index n = 0;
  for (const RecordedRollout* r : rollouts) n += with_copies ? r->copies : 1;
  Eigen::MatrixXd rows(n, rollouts.front()->noise.rows());
  Eigen::Index i = 0;
  for (const RecordedRollout* r : rollouts)
    for (int c = 0; c < (with_copies ? r->copies : 1); ++c) rows.row(i++) = r->noise.col(joint).transpose();
  return rows;
}

double width_or_median(double width, const Rollouts& train, int joint) {
  return width > 0.0 ? width : median_heuristic_width(joint_rows(train, joint, false));
}

JointCoupling fit_coupling(const Rollouts& train, const Rollouts& test, int reference, int joint,
                           KccaOptions kcca, double level) {
  kcca.width_x = width_or_median(kcca.width_x, train, reference);
  kcca.width_y = width_or_median(kcca.width_y, train, joint);
  const Eigen::MatrixXd y_train = joint_rows(train, joint, true);
  JointCoupling c;
  c.joint = joint;
  c.model = fit_kcca(joint_rows(train, reference, true), y_train, kcca);
  const double r =
      heldout_correlation(c.model, joint_rows(test, reference, false), joint_rows(test, joint, false))[0];
  c.test = fisher_z_test(r, static_cast<int>(test.size()), level);
  const Eigen::VectorXd b = y_train.transpose() * c.model.train_v.col(0);
  c.direction = b.norm() > 0.0 ? Eigen::VectorXd(b.normalized()) : Eigen::VectorXd::Zero(b.size());
  return c;
}

// Split by id parity (see the file comment of pcm.hpp); the pointers refer into `rollouts`.
template <typename Container>
void split(const Container& rollouts, Rollouts& train, Rollouts& test) {
  for (const RecordedRollout& r : rollouts) (r.id % 2 == 0 ? train : test).push_back(&r);
}

// A copy of the recorded samples with joint j's noise permuted among the samples of
// each update.
std::vector<RecordedRollout> permute_joint(const std::deque<RecordedRollout>& recorded, int joint,
                                           std::mt19937_64& rng) {
  std::vector<RecordedRollout> copy(recorded.begin(), recorded.end());
  std::map<int, std::vector<size_t>> by_update;
  for (size_t i = 0; i < copy.size(); ++i) by_update[copy[i].update].push_back(i);
  for (auto& [update, members] : by_update) {
    std::vector<size_t> source = members;
    std::shuffle(source.begin(), source.end(), rng);
    for (size_t i = 0; i < members.size(); ++i)
      copy[members[i]].noise.col(joint) = recorded[source[i]].noise.col(joint);
  }
  return copy;
}

}  // namespace

std::string CouplingTest::describe() const {
  std::ostringstream out;
  out.precision(3);
  out << "held-out correlation " << heldout_correlation << " over " << n_test << " rollouts: Fisher z " << z
      << (significant ? " > " : " <= ") << critical << " (level " << level << ")";
  return out.str();
}

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw InvalidArgument("normal_quantile needs 0 < p < 1");
  double lo = -40.0, hi = 40.0;  // Φ(±40) is 0 and 1 in double precision
  for (int i = 0; i < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * std::abs(hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

CouplingTest fisher_z_test(double heldout_correlation, int n, double level) {
  if (n < pcm_min_test_rollouts)
    throw InvalidArgument("Fisher's z needs at least " + std::to_string(pcm_min_test_rollouts) +
                          " held-out pairs, got " + std::to_string(n));
  CouplingTest t;
  t.heldout_correlation = heldout_correlation;
  t.n_test = n;
  t.level = level;
  t.critical = normal_quantile(1.0 - level);
  // |r| = 1 exactly would give an infinite z; clamp just inside.
  const double r = std::clamp(heldout_correlation, -1.0 + 1e-15, 1.0 - 1e-15);
  t.z = std::atanh(r) * std::sqrt(n - 3.0);
  t.significant = t.z > t.critical;
  return t;
}

Eigen::VectorXd PseudoCovariance::heldout_correlations() const {
  Eigen::VectorXd r = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(couplings.size()), std::nan(""));
  for (const auto& c : couplings)
    if (c) r[c->joint] = c->test.heldout_correlation;
  return r;
}

std::optional<PseudoCovariance> fit_pseudo_covariance(const RecordedNoise& recorded, int reference_joint,
                                                      const KccaOptions& kcca, double level) {
  validate(kcca);
  if (kcca.n_components != 1)
    throw InvalidArgument("the PCM uses one canonical component; n_components must be 1, got " +
                          std::to_string(kcca.n_components));
  Rollouts train, test;
  split(recorded.rollouts(), train, test);
  if (static_cast<int>(train.size()) < pcm_min_train_rollouts ||
      static_cast<int>(test.size()) < pcm_min_test_rollouts)
    return std::nullopt;
  const int dofs = static_cast<int>(train.front()->noise.cols());
  if (reference_joint < 0 || reference_joint >= dofs)
    throw InvalidArgument("reference_joint must be in [0, " + std::to_string(dofs) + "), got " +
                          std::to_string(reference_joint));
  PseudoCovariance pcm;
  pcm.reference_joint = reference_joint;
  pcm.matrix = Eigen::MatrixXd::Constant(dofs, dofs, std::nan(""));
  pcm.couplings.resize(dofs);
  for (int j = 0; j < dofs; ++j) {
    if (j == reference_joint) continue;
    JointCoupling c = fit_coupling(train, test, reference_joint, j, kcca, level);
    // Every coupling shares the reference's training rows and width, hence its Γ.
    pcm.matrix(reference_joint, reference_joint) = 1.0 - c.model.centring_x.grand_mean;
    pcm.matrix(j, j) = 1.0 - c.model.centring_y.grand_mean;
    pcm.matrix(reference_joint, j) = pcm.matrix(j, reference_joint) = c.model.correlations[0];
    pcm.couplings[j] = std::move(c);
  }
  return pcm;
}

std::vector<DependenceCheck> dependence_diagnostic(const RecordedNoise& recorded, const PseudoCovariance& pcm,
                                                   const KccaOptions& kcca, int permutations, int update,
                                                   std::mt19937_64& rng) {
  if (permutations < 1)
    throw InvalidArgument("permutations must be >= 1, got " + std::to_string(permutations));
  std::vector<DependenceCheck> checks;
  for (const auto& coupling : pcm.couplings) {
    if (!coupling) continue;
    DependenceCheck check;
    check.update = update;
    check.joint = coupling->joint;
    check.heldout_correlation = coupling->test.heldout_correlation;
    check.significant = coupling->test.significant;
    check.permuted.resize(permutations);
    for (int p = 0; p < permutations; ++p) {
      const std::vector<RecordedRollout> permuted = permute_joint(recorded.rollouts(), coupling->joint, rng);
      Rollouts train, test;
      split(permuted, train, test);
      check.permuted[p] = fit_coupling(train, test, pcm.reference_joint, coupling->joint, kcca,
                                       coupling->test.level).test.heldout_correlation;
    }
    checks.push_back(std::move(check));
  }
  return checks;
}

}  // namespace pi2kcca
