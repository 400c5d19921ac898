// glint/transport/standard_nee.h — next event estimation with one light sample per vertex,
// combined with BSDF sampling by multiple importance sampling (Veach 1997, §9).
#pragma once

#include <glint/render/scene.h>
#include <glint/transport/sampler.h>
#include <glint/transport/strategy.h>

namespace glint {

class StandardNee {
 public:
  explicit StandardNee(DirectMode mode = DirectMode::Mis,
                       MisHeuristic heuristic = MisHeuristic::Power)
      : m_mode(mode), m_heuristic(heuristic) {}

  // Scenes with at most kAllLightsMax lights: one sample of every light (no selection
  // noise: a point light next to a directional one would otherwise be picked rarely).
  // More lights: one light chosen ∝ power. One shadow ray per sample; MIS weight
  // w = h(p_light, p_bsdf), p_light including the selection probability.
  static constexpr size_t kAllLightsMax = 4;
  // Glint materials are evaluated with the half vector linearized over the footprint
  // (GlintBsdf::eval_linearized: from prev.p and the light point), their MIS weights from
  // the deterministic part of the filtered density.
  glm::vec3 direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                   const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const;
  float emission_weight(const Scene& scene, const PrevVertex& prev, int light_index,
                        glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const;

  DirectMode mode() const { return m_mode; }
  // Probability that direct() samples light `index` (1 when every light is sampled).
  static float selection_pmf(const Scene& scene, size_t index);

 private:
  glm::vec3 sample_light(const Scene& scene, size_t index, float pmf, const SurfaceInteraction& si,
                         const ShadingBsdf& bsdf, const PrevVertex& prev, glm::vec2 u2,
                         PathSampler& sampler, uint64_t* rays) const;
  float mis(float pf, float pg) const {
    return m_heuristic == MisHeuristic::Power ? power_heuristic(pf, pg) : balance_heuristic(pf, pg);
  }
  DirectMode m_mode;
  MisHeuristic m_heuristic;
};

// Whether the segment from the surface point p (unit geometric normal ng) along unit wi
// reaches the light sample ls unblocked (a segment test, or for cone-sampled sphere lights
// the first hit must be the light's mesh).
bool light_visible(const Scene& scene, glm::vec3 p, glm::vec3 ng, const LightSample& ls);

}  // namespace glint
