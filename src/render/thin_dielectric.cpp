// src/render/thin_dielectric.cpp — Mitsuba's thin dielectric sheet (see the header).
#include <glint/render/thin_dielectric.h>
#include <glint/render/fresnel.h>

namespace glint {

float ThinDielectric::reflectance(float cos_o) const {
  float R = fresnel_dielectric(std::abs(cos_o), eta);
  const float T = 1.0f - R;
  if (R < 1.0f) R += T * T * R / (1.0f - R * R);
  return R;
}

std::optional<BsdfSample> ThinDielectric::sample(glm::vec3 wo, float u_lobe, glm::vec2) const {
  if (wo.z == 0.0f) return std::nullopt;
  const float R = reflectance(wo.z), T = 1.0f - R;
  BsdfSample s;
  s.is_delta = true;
  if (u_lobe < R || T <= 0.0f) {
    s.wi = glm::vec3(-wo.x, -wo.y, wo.z);
    s.f = glm::vec3(R / std::abs(wo.z));
    s.pdf = R;
    return s;
  }
  s.wi = -wo;
  s.f = glm::vec3(T / std::abs(wo.z));
  s.pdf = T;
  s.is_transmission = true;
  s.eta = 1.0f;
  return s;
}

}  // namespace glint
