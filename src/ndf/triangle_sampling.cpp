// Sampling the GGX slope density restricted to a triangle (docs/method.md §3; paper §3.6).
//
// In unit-roughness space u = s/α the target density is ∝ (1+|u|²)^-2 = cos⁴θ, and the
// gnomonic map has dω = cos³θ du, so the target is the cosine-weighted spherical triangle
// of the directions ω_j = normalize(-u_j, 1). We draw ω uniformly in the spherical triangle
// (Arvo 1995) after warping the square by a bilinear approximation of cosθ at the vertices
// (as pbrt-v4 does for triangle lights), so
//   p(ω) = pdf_bilinear(ξ) / Ω,   p(u) = p(ω) cos³θ,   p(s) = p(u) / (αx αy).
// Arvo's construction is evaluated in a half-angle form written in slope-space quantities
// (no 1 - cos cancellations), and the sample is built as barycentric coordinates of T, so
// it lies in T by construction. Triangles that are tiny against the lobe (the §3 diameter
// test) are sampled uniformly instead, p(s) = 1/area(T); pdf_ggx_triangle repeats the same
// decision.
#include <glint/ndf/triangle_sampling.h>

namespace glint {
namespace {

constexpr double kUniformDiameter = 0.01;  // same switch as triangle_integral.cpp (§3)
constexpr double kMinSolidAngle = 1e-14;   // below: uniform (guards the spherical formulas)

inline double norm_h(glm::dvec2 u) { return std::sqrt(1.0 + glm::dot(u, u)); }  // |(-u, 1)|

// Unnormalized (-ui, 1) × (-uj, 1).
inline glm::dvec3 cross_h(glm::dvec2 ui, glm::dvec2 uj) {
  glm::dvec2 e = uj - ui;
  return glm::dvec3(e.y, -e.x, cross2(ui, uj));
}

// Sine and cosine of the angle between (-ui, 1) and (-uj, 1) (norms ni, nj), from the
// slope-space cross and dot products: no cancellation for nearby directions.
struct SinCos {
  double s, c;
};
inline SinCos arc(glm::dvec2 ui, glm::dvec2 uj, double ni, double nj) {
  glm::dvec3 x = cross_h(ui, uj);
  double inv = 1.0 / (ni * nj);
  return {std::sqrt(glm::dot(x, x)) * inv, (1.0 + glm::dot(ui, uj)) * inv};
}
// sin(x/2) from sin x and cos x, stable for both small and large x.
inline double half_sin(SinCos a) {
  return a.c >= 0.0 ? a.s / std::sqrt(2.0 * (1.0 + a.c)) : std::sqrt(0.5 * (1.0 - a.c));
}

// The point at angle t (sin t, cos t) along the great arc from (-ui,1) to (-uj,1) of angle
// len, as the fraction μ of the straight segment ui→uj (gnomonic lines are great circles):
// slerp weights sin(len - t), sin t, divided by the norms of the lifted vectors.
inline double arc_to_segment(SinCos t, SinCos len, double ni, double nj) {
  if (t.s <= 0.0) return 0.0;
  double rest = std::max(len.s * t.c - len.c * t.s, 0.0);  // sin(len - t)
  double a = t.s * ni, b = rest * nj;
  return std::min(a / (a + b), 1.0);
}

// Density ∝ (1-x) a + x b on [0,1] (a, b >= 0): inverse CDF in a cancellation-free form.
inline double sample_linear(double xi, double a, double b) {
  if (a == b) return xi;
  double x = xi * (a + b) / (a + std::sqrt((1.0 - xi) * a * a + xi * b * b));
  return std::min(x, 1.0);
}

// The spherical-triangle parametrization of T. Vertices are relabelled (a, b, c) with b
// opposite the longest edge; the square's edge ξ1 = 0 collapses onto b, ξ = (0,1) is a and
// ξ = (1,1) is c (Arvo 1995).
struct Spherical {
  int ia, ib, ic;             // original indices of a, b, c
  glm::dvec2 ua, ub, uc;      // unit-roughness vertices
  double na, nb, nc;          // |(-u, 1)| = 1/cosθ
  double omega;               // solid angle
  double det;                 // |det(a, b, c)| (unit vectors)
  double ab;                  // a·b
  double ab_ac;               // (a×b)·(a×c)
  SinCos ac;                  // arc a–c
  double w[3];                // bilinear corner weights: cosθ at b, a, c
};

struct Setup {
  glm::dvec2 s0, e1, e2;  // s = s0 + b1 e1 + b2 e2
  double cross;           // cross2(e1, e2)
  double area;            // slope-space area
  bool spherical;
  Spherical sph;
};

// Shared by the sampler and the pdf so both make the same decision. False if degenerate.
bool setup(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha, Setup* st) {
  st->s0 = s0;
  st->e1 = s1 - s0;
  st->e2 = s2 - s0;
  st->cross = cross2(st->e1, st->e2);
  st->area = 0.5 * std::abs(st->cross);
  if (!(st->area > 0.0) || !std::isfinite(st->area)) return false;
  const glm::dvec2 inv = 1.0 / alpha;
  const glm::dvec2 u[3] = {s0 * inv, s1 * inv, s2 * inv};
  const glm::dvec2 edge[3] = {(s2 - s1) * inv, (s0 - s2) * inv, (s1 - s0) * inv};  // opposite k
  double l2[3];
  for (int k = 0; k < 3; ++k) l2[k] = glm::dot(edge[k], edge[k]);
  const glm::dvec2 c = (u[0] + u[1] + u[2]) * (1.0 / 3.0);
  const double ell = std::max(1.0, std::sqrt(glm::dot(c, c)));
  const double diameter2 = std::max({l2[0], l2[1], l2[2]});
  st->spherical = false;
  if (diameter2 < sqr(kUniformDiameter * ell)) return true;

  Spherical& sp = st->sph;
  sp.ib = (l2[0] >= l2[1] && l2[0] >= l2[2]) ? 0 : (l2[1] >= l2[2] ? 1 : 2);
  sp.ia = (sp.ib + 1) % 3;
  sp.ic = (sp.ib + 2) % 3;
  sp.ua = u[sp.ia];
  sp.ub = u[sp.ib];
  sp.uc = u[sp.ic];
  sp.na = norm_h(sp.ua);
  sp.nb = norm_h(sp.ub);
  sp.nc = norm_h(sp.uc);
  // det(a', b', c') of the lifted vectors (-u, 1) is the signed double area in u space.
  const double inv_nabc = 1.0 / (sp.na * sp.nb * sp.nc);
  sp.det = std::abs(cross2(sp.ub - sp.ua, sp.uc - sp.ua)) * inv_nabc;
  sp.ab = (1.0 + glm::dot(sp.ua, sp.ub)) / (sp.na * sp.nb);
  const double bc = (1.0 + glm::dot(sp.ub, sp.uc)) / (sp.nb * sp.nc);
  const double ca = (1.0 + glm::dot(sp.uc, sp.ua)) / (sp.nc * sp.na);
  // Van Oosterom–Strackee: tan(Ω/2) = |det| / (1 + a·b + b·c + c·a).
  sp.omega = 2.0 * std::atan2(sp.det, 1.0 + sp.ab + bc + ca);
  if (!(sp.omega > kMinSolidAngle)) return true;  // uniform fallback
  const glm::dvec3 xab = cross_h(sp.ua, sp.ub), xac = cross_h(sp.ua, sp.uc);
  sp.ab_ac = glm::dot(xab, xac) / (sp.na * sp.na * sp.nb * sp.nc);
  sp.ac = arc(sp.ua, sp.uc, sp.na, sp.nc);
  sp.w[0] = 1.0 / sp.nb;
  sp.w[1] = 1.0 / sp.na;
  sp.w[2] = 1.0 / sp.nc;
  st->spherical = true;
  return true;
}

// Bilinear density (per unit area) on the square with corners (0,0), (1,0) -> w_b,
// (0,1) -> w_a, (1,1) -> w_c (pbrt-v4's weights for a spherical triangle).
inline double pdf_bilinear(glm::dvec2 x, const double w[3]) {
  double v = (1.0 - x.y) * w[0] + x.y * ((1.0 - x.x) * w[1] + x.x * w[2]);
  return 4.0 * v / (2.0 * w[0] + w[1] + w[2]);
}

inline glm::dvec2 sample_bilinear(glm::dvec2 xi, const double w[3]) {
  glm::dvec2 x;
  x.y = sample_linear(xi.y, 2.0 * w[0], w[1] + w[2]);  // marginal in x1
  x.x = sample_linear(xi.x, (1.0 - x.y) * w[0] + x.y * w[1], (1.0 - x.y) * w[0] + x.y * w[2]);
  return x;
}

// Arvo's map of the square onto the spherical triangle; returns barycentrics (λa, λb, λc).
glm::dvec3 sample_spherical(const Spherical& sp, glm::dvec2 x) {
  // Sub-triangle (a, b, c') of area x0·Ω with c' on arc a–c at angle t from a; by
  // Van Oosterom–Strackee on (a, b, c'(t)) with the half-angle substitution:
  //   tan(t/2) = sin(A'/2)(1 + a·b) sin(ac) / (cos(A'/2)|det| - sin(A'/2)(a×b)·(a×c)).
  const double half = 0.5 * x.x * sp.omega;
  const double sh = std::sin(half), ch = std::cos(half);
  const double num = sh * (1.0 + sp.ab) * sp.ac.s, den = ch * sp.det - sh * sp.ab_ac;
  const double q = num * num + den * den;
  const SinCos t = q > 0.0 ? SinCos{2.0 * num * den / q, (den * den - num * num) / q} : SinCos{0.0, 1.0};
  const double mu = arc_to_segment(t, sp.ac, sp.na, sp.nc);
  const glm::dvec2 ucp = sp.ua + mu * (sp.uc - sp.ua);
  const double ncp = norm_h(ucp);
  // Along arc b–c', 1 - cosθ is uniform in x1: sin(θ/2) = √x1 · sin(len/2).
  const SinCos len = arc(sp.ub, ucp, sp.nb, ncp);
  const double sh2 = std::min(1.0, std::sqrt(x.y) * half_sin(len));
  const double ch2 = std::sqrt(std::max(0.0, 1.0 - sh2 * sh2));
  const SinCos theta{2.0 * sh2 * ch2, 1.0 - 2.0 * sh2 * sh2};
  const double mu2 = arc_to_segment(theta, len, sp.nb, ncp);
  return glm::dvec3(mu2 * (1.0 - mu), 1.0 - mu2, mu2 * mu);
}

// Inverse of sample_spherical: the square point of barycentrics (λa, λb, λc).
glm::dvec2 spherical_invert(const Spherical& sp, glm::dvec3 lam) {
  const double lac = lam.x + lam.z;
  if (!(lac > 0.0)) return glm::dvec2(0.0);  // at b: x1 = 0, x0 irrelevant
  const double mu = std::clamp(lam.z / lac, 0.0, 1.0);
  const glm::dvec2 ucp = sp.ua + mu * (sp.uc - sp.ua);
  const double ncp = norm_h(ucp);
  // Area of (a, b, c'): det scales by μ along the segment; Van Oosterom–Strackee.
  const double det = mu * sp.det * sp.nc / ncp;
  const double bcp = (1.0 + glm::dot(sp.ub, ucp)) / (sp.nb * ncp);
  const double cpa = (1.0 + glm::dot(ucp, sp.ua)) / (ncp * sp.na);
  const double sub = 2.0 * std::atan2(det, 1.0 + sp.ab + bcp + cpa);
  // x1 = (1 - cos θ) / (1 - cos len) = (sin(θ/2) / sin(len/2))².
  const glm::dvec2 u = lam.x * sp.ua + lam.y * sp.ub + lam.z * sp.uc;
  const double hl = half_sin(arc(sp.ub, ucp, sp.nb, ncp));
  const double ht = half_sin(arc(sp.ub, u, sp.nb, norm_h(u)));
  const double x1 = hl > 0.0 ? sqr(ht / hl) : 0.0;
  return glm::dvec2(std::clamp(sub / sp.omega, 0.0, 1.0), std::clamp(x1, 0.0, 1.0));
}

// p(s) of the spherical branch at square point x and unit-roughness point u (slope-space
// area measure).
inline double pdf_spherical(const Spherical& sp, glm::dvec2 x, glm::dvec2 u, glm::dvec2 alpha) {
  double q = 1.0 + glm::dot(u, u);
  double cos3 = 1.0 / (q * std::sqrt(q));
  return pdf_bilinear(x, sp.w) / sp.omega * cos3 / (alpha.x * alpha.y);
}

}  // namespace

bool sample_ggx_triangle(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha,
                         glm::dvec2 u, TriangleSlopeSample* out) {
  Setup st;
  if (!setup(s0, s1, s2, alpha, &st)) return false;
  double b[3];
  if (!st.spherical) {
    // Uniform in T: b = (1 - r, r (1 - v), r v), r = √ξ0.
    double r = std::sqrt(u.x);
    b[0] = 1.0 - r;
    b[1] = r * (1.0 - u.y);
    b[2] = r * u.y;
    out->pdf = 1.0 / st.area;
  } else {
    const Spherical& sp = st.sph;
    glm::dvec2 x = sample_bilinear(u, sp.w);
    glm::dvec3 lam = sample_spherical(sp, x);
    b[sp.ia] = lam.x;
    b[sp.ib] = lam.y;
    b[sp.ic] = lam.z;
    glm::dvec2 uu = lam.x * sp.ua + lam.y * sp.ub + lam.z * sp.uc;
    out->pdf = pdf_spherical(sp, x, uu, alpha);
  }
  out->barycentric = glm::dvec2(b[1], b[2]);
  out->s = st.s0 + b[1] * st.e1 + b[2] * st.e2;
  return true;
}

bool ggx_triangle_has_density(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2) {
  double area = 0.5 * std::abs(cross2(s1 - s0, s2 - s0));  // as in setup()
  return area > 0.0 && std::isfinite(area);
}

double pdf_ggx_triangle(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha,
                        glm::dvec2 s) {
  Setup st;
  if (!setup(s0, s1, s2, alpha, &st)) return 0.0;
  // Barycentrics of s; a relative tolerance absorbs the rounding of s = s0 + b1 e1 + b2 e2
  // for samples on the boundary (the triangle is closed).
  const glm::dvec2 d = s - st.s0;
  double b1 = cross2(d, st.e2) / st.cross, b2 = cross2(st.e1, d) / st.cross;
  double b0 = 1.0 - b1 - b2;
  const double scale = std::abs(st.s0.x) + std::abs(st.s0.y) + std::abs(s.x) + std::abs(s.y);
  const double edges = std::abs(st.e1.x) + std::abs(st.e1.y) + std::abs(st.e2.x) + std::abs(st.e2.y);
  const double tol = 1e-12 + 1e-14 * scale * edges / std::abs(st.cross);
  if (b0 < -tol || b1 < -tol || b2 < -tol) return 0.0;
  if (!st.spherical) return 1.0 / st.area;
  b0 = std::max(b0, 0.0);
  b1 = std::max(b1, 0.0);
  b2 = std::max(b2, 0.0);
  const double sum = b0 + b1 + b2;
  const double b[3] = {b0 / sum, b1 / sum, b2 / sum};
  const Spherical& sp = st.sph;
  glm::dvec3 lam(b[sp.ia], b[sp.ib], b[sp.ic]);
  glm::dvec2 x = spherical_invert(sp, lam);
  return pdf_spherical(sp, x, s / alpha, alpha);
}

}  // namespace glint
