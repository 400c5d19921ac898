// src/render/plastic.cpp — Mitsuba's smooth plastic (see the header for the model).
#include <glint/render/plastic.h>
#include <glint/render/fresnel.h>
#include <glint/core/sampling.h>

namespace glint {

namespace {
float mean3(glm::vec3 v) { return (v.x + v.y + v.z) / 3.0f; }
}  // namespace

glm::vec3 plastic_diffuse_scale(glm::vec3 rho, float f_dr, bool nonlinear) {
  return nonlinear ? rho / (1.0f - rho * f_dr) : rho / (1.0f - f_dr);
}

Plastic Plastic::make(glm::vec3 diffuse, glm::vec3 specular, float eta, bool nonlinear,
                      glm::vec3 diffuse_mean, glm::vec3 specular_mean) {
  Plastic p;
  p.diffuse = diffuse;
  p.specular = specular;
  p.eta = eta;
  p.nonlinear = nonlinear;
  p.f_dr = static_cast<float>(fresnel_diffuse_reflectance(1.0f / eta));
  const float d = mean3(diffuse_mean), s = mean3(specular_mean);
  p.specular_weight = d + s > 0.0f ? s / (d + s) : 0.5f;
  return p;
}

float Plastic::specular_probability(float cos_o) const {
  const float F = fresnel_dielectric(cos_o, eta);
  const float ps = F * specular_weight, pd = (1.0f - F) * (1.0f - specular_weight);
  return ps + pd > 0.0f ? ps / (ps + pd) : 0.0f;
}

glm::vec3 Plastic::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return glm::vec3(0.0f);
  const float t = (1.0f - fresnel_dielectric(wo.z, eta)) * (1.0f - fresnel_dielectric(wi.z, eta));
  return plastic_diffuse_scale(diffuse, f_dr, nonlinear) * (t / (kPiF * eta * eta));
}

float Plastic::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  return (1.0f - specular_probability(wo.z)) * pdf_cosine_hemisphere(wi);
}

std::optional<BsdfSample> Plastic::sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const {
  if (wo.z <= 0.0f) return std::nullopt;
  const float p_spec = specular_probability(wo.z);
  BsdfSample s;
  if (u_lobe < p_spec) {
    s.wi = glm::vec3(-wo.x, -wo.y, wo.z);
    s.f = specular * (fresnel_dielectric(wo.z, eta) / wo.z);
    s.pdf = p_spec;
    s.is_delta = true;
    return s;
  }
  s.wi = sample_cosine_hemisphere(u2);
  if (s.wi.z <= 0.0f) return std::nullopt;
  s.f = eval(wo, s.wi);
  s.pdf = (1.0f - p_spec) * pdf_cosine_hemisphere(s.wi);
  if (!(s.pdf > 0.0f)) return std::nullopt;
  return s;
}

}  // namespace glint
