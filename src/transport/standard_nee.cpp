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

std::optional<LightSample> StandardNee::sample_light(const Scene& scene, size_t index, float pmf,
                                                     const SurfaceInteraction& si, glm::vec2 u2) const {
  const Light& light = scene.lights()[index];
  std::optional<LightSample> ls = light_sample_li(light, LightSampleContext{si.p}, u2);
  if (!ls || !(ls->pdf > 0.0f) || pmf <= 0.0f) return std::nullopt;
  if (m_mode == DirectMode::BsdfOnly && !ls->is_delta) return std::nullopt;
  if (ls->Li.x <= 0.0f && ls->Li.y <= 0.0f && ls->Li.z <= 0.0f) return std::nullopt;
  return ls;
}

glm::vec3 StandardNee::direct(const Scene& scene, const SurfaceInteraction& si,
                              const ShadingBsdf& bsdf, const PrevVertex& prev,
                              PathSampler& sampler, uint64_t* rays) const {
  return sum_over_lights(scene, prev, sampler, [&](size_t index, float pmf, glm::vec2 u2) {
    const std::optional<LightSample> ls = sample_light(scene, index, pmf, si, u2);
    if (!ls || bsdf.black) return glm::vec3(0.0f);
    return shade(scene, si, bsdf, *ls, pmf, bsdf.eval(si.wo, ls->wi), true,
                 [&] { return bsdf.pdf(si.wo, ls->wi); }, rays);
  });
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
  return mis(light_is_infinite(light) ? prev.pdf_mis_infinite(dir) : prev.pdf_mis(dir), pdf_light);
}

}  // namespace glint
