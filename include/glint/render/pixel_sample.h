// glint/render/pixel_sample.h — the camera sample behind a first hit, as materials see it.
#pragma once

#include <glint/core/math.h>
#include <glint/render/ray_differentials.h>

#include <cstdint>

namespace glint {

// For the pixel-filter split of glint footprints (docs/method.md, "Filter the glint term
// once"): the sample's offset x from the pixel centre, the Gaussian pixel filter's σ (0 for
// box and tent filters: no split), and the camera ray through the pixel centre (with its
// one-pixel differentials).
struct PixelSample {
  glm::vec2 offset{0.0f};  // pixels
  float filter_sigma = 0.0f;
  float filter_radius = 0.0f;  // where the filter is cut, pixels (Mitsuba's gaussian: 4σ)
  RayDifferential centre;
  // A glint material's choice between its filtered BSDF and plain normal mapping at this
  // pixel (GlintBsdf::choose), kept for the pixel's later samples that hit the
  // same triangle: the pixel footprint, and so the choice, is then exactly the same (the
  // tangent plane, its uv and differentials are the triangle's, the centre ray the pixel's).
  // Keyed by the centre ray too, so a PixelSample reused for another pixel never reuses it.
  struct GlintChoice {
    const void* material = nullptr;
    uint32_t mesh_id = 0, prim_id = 0;
    glm::vec3 centre_dir{0.0f};
    bool plain = false;
    bool holds(const void* m, uint32_t mesh, uint32_t prim, glm::vec3 dir) const {
      return material == m && mesh_id == mesh && prim_id == prim && centre_dir == dir;
    }
  };
  mutable GlintChoice glint_choice;
};

}  // namespace glint
