// src/render/rough_plastic.cpp — Mitsuba's rough plastic (see the header for the model).
#include <glint/render/rough_plastic.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>
#include <glint/render/microfacet.h>
#include <glint/render/plastic.h>
#include <glint/core/sampling.h>

namespace glint {

namespace {

float mean3(glm::vec3 v) { return (v.x + v.y + v.z) / 3.0f; }

constexpr int kGrid = 64;  // visible-normal samples per axis of the table integrals

// ∫ over the normals visible from w (cos θ = mu, φ = 0) of what `term`(wm) returns: the
// visible-normal density is the sampler's unit square, so a midpoint rule over it.
template <class Term>
double over_visible_normals(float alpha, float mu, Term&& term) {
  mu = std::clamp(mu, 1e-4f, 1.0f);
  const glm::vec3 w(std::sqrt(std::max(0.0f, 1.0f - mu * mu)), 0.0f, mu);
  const GgxDistribution mf(alpha, alpha);
  double sum = 0.0;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const glm::vec2 u((float(i) + 0.5f) / float(kGrid), (float(j) + 0.5f) / float(kGrid));
      sum += term(mf, w, mf.sample_visible_normal(w, u));
    }
  return sum / (kGrid * kGrid);
}

}  // namespace

double RoughPlasticTables::reflectance(float alpha, float eta, float mu) {
  // The reflection lobe's f cos θi / D_w(wm) = F G2 / G1(w) (Walter et al. 2007 Eq. 20 with
  // the Jacobian 1 / (4 |w·wm|), Heitz 2014 Eq. 38).
  return over_visible_normals(alpha, mu, [&](const GgxDistribution& mf, glm::vec3 w, glm::vec3 wm) {
    const glm::vec3 wr = reflect_dir(w, wm);
    if (wr.z <= 0.0f) return 0.0;
    return double(fresnel_dielectric(glm::dot(w, wm), eta)) * mf.G(w, wr) / mf.G1(w);
  });
}

double RoughPlasticTables::transmittance_of(float alpha, float eta, float mu) {
  // The refraction lobe's energy (without the radiance factor 1/η²) per visible normal:
  // (1 − F) G2 / G1(w) (Walter et al. 2007 Eqs. 21, 17).
  return over_visible_normals(alpha, mu, [&](const GgxDistribution& mf, glm::vec3 w, glm::vec3 wm) {
    const float F = fresnel_dielectric(glm::dot(w, wm), eta);
    float etap = 1.0f;
    const auto wt = refract_dir(w, wm, eta, &etap);
    if (!wt || wt->z >= 0.0f) return 0.0;
    return double(1.0f - F) * mf.G(w, *wt) / mf.G1(w);
  });
}

RoughPlasticTables RoughPlasticTables::compute(float alpha, float eta) {
  RoughPlasticTables t;
  t.alpha = alpha;
  t.eta = eta;
  for (int k = 0; k < kResolution; ++k)
    t.transmittance[size_t(k)] = float(transmittance_of(alpha, eta, float(k) / float(kResolution - 1)));
  // R_int = 1 − 2 ∫0^1 T(μ; 1/η) μ dμ: what does not leave the coating from inside (the
  // inside seen as an interface of relative IOR 1/η) goes back to the base, masking included.
  constexpr int kMu = 128;
  double escape = 0.0;
  for (int k = 0; k < kMu; ++k) {
    const float mu = (float(k) + 0.5f) / float(kMu);
    escape += 2.0 * transmittance_of(alpha, 1.0f / eta, mu) * mu;
  }
  t.internal_reflectance = float(1.0 - escape / kMu);
  return t;
}

float RoughPlasticTables::transmittance_at(float mu) const {
  const float x = std::clamp(mu, 0.0f, 1.0f) * float(kResolution - 1);
  const int i = std::min(int(x), kResolution - 2);
  const float a = x - float(i);
  return (1.0f - a) * transmittance[size_t(i)] + a * transmittance[size_t(i) + 1];
}

RoughPlastic RoughPlastic::make(glm::vec3 diffuse, glm::vec3 specular, bool nonlinear,
                                const RoughPlasticTables* tables, glm::vec3 diffuse_mean,
                                glm::vec3 specular_mean) {
  RoughPlastic p;
  p.diffuse = diffuse;
  p.specular = specular;
  p.alpha = tables->alpha;
  p.eta = tables->eta;
  p.nonlinear = nonlinear;
  p.tables = tables;
  const float d = mean3(diffuse_mean), s = mean3(specular_mean);
  p.specular_weight = d + s > 0.0f ? s / (d + s) : 0.5f;
  return p;
}

float RoughPlastic::specular_probability(float cos_o) const {
  const float t = tables->transmittance_at(cos_o);
  const float ps = (1.0f - t) * specular_weight, pd = t * (1.0f - specular_weight);
  return ps + pd > 0.0f ? ps / (ps + pd) : 0.0f;
}

glm::vec3 RoughPlastic::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return glm::vec3(0.0f);
  glm::vec3 f = plastic_diffuse_scale(diffuse, tables->internal_reflectance, nonlinear) *
                (tables->transmittance_at(wo.z) * tables->transmittance_at(wi.z) / (kPiF * eta * eta));
  const glm::vec3 h = wo + wi;
  if (glm::dot(h, h) > 0.0f) {
    const glm::vec3 wm = glm::normalize(h);
    const GgxDistribution mf(alpha, alpha);
    const float F = fresnel_dielectric(glm::dot(wo, wm), eta);
    f += specular * (mf.D(wm) * mf.G(wo, wi) * F / (4.0f * wo.z * wi.z));
  }
  return f;
}

float RoughPlastic::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const float p_spec = specular_probability(wo.z);
  float p = (1.0f - p_spec) * pdf_cosine_hemisphere(wi);
  const glm::vec3 h = wo + wi;
  if (glm::dot(h, h) > 0.0f) {
    const glm::vec3 wm = glm::normalize(h);
    const GgxDistribution mf(alpha, alpha);
    // Jacobian of the reflection map, 1 / (4 |wo·wm|) (Walter et al. 2007 Eq. 14).
    p += p_spec * mf.pdf_visible_normal(wo, wm) / (4.0f * std::abs(glm::dot(wo, wm)));
  }
  return p;
}

std::optional<BsdfSample> RoughPlastic::sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const {
  if (wo.z <= 0.0f) return std::nullopt;
  BsdfSample s;
  if (u_lobe < specular_probability(wo.z)) {
    const GgxDistribution mf(alpha, alpha);
    s.wi = reflect_dir(wo, mf.sample_visible_normal(wo, u2));
  } else {
    s.wi = sample_cosine_hemisphere(u2);
  }
  if (s.wi.z <= 0.0f) return std::nullopt;
  s.pdf = pdf(wo, s.wi);
  if (!(s.pdf > 0.0f)) return std::nullopt;
  s.f = eval(wo, s.wi);
  return s;
}

}  // namespace glint
