// tests/fuzz/image_input.cpp — see image_input.h.
#include "image_input.h"

#include "fuzz_support.h"

namespace glint::fuzz {

std::optional<std::string> image_input(const char* stem, const uint8_t* data, size_t size) {
  const std::string ext = image_extension(data, size);
  if (ext.empty()) return std::nullopt;
  return write_scratch_file(stem + ext, data, size);
}

}  // namespace glint::fuzz
