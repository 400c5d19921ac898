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

// For an OpenEXR file: whether every attribute of its (first) header claims at most the
// bytes left in the file (OpenEXR 2.0 file layout: magic, version, then name\0 type\0
// int32 size, value, ... up to an empty name). OpenEXR 3.1 allocates a claimed size before
// reading it, so a few corrupt bytes can ask for gigabytes (docs/testing.md); such files
// are skipped. True for a header that ends early: OpenEXR reports that itself.
bool exr_attribute_sizes_fit(const uint8_t* data, size_t size);

// Whether the image file's header (first subimage) claims at most max_texels texels and
// max_channels channels. The loaders accept what the machine's memory holds; a fuzz run
// has a memory limit far below that, so larger claims are skipped, not loaded.
bool image_header_fits(const std::string& path, int64_t max_texels, int max_channels);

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
