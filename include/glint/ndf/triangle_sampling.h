// glint/ndf/triangle_sampling.h — sampling the centred GGX slope density restricted to a
// slope-space triangle (docs/method.md §3; paper §3.6).
#pragma once

#include <glint/core/math.h>

namespace glint {

struct TriangleSlopeSample {
  glm::dvec2 s{0.0};           // the sampled slope, inside the triangle
  glm::dvec2 barycentric{0.0};  // (b1, b2) with s = s0 + b1 (s1 - s0) + b2 (s2 - s0)
  double pdf = 0.0;            // density of s w.r.t. slope-space area; ∫_T pdf ds = 1
};

// Draws s ∈ T with density ≈ P(s) / ∫_T P (exactly what pdf_ggx_triangle returns).
// Returns false (and leaves *out unchanged) for a degenerate triangle, which has no
// density over slope-space area. u: two uniforms in [0,1).
bool sample_ggx_triangle(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha,
                         glm::dvec2 u, TriangleSlopeSample* out);

// True when T has a density over slope-space area, i.e. sample_ggx_triangle can draw from
// it (T is not degenerate). The callers' fallback for degenerate T must use this test.
bool ggx_triangle_has_density(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2);

// The density (slope-space area measure) with which sample_ggx_triangle draws s;
// 0 outside T or for a degenerate T.
double pdf_ggx_triangle(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha,
                        glm::dvec2 s);

}  // namespace glint
