// tests/fuzz/image_input.cpp — see image_input.h.
#include "image_input.h"

#include "fuzz_support.h"

namespace glint::fuzz {

std::optional<std::string> image_input(const char* stem, const uint8_t* data, size_t size) {
  const std::string ext = image_extension(data, size);
  if (ext.empty()) return std::nullopt;
  if (ext == ".exr" && !exr_attribute_sizes_fit(data, size)) return std::nullopt;
  std::string path = write_scratch_file(stem + ext, data, size);
  if (!image_header_fits(path, int64_t(1) << 20, 16)) return std::nullopt;
  return path;
}

}  // namespace glint::fuzz
