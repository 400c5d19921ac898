// src/transport/glint_nee.cpp — light sampling at glint vertices (glint_nee.h).
#include <glint/transport/glint_nee.h>

namespace glint {

glm::vec3 GlintNee::direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                           const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const {
  if (!bsdf.glint) return m_standard.direct(scene, si, bsdf, prev, sampler, rays);
  return StandardNee::sum_over_lights(scene, prev, sampler, [&](size_t index, float pmf, glm::vec2 u2) {
    const std::optional<LightSample> ls = m_standard.sample_light(scene, index, pmf, si, u2);
    if (!ls || bsdf.black) return glm::vec3(0.0f);
    return shade_glint(scene, si, bsdf, prev, *ls, pmf, sampler, rays);
  });
}

GlintNee::LightTerm GlintNee::light_term(const SurfaceInteraction& si, const GlintBsdf& glint,
                                         const PrevVertex& prev, const LightSample& ls,
                                         glm::dvec3 residual_u) const {
  const DirectMode mode = m_standard.mode();
  const bool infinite = !std::isfinite(ls.dist) && !ls.is_delta;
  LightTerm t;
  // Smooth glints leave infinite emitters to BSDF sampling (glint_nee.h).
  t.none = mode == DirectMode::Mis && glint.is_smooth() && infinite;
  if (t.none) return t;
  if (ls.is_delta || mode != DirectMode::Mis || glint.light_alone(infinite) || glint.samples_pixel()) {
    // The filtered BSDF with h~ linearized over the footprint (Eq. 24): the light is a point
    // (or a direction) that the footprint sees under varying half vectors. With a pixel
    // footprint it filters the whole pixel (weight 1). A glint dielectric takes lights on
    // either side (wi through the surface: refraction, the generalized half vector).
    const DirectionSource from_prev{prev.p, false};
    const DirectionSource from_light{si.p + ls.wi * ls.dist, !std::isfinite(ls.dist)};
    t.f = glint.eval_linearized(si.wo, ls.wi, from_prev, from_light, residual_u).f * glint.linearized_weight();
    if (glint.samples_pixel() && infinite) t.pdf_mis = glint.pdf_mis_infinite(si.wo, ls.wi);
  } else {
    // Combined with BSDF sampling by MIS: the integrand BSDF sampling estimates (h fixed
    // over the footprint; weights that partition two different integrands would be
    // biased), filtered by the hit's own footprint and so weighted by w(x).
    const GlintEval e = glint.eval(si.wo, ls.wi, residual_u);
    t.f = e.f * glint.fixed_h_weight();
    t.pdf_mis = std::isfinite(ls.dist) ? e.pdf_mis : glint.pdf_mis_infinite(si.wo, ls.wi);
  }
  t.combine = !glint.light_alone(!std::isfinite(ls.dist));
  return t;
}

glm::vec3 GlintNee::shade_glint(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                                const PrevVertex& prev, const LightSample& ls, float pmf,
                                PathSampler& sampler, uint64_t* rays) const {
  const glm::vec2 r2 = sampler.next2d();
  const glm::dvec3 residual_u(sampler.next1d(), r2.x, r2.y);
  const LightTerm t = light_term(si, *bsdf.glint, prev, ls, residual_u);
  if (t.none) return glm::vec3(0.0f);
  return m_standard.shade(scene, si, bsdf, ls, pmf, t.f, t.combine,
                          [&] { return t.mis_density(bsdf, si.wo, ls.wi); }, rays);
}

float GlintNee::light_weight(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                             const PrevVertex& prev, int light_index, const LightSample& ls) const {
  if (!bsdf.glint) return m_standard.light_weight(scene, si, bsdf, prev, light_index, ls);
  // The weight does not depend on the residual's uniforms (glint_bsdf.h: MIS densities use
  // P̄'s deterministic part).
  const LightTerm t = light_term(si, *bsdf.glint, prev, ls, glm::dvec3(0.5));
  if (t.none) return 0.0f;
  return m_standard.combined_weight(ls, StandardNee::selection_pmf(scene, static_cast<size_t>(light_index)), t.combine,
                                    [&] { return t.mis_density(bsdf, si.wo, ls.wi); });
}

float GlintNee::emission_weight(const Scene& scene, const PrevVertex& prev, int light_index,
                                glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const {
  const GlintBsdf* glint = prev.bsdf && prev.bsdf->glint ? &*prev.bsdf->glint : nullptr;
  if (glint && !prev.is_delta && m_standard.mode() == DirectMode::Mis) {
    // Emitters light sampling takes alone, and the infinite ones a smooth glint leaves to
    // BSDF sampling alone (glint_nee.h).
    const bool infinite = light_is_infinite(scene.lights()[static_cast<size_t>(light_index)]);
    if (glint->is_smooth()) return infinite ? 1.0f : 0.0f;
    if (glint->light_alone(infinite)) return 0.0f;
  }
  return m_standard.emission_weight(scene, prev, light_index, dir, p_light, n_light);
}

}  // namespace glint
