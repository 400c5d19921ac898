// glint/render/rough_plastic.h — Mitsuba's `roughplastic`: an isotropic GGX dielectric
// coating over a Lambertian base with the base's internal scattering (Mitsuba 0.6 / 3
// `roughplastic`; the smooth case is plastic.h).
//
//   f = ks D G2 F(wo·wm) / (4 cos θo cos θi)                         (coating, Walter et al. 2007 Eq. 20)
//     + ρ' / π · T(cos θo) T(cos θi) / η²                            (base)
//   ρ' = ρ / (1 − R_int) or, nonlinear, ρ / (1 − ρ R_int)            (plastic_diffuse_scale)
//
// As in Mitsuba the smooth interface's 1 − F is replaced by the rough interface's
// transmittance T(μ) (the energy that the rough dielectric of the same α and η refracts
// for light arriving at cos θ = μ, masking included) and F_dr by R_int = 1 − T_int, T_int
// the same interface's transmittance from inside (relative IOR 1/η) averaged over
// projected solid angle: what does not escape goes back to the base (Mitsuba 0.6's
// roughplastic, 1 − its internal diffuse transmittance; Mitsuba 3 takes the rough
// reflectance from inside instead, which drops the coating's internal masking loss and is
// darker, ~0.7 for a white α = 0.3 plastic). Both are integrals of the rough dielectric
// glint renders (GgxDistribution, height-correlated G2) tabulated once per material
// (RoughPlasticTables). The model's approximation is that the light entering the base
// leaves it diffusely; then, by the interface's reciprocity (2 ∫ T μ dμ = η² T_int), a
// white rough plastic reflects R(cos θo) + T(cos θo): it loses what its coating loses to
// masking at the top and no more.
//
// Lobe choice (Mitsuba): the coating with probability
//   P_spec = (1 − T(cos θo)) s / ((1 − T(cos θo)) s + T(cos θo) (1 − s)),
// s = mean(ks) / (mean(ρ) + mean(ks)), visible-normal sampling; else the cosine-weighted
// base. pdf is the mixture of both, and a sample carries the full f and pdf at its wi.
// Opaque: wo and wi above the surface.
#pragma once

#include <glint/core/math.h>
#include <glint/render/bsdf_sample.h>

#include <array>
#include <optional>

namespace glint {

// T(μ) at kResolution evenly spaced μ ∈ [0, 1] (linearly interpolated) and R_int, for one
// (α, η). Immutable; a material builds it once and its RoughPlastic lobes point to it.
struct RoughPlasticTables {
  static constexpr int kResolution = 64;
  float alpha = 0.1f, eta = 1.49f;
  std::array<float, kResolution> transmittance{};
  float internal_reflectance = 0.0f;  // R_int = 1 − T_int

  // Numerical integration over the visible normals (a 64 × 64 midpoint grid in the
  // sampler's unit square, where the integrand is F or 1 − F times G2 / G1) and, for T_int,
  // over μ (128 midpoints): a few milliseconds.
  static RoughPlasticTables compute(float alpha, float eta);
  float transmittance_at(float mu) const;
  // The rough interface's directional reflectance and transmittance (energy) at cos θ =
  // mu > 0 for light from the side of relative IOR eta (1/eta: from inside).
  static double reflectance(float alpha, float eta, float mu);
  static double transmittance_of(float alpha, float eta, float mu);
};

struct RoughPlastic {
  glm::vec3 diffuse{0.5f};   // ρ
  glm::vec3 specular{1.0f};  // ks
  float alpha = 0.1f;
  float eta = 1.49f / 1.00028f;
  float specular_weight = 2.0f / 3.0f;
  bool nonlinear = false;
  const RoughPlasticTables* tables = nullptr;  // for (alpha, eta); must outlive the lobe

  // specular_weight from the means of ρ and ks (images: their means, as Mitsuba).
  static RoughPlastic make(glm::vec3 diffuse, glm::vec3 specular, bool nonlinear,
                           const RoughPlasticTables* tables, glm::vec3 diffuse_mean,
                           glm::vec3 specular_mean);
  static RoughPlastic make(glm::vec3 diffuse, glm::vec3 specular, bool nonlinear,
                           const RoughPlasticTables* tables) {
    return make(diffuse, specular, nonlinear, tables, diffuse, specular);
  }

  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
  float specular_probability(float cos_o) const;
};

}  // namespace glint
