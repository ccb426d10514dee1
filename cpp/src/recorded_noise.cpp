// Recording of resampled exploration noise for the PCM (paper §3.2).
#include "pi2kcca/recorded_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

std::vector<int> proportional_allocation(const Eigen::VectorXd& probabilities, int total) {
  require_finite(probabilities, "probabilities");
  if (probabilities.size() == 0 || (probabilities.array() < 0.0).any() || !(probabilities.sum() > 0.0))
    throw InvalidArgument("probabilities must be non-negative with a positive sum");
  if (total < 0) throw InvalidArgument("total must be >= 0, got " + std::to_string(total));
  const Eigen::ArrayXd share = probabilities.array() / probabilities.sum() * total;
  std::vector<int> copies(share.size());
  std::vector<int> order(share.size());
  int given = 0;
  for (Eigen::Index k = 0; k < share.size(); ++k) {
    copies[k] = static_cast<int>(std::floor(share[k]));
    given += copies[k];
  }
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return share[a] - copies[a] > share[b] - copies[b];
  });
  for (int i = 0; given < total; ++i, ++given) ++copies[order[i % order.size()]];
  return copies;
}

RecordedNoise::RecordedNoise(int capacity) : capacity_(capacity) {
  if (capacity < 1) throw InvalidArgument("n_max must be >= 1, got " + std::to_string(capacity));
}

void RecordedNoise::record(const Eigen::MatrixXd& eps, const Eigen::VectorXd& probabilities, int dofs,
                           int update) {
  const Eigen::Index rollouts = probabilities.size();
  require_shape(eps, -1, rollouts * dofs, "recorded noise");
  const std::vector<int> copies = proportional_allocation(probabilities, static_cast<int>(rollouts));
  for (Eigen::Index r = 0; r < rollouts; ++r) {
    if (copies[r] == 0) continue;
    rollouts_.push_back({next_id_++, update, copies[r], eps.middleCols(r * dofs, dofs)});
    n_pairs_ += copies[r];
  }
  while (n_pairs_ > capacity_) {
    RecordedRollout& oldest = rollouts_.front();
    const int drop = std::min(oldest.copies, n_pairs_ - capacity_);
    oldest.copies -= drop;
    n_pairs_ -= drop;
    if (oldest.copies == 0) rollouts_.pop_front();
  }
}

}  // namespace pi2kcca
