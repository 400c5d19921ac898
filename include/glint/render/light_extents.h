// glint/render/light_extents.h — how wide a scene's lights look from a point: what a glint
// vertex asks to decide whether filtering the map can beat plain normal mapping there
// (GlintBsdf::choose).
#pragma once

#include <glint/core/math.h>
#include <glint/render/lights.h>

#include <limits>
#include <vector>

namespace glint {

struct LightExtents {
  // A point, spot or directional light: light a filtered footprint always resolves better
  // than plain normal mapping. Environment maps (their sun included) do not count: light
  // sampling takes them by point samples of the map, as plain normal mapping does, and the
  // filtered footprint removes none of that noise (docs/results.md, "The equal-time grid").
  bool has_delta = false;
  std::vector<glm::vec4> finite;  // area lights' bounding spheres: centre, radius

  // The smallest solid angle at p of the finite lights' bounding spheres (4π inside one),
  // ∞ without finite lights. Constant environments are as wide as can be: they add nothing.
  double min_solid_angle(glm::vec3 p) const;
  static LightExtents of(const std::vector<Light>& lights);
};

}  // namespace glint
