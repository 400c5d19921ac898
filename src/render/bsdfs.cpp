// src/render/bsdfs.cpp — Lambert, conductors and dielectrics (see the header for measures).
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>
#include <glint/core/sampling.h>

namespace glint {

glm::vec3 reflect_dir(glm::vec3 w, glm::vec3 n) { return -w + 2.0f * glm::dot(w, n) * n; }

std::optional<glm::vec3> refract_dir(glm::vec3 w, glm::vec3 n, float eta, float* etap) {
  float cos_i = glm::dot(n, w);
  if (cos_i < 0.0f) {  // w on the −n side: swap media
    eta = 1.0f / eta;
    cos_i = -cos_i;
    n = -n;
  }
  const float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return std::nullopt;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  if (etap) *etap = eta;
  return -w / eta + (cos_i / eta - cos_t) * n;
}

// ---- Lambert ---------------------------------------------------------------------------
glm::vec3 Lambert::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return glm::vec3(0.0f);
  return albedo * static_cast<float>(kInvPi);
}
float Lambert::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  return wi.z * static_cast<float>(kInvPi);
}
std::optional<BsdfSample> Lambert::sample(glm::vec3 wo, float, glm::vec2 u2) const {
  if (wo.z <= 0.0f) return std::nullopt;
  BsdfSample s;
  s.wi = sample_cosine_hemisphere(u2);
  if (s.wi.z <= 0.0f) return std::nullopt;
  s.f = albedo * static_cast<float>(kInvPi);
  s.pdf = s.wi.z * static_cast<float>(kInvPi);
  return s;
}

// ---- Conductor -------------------------------------------------------------------------
std::optional<BsdfSample> Conductor::sample(glm::vec3 wo, float, glm::vec2) const {
  if (wo.z <= 0.0f) return std::nullopt;
  BsdfSample s;
  s.wi = glm::vec3(-wo.x, -wo.y, wo.z);
  s.f = fresnel_conductor(wo.z, eta, k) / wo.z;
  s.pdf = 1.0f;
  s.is_delta = true;
  return s;
}

// ---- RoughConductor ----------------------------------------------------------------------
glm::vec3 RoughConductor::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return glm::vec3(0.0f);
  glm::vec3 wm = wo + wi;
  if (glm::dot(wm, wm) == 0.0f) return glm::vec3(0.0f);
  wm = glm::normalize(wm);
  const GgxDistribution mf(alpha_x, alpha_y);
  const glm::vec3 F = fresnel_conductor(std::abs(glm::dot(wo, wm)), eta, k);
  return mf.D(wm) * mf.G(wo, wi) * F / (4.0f * wo.z * wi.z);
}
float RoughConductor::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  glm::vec3 wm = wo + wi;
  if (glm::dot(wm, wm) == 0.0f) return 0.0f;
  wm = glm::normalize(wm);
  const GgxDistribution mf(alpha_x, alpha_y);
  // Jacobian of the reflection map: dωm / dωi = 1 / (4 |wo·wm|) (Walter et al. 2007 Eq. 14).
  return mf.pdf_visible_normal(wo, wm) / (4.0f * std::abs(glm::dot(wo, wm)));
}
std::optional<BsdfSample> RoughConductor::sample(glm::vec3 wo, float, glm::vec2 u2) const {
  if (wo.z <= 0.0f) return std::nullopt;
  const GgxDistribution mf(alpha_x, alpha_y);
  const glm::vec3 wm = mf.sample_visible_normal(wo, u2);
  BsdfSample s;
  s.wi = reflect_dir(wo, wm);
  if (s.wi.z <= 0.0f) return std::nullopt;  // reflected below: energy lost (single scattering)
  const float cos_om = std::abs(glm::dot(wo, wm));
  s.pdf = mf.pdf_visible_normal(wo, wm) / (4.0f * cos_om);
  s.f = mf.D(wm) * mf.G(wo, s.wi) * fresnel_conductor(cos_om, eta, k) / (4.0f * wo.z * s.wi.z);
  return s;
}

// ---- Dielectric --------------------------------------------------------------------------
std::optional<BsdfSample> Dielectric::sample(glm::vec3 wo, float u_lobe, glm::vec2) const {
  if (wo.z == 0.0f) return std::nullopt;
  const float R = fresnel_dielectric(wo.z, eta);
  const float T = 1.0f - R;
  BsdfSample s;
  s.is_delta = true;
  if (u_lobe < R || T <= 0.0f) {
    s.wi = glm::vec3(-wo.x, -wo.y, wo.z);
    s.f = glm::vec3(R / std::abs(s.wi.z));
    s.pdf = R;
    return s;
  }
  float etap = 1.0f;
  const auto wt = refract_dir(wo, glm::vec3(0.0f, 0.0f, 1.0f), eta, &etap);
  if (!wt || wt->z == 0.0f) return std::nullopt;
  s.wi = *wt;
  // Radiance transport: divide by η_rel² (Veach 1997 Eq. 5.12).
  s.f = glm::vec3(T / std::abs(s.wi.z) / (etap * etap));
  s.pdf = T;
  s.is_transmission = true;
  s.eta = etap;
  return s;
}

