// glint/render/microfacet.h — anisotropic GGX / Trowbridge–Reitz microfacet distribution.
//
// Local shading frame: z = macro normal n, x/y = tangent directions of alpha_x / alpha_y.
// Formulas follow Heitz 2014 ("Understanding the masking-shadowing function", JCGT 3(2)):
// D Eq. 85, Λ Eq. 86, height-correlated G2 Eq. 99; visible normals from Heitz 2018
// ("Sampling the GGX distribution of visible normals", JCGT 7(4)). Same shape as pbrt-v4's
// TrowbridgeReitzDistribution: a cheap value type built where it is used.
#pragma once

#include <glint/core/math.h>

namespace glint {

class GgxDistribution {
 public:
  GgxDistribution(float alpha_x, float alpha_y)
      : m_ax(std::max(alpha_x, 1e-4f)), m_ay(std::max(alpha_y, 1e-4f)) {}

  float alpha_x() const { return m_ax; }
  float alpha_y() const { return m_ay; }
  // Below this roughness callers should treat the surface as smooth (delta lobes).
  bool effectively_smooth() const { return std::max(m_ax, m_ay) < 1e-3f; }

  // Microfacet normal density D(wm), solid-angle measure of wm, normalised so that
  // ∫ D(wm) cos θm dωm = 1 (Heitz 2014 Eq. 85). Zero for wm.z <= 0.
  float D(glm::vec3 wm) const;
  // Smith Λ(w) (Heitz 2014 Eq. 86); symmetric in w.z → −w.z.
  float Lambda(glm::vec3 w) const;
  // Smith masking G1(w) = 1 / (1 + Λ(w)).
  float G1(glm::vec3 w) const { return 1.0f / (1.0f + Lambda(w)); }
  // Height-correlated masking-shadowing G2 = 1 / (1 + Λ(wo) + Λ(wi)) (Heitz 2014 Eq. 99).
  float G(glm::vec3 wo, glm::vec3 wi) const { return 1.0f / (1.0f + Lambda(wo) + Lambda(wi)); }

  // Distribution of normals visible from wo: D_wo(wm) = G1(wo) max(0, wo·wm) D(wm) / |cos θo|
  // (Heitz 2014 Eq. 38). Solid-angle measure of wm. wo must be in the upper hemisphere
  // (wo.z > 0); callers with wo below pass −wo.
  float pdf_visible_normal(glm::vec3 wo, glm::vec3 wm) const;
  // Samples wm ~ D_wo (Heitz 2018, Listing 1) from u ∈ [0,1)². Uses |wo| mirrored to the
  // upper hemisphere, so wo.z < 0 samples the normals visible from −wo. Returns wm.z > 0.
  glm::vec3 sample_visible_normal(glm::vec3 wo, glm::vec2 u) const;

 private:
  float m_ax, m_ay;
};

}  // namespace glint
