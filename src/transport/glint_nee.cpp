// src/transport/glint_nee.cpp — light sampling at glint vertices (glint_nee.h).
#include <glint/transport/glint_nee.h>

#include <algorithm>

namespace glint {

glm::vec3 GlintNee::direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                           const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const {
  if (!bsdf.glint) return m_standard.direct(scene, si, bsdf, prev, sampler, rays);
  return StandardNee::sum_over_lights(scene, prev, sampler, [&](size_t index, float pmf, glm::vec2 u2) {
    const std::optional<LightSample> ls = m_standard.sample_light(scene, index, pmf, si, u2);
    if (!ls || bsdf.black) return glm::vec3(0.0f);
    return shade_glint(scene, si, bsdf, prev, scene.lights()[index], *ls, pmf, sampler, rays);
  });
}

std::optional<GlintBsdf::WholeLight> GlintNee::whole_light(const GlintBsdf& glint, glm::vec3 wo, glm::vec3 wo_source,
                                                           const Light& light) {
  const AreaLight* area = std::get_if<AreaLight>(&light);
  if (!area) return std::nullopt;
  const DirectionSource from{wo_source, false};
  if (area->sphere) return glint.sphere_light_region(wo, from, area->sphere_centre, area->sphere_radius);
  if (area->parallelogram)
    return glint.parallelogram_light_region(wo, from, area->parallelogram_centre, area->parallelogram_a,
                                            area->parallelogram_b, area->parallelogram_normal);
  return std::nullopt;
}

GlintNee::ProxyShare GlintNee::proxy_share(float pdf_light, float pdf_proxy) const {
  ProxyShare s;
  // pdf_proxy = 0: q = 1 (min returns its first argument for a NaN second).
  s.q = std::min(1.0f, pdf_light / (kLightCost * pdf_proxy));
  s.w_light = m_standard.mis(s.q * pdf_light, pdf_proxy);
  s.w_bsdf = m_standard.mis(pdf_proxy, s.q * pdf_light);
  return s;
}

GlintNee::Share GlintNee::share(const GlintBsdf& glint, const LightSample& ls) const {
  const bool infinite = !std::isfinite(ls.dist);
  if (ls.is_delta || m_standard.mode() != DirectMode::Mis || glint.light_alone(infinite)) return Share::LightAlone;
  if (glint.bsdf_alone(infinite)) return Share::BsdfAlone;
  return infinite ? Share::ProxyMis : Share::QueryMis;
}

GlintNee::LightTerm GlintNee::light_term(Share how, const SurfaceInteraction& si, const GlintBsdf& glint,
                                         const PrevVertex& prev, const LightSample& ls,
                                         glm::dvec3 residual_u) const {
  LightTerm t;
  if (how == Share::LightAlone || glint.samples_pixel()) {
    // The filtered BSDF with h~ linearized over the footprint (Eq. 24): the light is a point
    // (or a direction) that the footprint sees under varying half vectors. With a pixel
    // footprint it filters the whole pixel (weight 1). A glint dielectric takes lights on
    // either side (wi through the surface: refraction, the generalized half vector).
    const DirectionSource from_prev{prev.p, false};
    const DirectionSource from_light{si.p + ls.wi * ls.dist, !std::isfinite(ls.dist)};
    t.f = glint.eval_linearized(si.wo, ls.wi, from_prev, from_light, residual_u).f * glint.linearized_weight();
  } else {
    // Combined with BSDF sampling by MIS: the integrand BSDF sampling estimates (h fixed
    // over the footprint; weights that partition two different integrands would be
    // biased), filtered by the hit's own footprint and so weighted by w(x).
    const GlintEval e = glint.eval(si.wo, ls.wi, residual_u);
    t.f = e.f * glint.fixed_h_weight();
    t.pdf_query = e.pdf_mis;
  }
  return t;
}

glm::vec3 GlintNee::shade_glint(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                                const PrevVertex& prev, const Light& light, const LightSample& ls, float pmf,
                                PathSampler& sampler, uint64_t* rays) const {
  const GlintBsdf& glint = *bsdf.glint;
  const Share how = share(glint, ls);
  if (how == Share::BsdfAlone) return glm::vec3(0.0f);
  if (const std::optional<GlintBsdf::WholeLight> whole = whole_light(glint, si.wo, prev.p, light)) {
    // The whole light at once (GlintBsdf::eval_whole_light), its visibility from the light
    // point ls.
    const glm::vec2 lobe_u = sampler.next2d();
    sampler.next1d();  // the residual's third uniform, unused: keep the sample streams aligned
    const glm::vec3 f = glint.eval_whole_light(*whole, glm::dvec2(lobe_u)).f * glint.linearized_weight();
    if (f.x <= 0.0f && f.y <= 0.0f && f.z <= 0.0f) return glm::vec3(0.0f);
    ++*rays;
    if (!light_visible(scene, si.p, si.ng, ls)) return glm::vec3(0.0f);
    return f * std::get<AreaLight>(light).radiance / pmf;
  }
  ProxyShare proxy;
  if (how == Share::ProxyMis) {
    // The weight is known before the query: evaluate with probability q (glint_nee.h).
    proxy = light_proxy_share(glint, si, ls, pmf);
    if (!(sampler.next1d() < proxy.q)) return glm::vec3(0.0f);
  }
  const glm::vec2 r2 = sampler.next2d();
  const glm::dvec3 residual_u(sampler.next1d(), r2.x, r2.y);
  const LightTerm t = light_term(how, si, glint, prev, ls, residual_u);
  if (how == Share::ProxyMis)
    return m_standard.shade(scene, si, bsdf, ls, pmf, t.f, false, [] { return 0.0f; }, rays) *
           (proxy.w_light / proxy.q);
  return m_standard.shade(scene, si, bsdf, ls, pmf, t.f, how == Share::QueryMis, [&] { return t.pdf_query; }, rays);
}

float GlintNee::light_weight(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                             const PrevVertex& prev, int light_index, const LightSample& ls) const {
  if (!bsdf.glint) return m_standard.light_weight(scene, si, bsdf, prev, light_index, ls);
  const GlintBsdf& glint = *bsdf.glint;
  const float pmf = StandardNee::selection_pmf(scene, static_cast<size_t>(light_index));
  if (whole_light(glint, si.wo, prev.p, scene.lights()[static_cast<size_t>(light_index)])) return 1.0f;
  switch (share(glint, ls)) {
    case Share::LightAlone: return 1.0f;
    case Share::BsdfAlone: return 0.0f;
    case Share::ProxyMis: return light_proxy_share(glint, si, ls, pmf).w_light;
    case Share::QueryMis: break;
  }
  // The weight does not depend on the residual's uniforms (glint_bsdf.h: MIS densities use
  // P̄'s deterministic part).
  const LightTerm t = light_term(Share::QueryMis, si, glint, prev, ls, glm::dvec3(0.5));
  return m_standard.combined_weight(ls, pmf, true, [&] { return t.pdf_query; });
}

float GlintNee::emission_weight(const Scene& scene, const PrevVertex& prev, int light_index,
                                glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const {
  const GlintBsdf* glint = prev.bsdf && prev.bsdf->glint ? &*prev.bsdf->glint : nullptr;
  if (glint && !prev.is_delta && m_standard.mode() == DirectMode::Mis) {
    const Light& light = scene.lights()[static_cast<size_t>(light_index)];
    const bool infinite = light_is_infinite(light);
    if (glint->bsdf_alone(infinite)) return 1.0f;
    if (whole_light(*glint, prev.wo, prev.p_before, light)) return 0.0f;
    if (glint->light_alone(infinite)) return 0.0f;
    if (infinite) {
      const float pdf_light = StandardNee::selection_pmf(scene, static_cast<size_t>(light_index)) *
                              light_pdf_li(light, LightSampleContext{prev.p}, dir, p_light, n_light);
      return proxy_share(pdf_light, glint->pdf_mis_proxy(prev.wo, dir)).w_bsdf;
    }
  }
  return m_standard.emission_weight(scene, prev, light_index, dir, p_light, n_light);
}

}  // namespace glint
