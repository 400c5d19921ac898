// glint/transport/caustic_nee.h — caustic next event estimation (specular NEE, paper §4):
// a light-transport strategy layered on another (the standard or the glint one) that adds
// the light reaching receiver points through one caster triangle and takes those paths from
// the path tracer (docs/method.md §11).
//
// At a receiver vertex p_v (Material::is_receiver, at a depth where the path tracer could
// make the path: d + 2 ≤ max_depth) it adds caustic_radiance (Eq. 17) — after a
// non-specular bounce only with probability SneeSettings::indirect_probability, weighted by
// its inverse. At a caster vertex
// reached from a receiver it does the base strategy's next event estimation except for the
// light samples caustic NEE owns (CausticMap::owns at the receiver point before it), and
// emission_weight gives the emitter found after BSDF sampling at a caster weight 0 when
// caustic NEE owns that path — or, through a smooth caster from an area light, the balance
// heuristic's share w_bsdf (snee/caustic_mis.h), caustic NEE keeping w_snee and its caster
// sampling (a second technique at the receiver, caustic_radiance) w_caster. Every other vertex
// and path is the base strategy's. The weights of each path therefore still sum to 1: w_snee +
// w_caster in caustic NEE, w_bsdf and 0 in the two path-tracing techniques for owned paths
// (w_snee = 1 but for smooth casters under area lights), the base strategy's own weights for
// the rest.
#pragma once

#include <glint/snee/caustic_map.h>
#include <glint/snee/caustic_mis.h>
#include <glint/scene_io/snee_settings.h>
#include <glint/transport/standard_nee.h>
#include <glint/transport/strategy.h>

#include <cstdint>

namespace glint {

// Per-query counts (benchmarks).
struct CausticQueryStats {
  uint64_t queries = 0;       // (receiver point, caustic light) pairs
  uint64_t nodes = 0;         // BVH nodes whose bounds were tested
  uint64_t candidates = 0;    // boxes the pruned range query reached
  uint64_t pieces = 0;        // (sub-)triangles estimated
  uint64_t samples = 0;       // points sampled (one per query with a candidate)
};

// The light arriving at the receiver point si through one caster triangle, for every light
// with caustic boxes: one light point, the range query of its BVH at si.p with stochastic
// pruning (each box reached with probability Q); each reached smooth triangle subdivided
// (§4.6) and its pieces estimated (ĉ, snee/specular_triangle.h), each rough one weighted by
// rough_caster_proxy; one picked with p ∝ weight/Q by weighted reservoir sampling (a rough
// triangle then subdivided and one piece picked ∝ ĉ: p_Δ the product), one point sampled in
// it, both visibility segments traced, weighted by
//     f_v |v·n_v| · τ(p_s) · L_l / (p_s · p_Δ · Q)                               (Eq. 17)
// (smooth casters: τ/p_s is the linearised value X). Under an area light the smooth casters
// whose boxes hold p_v are also sampled by their solid angle (caster sampling,
// snee/caustic_mis.h), and both samples are MIS-weighted with BSDF sampling at p_v. Without
// the path throughput. An environment map's light point is a direction of its bright set (snee/caustic_envmap.h).
glm::vec3 caustic_radiance(const Scene& scene, const CausticMap& map, const SneeSettings& settings,
                           const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                           PathSampler& sampler, uint64_t* rays, CausticQueryStats* stats = nullptr);

template <LightTransportStrategy Base>
class CausticNee {
 public:
  // standard: the next event estimation the base strategy does at caster vertices (casters
  // are never glint vertices). max_depth: the path tracer's (−1: unbounded).
  CausticNee(const Base& base, const StandardNee& standard, const CausticMap& map,
             const SneeSettings& settings, int max_depth)
      : m_base(base), m_standard(standard), m_map(map), m_settings(settings), m_max_depth(max_depth) {}

  glm::vec3 direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                   const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const {
    const int64_t c = m_map.casters().index_of(si.mesh_id, si.prim_id);
    glm::vec3 L = c >= 0 && from_receiver(scene, prev) ? direct_at_caster(scene, si, bsdf, prev, c, sampler, rays)
                                                        : m_base.direct(scene, si, bsdf, prev, sampler, rays);
    const int depth = prev.depth + 1;
    if (scene.material_of(si.mesh_id).is_receiver() && (m_max_depth < 0 || depth + 2 <= m_max_depth)) {
      // After a non-specular bounce, a query with probability p, weighted 1/p (SneeSettings).
      const float p = prev.is_delta ? 1.0f : m_settings.indirect_probability;
      if (p >= 1.0f || sampler.next1d() < p)
        L += caustic_radiance(scene, m_map, m_settings, si, bsdf, sampler, rays) / p;
    }
    return L;
  }

