// glint/core/error.h — errors for bad input (files, parameters). Never thrown on hot paths.
#pragma once

#include <stdexcept>
#include <string>

namespace glint {

// A user-facing error: the message names the file, line, texel or value at fault.
// The CLI prints what() on one line and exits with code 2.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace glint
