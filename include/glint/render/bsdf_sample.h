// glint/render/bsdf_sample.h — what sampling a BSDF returns (conventions: bsdfs.h).
#pragma once

#include <glint/core/math.h>

namespace glint {

struct BsdfSample {
  glm::vec3 wi{0.0f};     // sampled incident direction (local frame)
  glm::vec3 f{0.0f};      // BSDF value (delta coefficient for delta lobes), no cosine
  float pdf = 0.0f;       // solid angle (delta: discrete lobe probability)
  bool is_delta = false;  // sampled a specular (Dirac) lobe
  bool is_transmission = false;
  float eta = 1.0f;       // relative IOR η_i / η_o crossed by the sample (1 for reflection)
  // Where the sampled ray leaves from, relative to the shading point (world): a glint
  // BSDF's point of its pixel footprint (GlintBsdf::sample); 0 elsewhere.
  glm::vec3 origin_offset{0.0f};
  // The pixel-filter weight of the sample (docs/method.md, "Filter the glint term once"):
  // w(x) for what a glint first hit filters with its own footprint, 1 elsewhere.
  float filter_weight = 1.0f;
  // false: `pdf` is 1 and `f` the sample's weight (f·|cos θi|/pdf stays right); the density
  // MIS weights need costs a query and is asked of ShadingBsdf::pdf when it is needed.
  bool has_density = true;
};

}  // namespace glint
