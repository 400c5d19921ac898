// glint/ndf/triangle_integral.h — closed-form integral of the centred anisotropic GGX
// slope density P over a slope-space triangle (docs/method.md §2; paper §3.5, Eq. 13–14).
#pragma once

#include <glint/core/math.h>

namespace glint {

// ∫_T P(s) ds over T = (s0, s1, s2), P as in slope.h, alpha > 0 componentwise.
// Accurate to 1e-4 relative for triangles from 1e-6 α to 1e2 α across, up to 1e3 α from
// the lobe centre; exactly 0 (never NaN) for degenerate triangles. Vertex order is free.
double ggx_triangle_integral(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha);

// Mean density over the triangle, ⟨P⟩_T = ∫_T P ds / area(T), defined for every triangle
// (including degenerate ones) as the expectation of P at a uniformly distributed point of
// T, i.e. E_b[P(b0 s0 + b1 s1 + b2 s2)] over uniform barycentrics b. This is what the NDF
// query needs (contribution = W · area_tex · ⟨P⟩, docs/method.md §5) without dividing by a tiny
// slope area. Same accuracy as ggx_triangle_integral.
double ggx_triangle_mean_density(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha);

// Single-precision inputs; evaluated in double internally (the cancellation in Lambert's
// formula needs it), returned in float.
float ggx_triangle_integral(glm::vec2 s0, glm::vec2 s1, glm::vec2 s2, glm::vec2 alpha);
float ggx_triangle_mean_density(glm::vec2 s0, glm::vec2 s1, glm::vec2 s2, glm::vec2 alpha);

}  // namespace glint
