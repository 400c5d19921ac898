// src/app/paths.h — small path helpers shared by the subcommands.
#pragma once

#include <string>

namespace glint::app {

// path with its extension replaced by ext (".png"), or ext appended if it has none.
inline std::string replace_extension(const std::string& path, const std::string& ext) {
  const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + ext;
  return path.substr(0, dot) + ext;
}

// The file name without directories and extension ("scenes/cornell-box.xml" → "cornell-box").
inline std::string stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

}  // namespace glint::app
