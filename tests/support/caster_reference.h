// tests/support/caster_reference.h — the exact transport of a caster triangle
// (snee/specular_triangle.h), to check its estimates and samplers against:
//   τ(p_s) = f_s(v, l) |n·v| |n·l| / |p_v − p_s|²,   X = ∫_Δ τ dA,
// f_s the slope-translated lobe itself (SlopeTranslatedConductor / SlopeTranslatedDielectric
// eval, base-frame Smith G2) at the slope interpolated in the triangle. Luminance (Rec. 709).
#pragma once

#include <glint/snee/specular_triangle.h>

#include "support/numerical_integration.h"

namespace glint::test {

double luminance(glm::dvec3 rgb);

// τ at the point p_s with mean slope n~ (base frame of `frame`); 0 when (v, l) is not a pair
// of the lobe (reflection on one side, refraction across). with_G = false divides G2 out,
// the G = 1 that estimate_caster_transport assumes.
double caster_tau_at(const Frame& frame, const CasterLobe& lobe, glm::vec3 p_s, glm::vec2 slope,
                     glm::vec3 p_v, const LightEnd& light, bool with_G = true);

// τ at the piece's barycentrics (b1, b2): position and slope interpolated from its corners.
double caster_tau(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                  const LightEnd& light, glm::dvec2 b, bool with_G = true);

// X by adaptive quadrature over the piece (in its barycentrics, times 2 area(Δ)).
IntegrationResult caster_transport_quadrature(const CasterTriangle& tri, const CasterLobe& lobe,
                                              glm::vec3 p_v, const LightEnd& light,
                                              double rel_tol = 1e-6, bool with_G = true);

}  // namespace glint::test