// ---- RoughDielectric ---------------------------------------------------------------------
namespace {
// Generalized half vector (Walter et al. 2007 Eq. 16) facing +z, and η_rel for the pair.
// Returns false for degenerate or back-facing configurations.
bool dielectric_half_vector(glm::vec3 wo, glm::vec3 wi, float eta, glm::vec3* wm, float* etap,
                            bool* reflect) {
  const float cos_o = wo.z, cos_i = wi.z;
  if (cos_o == 0.0f || cos_i == 0.0f) return false;
  *reflect = cos_o * cos_i > 0.0f;
  *etap = *reflect ? 1.0f : (cos_o > 0.0f ? eta : 1.0f / eta);
  glm::vec3 h = wi * *etap + wo;
  if (glm::dot(h, h) == 0.0f) return false;
  h = glm::normalize(h);
  if (h.z < 0.0f) h = -h;
  // Discard microfacets seen from behind by either direction.
  if (glm::dot(h, wi) * cos_i < 0.0f || glm::dot(h, wo) * cos_o < 0.0f) return false;
  *wm = h;
  return true;
}
glm::vec3 upper(glm::vec3 w) { return w.z < 0.0f ? -w : w; }
}  // namespace

glm::vec3 RoughDielectric::eval(glm::vec3 wo, glm::vec3 wi) const {
  glm::vec3 wm;
  float etap;
  bool refl;
  if (!dielectric_half_vector(wo, wi, eta, &wm, &etap, &refl)) return glm::vec3(0.0f);
  const GgxDistribution mf(alpha_x, alpha_y);
  const float F = fresnel_dielectric(glm::dot(wo, wm), eta);
  const float cos_o = wo.z, cos_i = wi.z;
  if (refl) return glm::vec3(mf.D(wm) * mf.G(wo, wi) * F / std::abs(4.0f * cos_i * cos_o));
  // Walter et al. 2007 Eq. 21, written with η_rel = η_i / η_o and /η_rel² for radiance.
  const float denom = sqr(glm::dot(wi, wm) + glm::dot(wo, wm) / etap) * cos_i * cos_o;
  const float ft = mf.D(wm) * (1.0f - F) * mf.G(wo, wi) *
                   std::abs(glm::dot(wi, wm) * glm::dot(wo, wm) / denom);
  return glm::vec3(ft / (etap * etap));
}

float RoughDielectric::pdf(glm::vec3 wo, glm::vec3 wi) const {
  glm::vec3 wm;
  float etap;
  bool refl;
  if (!dielectric_half_vector(wo, wi, eta, &wm, &etap, &refl)) return 0.0f;
  const GgxDistribution mf(alpha_x, alpha_y);
  const float R = fresnel_dielectric(glm::dot(wo, wm), eta);
  const float pm = mf.pdf_visible_normal(upper(wo), wm);
  if (refl) return pm / (4.0f * std::abs(glm::dot(wo, wm))) * R;
  // dωm/dωi for refraction (Walter et al. 2007 Eq. 17).
  const float dwm_dwi = std::abs(glm::dot(wi, wm)) / sqr(glm::dot(wi, wm) + glm::dot(wo, wm) / etap);
  return pm * dwm_dwi * (1.0f - R);
}

std::optional<BsdfSample> RoughDielectric::sample(glm::vec3 wo, float u_lobe,
                                                  glm::vec2 u2) const {
  if (wo.z == 0.0f) return std::nullopt;
  const GgxDistribution mf(alpha_x, alpha_y);
  const glm::vec3 wm = mf.sample_visible_normal(wo, u2);  // visible from upper(wo)
  const float pm = mf.pdf_visible_normal(upper(wo), wm);
  const float R = fresnel_dielectric(glm::dot(wo, wm), eta);
  const float T = 1.0f - R;
  BsdfSample s;
  if (u_lobe < R || T <= 0.0f) {
    s.wi = reflect_dir(wo, wm);
    if (s.wi.z * wo.z <= 0.0f) return std::nullopt;
    s.pdf = pm / (4.0f * std::abs(glm::dot(wo, wm))) * R;
    s.f = glm::vec3(mf.D(wm) * mf.G(wo, s.wi) * R / std::abs(4.0f * s.wi.z * wo.z));
    return s;
  }
  float etap = 1.0f;
  const auto wt = refract_dir(wo, wm, eta, &etap);
  if (!wt || wt->z * wo.z >= 0.0f) return std::nullopt;
  s.wi = *wt;
  const float im = glm::dot(s.wi, wm), om = glm::dot(wo, wm);
  const float denom = sqr(im + om / etap);
  s.pdf = pm * std::abs(im) / denom * T;
  s.f = glm::vec3(mf.D(wm) * T * mf.G(wo, s.wi) * std::abs(im * om / (s.wi.z * wo.z * denom)) /
                  (etap * etap));
  s.is_transmission = true;
  s.eta = etap;
  return s;
}

}  // namespace glint
