#include <cstdint>
#include <cstring>

#include "pi2kcca/checks.hpp"
#include "wide_vector_clones.hpp"

namespace pi2kcca::detail {

// A double is ±inf or NaN exactly when its exponent bits are all ones. Or-ing that test over
// the entries is a reduction the compiler vectorises as it is (a floating-point sum it may
// not reorder), and it has no order to keep: the same answer at any vector width, so it
// gets an AVX-512 copy where the CPU has it (wide_vector_clones.hpp).
PI2KCCA_WIDE_VECTOR_CLONES bool all_finite(const double* values, Eigen::Index n) noexcept {
  constexpr std::uint64_t exponent = 0x7ff0000000000000ULL;
  std::uint64_t non_finite = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, values + i, sizeof bits);
    non_finite |= static_cast<std::uint64_t>((bits & exponent) == exponent);
  }
  return non_finite == 0;
}

}  // namespace pi2kcca::detail
