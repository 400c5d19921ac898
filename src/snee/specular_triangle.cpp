// src/snee/specular_triangle.cpp — one caster triangle between a receiver point and a light:
// its slope triangle, the transport estimate, sampling in it and the smooth solve
// (snee/specular_triangle.h; paper §3.4–3.8, §4.6).
//
// Everything is evaluated in double from the float corners: the slope triangle of a tiny or
// distant triangle is a difference of nearly equal half-vector slopes.
#include <glint/ndf/slope.h>
#include <glint/ndf/smooth_solve.h>
#include <glint/ndf/triangle_integral.h>
#include <glint/ndf/triangle_sampling.h>
#include <glint/render/fresnel.h>
#include <glint/render/slope_lobe.h>
#include <glint/snee/specular_triangle.h>

#include <algorithm>
#include <limits>

namespace glint {
namespace {

constexpr glm::dvec3 kLuminance{0.212671, 0.715160, 0.072169};  // Rec. 709

// The roughness the slope-translated lobes use (their clamp, render/slope_lobe*.cpp).
glm::dvec2 lobe_alpha(const CasterLobe& lobe) {
  return {std::max(double(lobe.alpha.x), 1e-4), std::max(double(lobe.alpha.y), 1e-4)};
}

glm::dvec3 to_local(const Frame& f, glm::dvec3 w) {
  return {glm::dot(w, glm::dvec3(f.s)), glm::dot(w, glm::dvec3(f.t)), glm::dot(w, glm::dvec3(f.n))};
}

// The path's directions at p_s in the base frame and the lobe's half vector there.
struct PathGeometry {
  glm::dvec3 v{0.0}, l{0.0};  // unit, towards p_v and towards the light
  double rv2 = 0.0;           // |p_v − p_s|²
  DielectricHalf hv;          // hv.h: the half vector (conductors: normalize(v + l))
};

bool path_geometry(const Frame& frame, const CasterLobe& lobe, glm::dvec3 p_s, glm::dvec3 p_v,
                   const LightEnd& light, PathGeometry* g) {
  const glm::dvec3 to_v = p_v - p_s;
  g->rv2 = glm::dot(to_v, to_v);
  const glm::dvec3 to_l = light.at_infinity ? glm::dvec3(light.dir) : glm::dvec3(light.p) - p_s;
  const double ll = glm::length(to_l);
  if (!(g->rv2 > 0.0) || !(ll > 0.0)) return false;
  g->v = to_local(frame, to_v / std::sqrt(g->rv2));
  g->l = to_local(frame, to_l / ll);
  if (lobe.dielectric) {
    const auto hv = dielectric_half(g->v, g->l, lobe.eta);
    if (!hv || hv->reflect == lobe.refract) return false;
    g->hv = *hv;
    return true;
  }
  if (lobe.refract || !(g->v.z > 0.0) || !(g->l.z > 0.0)) return false;
  g->hv.h = glm::normalize(g->v + g->l);
  return g->hv.h.z > 0.0;
}

// [τ / P] per RGB channel: K |n·v| |n·l| / (|p_v − p_s|² cos⁴θ_h), G = 1.
glm::dvec3 transport_over_P(const CasterLobe& lobe, const PathGeometry& g) {
  const double c2 = sqr(g.hv.h.z);
  const double geom = 1.0 / (g.rv2 * c2 * c2);
  if (lobe.dielectric) {
    const double K = dielectric_terms(g.hv, g.v, g.l, lobe.eta, 1.0).value;
    return glm::dvec3(K * std::abs(g.v.z * g.l.z) * geom);
  }
  // Conductor: K |n·v| |n·l| = F(v·h) / 4.
  const glm::vec3 F = fresnel_conductor(float(glm::dot(g.v, g.hv.h)), lobe.eta_c, lobe.k_c);
  return glm::dvec3(F) * (0.25 * geom);
}

glm::dvec3 corner(const CasterTriangle& tri, int j) { return glm::dvec3(tri.p[j]); }

double area_of(const CasterTriangle& tri) {
  return 0.5 * glm::length(glm::cross(corner(tri, 1) - corner(tri, 0), corner(tri, 2) - corner(tri, 0)));
}

double slope_area_of(const glm::dvec2 d[3]) { return 0.5 * std::abs(cross2(d[1] - d[0], d[2] - d[0])); }

// The point and the parent barycentrics of the piece's barycentrics (b1, b2).
glm::dvec3 point_at(const CasterTriangle& tri, glm::dvec2 b) {
  const glm::dvec3 p0 = corner(tri, 0);
  return p0 + b.x * (corner(tri, 1) - p0) + b.y * (corner(tri, 2) - p0);
}
glm::vec2 parent_bary_at(const CasterTriangle& tri, glm::dvec2 b) {
  const glm::dvec2 q0(tri.bary[0]);
  return glm::vec2(q0 + b.x * (glm::dvec2(tri.bary[1]) - q0) + b.y * (glm::dvec2(tri.bary[2]) - q0));
}

// Barycentrics (b1, b2) of p_s in the piece, in the plane of frame.s, frame.t. False when p_s
// is outside by more than the rounding of a float point of the piece; inside, clamped to the
// closed triangle.
// (b1, b2) of the point p0 + q in the plane of frame.s, frame.t (q in those axes), extended
// beyond the triangle's edges. False for a degenerate triangle.
bool plane_barycentrics(const CasterTriangle& tri, glm::dvec2 q, double* b1, double* b2) {
  const glm::dvec3 s(tri.frame.s), t(tri.frame.t);
  const glm::dvec3 p0 = corner(tri, 0);
  const glm::dvec3 e1 = corner(tri, 1) - p0, e2 = corner(tri, 2) - p0;
  const glm::dvec2 a1(glm::dot(e1, s), glm::dot(e1, t)), a2(glm::dot(e2, s), glm::dot(e2, t));
  const double det = cross2(a1, a2);
  if (!(std::abs(det) > 0.0)) return false;
  *b1 = cross2(q, a2) / det;
  *b2 = cross2(a1, q) / det;
  return true;
}

bool bary_of(const CasterTriangle& tri, glm::dvec3 p_s, glm::dvec2* b) {
  const glm::dvec3 w = p_s - corner(tri, 0);
  double b1, b2;
  if (!plane_barycentrics(tri, glm::dvec2(glm::dot(w, glm::dvec3(tri.frame.s)), glm::dot(w, glm::dvec3(tri.frame.t))),
                          &b1, &b2))
    return false;
  double b0 = 1.0 - b1 - b2;
  double scale = 0.0;
  for (int j = 0; j < 3; ++j)
    scale = std::max({scale, std::abs(double(tri.p[j].x)), std::abs(double(tri.p[j].y)),
                      std::abs(double(tri.p[j].z))});
  const double tol = 1e-9 + 2.4e-7 * scale / std::max(double(tri.size()), 1e-30);
  if (b0 < -tol || b1 < -tol || b2 < -tol) return false;
  b0 = std::max(b0, 0.0);
  b1 = std::max(b1, 0.0);
  b2 = std::max(b2, 0.0);
  const double sum = b0 + b1 + b2;
  *b = glm::dvec2(b1 / sum, b2 / sum);
  return true;
}

// Closest point of the triangle (a, b, c) to q (Ericson, Real-Time Collision Detection §5.1.5).
glm::dvec3 closest_point(glm::dvec3 q, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = q - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = q - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = q - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

float CasterTriangle::size() const {
  return std::max({glm::length(p[1] - p[0]), glm::length(p[2] - p[1]), glm::length(p[0] - p[2])});
}

bool caster_slope_triangle(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                           const LightEnd& light, glm::dvec2 d[3]) {
  for (int j = 0; j < 3; ++j) {
    PathGeometry g;
    if (!path_geometry(tri.frame, lobe, corner(tri, j), glm::dvec3(p_v), light, &g)) return false;
    d[j] = normal_to_slope(g.hv.h) - glm::dvec2(tri.slope[j]);  // d_j = h~_j − n~_j
  }
  return true;
}

double caster_transport_over_P(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_s,
                               glm::vec3 p_v, const LightEnd& light) {
  PathGeometry g;
  if (!path_geometry(tri.frame, lobe, glm::dvec3(p_s), glm::dvec3(p_v), light, &g)) return 0.0;
  return glm::dot(kLuminance, transport_over_P(lobe, g));
}

double estimate_caster_transport(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                                 const LightEnd& light) {
  if (lobe.is_smooth()) {
    CasterPoint cp;
    if (!solve_caster_point(tri, lobe, p_v, light, &cp)) return 0.0;
    return glm::dot(kLuminance, glm::dvec3(cp.value));
  }
  glm::dvec2 d[3];
  if (!caster_slope_triangle(tri, lobe, p_v, light, d)) return 0.0;
  PathGeometry g;
  const glm::dvec3 p_c = (corner(tri, 0) + corner(tri, 1) + corner(tri, 2)) / 3.0;
  if (!path_geometry(tri.frame, lobe, p_c, glm::dvec3(p_v), light, &g)) return 0.0;
  // area(Δ)/area(Δ~) ∫_Δ~ P = area(Δ) ⟨P⟩_Δ~: defined without dividing by a tiny area(Δ~).
  const double mean_P = ggx_triangle_mean_density(d[0], d[1], d[2], lobe_alpha(lobe));
  return std::max(0.0, glm::dot(kLuminance, transport_over_P(lobe, g)) * area_of(tri) * mean_P);
}

double rough_caster_proxy(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                          const LightEnd& light) {
  const glm::dvec3 p_c = (corner(tri, 0) + corner(tri, 1) + corner(tri, 2)) / 3.0;
  PathGeometry g;
  glm::dvec2 d[3];
  if (lobe.is_smooth() || !path_geometry(tri.frame, lobe, p_c, glm::dvec3(p_v), light, &g) ||
      !caster_slope_triangle(tri, lobe, p_v, light, d))
    return estimate_caster_transport(tri, lobe, p_v, light);
  // d~_c: the centroid's half-vector slope minus the corners' mean slope; r: how far Δ~
  // reaches from it. P's mean over Δ~ is taken as P at r/2 nearer the peak than d~_c (the
  // nearer half of Δ~ dominates the mean in the lobe's tail), capped by the peak of a lobe
  // widened to α'² = α² + r²/2 (a triangle's second moment about its centroid, ≈ r²/4,
  // matched to the lobe's curvature at its peak: Δ~ spread over many α holds the peak's
  // mass over its whole area).
  const glm::dvec2 n_c = (glm::dvec2(tri.slope[0]) + glm::dvec2(tri.slope[1]) + glm::dvec2(tri.slope[2])) / 3.0;
  const glm::dvec2 d_c = normal_to_slope(g.hv.h) - n_c;
  double r2 = 0.0;
  for (int j = 0; j < 3; ++j) r2 = std::max(r2, glm::dot(d[j] - d_c, d[j] - d_c));
  const glm::dvec2 a = lobe_alpha(lobe);
  const double dist = glm::length(d_c);
  const glm::dvec2 nearest = dist > 0.0 ? d_c * (std::max(dist - 0.5 * std::sqrt(r2), 0.0) / dist) : d_c;
  const glm::dvec2 widened(std::sqrt(a.x * a.x + 0.5 * r2), std::sqrt(a.y * a.y + 0.5 * r2));
  const double mean_P = std::min(pdf_ggx_slope(nearest, a), pdf_ggx_slope(glm::dvec2(0.0), widened));
  return std::max(0.0, glm::dot(kLuminance, transport_over_P(lobe, g)) * area_of(tri) * mean_P);
}

bool sample_caster_point(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                         const LightEnd& light, glm::vec2 u, CasterPoint* out) {
  if (lobe.is_smooth()) return false;
  glm::dvec2 d[3];
  if (!caster_slope_triangle(tri, lobe, p_v, light, d)) return false;
  const double area = area_of(tri);
  if (!(area > 0.0) || !ggx_triangle_has_density(d[0], d[1], d[2])) return false;
  TriangleSlopeSample ts;
  if (!sample_ggx_triangle(d[0], d[1], d[2], lobe_alpha(lobe), glm::dvec2(u), &ts)) return false;
  // The affine map Δ~ → Δ keeps barycentrics: p_s has those of s.
  out->p = glm::vec3(point_at(tri, ts.barycentric));
  out->bary = parent_bary_at(tri, ts.barycentric);
  out->pdf_area = ts.pdf * slope_area_of(d) / area;
  out->value = glm::vec3(0.0f);
  return out->pdf_area > 0.0;
}

double pdf_caster_point(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                        const LightEnd& light, glm::vec3 p_s) {
  if (lobe.is_smooth()) return 0.0;
  glm::dvec2 d[3], b;
  if (!caster_slope_triangle(tri, lobe, p_v, light, d)) return 0.0;
  const double area = area_of(tri);
  if (!(area > 0.0) || !bary_of(tri, glm::dvec3(p_s), &b)) return 0.0;
  const glm::dvec2 s = d[0] + b.x * (d[1] - d[0]) + b.y * (d[2] - d[0]);
  return pdf_ggx_triangle(d[0], d[1], d[2], lobe_alpha(lobe), s) * slope_area_of(d) / area;
}

bool solve_caster_point(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                        const LightEnd& light, CasterPoint* out) {
  glm::dvec2 d[3];
  if (!caster_slope_triangle(tri, lobe, p_v, light, d)) return false;
  SmoothSolution sol;
  if (!solve_smooth_triangle(d[0], d[1], d[2], &sol)) return false;
  const glm::dvec3 p = point_at(tri, sol.barycentric);
  PathGeometry g;
  if (!path_geometry(tri.frame, lobe, p, glm::dvec3(p_v), light, &g)) return false;
  out->p = glm::vec3(p);
  out->bary = parent_bary_at(tri, sol.barycentric);
  out->pdf_area = 0.0;
  out->value = glm::vec3(transport_over_P(lobe, g) * (area_of(tri) / sol.slope_area));  // Eq. 16
  return true;
}

namespace {

// The exact specular ray map of caster_light_jacobian, in tri's base frame: the ray from p_v
// along d meets the plane at x, is reflected or refracted about the normal whose slope is
// interpolated at x, and leaves along *out. False without a continuation.
bool specular_ray_map(const CasterTriangle& tri, const CasterLobe& lobe, glm::dvec3 p_v, glm::dvec3 d,
                      glm::dvec3* x, glm::dvec3* out) {
  const glm::dvec3 p0 = to_local(tri.frame, corner(tri, 0));
  if (!(std::abs(d.z) > 1e-12)) return false;
  const double t = (p0.z - p_v.z) / d.z;
  if (!(t > 0.0)) return false;
  *x = p_v + t * d;
  // Barycentrics of x in the plane (local x, y are frame.s, frame.t), extrapolated outside.
  double b1, b2;
  if (!plane_barycentrics(tri, glm::dvec2(*x) - glm::dvec2(p0), &b1, &b2)) return false;
  const glm::dvec2 slope = (1.0 - b1 - b2) * glm::dvec2(tri.slope[0]) + b1 * glm::dvec2(tri.slope[1]) +
                           b2 * glm::dvec2(tri.slope[2]);
  glm::dvec3 m = slope_to_normal(slope);
  const glm::dvec3 v = -d;  // towards p_v
  if (!lobe.refract) {
    *out = 2.0 * glm::dot(v, m) * m - v;
    return true;
  }
  // Snell at m: v on the side of the base normal is outside (η_ext = 1), below it inside (η).
  const double mu = v.z > 0.0 ? 1.0 / double(lobe.eta) : double(lobe.eta);  // η_v / η_l
  if (glm::dot(v, m) < 0.0) m = -m;
  const double cos_i = glm::dot(v, m);
  const double sin2_t = mu * mu * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return false;  // total internal reflection
  *out = -mu * v + (mu * cos_i - std::sqrt(1.0 - sin2_t)) * m;
  return true;
}

}  // namespace

double caster_light_jacobian(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v, glm::vec3 p_s,
                             const LightEnd& light, glm::vec3 n_l) {
  const glm::dvec3 v = to_local(tri.frame, glm::dvec3(p_v));
  const glm::dvec3 w0 = to_local(tri.frame, glm::dvec3(p_s)) - v;
  if (!(glm::dot(w0, w0) > 0.0)) return 0.0;
  const glm::dvec3 w = glm::normalize(w0);
  const glm::dvec3 lp = to_local(tri.frame, glm::dvec3(light.p)), ln = to_local(tri.frame, glm::dvec3(n_l));
  // The light end of the path leaving along dir: its point on the light's tangent plane, or
  // (at infinity) its direction.
  auto end = [&](glm::dvec3 dir, glm::dvec3* e) {
    glm::dvec3 x, o;
    if (!specular_ray_map(tri, lobe, v, dir, &x, &o)) return false;
    if (light.at_infinity) {
      *e = o;
      return true;
    }
    const double on = glm::dot(o, ln);
    if (!(std::abs(on) > 1e-12)) return false;
    const double s = glm::dot(lp - x, ln) / on;
    if (!(s > 0.0)) return false;
    *e = x + s * o;
    return true;
  };
  // An orthonormal pair (a, b) ⟂ w; perturbations of ε radians.
  const glm::dvec3 a = glm::normalize(std::abs(w.x) < 0.9 ? glm::cross(w, glm::dvec3(1, 0, 0))
                                                          : glm::cross(w, glm::dvec3(0, 1, 0)));
  const glm::dvec3 b = glm::cross(w, a);
  constexpr double eps = 1e-6;
  glm::dvec3 ea_p, ea_m, eb_p, eb_m;
  if (!end(glm::normalize(w + eps * a), &ea_p) || !end(glm::normalize(w - eps * a), &ea_m) ||
      !end(glm::normalize(w + eps * b), &eb_p) || !end(glm::normalize(w - eps * b), &eb_m))
    return 0.0;
  const glm::dvec3 axis = light.at_infinity ? glm::normalize(ea_p + ea_m + eb_p + eb_m) : ln;
  return std::abs(glm::dot(glm::cross(ea_p - ea_m, eb_p - eb_m), axis)) / (4.0 * eps * eps);
}

bool caster_piece_is_near(const CasterTriangle& piece, glm::vec3 p_v, const LightEnd& light,
                          float N) {
  const double reach = double(N) * double(piece.size());
  const glm::dvec3 a = corner(piece, 0), b = corner(piece, 1), c = corner(piece, 2);
  // |q − centroid| − (the largest corner distance from it) bounds the distance to the
  // piece from below: most pieces are ruled out without the closest point.
  const glm::dvec3 centroid = (a + b + c) / 3.0;
  const double radius = std::sqrt(std::max({glm::dot(a - centroid, a - centroid), glm::dot(b - centroid, b - centroid),
                                            glm::dot(c - centroid, c - centroid)}));
  auto near = [&](glm::vec3 q) {
    const glm::dvec3 x(q);
    if (glm::length(x - centroid) - radius >= reach * (1.0 + 1e-9)) return false;
    return glm::length(x - closest_point(x, a, b, c)) < reach;
  };
  return near(p_v) || (!light.at_infinity && near(light.p));
}

bool smooth_piece_may_solve(const CasterTriangle& piece, const CasterLobe& lobe, glm::vec3 p_v,
                            const LightEnd& light) {
  glm::dvec2 d[3];
  if (!caster_slope_triangle(piece, lobe, p_v, light, d)) return true;  // a corner without a half vector
  const glm::dvec3 a = corner(piece, 0), b = corner(piece, 1), c = corner(piece, 2);
  auto distance_to = [&](glm::vec3 q) { return glm::length(glm::dvec3(q) - closest_point(glm::dvec3(q), a, b, c)); };
  double dist = distance_to(p_v);
  if (!light.at_infinity) dist = std::min(dist, distance_to(light.p));
  if (!(dist > 0.0)) return true;
  double edge = 0.0;
  for (int j = 0; j < 3; ++j) edge = std::max(edge, glm::length(d[(j + 1) % 3] - d[j]));
  const double margin = (0.1 + 2.0 * double(piece.size()) / dist) * edge;
  // The distance from 0 to Δ~: 0 inside (all edge functions of one sign), else to the nearest edge.
  const double orient = cross2(d[1] - d[0], d[2] - d[0]);
  bool inside = orient != 0.0;
  double nearest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 3; ++j) {
    const glm::dvec2 p = d[j], e = d[(j + 1) % 3] - d[j];
    if (cross2(e, -p) * orient < 0.0) inside = false;
    const double ee = glm::dot(e, e);
    const double t = ee > 0.0 ? std::clamp(glm::dot(-p, e) / ee, 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, glm::length(p + t * e));
  }
  return inside || nearest <= margin;
}

void split_caster_triangle(const CasterTriangle& tri, CasterTriangle child[4]) {
  // Midpoint of the edge (i, j); a + b is commutative, so both pieces of an edge agree.
  glm::vec3 mp[3];
  glm::vec2 ms[3], mb[3];
  for (int e = 0; e < 3; ++e) {
    const int i = e, j = (e + 1) % 3;
    mp[e] = 0.5f * (tri.p[i] + tri.p[j]);
    ms[e] = 0.5f * (tri.slope[i] + tri.slope[j]);
    mb[e] = 0.5f * (tri.bary[i] + tri.bary[j]);
  }
  // Corner k of tri with the midpoints of its two edges (k, k+1) and (k−1, k).
  for (int k = 0; k < 3; ++k) {
    const int out_e = k, in_e = (k + 2) % 3;
    CasterTriangle& c = child[k];
    c.frame = tri.frame;
    c.p[0] = tri.p[k];
    c.slope[0] = tri.slope[k];
    c.bary[0] = tri.bary[k];
    c.p[1] = mp[out_e];
    c.slope[1] = ms[out_e];
    c.bary[1] = mb[out_e];
    c.p[2] = mp[in_e];
    c.slope[2] = ms[in_e];
    c.bary[2] = mb[in_e];
  }
  CasterTriangle& m = child[3];
  m.frame = tri.frame;
  for (int e = 0; e < 3; ++e) {
    m.p[e] = mp[e];
    m.slope[e] = ms[e];
    m.bary[e] = mb[e];
  }
}

}  // namespace glint
