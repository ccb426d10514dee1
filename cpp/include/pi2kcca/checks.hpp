#pragma once
// Argument checks shared by every concept: each throws InvalidArgument with a message
// that names the argument and says what is wrong.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <type_traits>

#include "pi2kcca/errors.hpp"

namespace pi2kcca {

/// A number as it reads best in a message: 6 significant digits, 1e+300 rather than
/// std::to_string's 300 digits, and 1e-09 rather than 0.000000.
inline std::string show(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

namespace detail {
/// Whether x is ±inf or NaN, from its exponent bits alone (all ones): integer operations
/// that a loop of such tests, or-ed together, vectorises as written (a floating-point sum it
/// may not reorder).
inline bool non_finite_bits(double x) {
  constexpr std::uint64_t exponent = 0x7ff0000000000000ULL;
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & exponent) == exponent;
}
/// True if none of the n doubles from `values` is ±inf or NaN (all_finite.cpp).
bool all_finite(const double* values, Eigen::Index n) noexcept;
}  // namespace detail

/// Throws unless every entry of `m` is finite.
template <typename Derived>
void require_finite(const Eigen::DenseBase<Derived>& m, const std::string& what) {
  bool finite;
  if constexpr (std::is_base_of_v<Eigen::PlainObjectBase<Derived>, Derived> &&
                std::is_same_v<typename Derived::Scalar, double>) {
    finite = detail::all_finite(m.derived().data(), m.size());  // contiguous storage
  } else {
    // x·0 is 0 for every finite x and NaN for ±inf and NaN, so the sum is 0 exactly when all
    // entries are finite: one vectorised reduction, where allFinite() compares entry by entry.
    finite = (m.derived().array() * 0.0).sum() == 0.0;
  }
  if (!finite) throw InvalidArgument(what + " contains NaN or inf");
}

/// Throws unless `m` has the given shape; -1 accepts any size in that dimension.
template <typename Derived>
void require_shape(const Eigen::DenseBase<Derived>& m, Eigen::Index rows, Eigen::Index cols,
                   const std::string& what) {
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols)) {
    auto dim = [](Eigen::Index n) { return n < 0 ? std::string("any") : std::to_string(n); };
    throw InvalidArgument(what + " has shape (" + std::to_string(m.rows()) + ", " +
                          std::to_string(m.cols()) + "), expected (" + dim(rows) + ", " +
                          dim(cols) + ")");
  }
}

/// Throws unless value > 0 (and finite).
inline void require_positive(double value, const std::string& what) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InvalidArgument(what + " must be > 0 and finite, got " + show(value));
}

}  // namespace pi2kcca
