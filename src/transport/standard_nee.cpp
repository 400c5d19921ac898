// src/transport/standard_nee.cpp — NEE + MIS (Veach 1997 §9.2, one sample per technique).
#include <glint/transport/standard_nee.h>

namespace glint {

bool light_visible(const Scene& scene, glm::vec3 p, glm::vec3 ng, const LightSample& ls) {
  Ray ray;
  ray.o = offset_ray_origin(p, ng, ls.wi);
  ray.d = ls.wi;
  if (ls.first_hit_mesh != Hit::kInvalidId) {
    Hit hit;
    return scene.intersect(ray, &hit) && hit.mesh_id == ls.first_hit_mesh;
  }
  // Stop short of the light point (relative ε): the emitter itself must not occlude.
  ray.tmax = std::isfinite(ls.dist) ? ls.dist * (1.0f - 1e-4f) : std::numeric_limits<float>::infinity();
  return !scene.occluded(ray);
}

glm::vec3 StandardNee::sample_light(const Scene& scene, size_t index, float pmf,
                                    const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                                    const PrevVertex& prev, glm::vec2 u2, PathSampler& sampler,
                                    uint64_t* rays) const {
  const Light& light = scene.lights()[index];
  const std::optional<LightSample> ls = light_sample_li(light, LightSampleContext{si.p}, u2);
  if (!ls || !(ls->pdf > 0.0f) || pmf <= 0.0f) return glm::vec3(0.0f);
  if (m_mode == DirectMode::BsdfOnly && !ls->is_delta) return glm::vec3(0.0f);
  if (ls->Li.x <= 0.0f && ls->Li.y <= 0.0f && ls->Li.z <= 0.0f) return glm::vec3(0.0f);
  glm::vec3 f;
  float bsdf_pdf = -1.0f;  // < 0: ask bsdf.pdf below
  if (bsdf.black) {
    return glm::vec3(0.0f);
  } else if (bsdf.glint) {
    const glm::vec2 r2 = sampler.next2d();
    const glm::dvec3 residual_u(sampler.next1d(), r2.x, r2.y);
    // Which technique takes which emitter at a glint vertex: light_alone() (glint_bsdf.h,
    // "Light sampling and MIS"). Smooth glints leave infinite emitters to BSDF sampling
    // (light sampling a near-mirror under an environment is hopeless).
    const bool infinite = !std::isfinite(ls->dist) && !ls->is_delta;
    if (m_mode == DirectMode::Mis && bsdf.glint->is_smooth() && infinite) return glm::vec3(0.0f);
    const GlintBsdf& glint = *bsdf.glint;
    if (ls->is_delta || m_mode != DirectMode::Mis || glint.light_alone(infinite) || glint.samples_pixel()) {
      // The filtered BSDF with h~ linearized over the footprint (DESIGN §6, Eq. 24): the
      // light is a point (or direction) the footprint sees under varying half vectors. At a
      // first hit this is the pixel footprint, which filters the whole pixel (weight 1). A
      // glint dielectric takes lights on either side (wi through the surface: refraction,
      // the generalized half vector); light_visible offsets the shadow ray to wi's side.
      // With a pixel footprint BSDF sampling draws the same pixel integral (glint_bsdf.h,
      // samples_pixel): an environment combines the two by MIS.
      const DirectionSource from_prev{prev.p, false};
      const DirectionSource from_light{si.p + ls->wi * ls->dist, !std::isfinite(ls->dist)};
      f = glint.eval_linearized(si.wo, ls->wi, from_prev, from_light, residual_u).f * glint.linearized_weight();
      if (glint.samples_pixel() && infinite) bsdf_pdf = glint.pdf_mis_infinite(si.wo, ls->wi);
    } else {
      // Combined with BSDF sampling by MIS: the same integrand BSDF sampling estimates (h
      // fixed over the footprint). Weights that partition two different integrands (fixed
      // and linearized h) bias the sum towards the linearized one where BSDF sampling is
      // weak: measured +13% at α = 0.005. The two integrands differ by the far-field error,
      // and the fixed one filters a highlight by only half the pixel filter (glint_bsdf.h).
      // It is filtered by the hit's own footprint: weighted by w(x) (glint_bsdf.h).
      const GlintEval e = bsdf.glint->eval(si.wo, ls->wi, residual_u);
      f = e.f * bsdf.glint->fixed_h_weight();
      bsdf_pdf = std::isfinite(ls->dist) ? e.pdf_mis : bsdf.glint->pdf_mis_infinite(si.wo, ls->wi);
    }
  } else {
    f = bsdf.eval(si.wo, ls->wi);
  }
  f *= std::abs(glm::dot(ls->wi, bsdf.frame.n));
  if (f.x <= 0.0f && f.y <= 0.0f && f.z <= 0.0f) return glm::vec3(0.0f);
  ++*rays;
  if (!light_visible(scene, si.p, si.ng, *ls)) return glm::vec3(0.0f);
  const float p_light = pmf * ls->pdf;
  float w = 1.0f;
  const bool glint_alone = bsdf.glint && bsdf.glint->light_alone(!std::isfinite(ls->dist));
  if (!ls->is_delta && m_mode == DirectMode::Mis && !glint_alone)
    w = mis(p_light, bsdf_pdf >= 0.0f ? bsdf_pdf : bsdf.pdf(si.wo, ls->wi));
  return f * ls->Li * (w / p_light);
}

glm::vec3 StandardNee::direct(const Scene& scene, const SurfaceInteraction& si,
                              const ShadingBsdf& bsdf, const PrevVertex& prev,
                              PathSampler& sampler, uint64_t* rays) const {
  const size_t n = scene.lights().size();
  if (n == 0) return glm::vec3(0.0f);
  // A first hit's light points follow the pixel's samples (PathSampler::light2d).
  auto light_u = [&] { return prev.is_camera ? sampler.light2d() : sampler.next2d(); };
  if (n <= kAllLightsMax) {
    glm::vec3 L(0.0f);
    for (size_t i = 0; i < n; ++i) L += sample_light(scene, i, 1.0f, si, bsdf, prev, light_u(), sampler, rays);
    return L;
  }
  const float u_light = sampler.next1d();
  const glm::vec2 u2 = light_u();
  float pmf = 0.0f;
  const size_t index = scene.light_sampler().sample(u_light, &pmf);
  return sample_light(scene, index, pmf, si, bsdf, prev, u2, sampler, rays);
}

float StandardNee::selection_pmf(const Scene& scene, size_t index) {
  return scene.lights().size() <= kAllLightsMax ? 1.0f : scene.light_sampler().pmf(index);
}

float StandardNee::emission_weight(const Scene& scene, const PrevVertex& prev, int light_index,
                                   glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const {
  if (prev.is_delta) return 1.0f;
  if (prev.glint && m_mode == DirectMode::Mis) {
    // Emitters light sampling took alone (see sample_light), and the infinite ones a smooth
    // glint leaves to BSDF sampling alone.
    const bool infinite = light_is_infinite(scene.lights()[static_cast<size_t>(light_index)]);
    if (prev.glint->is_smooth()) return infinite ? 1.0f : 0.0f;
    if (prev.glint->light_alone(infinite)) return 0.0f;
  }
  switch (m_mode) {
    case DirectMode::BsdfOnly: return 1.0f;
    case DirectMode::LightOnly: return 0.0f;
    case DirectMode::Mis: break;
  }
  const Light& light = scene.lights()[static_cast<size_t>(light_index)];
  const float pdf_light = selection_pmf(scene, static_cast<size_t>(light_index)) *
                          light_pdf_li(light, LightSampleContext{prev.p}, dir, p_light, n_light);
  return mis(light_is_infinite(light) ? prev.pdf_towards_infinite(dir) : prev.pdf_towards(dir), pdf_light);
}

}  // namespace glint
