// glint/transport/standard_nee.h — next event estimation with one light sample per light
// (or per vertex, for many lights), combined with BSDF sampling by multiple importance
// sampling (Veach 1997, §9). The light-transport strategy for every BSDF that evaluates in
// closed form; its light selection and shading are the parts other strategies reuse.
#pragma once

#include <glint/render/lights.h>
#include <glint/render/scene.h>
#include <glint/transport/sampler.h>
#include <glint/transport/strategy.h>

#include <cstdint>
#include <optional>

namespace glint {

enum class MisHeuristic { Balance, Power };

// Which techniques are combined: both with MIS (the default), or one alone — light
// sampling only (BSDF-sampled rays count no emission from lights NEE can sample) or BSDF
// sampling only (NEE only for delta lights, which BSDF rays never hit).
enum class DirectMode { Mis, LightOnly, BsdfOnly };

class StandardNee {
 public:
  explicit StandardNee(DirectMode mode = DirectMode::Mis,
                       MisHeuristic heuristic = MisHeuristic::Power)
      : m_mode(mode), m_heuristic(heuristic) {}

  // Scenes with at most kAllLightsMax lights: one sample of every light (no selection
  // noise: a point light next to a directional one would otherwise be picked rarely).
  // More lights: one light chosen ∝ power. One shadow ray per sample; MIS weight
  // w = h(pdf_light, pdf_mis), pdf_light including the selection probability.
  static constexpr size_t kAllLightsMax = 4;

  glm::vec3 direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                   const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const;
  float emission_weight(const Scene& scene, const PrevVertex& prev, int light_index,
                        glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const;
  // The MIS weight direct() gives the visible sample ls of light `light_index` at si.
  float light_weight(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf, const PrevVertex&,
                     int light_index, const LightSample& ls) const {
    return combined_weight(ls, selection_pmf(scene, static_cast<size_t>(light_index)), true,
                           [&] { return bsdf.pdf(si.wo, ls.wi); });
  }

  DirectMode mode() const { return m_mode; }
  // Probability that direct() samples light `index` (1 when every light is sampled).
  static float selection_pmf(const Scene& scene, size_t index);

  // ---- parts of direct(), for strategies built on this one ----
  // Sums per_light(index, pmf, u2) over the lights direct() samples at si: every light
  // (pmf 1), or one chosen ∝ power. u2: the light sample's two uniforms (at a first hit
  // PathSampler::light2d's low-discrepancy points).
  template <class PerLight>
  static glm::vec3 sum_over_lights(const Scene& scene, const PrevVertex& prev, PathSampler& sampler,
                                   PerLight&& per_light);
  // The sample of light `index` that direct() shades: nullopt when it cannot contribute
  // (zero density or radiance, or a non-delta light under DirectMode::BsdfOnly).
  std::optional<LightSample> sample_light(const Scene& scene, size_t index, float pmf,
                                          const SurfaceInteraction& si, glm::vec2 u2) const;
  // The light sample's contribution f |cos θi| Li w / pdf_light, f the BSDF value (no cosine)
  // for ls.wi, after its shadow ray (counted in *rays). With `combine` and DirectMode::Mis
  // a non-delta light gets the MIS weight against BSDF sampling's density pdf_mis(), asked
  // only when the light is visible; without `combine`, light sampling takes it alone.
  template <class PdfMis>
  glm::vec3 shade(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                  const LightSample& ls, float pmf, glm::vec3 f, bool combine, PdfMis&& pdf_mis,
                  uint64_t* rays) const;
  // The weight shade() gives a visible sample ls: 1 for delta lights, without `combine`
  // or outside DirectMode::Mis; else the heuristic of pmf·ls.pdf against pdf_mis().
  template <class PdfMis>
  float combined_weight(const LightSample& ls, float pmf, bool combine, PdfMis&& pdf_mis) const {
    if (ls.is_delta || m_mode != DirectMode::Mis || !combine) return 1.0f;
    return mis(pmf * ls.pdf, pdf_mis());
  }
  float mis(float pf, float pg) const {
    return m_heuristic == MisHeuristic::Power ? power_heuristic(pf, pg) : balance_heuristic(pf, pg);
  }

 private:
  DirectMode m_mode;
  MisHeuristic m_heuristic;
};

// Whether the segment from the surface point p (unit geometric normal ng) along unit wi
// reaches the light sample ls unblocked (a segment test, or for cone-sampled sphere lights
// the first hit must be the light's mesh).
bool light_visible(const Scene& scene, glm::vec3 p, glm::vec3 ng, const LightSample& ls);

template <class PerLight>
glm::vec3 StandardNee::sum_over_lights(const Scene& scene, const PrevVertex& prev, PathSampler& sampler,
                                       PerLight&& per_light) {
  const size_t n = scene.lights().size();
  if (n == 0) return glm::vec3(0.0f);
  auto light_u = [&] { return prev.is_camera ? sampler.light2d() : sampler.next2d(); };
  if (n <= kAllLightsMax) {
    glm::vec3 L(0.0f);
    for (size_t i = 0; i < n; ++i) L += per_light(i, 1.0f, light_u());
    return L;
  }
  const float u_light = sampler.next1d();
  const glm::vec2 u2 = light_u();
  float pmf = 0.0f;
  const size_t index = scene.light_sampler().sample(u_light, &pmf);
  return per_light(index, pmf, u2);
}

template <class PdfMis>
glm::vec3 StandardNee::shade(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                             const LightSample& ls, float pmf, glm::vec3 f, bool combine,
                             PdfMis&& pdf_mis, uint64_t* rays) const {
  f *= std::abs(glm::dot(ls.wi, bsdf.frame.n));
  if (f.x <= 0.0f && f.y <= 0.0f && f.z <= 0.0f) return glm::vec3(0.0f);
  ++*rays;
  if (!light_visible(scene, si.p, si.ng, ls)) return glm::vec3(0.0f);
  return f * ls.Li * (combined_weight(ls, pmf, combine, pdf_mis) / (pmf * ls.pdf));
}

static_assert(LightTransportStrategy<StandardNee>);

}  // namespace glint
