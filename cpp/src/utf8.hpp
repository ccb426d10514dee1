#pragma once
// Private to the core: names read from files (URDF) reach messages and Python, which
// both need UTF-8 text.
#include <string>

namespace pi2kcca::detail {

/// True when `text` is well-formed UTF-8 (no overlong forms, surrogates or code points
/// beyond U+10FFFF).
bool is_utf8(const std::string& text);

/// `text` with every byte that is not part of well-formed UTF-8 shown as \xNN.
std::string printable(const std::string& text);

}  // namespace pi2kcca::detail
