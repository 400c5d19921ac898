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
                                    glm::vec2 u2, uint64_t* rays) const {
  const Light& light = scene.lights()[index];
  const std::optional<LightSample> ls = light_sample_li(light, LightSampleContext{si.p}, u2);
  if (!ls || !(ls->pdf > 0.0f) || pmf <= 0.0f) return glm::vec3(0.0f);
  if (m_mode == DirectMode::BsdfOnly && !ls->is_delta) return glm::vec3(0.0f);
  const glm::vec3 f = bsdf.eval(si.wo, ls->wi) * std::abs(glm::dot(ls->wi, bsdf.frame.n));
  if (f.x <= 0.0f && f.y <= 0.0f && f.z <= 0.0f) return glm::vec3(0.0f);
  if (ls->Li.x <= 0.0f && ls->Li.y <= 0.0f && ls->Li.z <= 0.0f) return glm::vec3(0.0f);
  ++*rays;
  if (!light_visible(scene, si.p, si.ng, *ls)) return glm::vec3(0.0f);
  const float p_light = pmf * ls->pdf;
  float w = 1.0f;
  if (!ls->is_delta && m_mode == DirectMode::Mis) w = mis(p_light, bsdf.pdf(si.wo, ls->wi));
  return f * ls->Li * (w / p_light);
}

glm::vec3 StandardNee::direct(const Scene& scene, const SurfaceInteraction& si,
                              const ShadingBsdf& bsdf, PathSampler& sampler,
                              uint64_t* rays) const {
  const size_t n = scene.lights().size();
  if (n == 0) return glm::vec3(0.0f);
  if (n <= kAllLightsMax) {
    glm::vec3 L(0.0f);
    for (size_t i = 0; i < n; ++i) L += sample_light(scene, i, 1.0f, si, bsdf, sampler.next2d(), rays);
    return L;
  }
  const float u_light = sampler.next1d();
  const glm::vec2 u2 = sampler.next2d();
  float pmf = 0.0f;
  const size_t index = scene.light_sampler().sample(u_light, &pmf);
  return sample_light(scene, index, pmf, si, bsdf, u2, rays);
}

float StandardNee::selection_pmf(const Scene& scene, size_t index) {
  return scene.lights().size() <= kAllLightsMax ? 1.0f : scene.light_sampler().pmf(index);
}

float StandardNee::emission_weight(const Scene& scene, const PrevVertex& prev, int light_index,
                                   glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const {
  if (prev.is_delta) return 1.0f;
  switch (m_mode) {
    case DirectMode::BsdfOnly: return 1.0f;
    case DirectMode::LightOnly: return 0.0f;
    case DirectMode::Mis: break;
  }
  const Light& light = scene.lights()[static_cast<size_t>(light_index)];
  const float pdf_light = selection_pmf(scene, static_cast<size_t>(light_index)) *
                          light_pdf_li(light, LightSampleContext{prev.p}, dir, p_light, n_light);
  return mis(prev.bsdf_pdf, pdf_light);
}

}  // namespace glint
