// glint/snee/caustic_map.h — what caustic NEE knows after its precomputation
// (caustic_precompute.h): the casters, and per caustic light the boxes of the receiver
// points each caster triangle's reflection or refraction reaches, in a weighted BVH
// (caustic_bvh.h); and the rule that splits caustic paths between it and the path tracer.
//
// Ownership (docs/method.md §11, "Partition"): a path light → caster triangle c → receiver
// point p_v belongs to caustic NEE iff the light has a caustic BVH, p_v lies on a receiver
// (Material::is_receiver) inside the box of (light, c, lobe), the lobe being refraction iff
// the light and p_v are on opposite sides of c's base plane (conductors: both in front), and —
// for an environment map — the direction towards the light lies in its bright set
// (caustic_envmap.h). Caustic NEE samples exactly
// those paths; the path tracer gives them weight 0 in both of its techniques that make them
// (next event estimation at the caster point, and the emitter found after BSDF sampling
// there) and keeps every other path as it was. Both use owns() — the same predicate at the
// same vertices. For area lights the box test is refined by the light point the path leaves
// from (light_shifted_box.h).
#pragma once

#include <glint/core/alias_table.h>
#include <glint/snee/caster_set.h>
#include <glint/snee/caustic_mis.h>
#include <glint/snee/caustic_bvh.h>
#include <glint/snee/light_shifted_box.h>
#include <glint/snee/caustic_envmap.h>
#include <glint/snee/walter_bvh.h>
#include <glint/scene_io/snee_settings.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace glint {

struct CausticLight {
  uint32_t light = 0;          // index into Scene::lights()
  CausticBvh bvh;
  std::vector<int32_t> box_of; // per caster c: [2c] its reflection box, [2c+1] refraction (−1: none)
  float threshold = 0.0f;      // the pruning threshold T of this light (Eq. 18), ≥ 0
  // Area lights: the emitter triangles that face some point of the casters' bounding box
  // (the others cannot light a caster: the back of a sphere light, a panel facing away),
  // chosen ∝ area, and their total area. Light points are drawn from these alone
  // (sample_point), with area density 1 / facing_area.
  AliasTable facing_triangles;
  std::vector<uint32_t> facing_index;  // the mesh triangle of each entry
  float facing_area = 0.0f;
  glm::vec3 casters_lower{0.0f}, casters_upper{0.0f};  // the casters' bounding box
  // Area lights: per box (bvh.boxes() order) its footprint's motion with the light point
  // (light_shifted_box.h); empty for lights of one point or direction.
  std::vector<LightShiftedBox> shifted;
  // Whether box b can light p_v from the light point p_l (boxes of other lights: always).
  bool box_reaches(size_t b, glm::vec3 p_v, glm::vec3 p_l) const {
    return shifted.empty() || shifted[b].contains(p_v, p_l);
  }
  std::optional<AreaLightPoint> sample_point(const AreaLight& emitter, glm::vec2 u) const;
  // The area density sample_point draws the emitter point p (unit geometric normal n, the
  // triangle's winding) with: 1 / facing_area on a facing triangle, else 0.
  float point_pdf(glm::vec3 p, glm::vec3 n) const;
  // Environment maps: the bright directions, caustic NEE's share of the map (empty otherwise).
  EnvmapBrightSet envmap;
};

struct CausticPrecomputeStats {
  double seconds = 0.0;
  uint64_t rays = 0;              // precomputation rays traced (light → caster → receiver)
  uint64_t boxes = 0;
  uint64_t bvh_bytes = 0;
  uint64_t triangles_skipped = 0; // (light, caster) pairs below the activation threshold
  // Coverage: of independent test rays that reach a receiver, the share landing outside
  // their triangle's box (paths the path tracer then carries alone). < 0: not measured.
  double outside_share = -1.0;
  uint64_t coverage_rays = 0;
};

class CausticMap {
 public:
  CausticMap() = default;
  CausticMap(CasterSet casters, std::vector<CausticLight> lights, size_t scene_light_count,
             CausticPrecomputeStats stats);

