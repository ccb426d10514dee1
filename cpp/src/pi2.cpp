#include "pi2kcca/pi2.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "exp_nonpositive.hpp"
#include "fixed_dofs.hpp"
#include "pi2kcca/checks.hpp"
#include "wide_vector_clones.hpp"

namespace pi2kcca {

namespace {

// S_i = S_{i+1} + cost_i for `Rollouts` rollouts from `first`, their sums carried together
// in registers step by step: one sum after the other would wait on each addition's
// latency, while the rollouts' additions are independent (the same additions, in the same
// order per rollout).
template <int Rollouts>
void sum_to_go(const Eigen::MatrixXd& costs, Eigen::Index first, Eigen::MatrixXd& s) {
  const Eigen::Index steps = costs.rows();
  std::array<double, Rollouts> sum{};
  for (Eigen::Index i = steps - 1; i >= 0; --i)
    for (int k = 0; k < Rollouts; ++k) s(i, first + k) = sum[k] += costs(i, first + k);
}

// Eq. 5's exponents −h·(S − min)/range of the rows at the edges of the double range, where
// path_probabilities' −h/range·(S − min) would give NaN from finite costs, formed with the
// division first: a range beyond the double range (costs of ±1e308) from halved costs, a
// range so small that −h/range overflows (a subnormal range) as it is. `lo` holds the rows'
// minima; `p` the exponents, column-major.
void exponents_at_range_edges(const Eigen::MatrixXd& s, double h, const double* lo, double* p) {
  constexpr double largest = std::numeric_limits<double>::max();
  const Eigen::Index steps = s.rows();
  for (Eigen::Index i = 0; i < steps; ++i) {
    const double hi = s.row(i).maxCoeff(), range = hi - lo[i];
    if (range == 0.0 || (range <= largest && -h / range >= -largest)) continue;  // an ordinary row
    const double factor = range <= largest ? 1.0 : 0.5;  // halving is exact
    const double low = factor * lo[i], width = factor * hi - low;
    for (Eigen::Index k = 0; k < s.cols(); ++k) p[k * steps + i] = -h * ((factor * s(i, k) - low) / width);
  }
}

}  // namespace

Eigen::MatrixXd cost_to_go(const Eigen::MatrixXd& per_step_costs) {
  Eigen::MatrixXd s(per_step_costs.rows(), per_step_costs.cols());
  const Eigen::Index rollouts = per_step_costs.cols();
  Eigen::Index k = 0;
  for (; k + 8 <= rollouts; k += 8) sum_to_go<8>(per_step_costs, k, s);
  if (k + 4 <= rollouts) sum_to_go<4>(per_step_costs, k, s), k += 4;
  if (k + 2 <= rollouts) sum_to_go<2>(per_step_costs, k, s), k += 2;
  if (k < rollouts) sum_to_go<1>(per_step_costs, k, s);
  return s;
}

namespace detail {

// The passes of path_probabilities over the steps × rollouts costs s (column-major), each a
// plain loop the compiler vectorises, element by element (an AVX-512 copy where the CPU has
// it; wide_vector_clones.hpp). Of external linkage: GCC 12 makes no copies of a function of
// this file only. None may throw: GCC 12 drops the exception path through a call to such a
// function from the same file, and a throw through path_probabilities ended the program.
//
// Each row's minimum into lo and its −h/range into scale (0 where every rollout costs the
// same: exp(0) everywhere); true if a row's range or −h/range left the double range. (Every
// row divides, by 1 where the range is 0, so that the loop has no branch and vectorises.)
PI2KCCA_WIDE_VECTOR_CLONES bool row_scales(const double* __restrict s, Eigen::Index steps, Eigen::Index rollouts,
                                           double h, double* __restrict lo, double* __restrict scale) noexcept {
  for (Eigen::Index i = 0; i < steps; ++i) lo[i] = scale[i] = s[i];  // scale holds the maximum first
  for (Eigen::Index k = 1; k < rollouts; ++k)
    for (Eigen::Index i = 0; i < steps; ++i) {
      const double x = s[k * steps + i];
      lo[i] = x < lo[i] ? x : lo[i];
      scale[i] = x > scale[i] ? x : scale[i];
    }
  constexpr double largest = std::numeric_limits<double>::max();
  int edge = 0;
  for (Eigen::Index i = 0; i < steps; ++i) {
    const double range = scale[i] - lo[i];
    const double quotient = -h / (range > 0.0 ? range : 1.0);
    edge |= static_cast<int>(!(range <= largest)) | static_cast<int>(!(quotient >= -largest));
    scale[i] = range > 0.0 ? quotient : 0.0;
  }
  return edge != 0;
}

// Eq. 5's exponents (S − min)·(−h/range) into p.
PI2KCCA_WIDE_VECTOR_CLONES void exponents(const double* __restrict s, Eigen::Index steps, Eigen::Index rollouts,
                                          const double* __restrict lo, const double* __restrict scale,
                                          double* __restrict p) noexcept {
  for (Eigen::Index k = 0; k < rollouts; ++k)
    for (Eigen::Index i = 0; i < steps; ++i) p[k * steps + i] = (s[k * steps + i] - lo[i]) * scale[i];
}

// Each row divided by its sum (sums holds the sums, then their inverses).
PI2KCCA_WIDE_VECTOR_CLONES void normalise_rows(double* __restrict p, Eigen::Index steps, Eigen::Index rollouts,
                                               double* __restrict sums) noexcept {
  for (Eigen::Index i = 0; i < steps; ++i) sums[i] = 1.0 / sums[i];
  for (Eigen::Index k = 0; k < rollouts; ++k)
    for (Eigen::Index i = 0; i < steps; ++i) p[k * steps + i] *= sums[i];
}

}  // namespace detail

Eigen::MatrixXd path_probabilities(const Eigen::MatrixXd& cost_to_go, double h) {
  require_positive(h, "h");
  if (cost_to_go.rows() == 0 || cost_to_go.cols() == 0)
    throw InvalidArgument("probabilities need at least one step and one rollout");
  require_finite(cost_to_go, "costs");
  // Column by column (contiguous loops): the row minimum and range, then the exponents
  // −h (S − min)/(max − min), their exponentials and the row sums, then the normalisation.
  const Eigen::Index steps = cost_to_go.rows(), rollouts = cost_to_go.cols();
  Eigen::ArrayXd lo(steps), scale(steps);
  const bool edge = detail::row_scales(cost_to_go.data(), steps, rollouts, h, lo.data(), scale.data());
  Eigen::MatrixXd probabilities(steps, rollouts);
  detail::exponents(cost_to_go.data(), steps, rollouts, lo.data(), scale.data(), probabilities.data());
  if (edge) exponents_at_range_edges(cost_to_go, h, lo.data(), probabilities.data());
  // lo's storage now takes the row sums (formed with the exponentials).
  detail::exp_nonpositive_with_row_sums(probabilities.data(), steps, rollouts, lo.data());
  detail::normalise_rows(probabilities.data(), steps, rollouts, lo.data());
  return probabilities;
}

Eigen::VectorXd episode_probabilities(const Eigen::VectorXd& costs, double h) {
  return path_probabilities(costs.transpose(), h).transpose();
}

Eigen::VectorXd remaining_steps(int n_steps) {
  return Eigen::VectorXd::LinSpaced(n_steps, n_steps, 1);
}

Eigen::MatrixXd projection_coefficients(const PhaseGrid& grid, const Eigen::MatrixXd& eps) {
  // a = (Gᵀε) ./ (gᵀg) with G = basis_t (K × N): steps × R.
  const Eigen::VectorXd& gg = grid.basis_norms;
  Eigen::MatrixXd a = grid.basis_t.transpose() * eps;
  a.array().colwise() /= gg.array();
  return a;
}

Eigen::MatrixXd control_costs(const PhaseGrid& grid, const Eigen::MatrixXd& theta,
                              const std::vector<Eigen::MatrixXd>& coefficients, double r) {
  const Eigen::Index steps = grid.n_steps(), dofs = theta.cols();
  if (theta.rows() != grid.n_basis())
    throw InvalidArgument("control cost: theta has " + std::to_string(theta.rows()) +
                          " rows, the grid " + std::to_string(grid.n_basis()) + " basis functions");
  if (static_cast<Eigen::Index>(coefficients.size()) != dofs)
    throw InvalidArgument("control cost: " + std::to_string(coefficients.size()) +
                          " coefficient matrices for " + std::to_string(dofs) + " DOFs");
  const Eigen::Index rollouts = dofs > 0 ? coefficients.front().cols() : 0;
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(steps, rollouts);
  if (r == 0.0) return cost;
  const Eigen::ArrayXd gg = grid.basis_norms.array();
  for (Eigen::Index d = 0; d < dofs; ++d) {
    require_shape(coefficients[d], steps, rollouts, "control cost coefficients");
    const Eigen::ArrayXd g_theta = (grid.basis_t.transpose() * theta.col(d)).array();
    const Eigen::ArrayXXd a = coefficients[d].array();
    cost.array() += theta.col(d).squaredNorm() + 2.0 * (a.colwise() * g_theta) +
                    (a.square().colwise() * gg);
  }
  return 0.5 * r * cost;
}

Eigen::VectorXd pi2_parameter_update(const PhaseGrid& grid, const Eigen::MatrixXd& probabilities,
                                     const Eigen::MatrixXd& coefficients) {
  // δθ_{t_i} = g_i·c_i with c_i = Σ_k P_{i,k} a_{i,k}; the (N−i)ψ_j(t_i) time average of
  // these is the grid's precomputed linear map.
  const Eigen::VectorXd c = (probabilities.array() * coefficients.array()).rowwise().sum();
  return grid.averaging * c;
}

namespace {

using detail::Packet;
using detail::kLanes;

// Vectors of length n as whole packets at these starts: 0, kLanes, 2·kLanes, …, and for a
// remainder one last packet ending at n (overlapping the one before, whose lanes it then
// computes again, to the same bits). n ≥ kLanes.
std::vector<Eigen::Index> packet_starts(Eigen::Index n) {
  std::vector<Eigen::Index> starts;
  for (Eigen::Index j = 0; j + kLanes <= n; j += kLanes) starts.push_back(j);
  if (n % kLanes != 0) starts.push_back(n - kLanes);
  return starts;
}

// c_{i,d} = Σ_k P_{i,k} g_iᵀε_{k,d} for the `Steps` steps from `first` (Dofs ≥ kLanes): the
// step's D sums in packets of DOFs (packet_starts), the steps' chains of fused
// multiply-adds over k side by side (one step's chain alone would wait on each
// multiply-add's latency).
template <int Dofs, int Steps>
void sum_steps(const double* __restrict p, Eigen::Index steps, Eigen::Index rollouts,
               const Eigen::Ref<const Eigen::MatrixXd>& projections, Eigen::Index first, double* __restrict c) {
  constexpr int packets = (Dofs + kLanes - 1) / kLanes;
  const auto start = [](int j) { return std::min(j * kLanes, Dofs - kLanes); };
  Packet sum[Steps][packets];  // (a plain array: std::array would drop the packets' alignment attribute)
  for (auto& step : sum)
    for (Packet& x : step) x = Eigen::internal::pset1<Packet>(0.0);
  for (Eigen::Index k = 0; k < rollouts; ++k)
    for (int s = 0; s < Steps; ++s) {
      const Packet w = Eigen::internal::pset1<Packet>(p[k * steps + first + s]);
      const double* __restrict channel = projections.col(first + s).data() + k * Dofs;
      for (int j = 0; j < packets; ++j)
        sum[s][j] = Eigen::internal::pmadd(w, Eigen::internal::ploadu<Packet>(channel + start(j)), sum[s][j]);
    }
  for (int s = 0; s < Steps; ++s)
    for (int j = 0; j < packets; ++j) Eigen::internal::pstoreu(c + (first + s) * Dofs + start(j), sum[s][j]);
}

// c_{i,d} = Σ_k P_{i,k} g_iᵀε_{k,d} into c (steps × D, a step's D entries contiguous): a
// step's projections are one contiguous column. With the DOF count a
// compile-time constant (Dofs > 0) the sums stay in registers; through memory each
// addition would wait on the store of the one before. Every sum is the same chain of
// fused multiply-adds over k whichever register lane holds it, so the bits do not depend
// on the CPU's vector width.
template <int Dofs>
void sum_over_rollouts(const Eigen::MatrixXd& probabilities, const Eigen::Ref<const Eigen::MatrixXd>& projections,
                       double* __restrict c, Eigen::Index dofs) {
  const Eigen::Index steps = probabilities.rows(), rollouts = probabilities.cols();
  const double* __restrict p = probabilities.data();
  if constexpr (Dofs >= kLanes) {
    Eigen::Index i = 0;
    for (; i + 4 <= steps; i += 4) sum_steps<Dofs, 4>(p, steps, rollouts, projections, i, c);
    for (; i < steps; ++i) sum_steps<Dofs, 1>(p, steps, rollouts, projections, i, c);
  } else {
    for (Eigen::Index i = 0; i < steps; ++i) {
      const double* __restrict projection = projections.col(i).data();
      double* __restrict c_i = c + i * dofs;
      if constexpr (Dofs > 0) {
        std::array<double, Dofs> sum{};
        for (Eigen::Index k = 0; k < rollouts; ++k)
          for (int d = 0; d < Dofs; ++d) sum[d] = detail::multiply_add(p[k * steps + i], projection[k * Dofs + d], sum[d]);
        std::copy(sum.begin(), sum.end(), c_i);
      } else {
        for (Eigen::Index d = 0; d < dofs; ++d) c_i[d] = 0.0;
        for (Eigen::Index k = 0; k < rollouts; ++k)
          for (Eigen::Index d = 0; d < dofs; ++d)
            c_i[d] = detail::multiply_add(p[k * steps + i], projection[k * dofs + d], c_i[d]);
      }
    }
  }
}

// δθ_{j,d} = Σ_i averaging(j, i) c_{i,d} for the `Groups` packets of basis functions that
// start at `starts`: one sweep over the steps with Groups·Dofs independent chains of fused
// multiply-adds in registers (one chain alone would wait on each multiply-add's latency).
template <int Dofs, int Groups>
void average_packets(const Eigen::MatrixXd& averaging, const double* __restrict c, const Eigen::Index* starts,
                     Eigen::MatrixXd& delta) {
  const Eigen::Index basis = averaging.rows(), steps = averaging.cols();
  const double* __restrict a = averaging.data();
  Packet sum[Groups][Dofs];
  for (auto& group : sum)
    for (Packet& s : group) s = Eigen::internal::pset1<Packet>(0.0);
  for (Eigen::Index i = 0; i < steps; ++i)
    for (int g = 0; g < Groups; ++g) {
      const Packet column = Eigen::internal::ploadu<Packet>(a + i * basis + starts[g]);
      for (int d = 0; d < Dofs; ++d)
        sum[g][d] = Eigen::internal::pmadd(column, Eigen::internal::pset1<Packet>(c[i * Dofs + d]), sum[g][d]);
    }
  for (int g = 0; g < Groups; ++g)
    for (int d = 0; d < Dofs; ++d) Eigen::internal::pstoreu(&delta(starts[g], d), sum[g][d]);
}

// δθ_{j,d} = Σ_i averaging(j, i) c_{i,d} (eq. 6's time average), each sum one chain of
// fused multiply-adds in i: in packets of basis functions two at a time where the DOF
// count is a compile-time constant of at most 6 (two packets' sums for every DOF in the
// 16 vector registers) and the basis has a packet's length, else one by one (the same
// chains, the same bits).
template <int Dofs>
void average_over_time(const Eigen::MatrixXd& averaging, const double* __restrict c, Eigen::Index dofs,
                       Eigen::MatrixXd& delta) {
  const Eigen::Index basis = averaging.rows(), steps = averaging.cols();
  if constexpr (Dofs > 0 && Dofs * 2 <= 12) {
    if (basis >= kLanes) {
      const std::vector<Eigen::Index> starts = packet_starts(basis);
      std::size_t g = 0;
      for (; g + 2 <= starts.size(); g += 2) average_packets<Dofs, 2>(averaging, c, &starts[g], delta);
      if (g < starts.size()) average_packets<Dofs, 1>(averaging, c, &starts[g], delta);
      return;
    }
  }
  const double* __restrict a = averaging.data();
  for (Eigen::Index j = 0; j < basis; ++j)
    for (Eigen::Index d = 0; d < dofs; ++d) {
      double sum = 0.0;
      for (Eigen::Index i = 0; i < steps; ++i) sum = detail::multiply_add(a[i * basis + j], c[i * dofs + d], sum);
      delta(j, d) = sum;
    }
}

}  // namespace

Eigen::MatrixXd pi2_parameter_updates(const PhaseGrid& grid, const Eigen::MatrixXd& probabilities,
                                      const Eigen::Ref<const Eigen::MatrixXd>& projections, int dofs) {
  const Eigen::Index steps = grid.n_steps(), rollouts = probabilities.cols();
  require_shape(probabilities, steps, rollouts, "probabilities");
  require_shape(projections, rollouts * dofs, steps, "projections");
  // c_{i,d} = Σ_k P_{i,k} g_iᵀε_{k,d}, the sum over rollouts of eq. 6 before M's division by
  // g_iᵀg_i, which grid.projected_averaging holds folded into the time average: no division here.
  thread_local std::vector<double> c;
  c.resize(static_cast<std::size_t>(steps) * dofs);
  Eigen::MatrixXd delta(grid.n_basis(), dofs);
  detail::with_fixed_dofs(dofs, [&](auto fixed) {
    constexpr int Dofs = decltype(fixed)::value;
    sum_over_rollouts<Dofs>(probabilities, projections, c.data(), dofs);
    average_over_time<Dofs>(grid.projected_averaging, c.data(), dofs, delta);
  });
  return delta;
}

Eigen::VectorXd time_averaged_probabilities(const Eigen::MatrixXd& probabilities) {
  const Eigen::VectorXd w = remaining_steps(static_cast<int>(probabilities.rows()));
  return probabilities.transpose() * w / w.sum();
}

Eigen::MatrixXd weighted_covariance(const Eigen::MatrixXd& eps, const Eigen::VectorXd& weights) {
  return eps * weights.asDiagonal() * eps.transpose();
}

}  // namespace pi2kcca
