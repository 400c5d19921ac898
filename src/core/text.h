// src/core/text.h — small string helpers for messages and file names, shared by the
// libraries and the CLI (internal: not installed).
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace glint {

// 'path' in single quotes, as messages quote file names and values.
inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

// "file:line", the prefix of messages about a scene element.
inline std::string file_line(const std::string& file, int line) { return file + ":" + std::to_string(line); }

// The path's extension with its dot, in lower case (".exr"; "" if none).
inline std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace glint