  const CasterSet& casters() const { return m_casters; }
  const std::vector<CausticLight>& lights() const { return m_lights; }
  // The caustic light of scene light `light_index`, or null.
  const CausticLight* light(size_t light_index) const {
    const int32_t slot = light_index < m_slot.size() ? m_slot[light_index] : -1;
    return slot < 0 ? nullptr : &m_lights[static_cast<size_t>(slot)];
  }
  bool empty() const { return m_lights.empty(); }
  const CausticPrecomputeStats& stats() const { return m_stats; }
  // The Walter et al. 2009 hierarchy over the casters (SneePruning::Walter), or null.
  const WalterBvh* walter() const { return m_walter.size() > 0 ? &m_walter : nullptr; }
  void set_walter(WalterBvh walter) { m_walter = std::move(walter); }

  // Whether caustic NEE owns the path light_index → caster c → p_v, l the unit direction
  // from the caster point towards the light, p_l the light point (area lights: it must pass
  // the box's light-shifted test, CausticLight::box_reaches; others: unused). The lobe is refraction iff p_v and l lie on
  // opposite sides of c's base plane; a conductor is lit from the front of it only. p_v's
  // surface must be a receiver: the caller checks.
  bool owns(size_t light_index, int64_t c, glm::vec3 p_v, glm::vec3 l, glm::vec3 p_l) const {
    return owning_lobe(light_index, c, p_v, l, p_l) >= 0;
  }
  // Caster sampling's candidates at p_v for the caustic light cl (snee/caustic_mis.h): each
  // never-pruned (smooth) box holding p_v, f(caster, refracted, solid angle); returns the sum
  // of the solid angles, Ω (0 when cl is not an area light's).
  template <class F>
  double for_each_caster_sampling_candidate(const CausticLight& cl, glm::vec3 p_v, F&& f) const {
    if (cl.facing_area <= 0.0f) return 0.0;
    double total = 0.0;
    cl.bvh.for_each_unprunable(p_v, [&](uint32_t b) {
      const CausticBox& box = cl.bvh.boxes()[b];
      const double omega = caster_solid_angle(m_casters.triangle(box.triangle), p_v);
      if (!(omega > 0.0)) return;
      total += omega;
      f(box.triangle, box.refracted, omega);
    });
    return total;
  }
  double caster_sampling_solid_angle(const CausticLight& cl, glm::vec3 p_v) const {
    return for_each_caster_sampling_candidate(cl, p_v, [](uint32_t, bool, double) {});
  }

  // The lobe of an owned path: 1 refraction, 0 reflection; −1 when caustic NEE does not own it.
  int owning_lobe(size_t light_index, int64_t c, glm::vec3 p_v, glm::vec3 l, glm::vec3 p_l) const {
    if (c < 0) return -1;
    const CausticLight* cl = light(light_index);
    if (!cl) return -1;
    if (!cl->envmap.empty() && !cl->envmap.contains(l)) return -1;  // a dim envmap direction
    const CasterTriangle& tri = m_casters.triangle(static_cast<uint32_t>(c));
    const float side_v = glm::dot(p_v - tri.p[0], tri.frame.n), side_l = glm::dot(l, tri.frame.n);
    const bool refract = side_v * side_l < 0.0f;
    if (!m_casters.is_dielectric(static_cast<uint32_t>(c)) && !(side_l > 0.0f && side_v > 0.0f)) return -1;
    const int32_t b = cl->box_of[2 * size_t(c) + (refract ? 1 : 0)];
    if (b < 0 || !cl->bvh.boxes()[static_cast<size_t>(b)].contains(p_v)) return -1;
    if (!cl->box_reaches(static_cast<size_t>(b), p_v, p_l)) return -1;
    return refract ? 1 : 0;
  }

 private:
  CasterSet m_casters;
  std::vector<CausticLight> m_lights;
  std::vector<int32_t> m_slot;  // per scene light: index into m_lights or −1
  CausticPrecomputeStats m_stats;
  WalterBvh m_walter;
};

}  // namespace glint
