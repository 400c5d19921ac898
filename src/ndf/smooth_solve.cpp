// The specular solution of a smooth (α = 0) triangle (docs/method.md §4; paper §3.8, Eq. 15–16).
//
// Cramer's rule for [d1-d0, d2-d0] (b1, b2)ᵀ = -d0 with the numerators written as the edge
// functions of the slope triangle seen from the origin: b0 = E(d1,d2)/det, b1 = E(d2,d0)/det,
// b2 = E(d0,d1)/det, E(p,q) = cross2(p, q), det = cross2(d1-d0, d2-d0).
//
// Shared edges. Adjacent texel triangles share the slopes d at their common vertices
// (bit for bit), so a closed test with a tolerance would count a solution on or near a
// shared edge twice, and an open one would lose it. Instead, as a rasterizer does:
//  - E(p,q) is evaluated exactly antisymmetrically (E(q,p) == -E(p,q) in floating point),
//    so both triangles see the same value with opposite orientation and agree on which
//    side of the edge the origin is, whatever the rounding;
//  - when the origin lies exactly on an edge (E == 0), the edge belongs to the triangle
//    whose positively oriented edge direction v = σ (q - p) points into the half-plane
//    v.y > 0 || (v.y == 0 && v.x > 0). Of two non-folded neighbours exactly one qualifies;
//    at a vertex shared by a fan of triangles exactly one triangle owns it.
// So the test is the closed triangle b ≥ 0, b1 + b2 ≤ 1 except on the edges it does not own
// (a set of measure zero). Where the slope mesh folds over (a caustic), the two triangles
// overlap and both legitimately report a solution.
#include <glint/ndf/smooth_solve.h>

namespace glint {
namespace {

// Relative singularity threshold: |det| <= kSingular |d1-d0| |d2-d0| means the two edges
// are parallel to ~1e-12 rad (or one has zero length).
constexpr double kSingular = 1e-12;

// cross2(p, q), evaluated in a canonical operand order so that edge(q, p) == -edge(p, q)
// exactly, even if the compiler contracts the products into fused multiply-adds.
inline double edge(glm::dvec2 p, glm::dvec2 q) {
  bool swap = (q.x < p.x) || (q.x == p.x && q.y < p.y);
  if (swap) return -(q.x * p.y - q.y * p.x);
  return p.x * q.y - p.y * q.x;
}

// Does the triangle with orientation sign sigma own its edge p→q when the origin is on it?
inline bool owns_edge(glm::dvec2 p, glm::dvec2 q, double sigma) {
  glm::dvec2 v = sigma > 0.0 ? q - p : p - q;  // exact negation of each other
  return v.y > 0.0 || (v.y == 0.0 && v.x > 0.0);
}

// Inside with respect to one edge: strictly on the triangle's side, or on the edge line
// and owning it.
inline bool inside_edge(double e, glm::dvec2 p, glm::dvec2 q, double sigma) {
  if (e != 0.0) return (e > 0.0) == (sigma > 0.0);
  return owns_edge(p, q, sigma);
}

}  // namespace

bool solve_smooth_triangle(glm::dvec2 d0, glm::dvec2 d1, glm::dvec2 d2, SmoothSolution* out) {
  const glm::dvec2 e1 = d1 - d0, e2 = d2 - d0;
  const double det = cross2(e1, e2);
  const double scale = std::sqrt(glm::dot(e1, e1) * glm::dot(e2, e2));
  if (!(std::abs(det) > kSingular * scale) || !std::isfinite(det)) return false;  // singular
  const double sigma = det > 0.0 ? 1.0 : -1.0;
  const double e12 = edge(d1, d2), e20 = edge(d2, d0), e01 = edge(d0, d1);
  if (!inside_edge(e12, d1, d2, sigma) || !inside_edge(e20, d2, d0, sigma) ||
      !inside_edge(e01, d0, d1, sigma))
    return false;
  out->barycentric = glm::dvec2(e20 / det, e01 / det);
  out->slope_area = 0.5 * std::abs(det);
  return true;
}

}  // namespace glint
