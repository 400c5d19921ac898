// glint/transport/path_tracer.h — unidirectional path tracing: the core loop, a template
// over the light-transport strategy (strategy.h). It knows no BSDF or light kind beyond
// ShadingBsdf's interface: strategies add techniques without touching it.
//
// Path length follows Mitsuba's max_depth: a path of k segments from the camera has depth
// k; emitters seen directly have depth 1, direct lighting depth 2. max_depth = −1 is
// unbounded; Russian roulette starts at depth rr_depth (Mitsuba: survival probability
// min(max(β)·η², 0.95), η the relative IOR crossed so far).
#pragma once

#include <glint/render/scene.h>
#include <glint/transport/sampler.h>
#include <glint/transport/strategy.h>

#include <glint/core/inline_optional.h>

#include <cstdint>
#include <type_traits>

namespace glint {

struct PathSettings {
  int max_depth = -1;
  int rr_depth = 5;
  bool hide_emitters = false;
  // Ray-differential spread (radians per pixel step) after a non-specular bounce: the
  // conservative widening of widen_differentials (ray_differentials.h).
  float rough_spread = 0.1f;

  static PathSettings from_desc(const IntegratorDesc& d) {
    PathSettings s;
    s.max_depth = static_cast<int>(d.max_depth);
    s.rr_depth = static_cast<int>(d.rr_depth);
    s.hide_emitters = d.hide_emitters;
    return s;
  }
};

// The ray spawned from si along the unit direction wi, with differentials propagated
// through a specular reflection/refraction or widened after a rough/diffuse bounce.
// origin_offset: where the ray leaves from, relative to si.p (BsdfSample::origin_offset).
RayDifferential spawn_ray(const RayDifferential& incident, const SurfaceInteraction& si,
                          const glm::vec3& shading_n, glm::vec3 wi, bool is_delta,
                          bool is_transmission, float eta, float rough_spread,
                          glm::vec3 origin_offset = glm::vec3(0.0f));

// The normal a specular sample scattered about, to propagate its differentials: the
// generalized half vector of wo + eta·wi (Walter et al. 2007 Eq. 16; eta = BsdfSample::eta,
// 1 for reflection) — a caster's tilted facet, not its base normal (slope_lobe.h) —
// turned to the side of ns, the normal whose derivatives (SurfaceInteraction::dndu, dndv)
// go with it; ns itself where the half vector vanishes.
glm::vec3 specular_normal(glm::vec3 wo, glm::vec3 wi, float eta, glm::vec3 ns);

// Converts to what f returns: InlineOptional<T>::emplace(ReturnedBy{f}) builds f's result
// in the optional's storage (guaranteed copy elision), where emplace(f()) would copy it.
template <class F>
struct ReturnedBy {
  F f;
  operator std::invoke_result_t<F&>() { return f(); }
};
// Spelled out: clang before 17 does not deduce an aggregate's template arguments (P1816).
template <class F>
ReturnedBy(F) -> ReturnedBy<F>;

// Radiance along the camera ray `rd` (world units: W/(m² sr)). *rays is incremented by the
// number of rays traced (camera + continuation + shadow).
// pixel: the camera sample behind the first hit, handed to its material (Material::at; a
// glint material's pixel footprint and filter weight, BsdfSample::filter_weight).
template <LightTransportStrategy Strategy>
glm::vec3 trace_path(const Scene& scene, const Strategy& strategy, const PathSettings& settings,
                     RayDifferential rd, PathSampler& sampler, uint64_t* rays,
                     const PixelSample& pixel = {}) {
  glm::vec3 L(0.0f), beta(1.0f);
  float eta_scale = 1.0f;
  PrevVertex prev;  // the camera: emission found by the first ray has weight 1
  prev.p = rd.ray.o;
  prev.is_camera = true;
  // Two BSDF slots, alternating by depth: the previous vertex's BSDF stays alive while the
  // next ray's emission is weighted (a glint vertex's MIS density is computed lazily).
  // Constructed in place (ReturnedBy): a ShadingBsdf with a glint BSDF is ~13 KB, which
  // neither a path nor a vertex should have to clear or copy.
  InlineOptional<ShadingBsdf> slots[2];
  for (int depth = 1;; ++depth) {
    ++*rays;
    SurfaceInteraction si;
    if (!scene.intersect(rd, &si)) {
      if (depth == 1 && settings.hide_emitters) break;
      for (uint32_t li : scene.infinite_lights()) {
        const Light& light = scene.lights()[li];
        const glm::vec3 dir = glm::normalize(rd.ray.d);
        const glm::vec3 Le = light_Le(light, dir);
        if (Le.x <= 0.0f && Le.y <= 0.0f && Le.z <= 0.0f) continue;
        L += beta * Le *
             strategy.emission_weight(scene, prev, static_cast<int>(li), dir, glm::vec3(0.0f),
                                      glm::vec3(0.0f));
      }
      break;
    }
    // Emission of an area light hit by this ray.
    const int light_index = scene.light_of(si.mesh_id);
    if (light_index >= 0 && !(depth == 1 && settings.hide_emitters)) {
      const auto& area = std::get<AreaLight>(scene.lights()[static_cast<size_t>(light_index)]);
      const glm::vec3 Le = area_light_L(area, si.ng, si.wo);
      if (Le.x > 0.0f || Le.y > 0.0f || Le.z > 0.0f)
        L += beta * Le * strategy.emission_weight(scene, prev, light_index, -si.wo, si.p, si.ng);
    }
    if (settings.max_depth >= 0 && depth >= settings.max_depth) break;

    // The material's per-hit uniforms: at a first hit from the pixel's low-discrepancy
    // points (PathSampler::lattice2d).
    const glm::vec2 u_hit = depth == 1 ? sampler.lattice2d() : sampler.next2d();
    const ShadingBsdf& bsdf = slots[depth & 1].emplace(ReturnedBy{[&] {
      return scene.material_of(si.mesh_id).at(si, u_hit, depth == 1 ? &pixel : nullptr);
    }});
    if (bsdf.black) break;
    if (!bsdf.is_delta()) L += beta * strategy.direct(scene, si, bsdf, prev, sampler, rays);
    // The next ray could only find emission (its vertex is past max_depth): pointless when
    // nothing emits where a ray can reach (point and directional lights only).
    if (settings.max_depth >= 0 && depth + 1 >= settings.max_depth && !scene.has_hittable_emitters()) break;

    const float u_lobe = sampler.next1d();
    const glm::vec2 u2 = sampler.next2d();
    const glm::vec2 u2b = sampler.next2d();
    const float u_lobe2 = bsdf.sample_uniform_count() > 5 ? sampler.next1d() : 0.5f;
    const std::optional<BsdfSample> bs = bsdf.sample(si.wo, u_lobe, u2, u2b, u_lobe2);
    if (!bs || !(bs->pdf > 0.0f)) break;
    beta *= bs->f * (std::abs(glm::dot(bs->wi, bsdf.frame.n)) / bs->pdf);
    beta *= bs->filter_weight;
    if (bs->is_transmission) eta_scale *= sqr(bs->eta);
    if (!(beta.x > 0.0f || beta.y > 0.0f || beta.z > 0.0f)) break;
    if (!std::isfinite(beta.x + beta.y + beta.z)) break;  // guard: a NaN never reaches the film

    if (depth >= settings.rr_depth) {
      const float q = std::min(std::max(beta.x, std::max(beta.y, beta.z)) * eta_scale, 0.95f);
      if (sampler.next1d() >= q) break;
      beta /= q;
    }
    prev = PrevVertex::after_sample(si, *bs, depth, prev, &bsdf);
    // A sample may leave from another point than si.p (BsdfSample::origin_offset).
    const glm::vec3 n = bs->is_delta ? specular_normal(si.wo, bs->wi, bs->eta, si.ns) : bsdf.frame.n;
    rd = spawn_ray(rd, si, n, bs->wi, bs->is_delta, bs->is_transmission, bs->eta,
                   settings.rough_spread, bs->origin_offset);
  }
  return L;
}

}  // namespace glint
