// src/core/parse_number.h — strict number parsing: the whole text must be one number
// (internal: not installed).
#pragma once

#include <charconv>
#include <optional>
#include <string_view>
#include <system_error>

namespace glint {

// `text` as one T by std::from_chars: nullopt if it is empty, has characters after the
// number, or the value does not fit T. No surrounding blanks and no leading '+' are
// accepted; for floating-point T "inf" and "nan" are (callers that need finite values
// check). Callers with a more lenient syntax (scene files: blanks, '+') strip it first.
template <class T>
std::optional<T> parse_exact(std::string_view text) {
  if (text.empty()) return std::nullopt;
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace glint
