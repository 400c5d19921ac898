// src/render/microfacet.cpp — GGX D, Λ and visible-normal sampling (see the header).
#include <glint/render/microfacet.h>

namespace glint {

float GgxDistribution::D(glm::vec3 wm) const {
  const float cos2 = wm.z * wm.z;
  if (wm.z <= 0.0f) return 0.0f;
  // Heitz 2014 Eq. 85 written without trigonometry: 1 / (π αx αy (x²/αx² + y²/αy² + z²)²).
  const float e = sqr(wm.x / m_ax) + sqr(wm.y / m_ay) + cos2;
  return 1.0f / (kPiF * m_ax * m_ay * e * e);
}

float GgxDistribution::Lambda(glm::vec3 w) const {
  const float cos2 = w.z * w.z;
  if (cos2 <= 0.0f) return 1e30f;  // grazing: fully masked
  // α² tan²θ with the direction-dependent α (Heitz 2014 Eq. 80), then Eq. 86.
  const float a2tan2 = (sqr(w.x * m_ax) + sqr(w.y * m_ay)) / cos2;
  return 0.5f * (std::sqrt(1.0f + a2tan2) - 1.0f);
}

float GgxDistribution::pdf_visible_normal(glm::vec3 wo, glm::vec3 wm) const {
  const float cos_o = std::abs(wo.z);
  if (cos_o <= 0.0f) return 0.0f;
  return G1(wo) * std::max(0.0f, glm::dot(wo, wm)) * D(wm) / cos_o;
}

glm::vec3 GgxDistribution::sample_visible_normal(glm::vec3 wo, glm::vec2 u) const {
  // Stretch to the α = 1 configuration (Heitz 2018 Sec. 3).
  glm::vec3 wh = glm::normalize(glm::vec3(m_ax * wo.x, m_ay * wo.y, wo.z));
  if (wh.z < 0.0f) wh = -wh;
  // Orthonormal basis around wh.
  const float len2 = wh.x * wh.x + wh.y * wh.y;
  const glm::vec3 t1 = len2 > 0.0f ? glm::vec3(-wh.y, wh.x, 0.0f) / std::sqrt(len2)
                                   : glm::vec3(1.0f, 0.0f, 0.0f);
  const glm::vec3 t2 = glm::cross(wh, t1);
  // Uniform disk point, then the half-disk warp by the projected hemisphere.
  const float r = std::sqrt(u.x);
  const float phi = 2.0f * kPiF * u.y;
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1.0f + wh.z);
  const float h = std::sqrt(std::max(0.0f, 1.0f - p1 * p1));
  p2 = (1.0f - s) * h + s * p2;
  const float p3 = std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
  const glm::vec3 nh = p1 * t1 + p2 * t2 + p3 * wh;
  // Unstretch (Heitz 2018 Eq. 10 / Listing 1).
  return glm::normalize(glm::vec3(m_ax * nh.x, m_ay * nh.y, std::max(1e-6f, nh.z)));
}

}  // namespace glint
