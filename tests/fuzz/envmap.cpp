// tests/fuzz/envmap.cpp — an environment map read through OpenImageIO (read_image) and
// made into the envmap light (make_envmap_light: validation, sampling distribution), then
// its radiance, light samples and densities, and caustic NEE's bright set over it.
//
// Input: a PNG, JPEG, TIFF, EXR or Radiance HDR file (image_input.h).
#include "entry_points.h"
#include "fuzz_support.h"
#include "image_input.h"

#include <glint/core/error.h>
#include <glint/io/image.h>
#include <glint/render/lights.h>
#include <glint/snee/caustic_envmap.h>

#include <cmath>
#include <string>

namespace glint::fuzz {
namespace {

bool finite_nonnegative(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && v.x >= 0 && v.y >= 0 && v.z >= 0;
}

std::string str(glm::vec3 v) {
  return std::to_string(v.x) + " " + std::to_string(v.y) + " " + std::to_string(v.z);
}

}  // namespace

int envmap(const uint8_t* data, size_t size) {
  const auto path = image_input("envmap", data, size);
  if (!path) return 0;
  const ScopedMemoryLimit limit(uint64_t(128) << 20);
  try {
    const Light light = make_envmap_light(read_image(*path), glm::mat4(1.0f), 1.0f, *path);
    const LightSampleContext ctx{glm::vec3(0.0f)};
    // A fixed 8 × 8 grid of sample points (the same for every input).
    for (int i = 0; i < 64; ++i) {
      const glm::vec2 u((float(i % 8) + 0.5f) / 8.0f, (float(i / 8) + 0.5f) / 8.0f);
      if (const auto s = light_sample_li(light, ctx, u)) {
        GLINT_FUZZ_CHECK(std::isfinite(s->pdf) && s->pdf >= 0.0f, "sample pdf " + std::to_string(s->pdf));
        GLINT_FUZZ_CHECK(finite_nonnegative(s->Li), "sample Li " + str(s->Li));
        GLINT_FUZZ_CHECK(std::abs(glm::length(s->wi) - 1.0f) < 1e-3f, "sample wi " + str(s->wi));
        const float pdf = light_pdf_li(light, ctx, s->wi, glm::vec3(0.0f), glm::vec3(0.0f));
        GLINT_FUZZ_CHECK(std::isfinite(pdf) && pdf >= 0.0f, "pdf_li " + std::to_string(pdf));
      }
      const glm::vec3 d = envmap_uv_to_world(glm::mat3(1.0f), u);
      GLINT_FUZZ_CHECK(finite_nonnegative(light_Le(light, d)), "Le " + str(light_Le(light, d)));
    }
    const EnvmapBrightSet bright(std::get<EnvmapLight>(light), 0.05f);
    for (int i = 0; i < 16; ++i) {
      const glm::vec2 u((float(i % 4) + 0.5f) / 4.0f, (float(i / 4) + 0.5f) / 4.0f);
      if (const auto s = bright.sample(u)) {
        GLINT_FUZZ_CHECK(std::isfinite(s->pdf) && s->pdf > 0.0f, "bright-set pdf " + std::to_string(s->pdf));
        GLINT_FUZZ_CHECK(bright.contains(s->dir), "a bright-set sample outside the set");
        GLINT_FUZZ_CHECK(bright.pdf(s->dir) == s->pdf, "bright-set pdf() differs from the sample's");
      }
    }
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace glint::fuzz
