// glint/render/bsdfs.h — the closed set of BSDFs, as value types dispatched by std::visit.
//
// Conventions (all functions):
//  * Local shading frame: z = shading normal. Directions point away from the surface.
//    wo = towards the viewer/camera, wi = towards the light (radiance transport).
//  * eval(wo, wi) returns the BSDF value f (pbrt's convention), WITHOUT the |cos θi|.
//  * pdf(wo, wi) and BsdfSample::pdf are solid-angle densities of wi. For delta lobes pdf
//    is the discrete probability of choosing the lobe (1 for a single delta lobe) and f is
//    the delta coefficient, so the path weight f |cos θi| / pdf holds in every case;
//    eval/pdf return 0 for delta lobes.
//  * Opaque BSDFs (Lambert, conductors) reflect only for wo.z > 0 and wi.z > 0: two-sided
//    materials flip the frame before calling. Dielectrics: the interior (η) is below the
//    surface (z < 0); eta = η_int / η_ext.
//  * Transmission carries the radiance factor 1 / η_rel² (Veach 1997 §5.2), so
//    f(wo, wi) / η_o² = f(wi, wo) / η_i² with η_o, η_i the IORs on the side of wo, wi.
#pragma once

#include <glint/core/math.h>
#include <glint/render/bsdf_sample.h>
#include <glint/render/microfacet.h>
#include <glint/render/plastic.h>
#include <glint/render/rough_plastic.h>
#include <glint/render/slope_lobe.h>
#include <glint/render/thin_dielectric.h>

#include <array>
#include <optional>
#include <type_traits>
#include <variant>

namespace glint {

// Ideal diffuse reflector, f = albedo / π.
struct Lambert {
  glm::vec3 albedo{0.5f};
  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;  // cosine-weighted hemisphere
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
};

// Smooth conductor (mirror with Fresnel F(eta + i k)).
struct Conductor {
  glm::vec3 eta{0.0f}, k{1.0f};  // default: perfect mirror
  glm::vec3 eval(glm::vec3, glm::vec3) const { return glm::vec3(0.0f); }
  float pdf(glm::vec3, glm::vec3) const { return 0.0f; }
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
};

// Rough conductor: anisotropic GGX, f = D G2 F / (4 cos θo cos θi) (Walter et al. 2007
// Eq. 20), sampled by visible normals.
struct RoughConductor {
  float alpha_x = 0.1f, alpha_y = 0.1f;
  glm::vec3 eta{0.0f}, k{1.0f};
  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
};

// Smooth dielectric interface: specular reflection (prob. F) and refraction (prob. 1 − F).
struct Dielectric {
  float eta = 1.5f;  // η_int / η_ext
  glm::vec3 eval(glm::vec3, glm::vec3) const { return glm::vec3(0.0f); }
  float pdf(glm::vec3, glm::vec3) const { return 0.0f; }
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
};

// Rough dielectric interface, GGX (Walter et al. 2007, Eqs. 20, 21, 38, 41; generalized
// half vector Eq. 16). Lobe chosen with probability F(wo·wm) after sampling wm.
struct RoughDielectric {
  float alpha_x = 0.1f, alpha_y = 0.1f;
  float eta = 1.5f;  // η_int / η_ext
  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
};

// Plastic (plastic.h), RoughPlastic (rough_plastic.h), ThinDielectric (thin_dielectric.h):
// Mitsuba's plastic, roughplastic and thindielectric.

// What a blendbsdf mixes: the BSDFs of the scene's plugins.
using BsdfLobe = std::variant<Lambert, Conductor, RoughConductor, Dielectric, RoughDielectric,
                              Plastic, RoughPlastic, ThinDielectric>;

// Mitsuba's blendbsdf, nested blends flattened: f = Σ w_k s_k f_k, the weights summing to 1
// (a blend of weight w gives its first BSDF 1 − w, its second w), s_k the lobe's
// reflection or transmission scale (its specular_reflectance / _transmittance). A value
// with a fixed capacity, not a tree of pointers, so that a hit's BSDF stays one allocation-
// free variant; all lobes share the shading frame. sample picks lobe k with probability
// w_k, samples it, and returns the mixture's f and pdf at wi (Σ w_j s_j f_j, Σ w_j pdf_j),
// so MIS sees the same density as pdf(); a delta sample keeps its lobe's f, pdf times w_k.
struct BlendBsdf {
  static constexpr int kMaxLobes = 4;
  struct Lobe {
    BsdfLobe bsdf = Lambert{};
    glm::vec3 reflect_scale{1.0f}, transmit_scale{1.0f};
    float weight = 0.0f;
  };
  std::array<Lobe, kMaxLobes> lobes{};
  int count = 0;

  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const;
  bool is_delta() const;  // every lobe of nonzero weight is delta
};

// SlopeTranslatedConductor, SlopeTranslatedDielectric (slope_lobe.h): the glint materials'
// plain-normal-mapping baselines (`--glints off`) and the casters' BSDFs.
using Bsdf = std::variant<Lambert, Conductor, RoughConductor, Dielectric, RoughDielectric,
                          SlopeTranslatedConductor, SlopeTranslatedDielectric, Plastic,
                          RoughPlastic, ThinDielectric, BlendBsdf>;

template <class V>
glm::vec3 bsdf_eval(const V& b, glm::vec3 wo, glm::vec3 wi) {
  return std::visit([&](const auto& x) { return x.eval(wo, wi); }, b);
}
template <class V>
float bsdf_pdf(const V& b, glm::vec3 wo, glm::vec3 wi) {
  return std::visit([&](const auto& x) { return x.pdf(wo, wi); }, b);
}
template <class V>
std::optional<BsdfSample> bsdf_sample(const V& b, glm::vec3 wo, float u_lobe, glm::vec2 u2) {
  return std::visit([&](const auto& x) { return x.sample(wo, u_lobe, u2); }, b);
}
// True when every lobe is a Dirac delta (no point in light sampling). Plastic mixes a delta
// lobe with a diffuse one: not delta (light sampling takes the diffuse lobe, BSDF samples
// of the delta lobe say so in BsdfSample::is_delta).
namespace bsdf_detail {
template <class T>
bool is_delta(const T& x) {
  if constexpr (requires { x.is_smooth(); }) return x.is_smooth();  // slope-translated lobes
  else if constexpr (requires { x.is_delta(); }) return x.is_delta();  // BlendBsdf
  else return std::is_same_v<T, Conductor> || std::is_same_v<T, Dielectric> || std::is_same_v<T, ThinDielectric>;
}
}  // namespace bsdf_detail
template <class V>
bool bsdf_is_delta(const V& b) {
  return std::visit([](const auto& x) { return bsdf_detail::is_delta(x); }, b);
}

// Mirror reflection of w about the unit normal n.
glm::vec3 reflect_dir(glm::vec3 w, glm::vec3 n);
// Refracts w (pointing away from the surface) through the interface with normal n and
// eta = η_(−n side) / η_(n side); w may be on either side. nullopt under TIR.
// *etap receives η_t / η_i for the actual crossing.
std::optional<glm::vec3> refract_dir(glm::vec3 w, glm::vec3 n, float eta, float* etap);

}  // namespace glint
