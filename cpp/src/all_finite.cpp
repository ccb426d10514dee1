#include <cstdint>

#include "pi2kcca/checks.hpp"
#include "wide_vector_clones.hpp"

namespace pi2kcca::detail {

// Or-ing non_finite_bits over the entries has no order to keep: the same answer at any
// vector width, so it gets an AVX-512 copy where the CPU has it (wide_vector_clones.hpp).
PI2KCCA_WIDE_VECTOR_CLONES bool all_finite(const double* values, Eigen::Index n) noexcept {
  std::uint64_t non_finite = 0;
  for (Eigen::Index i = 0; i < n; ++i) non_finite |= static_cast<std::uint64_t>(non_finite_bits(values[i]));
  return non_finite == 0;
}

}  // namespace pi2kcca::detail
