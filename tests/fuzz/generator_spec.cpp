// tests/fuzz/generator_spec.cpp — the generator-spec parser ("kind:size[:key=value...]",
// parse_generator_spec) and the canonical form: a spec that parses prints as a string that
// parses back to the same string (generators.h); a small one (size <= 32) is generated too,
// and its slopes must be finite.
//
// Input: the spec string.
#include "entry_points.h"
#include "fuzz_support.h"

#include <glint/core/error.h>
#include <glint/ndf/generators.h>

#include <cmath>
#include <string>

namespace glint::fuzz {

int generator_spec(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  GeneratorSpec spec;
  try {
    spec = parse_generator_spec(text);
  } catch (const Error&) {
    return 0;
  }
  std::string canonical;
  try {
    canonical = to_string(spec);
  } catch (const Error&) {
    return 0;  // parsed, but out of range (size, strength, feature, count)
  }
  GeneratorSpec again;
  try {
    again = parse_generator_spec(canonical);
  } catch (const Error& e) {
    GLINT_FUZZ_CHECK(false, "the canonical form '" + canonical + "' of '" + text + "' does not parse: " + e.what());
  }
  GLINT_FUZZ_CHECK(to_string(again) == canonical,
                   "'" + canonical + "' reads back as '" + to_string(again) + "'");
  if (spec.size <= 32) {
    const NormalMap map = generate_normal_map(spec);
    GLINT_FUZZ_CHECK(map.width() == spec.size && map.height() == spec.size, canonical);
    for (int y = 0; y < map.height(); ++y)
      for (int x = 0; x < map.width(); ++x) {
        const glm::vec2 s = map.slope(x, y);
        GLINT_FUZZ_CHECK(std::isfinite(s.x) && std::isfinite(s.y), canonical + ": a slope is not finite");
      }
  }
  return 0;
}

}  // namespace glint::fuzz
