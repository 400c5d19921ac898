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
  // The density MIS weights should use for this direction, when it is not `pdf` (glint
  // BSDFs: the deterministic part of the filtered density); < 0: use pdf.
  float mis_pdf = -1.0f;
  // Where the sampled ray leaves from, relative to the shading point (world): a glint
  // BSDF's point of its pixel footprint (GlintBsdf::sample); 0 elsewhere.
  glm::vec3 origin_offset{0.0f};
  float pdf_for_mis() const { return mis_pdf >= 0.0f ? mis_pdf : pdf; }
};

}  // namespace glint
