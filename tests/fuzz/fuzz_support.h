// tests/fuzz/fuzz_support.h — what the fuzz entry points share: the check that ends a run,
// a scratch directory for inputs the code under test reads from files, and a little
// structure read off the fuzzer's bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace glint::fuzz {

// A property the target asserts does not hold: prints it and aborts, so libFuzzer keeps the
// input as a crash and the regression replay (a GoogleTest) fails.
[[noreturn]] void fail(const char* file, int line, const char* what, const std::string& detail);

#define GLINT_FUZZ_CHECK(cond, detail)                                   \
  do {                                                                   \
    if (!(cond)) ::glint::fuzz::fail(__FILE__, __LINE__, #cond, detail); \
  } while (0)

// A directory of this process alone (glint-fuzz-XXXXXX under $TMPDIR or /tmp), created on
// first use and removed at exit.
const std::string& scratch_dir();

// Writes the bytes to scratch_dir()/name (replacing it) and returns the path.
std::string write_scratch_file(const std::string& name, const uint8_t* data, size_t size);

// The file extension OpenImageIO should see for an image whose bytes start like `data`
// (".png", ".jpg", ".tif", ".exr", ".hdr"), or "" for none of these.
std::string image_extension(const uint8_t* data, size_t size);

// While it lives, glint's memory limit (glint/core/memory_limit.h) is what is resident plus
// `headroom` bytes: the loaders refuse larger claims with a glint::Error, as they would on
// a user's machine, and a fuzz run stays far below libFuzzer's -rss_limit_mb. The previous
// limit comes back after.
class ScopedMemoryLimit {
 public:
  explicit ScopedMemoryLimit(uint64_t headroom);
  ~ScopedMemoryLimit();
  ScopedMemoryLimit(const ScopedMemoryLimit&) = delete;
  ScopedMemoryLimit& operator=(const ScopedMemoryLimit&) = delete;

 private:
  uint64_t m_previous;
};

// Reads fixed-size values off the front of the input; past the end it yields zeros.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : m_data(data), m_size(size) {}
  uint8_t byte() { return m_pos < m_size ? m_data[m_pos++] : 0; }
  uint32_t u32();
  // A uniform double in [0, 1) from 32 bits.
  double unit() { return u32() * (1.0 / 4294967296.0); }
  // lo + (hi - lo) · unit().
  double range(double lo, double hi) { return lo + (hi - lo) * unit(); }
  size_t remaining() const { return m_size - m_pos; }

 private:
  const uint8_t* m_data;
  size_t m_size;
  size_t m_pos = 0;
};

}  // namespace glint::fuzz
