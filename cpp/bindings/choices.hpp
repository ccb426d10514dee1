#pragma once
// Enum options given by name from Python: one table per enum serves both directions, and
// an unknown name is an InvalidArgument that lists the valid ones.
#include <array>
#include <string>

#include "pi2kcca/errors.hpp"

namespace pi2kcca::bindings {

template <typename E>
struct Choice {
  const char* name;
  E value;
};

template <typename E, std::size_t N>
E parse_choice(const std::array<Choice<E>, N>& table, const std::string& option,
               const std::string& given) {
  std::string valid;
  for (const Choice<E>& c : table) {
    if (given == c.name) return c.value;
    valid += std::string(valid.empty() ? "" : ", ") + "'" + c.name + "'";
  }
  throw InvalidArgument(option + " must be one of " + valid + "; got '" + given + "'");
}

template <typename E, std::size_t N>
std::string choice_name(const std::array<Choice<E>, N>& table, E value) {
  for (const Choice<E>& c : table)
    if (c.value == value) return c.name;
  return "?";
}

}  // namespace pi2kcca::bindings
