// src/io/png_chunks.cpp — see png_chunks.h. PNG's layout (ISO/IEC 15948 §5): an 8-byte
// signature, then chunks of a 4-byte big-endian length, a 4-byte type, the data and a
// 4-byte CRC, up to IEND.
#include "io/png_chunks.h"

#include <glint/core/error.h>
#include "core/text.h"

#include <cstdint>
#include <cstring>
#include <fstream>

namespace glint {

void check_png_chunks(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return;
  const int64_t size = int64_t(in.tellg());
  in.seekg(0);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  unsigned char head[8];
  if (size < 8 || !in.read(reinterpret_cast<char*>(head), 8) || std::memcmp(head, kSignature, 8) != 0) return;
  int64_t pos = 8;
  while (size - pos >= 8) {
    if (!in.read(reinterpret_cast<char*>(head), 8)) return;  // libpng reports the short read
    const int64_t length = int64_t(uint32_t(head[0]) << 24 | uint32_t(head[1]) << 16 | uint32_t(head[2]) << 8 | head[3]);
    std::string type(reinterpret_cast<const char*>(head + 4), 4);
    for (char& c : type)
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'))) c = '?';  // for the message
    pos += 8;
    if (length + 4 > size - pos)
      throw Error("cannot read " + quoted(path) + ": corrupt PNG: chunk '" + type + "' claims " +
                  std::to_string(length) + " bytes, the file has " + std::to_string(size - pos) + " after it");
    if (type == "IEND") return;
    pos += length + 4;
    in.seekg(pos);
  }
}

}  // namespace glint
