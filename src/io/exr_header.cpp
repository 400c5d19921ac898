// src/io/exr_header.cpp — see exr_header.h. The layout is OpenEXR's file format: magic
// number, version field (bit 12: multi-part), then per part a header of attributes
// `name\0 type\0 int32 size, value[size]` ended by an empty name; a multi-part file ends
// its list of headers with an empty header.
#include "io/exr_header.h"

#include <glint/core/error.h>
#include "core/text.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <vector>

namespace glint {
namespace {

constexpr uint32_t kExrMagic = 20000630;
constexpr uint32_t kMultiPartBit = 1u << 12;
constexpr int kMaxNameLength = 255;  // with the long-names bit; 31 without it

uint32_t little_endian_u32(const unsigned char* b) {
  return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
}

class HeaderReader {
 public:
  // `in` is at byte `pos` of the file.
  HeaderReader(const std::string& path, std::ifstream& in, int64_t pos, int64_t file_size)
      : m_path(path), m_in(in), m_size(file_size), m_pos(pos) {}

  [[noreturn]] void corrupt(const std::string& what) const {
    throw Error("cannot read " + quoted(m_path) + ": corrupt EXR header: " + what);
  }
  int64_t remaining() const { return m_size - m_pos; }

  // A null-terminated name; empty at the end of a header.
  std::string name(const char* what) {
    std::string s;
    for (;;) {
      if (remaining() <= 0) corrupt(std::string("the file ends inside an attribute ") + what);
      const int c = m_in.get();
      ++m_pos;
      if (c == 0) return s;
      if (int(s.size()) == kMaxNameLength) corrupt(std::string("an attribute ") + what + " longer than 255 bytes");
      s += char(c);
    }
  }
  uint32_t u32() {
    unsigned char b[4];
    read(b, 4);
    return little_endian_u32(b);
  }
  void read(unsigned char* out, int64_t n) {
    if (remaining() < n) corrupt("the file ends inside an attribute");
    m_in.read(reinterpret_cast<char*>(out), std::streamsize(n));
    m_pos += n;
  }
  void skip(int64_t n) {
    m_in.seekg(std::streamoff(n), std::ios::cur);
    m_pos += n;
  }

 private:
  const std::string& m_path;
  std::ifstream& m_in;
  int64_t m_size;
  int64_t m_pos;
};

// One header; false if it was empty (the end of a multi-part file's list).
bool read_header(HeaderReader& r, ExrHeaderSize* size) {
  bool any = false;
  for (;;) {
    const std::string name = r.name("name");
    if (name.empty()) return any;
    any = true;
    const std::string type = r.name("type");
    const uint32_t claimed = r.u32();
    if (int64_t(claimed) > r.remaining())
      r.corrupt("attribute '" + name + "' claims " + std::to_string(claimed) + " bytes, the file has " +
                std::to_string(r.remaining()) + " after it");
    if (name == "dataWindow" && type == "box2i" && claimed == 16) {
      std::array<unsigned char, 16> b{};
      r.read(b.data(), 16);
      const auto i32 = [&](int k) { return int64_t(int32_t(little_endian_u32(b.data() + 4 * k))); };
      size->width = std::max<int64_t>(0, i32(2) - i32(0) + 1);
      size->height = std::max<int64_t>(0, i32(3) - i32(1) + 1);
    } else if (name == "channels" && type == "chlist") {
      // name\0, int32 pixel type (0 uint, 1 half, 2 float), 4 bytes, 2 × int32 sampling; ended by \0.
      std::vector<unsigned char> v(claimed);
      r.read(v.data(), claimed);
      size->channels = 0;
      size->bytes_per_pixel = 0;
      size_t p = 0;
      while (p < v.size() && v[p] != 0) {
        const void* end = std::memchr(v.data() + p, 0, v.size() - p);
        if (!end) break;
        p = size_t(static_cast<const unsigned char*>(end) - v.data()) + 1;
        if (v.size() - p < 16) break;
        const uint32_t pixel_type = little_endian_u32(v.data() + p);
        p += 16;
        ++size->channels;
        size->bytes_per_pixel += pixel_type == 1 ? 2 : 4;
      }
    } else {
      r.skip(claimed);
    }
  }
}

}  // namespace

std::optional<ExrHeaderSize> check_exr_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  const int64_t file_size = int64_t(in.tellg());
  in.seekg(0);
  unsigned char start[8];
  if (file_size < 8 || !in.read(reinterpret_cast<char*>(start), 8) || little_endian_u32(start) != kExrMagic)
    return std::nullopt;
  const bool multi_part = (little_endian_u32(start + 4) & kMultiPartBit) != 0;

  HeaderReader reader(path, in, 8, file_size);
  ExrHeaderSize largest;
  for (;;) {
    ExrHeaderSize part;
    const bool had_attributes = read_header(reader, &part);
    if (double(part.width) * double(part.height) > double(largest.width) * double(largest.height)) largest = part;
    if (!multi_part || !had_attributes) break;
  }
  return largest;
}

}  // namespace glint
