// glint/snee/light_shifted_box.h — where one caster triangle's caustic lands for ONE point of
// an area light (docs/method.md §11, "Light-shifted boxes").
//
// A caustic box holds the receiver points a triangle's light reaches from the WHOLE light: for
// a distant sphere light (a sun of 1°) it is mostly the blur of the light's disk, several times
// the footprint of one light point, and a receiver point falls inside many more boxes than can
// light it from the point caustic NEE drew. To first order the footprint moves with the light
// point: p_v ≈ r + M (p_l − l̄), r in a small residual box. M and the residual box are fitted to
// the precomputation's rays (least squares), and the test "p_v − M (p_l − l̄) in the residual box"
// joins the ownership rule (caustic_map.h): a path light point p_l → triangle → p_v is caustic
// NEE's only if it passes, a deterministic function of the path that the path tracer
// evaluates alike. Like the boxes themselves, the fit affects which technique carries a path,
// never the expectation.
#pragma once

#include <glint/core/math.h>

#include <cstddef>
#include <limits>

namespace glint {

struct LightShiftedBox {
  glm::mat3 shift{0.0f};       // M: the landing point's motion per unit motion of the light point
  glm::vec3 light_mean{0.0f};  // l̄
  glm::vec3 lower{-std::numeric_limits<float>::infinity()};  // the residual box (unbounded: no test)
  glm::vec3 upper{std::numeric_limits<float>::infinity()};

  bool contains(glm::vec3 p_v, glm::vec3 p_l) const {
    const glm::vec3 r = p_v - shift * (p_l - light_mean);
    return r.x >= lower.x && r.y >= lower.y && r.z >= lower.z && r.x <= upper.x && r.y <= upper.y && r.z <= upper.z;
  }
};

// The fit to n rays (light point, landing point): M = C_vl (C_ll + λI)⁻¹ over the centred
// points (λ a 1e-6 fraction of C_ll's trace: a flat light's normal direction has no spread),
// the residuals' box padded by margin × its diagonal + eps, like the boxes. Fewer than 16 rays,
// or a fit that is not finite: no residual test (the box alone decides).
LightShiftedBox fit_light_shifted_box(const glm::vec3* light_points, const glm::vec3* hits, size_t n, float margin,
                                      float eps);

}  // namespace glint
