// glint/render/slope_lobe.h — the slope-translated GGX conductor: the closed-form BSDF of
// the `--glints off` baseline (plain normal mapping that matches what the glint NDF
// queries integrate) and of casters (specular meshes, render/caster_geometry.h).
// docs/method.md §7: "a translation in slope space, not a lobe in a rotated shading frame".
//
// Frame and conventions: those of bsdfs.h. The local frame is the BASE shading normal
// (z); wo, wi point away from the surface; eval returns f without the cosine; pdf is a
// solid-angle density of wi; reflection only (wo.z > 0, wi.z > 0).
//
// Model. `slope` = n~ is the normal map's microsurface tilt at the point, as a slope in
// the base frame (n~ = normal_to_slope(n_map), ndf/slope.h). The microfacet slope density
// is the GGX slope density translated by n~:
//     P_t(m~) = P(m~ − n~; αx, αy)                        (P = pdf_ggx_slope)
// The gnomonic map m~ ↦ m = normalize(−m~x, −m~y, 1) has dω_m = cos³θm dA(m~), so the
// solid-angle density of m is P_t / cos³θm and the normal distribution (projected-area
// normalised, ∫ D_t(m) cos θm dω_m = ∫ P_t dA = 1 over the upper hemisphere, for every n~)
// is
//     D_t(m) = P(m~ − n~) / cos⁴θm.
// BRDF, h = normalize(wo + wi):
//     f = F(wo·h) G2(wo, wi) D_t(h) / (4 cos θo cos θi)
// with F the conductor Fresnel (eta + i k per RGB) and G2 the height-correlated Smith term
// of GgxDistribution(αx, αy) in the BASE frame.
//   APPROXIMATION: the translated lobe is not the normal distribution of a Smith
//   microsurface over the base plane (its mean normal is (−n~, 1), not z), so its exact
//   masking is not a Smith term; the base-frame G2 is a choice, not a derivation. For
//   n~ = 0 everything equals RoughConductor's eval exactly. A consequence: for n~ ≠ 0 the
//   lobe is not energy conserving w.r.t. the base plane — ∫ D_t(m) (wo·m) dω_m =
//   wo·(−n~, 1) can exceed cos θo, so the albedo exceeds 1 when wo leans towards the map
//   normal (≈ 1 + |n~|² at wo = map normal for small α), as plain normal mapping does.
// Sampling ("standard", not visible normals): s ~ P (sample_ggx_slope), m~ = n~ + s,
// m = slope_to_normal(m~), wi = reflect(wo, m); rejected (nullopt) when wo·m ≤ 0 or
// wi.z ≤ 0, so ∫ pdf dωi ≤ 1 (the deficit is the rejection probability). Density:
//     p(wi) = [P_t(h~) / cos³θh] · 1/(4 |wo·h|) = D_t(h) cos θh / (4 |wo·h|)
// (solid angle of m, then the reflection Jacobian dω_m/dω_i = 1/(4|wo·m|), Walter et al.
// 2007 Eq. 14). With n~ = 0 this is the classical D-sampling pdf, NOT RoughConductor's
// visible-normal pdf.
#pragma once

#include <glint/core/math.h>
#include <glint/render/bsdf_sample.h>

#include <optional>

namespace glint {

struct SlopeTranslatedConductor {
  glm::vec2 slope{0.0f};                 // n~: map tilt as a slope in the base frame
  float alpha_x = 0.1f, alpha_y = 0.1f;  // GGX roughness along the base x / y axes
  glm::vec3 eta{0.0f}, k{1.0f};          // default: perfect mirror
  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;

  // The translated normal distribution D_t(m) (solid angle of m, ∫ D_t cos θm dω = 1);
  // 0 for m.z ≤ 0. m need not be normalised (its direction is used).
  double D(glm::dvec3 m) const;

  // alpha_x = alpha_y = 0: a single mirror microfacet of slope n~ (a Dirac lobe; eval and
  // pdf are 0, sample returns it with is_delta, weight F |wo·m| / (cos θo cos θm)).
  bool is_smooth() const { return alpha_x <= 0.0f && alpha_y <= 0.0f; }
};

// ---- Dielectric base -------------------------------------------------------------------------
// The generalized half vector of a dielectric pair (Walter et al. 2007 Eq. 16) in a local
// frame whose z is the base normal; the interior (η_int) is below (z < 0), eta = η_int/η_ext
// (bsdfs.h). h ∝ wo + etap·wi, oriented to z > 0, etap = η_i/η_o (the IORs on the sides of
// wi and wo; 1 for reflection).
struct DielectricHalf {
  glm::dvec3 h{0.0, 0.0, 1.0};  // unit, h.z > 0
  double len = 1.0;             // |wo + etap·wi|
  double sign = 1.0;            // h = sign · (wo + etap·wi) / len
  float etap = 1.0f;            // η_i / η_o
  bool reflect = true;          // wo and wi on the same side
};
// nullopt for grazing or degenerate pairs and for microfacets seen from behind by wo or wi
// ((h·w) cos θ ≤ 0, as RoughDielectric).
std::optional<DielectricHalf> dielectric_half(glm::dvec3 wo, glm::dvec3 wi, float eta);

// Walter et al. 2007 terms of a dielectric pair without the normal distribution D(h):
//   value:    f / D — reflection F G / (4 |cos θo cos θi|) (Eq. 20); transmission
//             (1 − F) G |wi·h||wo·h| / (|cos θo cos θi| (wi·h + wo·h/etap)²) / etap² (Eq. 21
//             with η_i² factored out, then the radiance factor 1/etap², bsdfs.h);
//   jacobian: density of wi per solid-angle density of h, times the lobe's choice
//             probability — F / (4 |wo·h|) (Eq. 14), (1 − F) |wi·h| / (wi·h + wo·h/etap)²
//             (Eq. 17).
// F = fresnel_dielectric(wo·h, eta); G: the masking-shadowing term (1 for smooth lobes).
struct DielectricTerms {
  double value = 0.0;
  double jacobian = 0.0;
};
DielectricTerms dielectric_terms(const DielectricHalf& hv, glm::dvec3 wo, glm::dvec3 wi, float eta,
                                 double G);

// The slope-translated GGX dielectric: the `--glints off` baseline of a glint material with a
// dielectric base. The same translated normal distribution D_t(m) = P(m~ − n~)/cos⁴θm as
// SlopeTranslatedConductor (see above: base-frame G2, the same approximation), with Walter et
// al. 2007's reflection and transmission (dielectric_terms) at the generalized half vector.
// Both sides: wo.z < 0 is the camera inside (η swapped through etap; D_t is a density over
// the upward microfacet normals, the same surface seen from below).
// Sampling: s ~ P, m~ = n~ + s, reflect with probability F(wo·m) else refract; rejected when
// wo sees m from behind or the direction leaves on the wrong side. Density:
//     p(wi) = D_t(h) cos θh · jacobian
// α = 0 (is_smooth): a single smooth interface of normal m = slope_to_normal(n~) (Dirac lobes;
// eval and pdf are 0; sample picks reflection with probability F, weight
// |wo·m| / (|cos θo| cos θm) (× 1/etap² for transmission): the limit of the rough weight).
struct SlopeTranslatedDielectric {
  glm::vec2 slope{0.0f};
  float alpha_x = 0.1f, alpha_y = 0.1f;
  float eta = 1.5f;  // η_int / η_ext
  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
  double D(glm::dvec3 m) const;  // as SlopeTranslatedConductor::D
  bool is_smooth() const { return alpha_x <= 0.0f && alpha_y <= 0.0f; }
};

}  // namespace glint
