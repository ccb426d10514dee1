#include <atomic>

#include "wide_vector_clones.hpp"

namespace pi2kcca::detail {
namespace {

std::atomic<bool> narrow_asked{false};

}  // namespace

bool wide_vectors() {
#ifdef PI2KCCA_HAS_WIDE_VECTORS
  static const bool cpu_has_them = __builtin_cpu_supports("x86-64-v4");
  return cpu_has_them && !narrow_asked.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

void use_narrow_vectors(bool narrow) { narrow_asked.store(narrow, std::memory_order_relaxed); }

}  // namespace pi2kcca::detail
