// glint/scene_io/snee_settings.h — the parameters of caustic NEE (specular next event
// estimation, paper §4), as the `path` integrator's scene parameters and `glint render
// --snee` set them (docs/scene-format.md, "Integrator").
#pragma once

#include <cstdint>

namespace glint {

// Which candidates a receiver point evaluates: the boxes its range query reaches with
// stochastic pruning (paper §4.5, Eq. 18), or every caster triangle that the position /
// normal-cone hierarchy of Walter et al. 2009 cannot rule out (the baseline).
enum class SneePruning { Stochastic, Walter };

struct SneeSettings {
  bool enabled = true;               // `snee`: false = the plain path tracer for caustics
  SneePruning pruning = SneePruning::Stochastic;
  // T of Eq. 18 as a multiple of the light's mean caustic irradiance over the region its boxes cover
  // (`snee_threshold`); 0: no pruning (every box containing p_v is a candidate). Larger T
  // prunes more and adds noise ∝ √(T · E) where a box of irradiance E is pruned.
  float prune_threshold = 0.1f;
  // Selective activation (`snee_activation`): a (light, caster) pair whose plain
  // path-tracing sample value (≈ emitted radiance × the lobe's mean Fresnel weight) is below
  // this is left to the path tracer; delta lights are always kept. 0: every pair.
  float activation = 0.0f;
  // The probability of a caustic query at a receiver reached after a non-specular bounce
  // (`snee_indirect`; 1 at receivers seen from the camera through specular vertices only):
  // a diffuse bounce blurs the caustics it sees, the query's cost stays. Queries skipped
  // this way are made up for by weighting the others 1/p (a Russian roulette on the query),
  // so the expectation is unchanged.
  float indirect_probability = 0.25f;
  // Environment maps (`snee_env_fraction`): a texel whose luminance is at least this
  // fraction of the map's brightest is bright; the bright texels' directions (with the ring
  // of cells their bilinear reconstruction reaches) are caustic NEE's light, the rest of the
  // sphere stays with the path tracer (snee/caustic_envmap.h). In [0, 1]; 0: every direction
  // with radiance.
  float env_fraction = 0.01f;
  int rays_smooth = 500;             // precomputation rays per smooth caster triangle
  int rays_rough = 2000;             // … per rough one (sampling microfacet normals)
  // Subdivision (paper §4.6): a triangle closer than N × its size to p_v or the light point
  // is split in four, recursively, at most max_subdivision levels.
  float subdivision = 10.0f;
  int max_subdivision = 20;
  // Boxes are padded by this fraction of their diagonal (plus a scene-scale ε): the rays
  // only sample the caustic's footprint.
  float box_margin = 0.05f;
  uint64_t seed = 0;                 // precomputation randomness (deterministic for a seed)
};

}  // namespace glint
