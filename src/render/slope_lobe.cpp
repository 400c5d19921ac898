// src/render/slope_lobe.cpp — slope-translated GGX conductor (see the header for the model,
// the measures and the approximation in G2).
#include <glint/ndf/slope.h>
#include <glint/render/fresnel.h>
#include <glint/render/microfacet.h>
#include <glint/render/slope_lobe.h>
#include <glint/render/bsdfs.h>

namespace glint {

namespace {
// Same clamp as GgxDistribution, so that n~ = 0 reproduces RoughConductor bit for bit in
// the roughness it uses.
glm::dvec2 clamped_alpha(float au, float av) {
  return {double(std::max(au, 1e-4f)), double(std::max(av, 1e-4f))};
}
}  // namespace

double SlopeTranslatedConductor::D(glm::dvec3 m) const {
  if (!(m.z > 0.0)) return 0.0;
  const double len2 = glm::dot(m, m);
  // Slope of m (scale invariant), translated by −n~; cos²θm = m.z² / |m|².
  const glm::dvec2 mt = glm::dvec2(-m.x / m.z, -m.y / m.z) - glm::dvec2(slope);
  const double c2 = m.z * m.z / len2;
  return pdf_ggx_slope(mt, clamped_alpha(alpha_x, alpha_y)) / (c2 * c2);
}

glm::vec3 SlopeTranslatedConductor::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (is_smooth() || wo.z <= 0.0f || wi.z <= 0.0f) return glm::vec3(0.0f);
  const glm::dvec3 o(wo), i(wi);
  glm::dvec3 h = o + i;
  const double hl = glm::length(h);
  if (hl == 0.0) return glm::vec3(0.0f);
  h /= hl;
  const GgxDistribution mf(alpha_x, alpha_y);  // base-frame Smith G2 (approximation)
  const glm::vec3 F = fresnel_conductor(float(std::abs(glm::dot(o, h))), eta, k);
  const double v = D(h) * double(mf.G(wo, wi)) / (4.0 * o.z * i.z);
  return F * float(v);
}

float SlopeTranslatedConductor::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (is_smooth() || wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const glm::dvec3 o(wo), i(wi);
  glm::dvec3 h = o + i;
  const double hl = glm::length(h);
  if (hl == 0.0) return 0.0f;
  h /= hl;
  const double cos_oh = std::abs(glm::dot(o, h));
  if (cos_oh <= 0.0) return 0.0f;
  // p_ω(m) = P_t / cos³θm = D_t cos θm; reflection Jacobian 1 / (4 |wo·m|).
  return float(D(h) * h.z / (4.0 * cos_oh));
}

std::optional<BsdfSample> SlopeTranslatedConductor::sample(glm::vec3 wo, float,
                                                           glm::vec2 u2) const {
  if (wo.z <= 0.0f) return std::nullopt;
  if (is_smooth()) {
    // The α → 0 limit: a mirror microfacet of slope n~ seen from the base frame. Its weight
    // f cos θi / pdf = F |wo·m| / (cos θo cos θm) (the limit of the rough weight F G |wo·m| /
    // (cos θo cos θm) with G → 1): the facet's foreshortening relative to the base surface,
    // which a mirror in a rotated shading frame (plain normal mapping) leaves out.
    const glm::dvec3 m = slope_to_normal(glm::dvec2(slope));
    const glm::dvec3 o(wo);
    const double cos_om = glm::dot(o, m);
    if (!(cos_om > 0.0)) return std::nullopt;
    const glm::dvec3 i = 2.0 * cos_om * m - o;
    if (!(i.z > 0.0)) return std::nullopt;
    BsdfSample r;
    r.wi = glm::vec3(glm::normalize(i));
    if (r.wi.z <= 0.0f) return std::nullopt;
    r.is_delta = true;
    r.pdf = 1.0f;
    r.f = fresnel_conductor(float(cos_om), eta, k) * float(cos_om / (o.z * m.z * double(r.wi.z)));
    return r;
  }
  const glm::dvec2 s = sample_ggx_slope(glm::dvec2(u2), clamped_alpha(alpha_x, alpha_y));
  const glm::dvec3 m = slope_to_normal(glm::dvec2(slope) + s);
  const glm::dvec3 o(wo);
  const double cos_om = glm::dot(o, m);
  if (!(cos_om > 0.0)) return std::nullopt;  // back-facing microfacet
  const glm::dvec3 i = 2.0 * cos_om * m - o;
  if (!(i.z > 0.0)) return std::nullopt;  // reflected below the base surface
  BsdfSample r;
  r.wi = glm::vec3(glm::normalize(i));
  if (r.wi.z <= 0.0f) return std::nullopt;
  const double d = D(m);
  r.pdf = float(d * m.z / (4.0 * cos_om));
  const GgxDistribution mf(alpha_x, alpha_y);
  r.f = fresnel_conductor(float(cos_om), eta, k) *
        float(d * double(mf.G(wo, r.wi)) / (4.0 * o.z * double(r.wi.z)));
  if (!(r.pdf > 0.0f)) return std::nullopt;
  return r;
}

}  // namespace glint
