// src/render/light_extents.cpp — the lights' extents seen from a point (light_extents.h).
#include <glint/render/light_extents.h>

#include <algorithm>
#include <cmath>

namespace glint {

double LightExtents::min_solid_angle(glm::vec3 p) const {
  double omega = std::numeric_limits<double>::infinity();
  for (const glm::vec4& s : finite) {
    const double d2 = glm::dot(glm::vec3(s) - p, glm::vec3(s) - p), r2 = double(s.w) * s.w;
    // The cone of the bounding sphere: 2π(1 − cos θ), sin²θ = r²/d².
    const double cone = d2 <= r2 ? 4.0 * kPi : 2.0 * kPi * r2 / d2 / (1.0 + std::sqrt(1.0 - r2 / d2));
    omega = std::min(omega, cone);
  }
  return omega;
}

LightExtents LightExtents::of(const std::vector<Light>& lights) {
  LightExtents e;
  for (const Light& light : lights) {
    if (const auto* area = std::get_if<AreaLight>(&light)) {
      if (area->sphere) {
        e.finite.emplace_back(area->sphere_centre, area->sphere_radius);
        continue;
      }
      glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
      for (const glm::vec3& v : area->mesh->positions) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
      }
      e.finite.emplace_back(0.5f * (lo + hi), 0.5f * glm::length(hi - lo));
    } else if (!std::holds_alternative<ConstantLight>(light) && !std::holds_alternative<EnvmapLight>(light)) {
      e.has_delta = true;  // point, spot, directional
    }
  }
  return e;
}

}  // namespace glint
