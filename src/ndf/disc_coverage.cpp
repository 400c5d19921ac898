// src/ndf/disc_coverage.cpp — triangle ∩ unit disc (disc_coverage.h).
#include <glint/ndf/disc_coverage.h>

#include <algorithm>
#include <cmath>

namespace glint {
namespace {

// Signed area of (0, p, q) ∩ unit disc: the segment p → q cut where it crosses the circle;
// a piece inside contributes its triangle with the origin, a piece outside the sector it
// subtends (both signed by the turn from one end to the other).
double fan_area(glm::dvec2 p, glm::dvec2 q) {
  const glm::dvec2 d = q - p;
  const double a = glm::dot(d, d);
  if (!(a > 0.0)) return 0.0;
  // |p + t d|² = 1: a t² + 2 b t + c = 0.
  const double b = glm::dot(p, d), c = glm::dot(p, p) - 1.0;
  double t[4] = {0.0, 0.0, 0.0, 1.0};
  int n = 1;
  const double disc = b * b - a * c;
  if (disc > 0.0) {
    const double r = std::sqrt(disc);
    for (double root : {(-b - r) / a, (-b + r) / a})
      if (root > 0.0 && root < 1.0) t[n++] = root;
  }
  t[n++] = 1.0;
  double area = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const glm::dvec2 u = p + t[k] * d, v = p + t[k + 1] * d;
    const glm::dvec2 mid = 0.5 * (u + v);
    const double cross = u.x * v.y - u.y * v.x;
    if (glm::dot(mid, mid) <= 1.0)
      area += 0.5 * cross;
    else
      area += 0.5 * std::atan2(cross, glm::dot(u, v));
  }
  return area;
}

}  // namespace

double triangle_unit_disc_area(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  return std::abs(fan_area(a, b) + fan_area(b, c) + fan_area(c, a));
}

double triangle_unit_disc_fraction(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const double area = 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
  // Below 1e-10 of the disc's scale the quotient of two tiny areas would be mostly rounding
  // (~1e-16 each): take the triangle as a point.
  if (!(area > 1e-10)) {
    const glm::dvec2 m = (a + b + c) / 3.0;
    return glm::dot(m, m) <= 1.0 ? 1.0 : 0.0;
  }
  return std::clamp(triangle_unit_disc_area(a, b, c) / area, 0.0, 1.0);
}

}  // namespace glint
