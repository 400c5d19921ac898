// glint/ndf/smooth_solve.h — the specular solution inside a triangle for smooth (α = 0)
// materials (docs/method.md §4; paper §3.8).
#pragma once

#include <glint/core/math.h>

namespace glint {

struct SmoothSolution {
  glm::dvec2 barycentric{0.0};  // (b1, b2): the point p = p0 + b1 (p1-p0) + b2 (p2-p0)
  double slope_area = 0.0;      // |area(Δ~)| of the slope-space triangle (d0, d1, d2)
};

// d_j = h~_j - n~_j at the triangle's vertices. Solves [d1-d0, d2-d0] (b1, b2)ᵀ = -d0.
// Returns true when the system is regular and the solution lies in the closed triangle
// (b1, b2 >= 0, b1 + b2 <= 1) minus the edges it does not own: of two triangles sharing an
// edge with bit-identical d, exactly one reports a solution on it (the rasterizer rule in
// src/ndf/smooth_solve.cpp). The caller's weight is area(Δ) / slope_area — the Jacobian
// |∂p/∂s~| of the affine map from slopes to positions. No iteration.
bool solve_smooth_triangle(glm::dvec2 d0, glm::dvec2 d1, glm::dvec2 d2, SmoothSolution* out);

}  // namespace glint
