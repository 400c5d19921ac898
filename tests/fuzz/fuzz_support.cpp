// tests/fuzz/fuzz_support.cpp — see fuzz_support.h.
#include "fuzz_support.h"

#include <glint/core/memory_limit.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace glint::fuzz {
namespace {

namespace fs = std::filesystem;

std::string make_scratch_dir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/glint-fuzz-XXXXXX";
  if (!mkdtemp(pattern.data())) {
    std::fprintf(stderr, "fuzz: cannot create a scratch directory from %s\n", pattern.c_str());
    std::abort();
  }
  return pattern;
}

bool starts_with(const uint8_t* data, size_t size, const char* magic, size_t n) {
  return size >= n && std::memcmp(data, magic, n) == 0;
}

}  // namespace

void fail(const char* file, int line, const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s:%d: fuzz check failed: %s%s%s\n", file, line, what,
               detail.empty() ? "" : ": ", detail.c_str());
  std::fflush(stderr);
  std::abort();
}

const std::string& scratch_dir() {
  // Its destructor removes the directory at exit.
  struct ScratchDir {
    std::string path = make_scratch_dir();
    ~ScratchDir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const ScratchDir dir;
  return dir.path;
}

std::string write_scratch_file(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  out.close();
  if (!out) fail(__FILE__, __LINE__, "write_scratch_file", path);
  return path;
}

std::string image_extension(const uint8_t* data, size_t size) {
  if (starts_with(data, size, "\x89PNG", 4)) return ".png";
  if (starts_with(data, size, "\xFF\xD8", 2)) return ".jpg";
  if (starts_with(data, size, "II*\0", 4) || starts_with(data, size, "MM\0*", 4)) return ".tif";
  if (starts_with(data, size, "\x76\x2F\x31\x01", 4)) return ".exr";  // OpenEXR magic 20000630
  if (starts_with(data, size, "#?", 2)) return ".hdr";                // Radiance RGBE
  return "";
}

ScopedMemoryLimit::ScopedMemoryLimit(uint64_t headroom) : m_previous(memory_limit()) {
  set_memory_limit(resident_memory() + headroom);
}

ScopedMemoryLimit::~ScopedMemoryLimit() { set_memory_limit(m_previous); }

uint32_t ByteReader::u32() {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(byte()) << (8 * i);
  return v;
}

}  // namespace glint::fuzz
