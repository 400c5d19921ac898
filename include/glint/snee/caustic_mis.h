// glint/snee/caustic_mis.h — how the three techniques that make a path through a SMOOTH caster
// from an area light share it (docs/method.md §11, "Smooth casters under area lights").
//
// Each makes the path light point p_l → caster point p_s → receiver p_v:
//   caustic NEE draws p_l on the light (area density p_A) and solves for p_s;
//   caster sampling draws a caster triangle among the smooth ones whose box holds p_v, ∝ its
//     solid angle Ω_i from p_v (of their sum Ω), and a uniform point p_s in it, then follows
//     the specular bounce to the light;
//   the path tracer draws ω_v at p_v from the receiver's BSDF (solid-angle density p_bsdf),
//     bounces at p_s and hits the light.
// In the measure of the direction ω_v leaving p_v their densities are
//     p_snee = p_A · |dA_l / dω_v|       (caster_light_jacobian, snee/specular_triangle.h)
//     p_caster = (Ω_i / Ω) · |p_s − p_v|² / (A_i |cos θ_s|)      (caster_sampling_pdf)
//     p_bsdf
// and the path is shared by the balance heuristic over the three. The weights leave out
// caustic NEE's choice of the triangle (random under the stochastic pruning): any deterministic
// function of the path that all three evaluate alike keeps the sum at 1. What matters is a
// caustic fold: |dA_l/dω_v| → 0 there and caustic NEE's value f·W·L_e/p_snee diverges, while
// the weighted value f·W·L_e/(p_snee + p_caster + p_bsdf) stays below f·W·L_e/p_caster, about
// f·W·L_e·Ω — where the fold focuses the light most, caster sampling hits the light most often. Point, spot and directional lights
// (the path tracer cannot hit them) and rough casters (their paths leave the caster by NEE,
// which caustic NEE replaces) keep w_snee = 1.
#pragma once

#include <glint/snee/specular_triangle.h>

#include <cmath>

namespace glint {

struct CausticSmoothWeights {
  float snee = 1.0f, caster = 0.0f, bsdf = 0.0f;  // sum 1
};

// The weights of the path p_v → p_s on caster triangle `tri` (its smooth lobe `lobe`) → the
// area light point p_l (unit normal n_l): caustic NEE draws p_l with area density light_pdf,
// the receiver the direction p_v → p_s with solid-angle density receiver_pdf, caster sampling
// with caster_pdf (caster_sampling_pdf; 0: not available).
inline CausticSmoothWeights caustic_smooth_weights(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                                                   glm::vec3 p_s, glm::vec3 p_l, glm::vec3 n_l, float light_pdf,
                                                   float receiver_pdf, float caster_pdf) {
  const double p_bsdf = receiver_pdf > 0.0f ? double(receiver_pdf) : 0.0;
  const double p_caster = caster_pdf > 0.0f && std::isfinite(caster_pdf) ? double(caster_pdf) : 0.0;
  if (p_bsdf + p_caster == 0.0) return {};
  LightEnd end;
  end.p = p_l;
  const double p_snee = double(light_pdf) * caster_light_jacobian(tri, lobe, p_v, p_s, end, n_l);
  if (!std::isfinite(p_snee)) return {};
  const double p_s_ = p_snee > 0.0 ? p_snee : 0.0;
  const double sum = p_s_ + p_caster + p_bsdf;
  CausticSmoothWeights w;
  w.snee = static_cast<float>(p_s_ / sum);
  w.caster = static_cast<float>(p_caster / sum);
  w.bsdf = std::max(0.0f, 1.0f - w.snee - w.caster);
  return w;
}

// The solid angle of caster triangle `tri` from p_v as caster sampling weighs it: its area
// times the cosine at its centroid over the squared distance (steradians; not clamped — a
// weight, not a measure).
inline double caster_solid_angle(const CasterTriangle& tri, glm::vec3 p_v) {
  const glm::vec3 c = (tri.p[0] + tri.p[1] + tri.p[2]) / 3.0f;
  const glm::vec3 d = c - p_v;
  const double r2 = double(glm::dot(d, d));
  if (!(r2 > 0.0)) return 0.0;
  return double(tri.area()) * std::abs(double(glm::dot(d, tri.frame.n))) / (r2 * std::sqrt(r2));
}

// Caster sampling's density of the direction p_v → p_s (p_s on tri), solid angle: tri chosen
// with probability Ω_i/Ω (Ω_i = caster_solid_angle(tri, p_v), Ω the candidates' sum), p_s
// uniform in its area. 0 when Ω is 0 (no caster sampling) or the direction grazes tri.
inline double caster_sampling_pdf(const CasterTriangle& tri, glm::vec3 p_v, glm::vec3 p_s, double omega) {
  if (!(omega > 0.0)) return 0.0;
  const glm::vec3 d = p_s - p_v;
  const double r2 = double(glm::dot(d, d));
  const double cos_s = std::abs(double(glm::dot(d, tri.frame.n))) / std::sqrt(r2);
  const double area = double(tri.area());
  if (!(r2 > 0.0) || !(cos_s > 0.0) || !(area > 0.0)) return 0.0;
  return caster_solid_angle(tri, p_v) / omega * r2 / (area * cos_s);
}

}  // namespace glint
