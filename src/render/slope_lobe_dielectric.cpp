// src/render/slope_lobe_dielectric.cpp — the slope-translated GGX dielectric (glints-off
// baseline of a dielectric glint) and the Walter et al. 2007 terms it shares with GlintBsdf.
// Model and measures: slope_lobe.h.
#include <glint/ndf/slope.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>
#include <glint/render/microfacet.h>
#include <glint/render/slope_lobe.h>

namespace glint {

std::optional<DielectricHalf> dielectric_half(glm::dvec3 wo, glm::dvec3 wi, float eta) {
  if (wo.z == 0.0 || wi.z == 0.0) return std::nullopt;
  DielectricHalf hv;
  hv.reflect = wo.z * wi.z > 0.0;
  hv.etap = hv.reflect ? 1.0f : (wo.z > 0.0 ? eta : 1.0f / eta);
  const glm::dvec3 sum = wo + double(hv.etap) * wi;  // Walter et al. 2007 Eq. 16
  hv.len = glm::length(sum);
  if (!(hv.len > 1e-12)) return std::nullopt;
  hv.h = sum / hv.len;
  if (hv.h.z < 0.0) {
    hv.h = -hv.h;
    hv.sign = -1.0;
  }
  if (!(hv.h.z > 1e-9)) return std::nullopt;
  if (glm::dot(hv.h, wo) * wo.z <= 0.0 || glm::dot(hv.h, wi) * wi.z <= 0.0) return std::nullopt;
  return hv;
}

DielectricTerms dielectric_terms(const DielectricHalf& hv, glm::dvec3 wo, glm::dvec3 wi, float eta,
                                 double G) {
  const double oh = glm::dot(wo, hv.h), ih = glm::dot(wi, hv.h);
  const double F = fresnel_dielectric(float(oh), eta);
  const double cos_oi = std::abs(wo.z * wi.z);
  DielectricTerms t;
  if (hv.reflect) {
    t.value = F * G / (4.0 * cos_oi);        // Eq. 20
    t.jacobian = F / (4.0 * std::abs(oh));   // Eq. 14
    return t;
  }
  const double etap = hv.etap;
  const double denom = sqr(ih + oh / etap);
  if (!(denom > 0.0)) return t;
  t.value = (1.0 - F) * G * std::abs(ih * oh) / (cos_oi * denom) / (etap * etap);  // Eq. 21
  t.jacobian = (1.0 - F) * std::abs(ih) / denom;                                   // Eq. 17
  return t;
}

namespace {
glm::dvec2 clamped_alpha(float au, float av) {  // as slope_lobe.cpp (GgxDistribution's clamp)
  return {double(std::max(au, 1e-4f)), double(std::max(av, 1e-4f))};
}
}  // namespace

double SlopeTranslatedDielectric::D(glm::dvec3 m) const {
  return SlopeTranslatedConductor{slope, alpha_x, alpha_y}.D(m);
}

glm::vec3 SlopeTranslatedDielectric::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (is_smooth()) return glm::vec3(0.0f);
  const auto hv = dielectric_half(glm::dvec3(wo), glm::dvec3(wi), eta);
  if (!hv) return glm::vec3(0.0f);
  const GgxDistribution mf(alpha_x, alpha_y);  // base-frame Smith G2 (approximation)
  const DielectricTerms t = dielectric_terms(*hv, glm::dvec3(wo), glm::dvec3(wi), eta, mf.G(wo, wi));
  return glm::vec3(float(D(hv->h) * t.value));
}

float SlopeTranslatedDielectric::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (is_smooth()) return 0.0f;
  const auto hv = dielectric_half(glm::dvec3(wo), glm::dvec3(wi), eta);
  if (!hv) return 0.0f;
  const DielectricTerms t = dielectric_terms(*hv, glm::dvec3(wo), glm::dvec3(wi), eta, 1.0);
  // p_ω(m) = P_t / cos³θm = D_t cos θm, then the lobe's Jacobian and choice.
  return float(D(hv->h) * hv->h.z * t.jacobian);
}

std::optional<BsdfSample> SlopeTranslatedDielectric::sample(glm::vec3 wo, float u_lobe,
                                                            glm::vec2 u2) const {
  if (wo.z == 0.0f) return std::nullopt;
  const glm::dvec2 s = is_smooth() ? glm::dvec2(0.0) : sample_ggx_slope(glm::dvec2(u2), clamped_alpha(alpha_x, alpha_y));
  const glm::dvec3 m = slope_to_normal(glm::dvec2(slope) + s);
  const glm::dvec3 o(wo);
  const double cos_om = glm::dot(o, m);
  if (!(cos_om * o.z > 0.0)) return std::nullopt;  // m seen from behind
  const float F = fresnel_dielectric(float(cos_om), eta);
  BsdfSample r;
  glm::dvec3 i;
  float etap = 1.0f;
  const bool reflect = u_lobe < F;
  if (reflect) {
    i = 2.0 * cos_om * m - o;
    if (!(i.z * o.z > 0.0)) return std::nullopt;  // reflected through the base surface
  } else {
    const auto t = refract_dir(wo, glm::vec3(m), eta, &etap);
    if (!t) return std::nullopt;
    i = glm::dvec3(*t);
    if (!(i.z * o.z < 0.0)) return std::nullopt;  // refracted back to wo's side
    r.is_transmission = true;
    r.eta = etap;
  }
  r.wi = glm::vec3(glm::normalize(i));
  if (r.wi.z * wo.z == 0.0f || (r.wi.z * wo.z > 0.0f) != reflect) return std::nullopt;
  if (is_smooth()) {
    // The mirror/refraction limit: weight |wo·m| / (|cos θo| cos θm) (/etap²), as the smooth
    // SlopeTranslatedConductor; pdf is the discrete lobe probability.
    r.is_delta = true;
    r.pdf = reflect ? F : 1.0f - F;
    const double w = std::abs(cos_om) / (std::abs(o.z) * m.z) / (double(etap) * etap);
    r.f = glm::vec3(float(double(r.pdf) * w / std::abs(double(r.wi.z))));
    if (!(r.pdf > 0.0f)) return std::nullopt;
    return r;
  }
  r.f = eval(wo, r.wi);
  r.pdf = pdf(wo, r.wi);
  if (!(r.pdf > 0.0f)) return std::nullopt;
  return r;
}

}  // namespace glint
