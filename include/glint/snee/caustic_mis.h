// glint/snee/caustic_mis.h — how caustic NEE and BSDF sampling at the receiver share the
// paths through a SMOOTH caster from an area light (docs/method.md §11, "Partition").
//
// Both techniques make such a path light point p_l → caster point p_s → receiver p_v:
// caustic NEE draws p_l on the light (area density p_A) and solves for p_s; the path tracer
// draws ω_v at p_v from the receiver's BSDF (solid-angle density p_bsdf), reflects or
// refracts at p_s and hits the light. In the measure of ω_v caustic NEE's density is
//     p_snee = p_A · |dA_l / dω_v|           (caster_light_jacobian, snee/specular_triangle.h)
// and the path is shared by the balance heuristic over these two densities,
//     w_snee = p_snee / (p_snee + p_bsdf),     w_bsdf = 1 − w_snee.
// The weight leaves out caustic NEE's choice of the triangle (p_Δ · Q, random through the
// stochastic pruning): any deterministic function of the path that both techniques evaluate
// alike keeps the sum at 1, and this one is what matters where it matters — at a caustic fold
// |dA_l/dω_v| → 0 and caustic NEE's value f·W·L_e/p_snee diverges, while the weighted value
// f·W·L_e/(p_snee + p_bsdf) stays below the path tracer's own f·W·L_e/p_bsdf.
// Point, spot and directional lights (the path tracer cannot hit them) and rough casters
// (their paths leave the caster by NEE, which caustic NEE replaces) keep w_snee = 1.
#pragma once

#include <glint/snee/specular_triangle.h>

#include <cmath>

namespace glint {

// w_snee for the path p_v → p_s on caster triangle `tri` (its smooth lobe `lobe`) → the area
// light point p_l (unit normal n_l) that caustic NEE draws with area density light_pdf, the
// receiver drawing the direction p_v → p_s with solid-angle density receiver_pdf.
inline float caustic_smooth_weight(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v, glm::vec3 p_s,
                                   glm::vec3 p_l, glm::vec3 n_l, float light_pdf, float receiver_pdf) {
  if (!(receiver_pdf > 0.0f)) return 1.0f;
  LightEnd end;
  end.p = p_l;
  const double p_snee = double(light_pdf) * caster_light_jacobian(tri, lobe, p_v, p_s, end, n_l);
  if (!(p_snee > 0.0)) return 0.0f;
  if (!std::isfinite(p_snee)) return 1.0f;
  return static_cast<float>(p_snee / (p_snee + double(receiver_pdf)));
}

}  // namespace glint
