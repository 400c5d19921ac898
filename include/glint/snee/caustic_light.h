// glint/snee/caustic_light.h — the light end of a caustic path, as the precomputation and the
// receiver estimator both see it: a point (point, spot, a point drawn on an area light) or a
// direction at infinity (directional, a direction drawn in an environment map's bright set,
// snee/caustic_envmap.h), and the light term L_l / p_l of Eq. 17 it brings to a caster point
// (docs/method.md §11).
#pragma once

#include <glint/render/lights.h>
#include <glint/snee/specular_triangle.h>

#include <optional>

namespace glint {

struct CausticLightPoint {
  LightEnd end;
  glm::vec3 n{0.0f};      // area lights: the point's emitting normal
  float pdf_area = 0.0f;  // area lights: its area density
  float pdf_dir = 0.0f;   // environment maps: the solid-angle density of end.dir
  bool ok = false;        // false: no light end (an area light without a point, an infinite light)
};

// The light end of `light`; area lights need the point drawn on them (area_point).
// Environment maps get theirs from EnvmapBrightSet::light_point.
CausticLightPoint caustic_light_point(const Light& light, const std::optional<AreaLightPoint>& area_point);

// L_l / p_l at the caster point p_s (RGB): I/r² for a point light (spot: times its falloff),
// the irradiance for a directional light, L_e |n_l·l| / (r² pdf_area) for an area light's
// point (0 from its back), L_env(l) / pdf_dir for an environment map's direction. *l: the
// unit direction p_s → light, *dist: its distance (∞ at infinity).
glm::vec3 caustic_light_term(const Light& light, const CausticLightPoint& lp, glm::vec3 p_s, glm::vec3* l,
                             float* dist);

}  // namespace glint