  float emission_weight(const Scene& scene, const PrevVertex& prev, int light_index, glm::vec3 dir,
                        glm::vec3 p_light, glm::vec3 n_light) const {
    // prev is the caster point p_s; the vertex before it, p_before, the receiver p_v.
    if (!prev.is_camera && prev.depth >= 2 && prev.mesh_before != Hit::kInvalidId &&
        scene.material_of(prev.mesh_before).is_receiver()) {
      const int64_t c = m_map.casters().index_of(prev.mesh_id, prev.prim_id);
      const int lobe = m_map.owning_lobe(static_cast<size_t>(light_index), c, prev.p_before, dir, p_light);
      if (lobe >= 0) return owned_emission_weight(scene, prev, static_cast<size_t>(light_index),
                                                  static_cast<uint32_t>(c), lobe == 1, p_light, n_light);
    }
    return m_base.emission_weight(scene, prev, light_index, dir, p_light, n_light);
  }

  float light_weight(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                     const PrevVertex& prev, int light_index, const LightSample& ls) const {
    const int64_t c = m_map.casters().index_of(si.mesh_id, si.prim_id);
    if (c >= 0 && from_receiver(scene, prev)) {
      // direct_at_caster: the samples caustic NEE owns are its own.
      if (m_map.owns(static_cast<size_t>(light_index), c, prev.p, ls.wi, si.p + ls.wi * ls.dist)) return 0.0f;
      return m_standard.light_weight(scene, si, bsdf, prev, light_index, ls);
    }
    return m_base.light_weight(scene, si, bsdf, prev, light_index, ls);
  }

 private:
  static bool from_receiver(const Scene& scene, const PrevVertex& prev) {
    return !prev.is_camera && scene.material_of(prev.mesh_id).is_receiver();
  }
  // An owned path's weight in BSDF sampling: 0, except through a smooth caster from an area
  // light, shared with caustic NEE and caster sampling by caustic_smooth_weights
  // (snee/caustic_mis.h); the caster vertex is a Dirac one, where the base strategy's weight is 1.
  float owned_emission_weight(const Scene& scene, const PrevVertex& prev, size_t light_index, uint32_t c,
                              bool refract, glm::vec3 p_light, glm::vec3 n_light) const {
    const CasterLobe& lobe = m_map.casters().lobe(c, refract);
    const CausticLight* cl = m_map.light(light_index);
    if (!lobe.is_smooth() || !cl || !std::holds_alternative<AreaLight>(scene.lights()[light_index])) return 0.0f;
    const double omega = m_map.caster_sampling_solid_angle(*cl, prev.p_before);
    return caustic_smooth_weights(m_map.casters().triangle(c), lobe, prev.p_before, prev.p, p_light, n_light,
                                  cl->point_pdf(p_light, n_light), prev.pdf_before,
                                  float(caster_sampling_pdf(m_map.casters().triangle(c), prev.p_before, prev.p, omega)))
        .bsdf;
  }
  // StandardNee::direct without the light samples caustic NEE owns.
  glm::vec3 direct_at_caster(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                             const PrevVertex& prev, int64_t c, PathSampler& sampler, uint64_t* rays) const {
    return StandardNee::sum_over_lights(scene, prev, sampler, [&](size_t index, float pmf, glm::vec2 u2) {
      const std::optional<LightSample> ls = m_standard.sample_light(scene, index, pmf, si, u2);
      if (!ls || bsdf.black) return glm::vec3(0.0f);
      if (m_map.owns(index, c, prev.p, ls->wi, si.p + ls->wi * ls->dist)) return glm::vec3(0.0f);
      return m_standard.shade(scene, si, bsdf, *ls, pmf, bsdf.eval(si.wo, ls->wi), true,
                              [&] { return bsdf.pdf(si.wo, ls->wi); }, rays);
    });
  }

  Base m_base;
  StandardNee m_standard;
  const CausticMap& m_map;
  SneeSettings m_settings;
  int m_max_depth;
};

}  // namespace glint
