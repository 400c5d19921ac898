// glint/render/pixel_sample.h — the camera sample behind a first hit, as materials see it.
#pragma once

#include <glint/core/math.h>
#include <glint/render/ray_differentials.h>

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
};

}  // namespace glint
