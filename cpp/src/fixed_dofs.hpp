#pragma once
// The inner loops over a batch's channels (rollout r, DOF d at r·D + d) run D times per
// rollout; with D a run-time value they neither unroll nor keep their D partial results in
// registers. `with_fixed_dofs` compiles such a loop for the robots' DOF counts (1 … 8) and
// once more for any other count (docs/design.md §6).
#include <Eigen/Core>
#include <cmath>
#include <type_traits>

namespace pi2kcca::detail {

/// f(std::integral_constant<int, D>{}) with D = dofs for 1 ≤ dofs ≤ 8, else with D = 0,
/// which f takes to mean "use the run-time count".
template <int D = 1, typename F>
decltype(auto) with_fixed_dofs(int dofs, F&& f) {
  if constexpr (D <= 8) {
    if (dofs == D) return f(std::integral_constant<int, D>{});
    return with_fixed_dofs<D + 1>(dofs, static_cast<F&&>(f));
  } else {
    return f(std::integral_constant<int, 0>{});
  }
}

/// a·b + c, fused where the CPU has FMA: how GCC compiles `c += a * b` there, pinned so that
/// how a loop happens to be vectorised cannot change the sums' bits.
inline double multiply_add(double a, double b, double c) {
#ifdef FP_FAST_FMA
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// Eigen's widest packet of doubles on this CPU (1 lane without SIMD) for loops whose DOF
/// or basis count is a compile-time constant: whole packets, then single doubles.
using Packet = Eigen::internal::packet_traits<double>::type;
inline constexpr int kLanes = Eigen::internal::packet_traits<double>::size;

}  // namespace pi2kcca::detail
