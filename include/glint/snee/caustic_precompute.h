// glint/snee/caustic_precompute.h — the per-light precomputation of caustic NEE (paper
// §4.2–4.4; docs/method.md §11, "Precomputation").
//
// For every caustic light (point, spot, area, directional, environment map) and every caster
// triangle, rays from the light to uniformly distributed points of the triangle (area lights:
// a uniform point of the light per ray; directional lights: parallel rays; environment maps:
// a direction of the bright set per ray, caustic_envmap.h), unblocked, are reflected —
// and for dielectrics refracted — at a microfacet normal (smooth: the interpolated mean
// normal; rough: one drawn from the slope-translated lobe) and traced to their first hit.
// Hits on receivers (Material::is_receiver) make the box of that (triangle, lobe); a ray that
// lands on another surface is not a caustic path. The box is padded (SneeSettings::box_margin)
// and carries the expected irradiance: the flux its rays carry over the area of its largest
// face. Selective activation drops pairs below SneeSettings::activation (not delta lights).
// Constant lights have no caustic boxes (no region of theirs is brighter than the rest):
// their caustics stay with the path tracer, as do an environment map's outside its bright set.
//
// Parallel over triangles on oneTBB, deterministic for SneeSettings::seed. Coverage: after
// the boxes are made, an eighth as many independent rays per (triangle, lobe) count how
// many receiver hits fall outside their box (CausticPrecomputeStats::outside_share).
#pragma once

#include <glint/render/scene.h>
#include <glint/snee/caustic_map.h>
#include <glint/scene_io/snee_settings.h>

#include <functional>
#include <vector>

namespace glint {

// casts: per scene mesh, whether it casts caustics (empty: every caster mesh).
// progress(fraction) is called from worker threads (serialise yourself).
CausticMap precompute_caustics(const Scene& scene, const SneeSettings& settings,
                               const std::vector<bool>& casts = {},
                               const std::function<void(double)>& progress = {});

// Whether caustic NEE handles a light of this kind (point, spot, area, directional, envmap).
bool is_caustic_light(const Light& light);

}  // namespace glint
