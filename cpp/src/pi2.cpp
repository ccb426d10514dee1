#include "pi2kcca/pi2.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#ifdef __x86_64__
#include <immintrin.h>
#endif

#include "exp_nonpositive.hpp"
#include "fixed_dofs.hpp"
#include "pi2kcca/checks.hpp"
#include "wide_vector_clones.hpp"

namespace pi2kcca {

namespace {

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
  // S_i = S_{i+1} + cost_i per rollout (S past the last step 0), in tiles of 8 steps from
  // the end and, within a tile, one rollout's column after the other: a column's additions
  // are a chain, but the columns' chains are independent and the CPU overlaps them, while
  // every column's pointer stays in a register (carried across all the rollouts step by
  // step, they did not fit). A tile starts from the sum its successor ended with.
  const Eigen::Index steps = per_step_costs.rows(), rollouts = per_step_costs.cols();
  Eigen::MatrixXd s(steps, rollouts);
  constexpr Eigen::Index tile = 8;
  // The last steps % 8 steps first, as a shorter tile; then whole tiles, unrolled.
  const Eigen::Index whole = steps - steps % tile;
  for (Eigen::Index k = 0; k < rollouts; ++k) {
    double to_go = 0.0;
    for (Eigen::Index i = steps - 1; i >= whole; --i) s(i, k) = to_go += per_step_costs(i, k);
  }
  for (Eigen::Index begin = whole - tile; begin >= 0; begin -= tile)
    for (Eigen::Index k = 0; k < rollouts; ++k) {
      const double* __restrict cost = per_step_costs.col(k).data() + begin;
      double* __restrict sum = s.col(k).data() + begin;
      double to_go = begin + tile < steps ? sum[tile] : 0.0;
      for (int i = tile - 1; i >= 0; --i) sum[i] = to_go += cost[i];
    }
  return s;
}

namespace detail {

// What row_scales found besides the scales: nothing, a row at the edges of the double
// range, or a cost that is not finite.
enum class RowScan { ordinary, range_edge, not_finite };

// The passes of path_probabilities over the steps × rollouts costs s (column-major), each a
// plain loop the compiler vectorises, element by element (an AVX-512 copy where the CPU has
// it; wide_vector_clones.hpp). Of external linkage: GCC 12 makes no copies of a function of
// this file only. None may throw: GCC 12 drops the exception path through a call to such a
// function from the same file, and a throw through path_probabilities ended the program.
//
// Each row's minimum into lo and its −h/range into scale (0 where every rollout costs the
// same: exp(0) everywhere). Returns range_edge if a row's range or −h/range left the double
// range, not_finite if a cost is ±inf or NaN (non_finite_bits, or-ed in the same pass; lo
// and scale are then meaningless). (Every row divides, by 1 where the range is 0,
// so that the loop has no branch and vectorises.)
PI2KCCA_WIDE_VECTOR_CLONES RowScan row_scales(const double* __restrict s, Eigen::Index steps, Eigen::Index rollouts,
                                               double h, double* __restrict lo, double* __restrict scale) noexcept {
  std::uint64_t non_finite = 0;
  const auto check = [&](double x) { non_finite |= static_cast<std::uint64_t>(non_finite_bits(x)); };
  for (Eigen::Index i = 0; i < steps; ++i) {
    lo[i] = scale[i] = s[i];  // scale holds the maximum first
    check(s[i]);
  }
  for (Eigen::Index k = 1; k < rollouts; ++k)
    for (Eigen::Index i = 0; i < steps; ++i) {
      const double x = s[k * steps + i];
      lo[i] = x < lo[i] ? x : lo[i];
      scale[i] = x > scale[i] ? x : scale[i];
      check(x);
    }
  if (non_finite != 0) return RowScan::not_finite;
  constexpr double largest = std::numeric_limits<double>::max();
  int edge = 0;
  for (Eigen::Index i = 0; i < steps; ++i) {
    const double range = scale[i] - lo[i];
    const double quotient = -h / (range > 0.0 ? range : 1.0);
    edge |= static_cast<int>(!(range <= largest)) | static_cast<int>(!(quotient >= -largest));
    scale[i] = range > 0.0 ? quotient : 0.0;
  }
  return edge != 0 ? RowScan::range_edge : RowScan::ordinary;
}

// Eq. 5's exponents (S − min)·(−h/range) into p, raised to at least kLowestExponent as
// exp_normalised_rows takes them (raise_to_lowest's pass done here, in the pass that writes
// them); true if one is below kLowestNormalExponent.
PI2KCCA_WIDE_VECTOR_CLONES bool raised_exponents(const double* __restrict s, Eigen::Index steps, Eigen::Index rollouts,
                                                 const double* __restrict lo, const double* __restrict scale,
                                                 double* __restrict p) noexcept {
  Eigen::Index subnormal = 0;
  for (Eigen::Index k = 0; k < rollouts; ++k)
    for (Eigen::Index i = 0; i < steps; ++i) {
      const double x = (s[k * steps + i] - lo[i]) * scale[i];
      p[k * steps + i] = x < kLowestExponent ? kLowestExponent : x;
      subnormal += x < kLowestNormalExponent;
    }
  return subnormal > 0;
}

}  // namespace detail

Eigen::MatrixXd path_probabilities(const Eigen::MatrixXd& cost_to_go, double h) {
  require_positive(h, "h");
  if (cost_to_go.rows() == 0 || cost_to_go.cols() == 0)
    throw InvalidArgument("probabilities need at least one step and one rollout");
  // Column by column (contiguous loops): the row minimum and range (and the check that
  // every cost is finite), then the exponents −h (S − min)/(max − min); then in tiles of
  // rows their exponentials, the row sums and the normalisation.
  const Eigen::Index steps = cost_to_go.rows(), rollouts = cost_to_go.cols();
  Eigen::ArrayXd lo(steps), scale(steps);
  const detail::RowScan found = detail::row_scales(cost_to_go.data(), steps, rollouts, h, lo.data(), scale.data());
  if (found == detail::RowScan::not_finite) throw InvalidArgument("costs contains NaN or inf");
  Eigen::MatrixXd probabilities(steps, rollouts);
  double* p = probabilities.data();
  bool subnormal = detail::raised_exponents(cost_to_go.data(), steps, rollouts, lo.data(), scale.data(), p);
  if (found == detail::RowScan::range_edge) {
    exponents_at_range_edges(cost_to_go, h, lo.data(), p);
    subnormal = detail::raise_to_lowest(p, steps * rollouts);
  }
  detail::exp_normalised_rows(p, steps, rollouts, subnormal);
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

// The vector registers eq. 6's sums run in: Eigen's widest packet (Narrow), or 8 doubles
// where the CPU has AVX-512 (Wide, inlined into PI2KCCA_WIDE_VECTOR_TARGET functions only:
// the library's own target has no AVX-512, see wide_vector_clones.hpp). Every multiply-add
// is one fused instruction where the CPU has FMA (which every AVX-512 CPU has), so a sum's
// bits do not depend on which register, or lane of it, holds it.
struct Narrow {
  using V = detail::Packet;
  static constexpr int lanes = detail::kLanes;
  static V load(const double* p) { return Eigen::internal::ploadu<V>(p); }
  static void store(double* p, V x) { Eigen::internal::pstoreu(p, x); }
  static V broadcast(double x) { return Eigen::internal::pset1<V>(x); }
  static V multiply_add(V a, V b, V c) { return Eigen::internal::pmadd(a, b, c); }
};

#ifdef PI2KCCA_HAS_WIDE_VECTORS
// (GCC warns that passing __m512d by value from code without AVX-512 changes the ABI: Wide's
// functions and the templates over it are only ever inlined into AVX-512 functions.)
#pragma GCC diagnostic ignored "-Wpsabi"
struct Wide {
  using V = __m512d;
  static constexpr int lanes = 8;
  PI2KCCA_WIDE_VECTOR_TARGET static V load(const double* p) { return _mm512_loadu_pd(p); }
  PI2KCCA_WIDE_VECTOR_TARGET static void store(double* p, V x) { _mm512_storeu_pd(p, x); }
  PI2KCCA_WIDE_VECTOR_TARGET static V broadcast(double x) { return _mm512_set1_pd(x); }
  PI2KCCA_WIDE_VECTOR_TARGET static V multiply_add(V a, V b, V c) { return _mm512_fmadd_pd(a, b, c); }
};
#endif

// Vectors of length n as whole registers of `lanes` at these starts: 0, lanes, 2·lanes, …,
// and for a remainder one last register ending at n (overlapping the one before, whose lanes
// it then computes again, to the same bits). n ≥ lanes.
std::vector<Eigen::Index> packet_starts(Eigen::Index n, int lanes) {
  std::vector<Eigen::Index> starts;
  for (Eigen::Index j = 0; j + lanes <= n; j += lanes) starts.push_back(j);
  if (n % lanes != 0) starts.push_back(n - lanes);
  return starts;
}

// c_{i,d} = Σ_k P_{i,k} g_iᵀε_{k,d} for the `Steps` steps from `first`: the step's D sums
// in registers of DOFs (packet_starts), the steps' chains of fused multiply-adds over k side
// by side (one step's chain alone would wait on each multiply-add's latency). A step's
// projections are the contiguous R·D channels from projections + i·stride. With fewer
// DOFs than lanes (6 DOFs in 8 lanes) a step's sums take one register whose last lanes
// read the channels after its rollout's and store into the next step's sums: the caller
// leaves out the step whose last rollout has no channels after it and stores the next
// step's sums after these.
template <class Ops, int Dofs, int Steps>
[[gnu::always_inline]] inline void sum_steps(const double* __restrict p, Eigen::Index steps, Eigen::Index rollouts,
                                             const double* __restrict projections, Eigen::Index stride,
                                             Eigen::Index first, double* __restrict c) {
  using V = typename Ops::V;
  constexpr int lanes = Ops::lanes;
  constexpr int packets = Dofs >= lanes ? (Dofs + lanes - 1) / lanes : 1;
  const auto start = [](int j) { return Dofs >= lanes ? std::min(j * lanes, Dofs - lanes) : 0; };
  V sum[Steps][packets];  // (a plain array: std::array would drop the packets' alignment attribute)
  for (auto& step : sum)
    for (V& x : step) x = Ops::broadcast(0.0);
  for (Eigen::Index k = 0; k < rollouts; ++k)
    for (int s = 0; s < Steps; ++s) {
      const V w = Ops::broadcast(p[k * steps + first + s]);
      const double* __restrict channel = projections + (first + s) * stride + k * Dofs;
      for (int j = 0; j < packets; ++j) sum[s][j] = Ops::multiply_add(w, Ops::load(channel + start(j)), sum[s][j]);
    }
  for (int s = 0; s < Steps; ++s)
    for (int j = 0; j < packets; ++j) Ops::store(c + (first + s) * Dofs + start(j), sum[s][j]);
}

// sum_steps over the steps [first, end), four at a time.
template <class Ops, int Dofs>
[[gnu::always_inline]] inline void sum_step_range(const double* p, Eigen::Index steps, Eigen::Index rollouts,
                                                  const double* projections, Eigen::Index stride, Eigen::Index first,
                                                  Eigen::Index end, double* c) {
  Eigen::Index i = first;
  for (; i + 4 <= end; i += 4) sum_steps<Ops, Dofs, 4>(p, steps, rollouts, projections, stride, i, c);
  for (; i < end; ++i) sum_steps<Ops, Dofs, 1>(p, steps, rollouts, projections, stride, i, c);
}

#ifdef PI2KCCA_HAS_WIDE_VECTORS
// The steps in 8-lane registers, but for the last where D < 8 (sum_steps); returns how many.
template <int Dofs>
PI2KCCA_WIDE_VECTOR_TARGET [[gnu::flatten]] Eigen::Index wide_sum_steps(const double* p, Eigen::Index steps,
                                                                        Eigen::Index rollouts,
                                                                        const double* projections,
                                                                        Eigen::Index stride, double* c) {
  const Eigen::Index end = Dofs >= Wide::lanes ? steps : std::max<Eigen::Index>(steps - 1, 0);
  sum_step_range<Wide, Dofs>(p, steps, rollouts, projections, stride, 0, end, c);
  return end;
}
#endif

// c_{i,d} = Σ_k P_{i,k} g_iᵀε_{k,d} into c (steps × D, a step's D entries contiguous): a
// step's projections are one contiguous column (the columns `stride` apart). With the DOF count a
// compile-time constant (Dofs > 0) the sums stay in registers; through memory each
// addition would wait on the store of the one before. Every sum is the same chain of
// fused multiply-adds over k whichever register lane holds it, so the bits do not depend
// on the CPU's vector width.
template <int Dofs>
void sum_over_rollouts(const Eigen::MatrixXd& probabilities, const Eigen::Ref<const Eigen::MatrixXd>& projections,
                       double* __restrict c, Eigen::Index dofs) {
  const Eigen::Index steps = probabilities.rows(), rollouts = probabilities.cols();
  const double* __restrict p = probabilities.data();
  if constexpr (Dofs >= detail::kLanes) {
    const double* channels = projections.data();
    const Eigen::Index stride = projections.outerStride();
    Eigen::Index done = 0;
#ifdef PI2KCCA_HAS_WIDE_VECTORS
    // (At least 4 DOFs: fewer in an 8-lane register would store past the last step's sums.)
    if constexpr (Dofs >= 4)
      if (detail::wide_vectors()) done = wide_sum_steps<Dofs>(p, steps, rollouts, channels, stride, c);
#endif
    sum_step_range<Narrow, Dofs>(p, steps, rollouts, channels, stride, done, steps, c);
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

// δθ_{j,d} = Σ_i averaging(j, i) c_{i,d} for the `Groups` registers of basis functions that
// start at `starts`: one sweep over the steps with Groups·Dofs independent chains of fused
// multiply-adds in registers (one chain alone would wait on each multiply-add's latency).
template <class Ops, int Dofs, int Groups>
[[gnu::always_inline]] inline void average_packets(const double* __restrict a, Eigen::Index basis, Eigen::Index steps,
                                                   const double* __restrict c, const Eigen::Index* starts,
                                                   double* __restrict delta) {
  using V = typename Ops::V;
  V sum[Groups][Dofs];
  for (auto& group : sum)
    for (V& s : group) s = Ops::broadcast(0.0);
  for (Eigen::Index i = 0; i < steps; ++i)
    for (int g = 0; g < Groups; ++g) {
      const V column = Ops::load(a + i * basis + starts[g]);
      for (int d = 0; d < Dofs; ++d) sum[g][d] = Ops::multiply_add(column, Ops::broadcast(c[i * Dofs + d]), sum[g][d]);
    }
  for (int g = 0; g < Groups; ++g)
    for (int d = 0; d < Dofs; ++d) Ops::store(delta + d * basis + starts[g], sum[g][d]);
}

// average_packets over all the starts, two registers' groups at a time.
template <class Ops, int Dofs>
[[gnu::always_inline]] inline void average_all_packets(const double* a, Eigen::Index basis, Eigen::Index steps,
                                                       const double* c, const std::vector<Eigen::Index>& starts,
                                                       double* delta) {
  std::size_t g = 0;
  for (; g + 2 <= starts.size(); g += 2) average_packets<Ops, Dofs, 2>(a, basis, steps, c, &starts[g], delta);
  if (g < starts.size()) average_packets<Ops, Dofs, 1>(a, basis, steps, c, &starts[g], delta);
}

#ifdef PI2KCCA_HAS_WIDE_VECTORS
template <int Dofs>
PI2KCCA_WIDE_VECTOR_TARGET [[gnu::flatten]] void wide_average(const double* a, Eigen::Index basis,
                                                              Eigen::Index steps, const double* c,
                                                              const std::vector<Eigen::Index>& starts,
                                                              double* delta) {
  average_all_packets<Wide, Dofs>(a, basis, steps, c, starts, delta);
}
#endif

// δθ_{j,d} = Σ_i averaging(j, i) c_{i,d} (eq. 6's time average), each sum one chain of
// fused multiply-adds in i: in registers of basis functions, two at a time, where the DOF
// count is a compile-time constant of at most 6 (two registers' sums for every DOF in the
// 16 vector registers; AVX-512 has 32, of 8 lanes) and the basis fills a register, else one
// by one (the same chains, the same bits).
template <int Dofs>
void average_over_time(const Eigen::MatrixXd& averaging, const double* __restrict c, Eigen::Index dofs,
                       Eigen::MatrixXd& delta) {
  const Eigen::Index basis = averaging.rows(), steps = averaging.cols();
  if constexpr (Dofs > 0 && Dofs * 2 <= 12) {
#ifdef PI2KCCA_HAS_WIDE_VECTORS
    if (basis >= Wide::lanes && detail::wide_vectors()) {
      wide_average<Dofs>(averaging.data(), basis, steps, c, packet_starts(basis, Wide::lanes), delta.data());
      return;
    }
#endif
    if (basis >= Narrow::lanes) {
      average_all_packets<Narrow, Dofs>(averaging.data(), basis, steps, c, packet_starts(basis, Narrow::lanes),
                                        delta.data());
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
  // Eigen forms ε W into a temporary and multiplies that by εᵀ: the same two steps, with
  // the temporary's storage kept with the thread (one allocation fewer a covariance).
  thread_local Eigen::MatrixXd weighted;
  weighted.noalias() = eps * weights.asDiagonal();
  return weighted * eps.transpose();
}

}  // namespace pi2kcca
