// tests/fuzz/normal_map.cpp — loading a normal map through OpenImageIO (NormalMap::load:
// bit depths, channels, the green flip, validation and repair), then the slope tree over it.
//
// Input: a PNG, JPEG, TIFF, EXR or Radiance HDR file (image_input.h). The size's low bits
// pick the load options, so every file is tried with each of them across a corpus.
#include "entry_points.h"
#include "fuzz_support.h"
#include "image_input.h"

#include <glint/core/error.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope_tree.h>

#include <cmath>

namespace glint::fuzz {

int normal_map(const uint8_t* data, size_t size) {
  const auto path = image_input("normalmap", data, size);
  if (!path) return 0;
  const ScopedMemoryLimit limit(uint64_t(128) << 20);
  NormalMapLoadOptions options;
  options.green_down = (size & 1) != 0;
  options.repair = (size & 2) != 0;
  try {
    NormalMapLoadReport report;
    const NormalMap map = NormalMap::load(*path, options, &report);
    GLINT_FUZZ_CHECK(map.width() >= 1 && map.height() >= 1, "empty map");
    // Validation leaves finite slopes short of the horizon: |m~| < sqrt(1 - min_z²) / min_z.
    const double max_slope = std::sqrt(1.0 - options.min_z * options.min_z) / options.min_z;
    for (int y = 0; y < map.height(); ++y)
      for (int x = 0; x < map.width(); ++x) {
        const glm::vec2 s = map.slope(x, y);
        GLINT_FUZZ_CHECK(std::isfinite(s.x) && std::isfinite(s.y) && glm::length(glm::dvec2(s)) <= max_slope * 1.001,
                         "texel slope out of range after validation");
      }
    const SlopeTree tree(map);
    GLINT_FUZZ_CHECK(tree.top_level() >= SlopeTree::kLeafLevel, "slope tree has no levels");
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace glint::fuzz
