// glint/render/plastic.h — Mitsuba's smooth `plastic`: a smooth dielectric coating (η =
// η_int / η_ext) over a Lambertian base, with the light the base scatters back into the
// coating reflected down again (Mitsuba 0.6 / 3 `plastic`, after Weidlich & Wilkie 2007's
// layered model without absorption in the layer).
//
//   f_spec  = ks F(cos θo) δ(wi − mirror(wo)) / cos θi             (delta lobe)
//   f_diff  = ρ' / π · (1 − F(cos θo)) (1 − F(cos θi)) / η²         (no cosine)
//   ρ'      = ρ / (1 − F_dr) (nonlinear = false) or ρ / (1 − ρ F_dr) (nonlinear = true)
//
// F_dr: the coating's diffuse reflectance seen from inside, fresnel_diffuse_reflectance(1/η).
// nonlinear = true sums the internal bounces Σ ρ (ρ F_dr)^k; false (Mitsuba's default)
// divides by the ρ = 1 sum so that texture colours keep their hue. With ρ = ks = 1 both
// conserve energy exactly: F + (1 − F)(1 − F_dr,ext) / (η² (1 − F_dr)) = 1 (reciprocity of
// the interface, η² (1 − F_dr) = 1 − F_dr,ext).
//
// Lobe choice (Mitsuba): the delta lobe with probability
//   P_spec = F s / (F s + (1 − F)(1 − s)),  s = specular_weight = mean(ks) / (mean(ρ) + mean(ks)),
// F = F(cos θo). eval and pdf are the diffuse lobe's (the delta lobe has none); pdf =
// (1 − P_spec) cos θi / π, what light sampling's MIS weights use, and the density a
// diffuse sample carries. Opaque: wo and wi above the surface.
#pragma once

#include <glint/core/math.h>
#include <glint/render/bsdf_sample.h>

#include <optional>

namespace glint {

// ρ' of the diffuse base (see above), per channel; f_dr the internal diffuse reflectance.
glm::vec3 plastic_diffuse_scale(glm::vec3 rho, float f_dr, bool nonlinear);

struct Plastic {
  glm::vec3 diffuse{0.5f};    // ρ, diffuse_reflectance
  glm::vec3 specular{1.0f};   // ks, specular_reflectance
  float eta = 1.49f / 1.00028f;
  float f_dr = 0.0f;          // fresnel_diffuse_reflectance(1 / eta)
  float specular_weight = 2.0f / 3.0f;
  bool nonlinear = false;

  // The fields from the parameters; specular_weight from the means of ρ and ks (for
  // textures the means of the images, as Mitsuba).
  static Plastic make(glm::vec3 diffuse, glm::vec3 specular, float eta, bool nonlinear,
                      glm::vec3 diffuse_mean, glm::vec3 specular_mean);
  static Plastic make(glm::vec3 diffuse, glm::vec3 specular, float eta, bool nonlinear) {
    return make(diffuse, specular, eta, nonlinear, diffuse, specular);
  }

  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
  // P_spec for wo.z = cos θo > 0.
  float specular_probability(float cos_o) const;
};

}  // namespace glint
