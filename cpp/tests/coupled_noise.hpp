#pragma once
// Test data of the guidance tests: noise of three joints in the learner's layout, with a
// planted nonlinear coupling of joint 1 to joint 0 or none, and small helpers.
#include <Eigen/Core>
#include <cmath>
#include <random>

#include "pi2kcca/exploration.hpp"
#include "pi2kcca/pcm.hpp"
#include "pi2kcca/recorded_noise.hpp"

namespace pi2kcca::testing {

constexpr int kBasis = 10, kDofs = 3;
constexpr double kSigma = 20.0;  // the SCARA fixture's exploration std

// f(ε_ref) of the dependent training pairs: a saturating, reversed copy.
inline Eigen::VectorXd coupling_function(const Eigen::VectorXd& eps_reference) {
  return kSigma * (eps_reference.reverse() / kSigma).array().tanh().matrix();
}

// Rollouts whose joint 1 is f(ε_0) plus small noise when `dependent`; joint 2 is always
// independent. Returns K × (R·D) noise in the learner's layout (column r·D + d).
inline Eigen::MatrixXd coupled_noise(std::mt19937_64& rng, int rollouts, bool dependent) {
  Eigen::MatrixXd eps(kBasis, rollouts * kDofs);
  standard_normal(rng, eps);
  eps *= kSigma;
  if (!dependent) return eps;
  for (int r = 0; r < rollouts; ++r)
    eps.col(r * kDofs + 1) = coupling_function(eps.col(r * kDofs)) + 0.1 * eps.col(r * kDofs + 1);
  return eps;
}

inline RecordedNoise record_uniformly(const Eigen::MatrixXd& eps) {
  const int rollouts = static_cast<int>(eps.cols()) / kDofs;
  RecordedNoise recorded(rollouts);
  recorded.record(eps, Eigen::VectorXd::Constant(rollouts, 1.0 / rollouts), kDofs);
  return recorded;
}

inline PseudoCovariance fitted_pcm(const Eigen::MatrixXd& eps) {
  return *fit_pseudo_covariance(record_uniformly(eps), 0, KccaOptions{}, 0.05);
}

inline double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd da = a.array() - a.mean(), db = b.array() - b.mean();
  return (da * db).sum() / std::sqrt(da.square().sum() * db.square().sum());
}

}  // namespace pi2kcca::testing
