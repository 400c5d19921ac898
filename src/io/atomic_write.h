// src/io/atomic_write.h — writing a file so that readers never see a partial one.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace glint {

// A failure inside a writer callback: write_atomically prefixes the path.
struct WriteFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Calls write(tmp) with a temporary path `<path>.<pid>-<n>.tmp` in the target's directory
// (unique per process and call, so concurrent writers of one target never share a temp
// file; '*.tmp' is git-ignored), then renames it over `path`. Creates the directory if
// needed. If `write` throws, the temp file is removed and glint::Error names the path and
// the cause; a failed rename is reported the same way.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

}  // namespace glint
