// glint/render/thin_dielectric.h — Mitsuba's `thindielectric`: a thin, non-absorbing
// sheet of a dielectric (η = η_int / η_ext), both interfaces parallel, the light inside
// bouncing between them without being followed. With R = F(|cos θo|) of one interface the
// sheet reflects (Mitsuba 0.6 / 3 thindielectric)
//   R' = R + T² R / (1 − R²)          (T = 1 − R: R + T R T + T R³ T + …)
// and transmits T' = 1 − R' straight through (wi = −wo: the two refractions cancel, no
// radiance factor, eta 1). Both lobes are deltas, chosen with probabilities R' and T'; the
// same from either side (no inside).
#pragma once

#include <glint/core/math.h>
#include <glint/render/bsdf_sample.h>

#include <optional>

namespace glint {

struct ThinDielectric {
  float eta = 1.5046f / 1.00028f;
  glm::vec3 eval(glm::vec3, glm::vec3) const { return glm::vec3(0.0f); }
  float pdf(glm::vec3, glm::vec3) const { return 0.0f; }
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
  // R' at |cos θo| = cos_o.
  float reflectance(float cos_o) const;
};

}  // namespace glint
