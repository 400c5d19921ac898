// src/ndf/disc_coverage.cpp — triangle ∩ unit disc (disc_coverage.h).
#include <glint/ndf/disc_coverage.h>

#include <algorithm>
#include <cmath>
#include <utility>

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

namespace {

// The fraction region_area / area of the triangle; below 1e-10 of the region's scale the
// quotient of two tiny areas would be mostly rounding (~1e-16 each): the triangle is then
// taken as a point, inside or not.
template <class Area, class Inside>
double fraction_of(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, Area&& region_area, Inside&& inside) {
  const double area = 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
  if (!(area > 1e-10)) return inside((a + b + c) / 3.0) ? 1.0 : 0.0;
  return std::clamp(region_area() / area, 0.0, 1.0);
}

}  // namespace

double triangle_unit_disc_fraction(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  return fraction_of(
      a, b, c, [&] { return triangle_unit_disc_area(a, b, c); }, [](glm::dvec2 m) { return glm::dot(m, m) <= 1.0; });
}

double triangle_convex_polygon_area(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, const glm::dvec2* q, int n) {
  double orientation = 0.0;
  for (int k = 0; k < n; ++k) orientation += q[k].x * q[(k + 1) % n].y - q[k].y * q[(k + 1) % n].x;
  if (orientation == 0.0) return 0.0;
  const double sign = orientation > 0.0 ? 1.0 : -1.0;
  // A triangle clipped by n ≤ 8 half-planes has at most 3 + n vertices (two buffers, swapped).
  glm::dvec2 buffers[2][12];
  buffers[0][0] = a, buffers[0][1] = b, buffers[0][2] = c;
  glm::dvec2* poly = buffers[0];
  glm::dvec2* next = buffers[1];
  int m = 3;
  for (int side = 0; side < n && m > 0; ++side) {
    const glm::dvec2 p0 = q[side], d = q[(side + 1) % n] - p0;
    auto inside = [&](glm::dvec2 p) { return sign * (d.x * (p.y - p0.y) - d.y * (p.x - p0.x)); };
    int k2 = 0;
    for (int k = 0; k < m; ++k) {
      const glm::dvec2 p = poly[k], r = poly[(k + 1) % m];
      const double dp = inside(p), dr = inside(r);
      if (dp >= 0.0) next[k2++] = p;
      if ((dp >= 0.0) != (dr >= 0.0)) next[k2++] = p + (r - p) * (dp / (dp - dr));
    }
    m = k2;
    std::swap(poly, next);
  }
  double twice = 0.0;
  for (int k = 0; k < m; ++k) twice += poly[k].x * poly[(k + 1) % m].y - poly[k].y * poly[(k + 1) % m].x;
  return 0.5 * std::abs(twice);
}

double triangle_star_polygon_fraction(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, const glm::dvec2* q, int n) {
  const double area = 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
  glm::dvec2 lo = q[0], hi = q[0];
  for (int k = 1; k < n; ++k) lo = glm::min(lo, q[k]), hi = glm::max(hi, q[k]);
  const bool point = !(area > 1e-10 * std::max(1e-300, (hi.x - lo.x) * (hi.y - lo.y)));
  const glm::dvec2 t_lo = glm::min(glm::min(a, b), c), t_hi = glm::max(glm::max(a, b), c);
  double covered = 0.0;
  for (int k = 0; k < n; ++k) {
    // The fan triangle (0, q_k, q_k+1), counter-clockwise.
    glm::dvec2 u = q[k], v = q[(k + 1) % n];
    if (u.x * v.y - u.y * v.x < 0.0) std::swap(u, v);
    const glm::dvec2 f_lo = glm::min(glm::min(u, v), glm::dvec2(0.0)), f_hi = glm::max(glm::max(u, v), glm::dvec2(0.0));
    if (t_lo.x > f_hi.x || t_lo.y > f_hi.y || t_hi.x < f_lo.x || t_hi.y < f_lo.y) continue;
    auto inside = [&](glm::dvec2 p) {
      return (u.x * p.y - u.y * p.x) >= 0.0 && ((v.x - u.x) * (p.y - u.y) - (v.y - u.y) * (p.x - u.x)) >= 0.0 &&
             (p.x * v.y - p.y * v.x) >= 0.0;
    };
    if (point) {
      if (inside((a + b + c) / 3.0)) return 1.0;
      continue;
    }
    // Wholly inside one fan triangle (the usual case: texel triangles are small): all of it.
    if (inside(a) && inside(b) && inside(c)) return 1.0;
    const glm::dvec2 fan[3] = {glm::dvec2(0.0), u, v};
    covered += triangle_convex_polygon_area(a, b, c, fan, 3);
  }
  if (point) return 0.0;
  return std::clamp(covered / area, 0.0, 1.0);
}

}  // namespace glint
