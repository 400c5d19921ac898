// src/app/output_path.h — checking an output path before any work, so a render of hours
// is not lost at the write: the extension the writer produces, an existing and writable
// directory (a missing one is an error, not created: a typo in -o should not make a tree).
#pragma once

#include <glint/core/error.h>
#include "core/text.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace glint::app {

// Throws glint::Error naming `flag` and `path` unless `path` ends in `ext` (".exr", any
// case), is not a directory, and lies in an existing directory this process may write.
inline void check_output_path(const std::string& path, const std::string& ext, const std::string& flag) {
  namespace fs = std::filesystem;
  const std::string what = flag + " " + quoted(path);
  if (path.empty()) throw Error(flag + ": empty output path");
  if (lower_extension(path) != ext) throw Error(what + ": the output must end in " + ext);
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(what + ": is a directory");
  const fs::path parent = fs::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  if (!fs::exists(dir, ec)) throw Error(what + ": directory " + quoted(dir) + " does not exist");
  if (!fs::is_directory(dir, ec)) throw Error(what + ": " + quoted(dir) + " is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw Error(what + ": directory " + quoted(dir) + " is not writable (" + std::strerror(errno) + ")");
}

}  // namespace glint::app
