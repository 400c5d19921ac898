// tests/support/files.h — whole files as bytes, for tests that forge or corrupt inputs.
#pragma once

#include <fstream>
#include <iterator>
#include <string>

namespace glint::test {

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace glint::test
