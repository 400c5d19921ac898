// Closed-form GGX slope integral over a triangle (docs/method.md §2; paper §3.5, Eq. 13–14).
//
// Three evaluation paths, all in unit-roughness space u = s / α, where P ds = Pstd du with
// Pstd(u) = 1 / (π (1 + |u|²)²):
//  1. tiny triangles (diameter < 1% of ℓ = max(1, |u_centroid|)): a 7-point degree-5
//     quadrature (relative error ~ (diam/ℓ)^6, no division by the area);
//  2. otherwise Lambert's formula (Eq. 14) for the projected solid angle, written in
//     slope-space quantities, with an a-posteriori bound on its cancellation (retried with
//     an extended-precision cross product before giving up on it);
//  3. thin triangles (width < 1e-7 ℓ, including exactly collinear ones) and triangles for
//     which Lambert's sum cancels too much (far, thin ones): a 1D adaptive Gauss–Kronrod
//     integral along the longest edge of the tent-shaped cross-section density, with a
//     Gauss–Legendre rule across the (tiny) width.
#include <glint/ndf/triangle_integral.h>

#include <limits>

namespace glint {
namespace {

constexpr double kQuadDiameter = 0.01;  // §3 diameter switch, relative to ℓ
constexpr double kThinWidth = 1e-7;     // width/ℓ below which the triangle is a segment
// Lambert is accepted when |Σ| >= kLambertCondition × its rounding-error scale (in units of
// ε), which bounds its relative error by ~1e-7.
constexpr double kLambertCondition = 1e-9;

// (1 + |u|²)^-2: Pstd without its 1/π.
inline double pstd_unnormalized(glm::dvec2 u) {
  double q = 1.0 + glm::dot(u, u);
  return 1.0 / (q * q);
}

// The triangle in unit-roughness space. Edges are formed from slope differences before
// scaling so they stay exact for tiny triangles far from the lobe centre.
struct UnitTriangle {
  glm::dvec2 s[3];     // the input slopes
  double inv_area_scale;  // 1 / (αx αy)
  glm::dvec2 u[3];
  glm::dvec2 e[3];     // e[k] = u[k+1] - u[k]
  double diameter2;    // squared longest edge
  double ell;          // max(1, |centroid|)
  double cross;        // cross2(u1 - u0, u2 - u0) = ±2 area
};

UnitTriangle make_unit_triangle(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha) {
  UnitTriangle t;
  glm::dvec2 inv = 1.0 / alpha;
  t.s[0] = s0;
  t.s[1] = s1;
  t.s[2] = s2;
  t.inv_area_scale = 1.0 / (alpha.x * alpha.y);
  t.u[0] = s0 * inv;
  t.u[1] = s1 * inv;
  t.u[2] = s2 * inv;
  t.e[0] = (s1 - s0) * inv;
  t.e[1] = (s2 - s1) * inv;
  t.e[2] = (s0 - s2) * inv;
  t.diameter2 = std::max({glm::dot(t.e[0], t.e[0]), glm::dot(t.e[1], t.e[1]),
                          glm::dot(t.e[2], t.e[2])});
  glm::dvec2 c = (t.u[0] + t.u[1] + t.u[2]) * (1.0 / 3.0);
  t.ell = std::max(1.0, std::sqrt(glm::dot(c, c)));
  // Twice the area from the exact inputs. A sliver's area is ill-conditioned in double
  // (relative error ~ ε · diameter/width): redo it with extended-precision differences and
  // products when double would lose more than ~1e-10.
  const glm::dvec2 d1 = s1 - s0, d2 = s2 - s0;
  double cross = cross2(d1, d2);
  if (std::abs(cross) < 1e-6 * (std::abs(d1.x) + std::abs(d1.y)) * (std::abs(d2.x) + std::abs(d2.y))) {
    const long double e1x = (long double)s1.x - s0.x, e1y = (long double)s1.y - s0.y;
    const long double e2x = (long double)s2.x - s0.x, e2y = (long double)s2.y - s0.y;
    cross = static_cast<double>(e1x * e2y - e1y * e2x);
  }
  t.cross = cross * t.inv_area_scale;
  return t;
}

// 7-point degree-5 rule on a triangle (Radon 1948; Stroud T2:5-1), barycentric weights
// summing to 1. Returns E_b[(1+|u(b)|²)^-2] for uniform barycentrics b.
double quadrature_mean(const UnitTriangle& t) {
  constexpr double kA1 = 0.10128650732345633880;  // (6 - √15) / 21
  constexpr double kA2 = 0.47014206410511508977;  // (6 + √15) / 21
  constexpr double kW0 = 0.225;                    // 9 / 40
  constexpr double kW1 = 0.12593918054482715260;  // (155 - √15) / 1200
  constexpr double kW2 = 0.13239415278850618074;  // (155 + √15) / 1200
  const glm::dvec2 o = t.u[0], e1 = t.e[0], e2 = -t.e[2];
  auto at = [&](double b1, double b2) { return pstd_unnormalized(o + b1 * e1 + b2 * e2); };
  double sum = kW0 * at(1.0 / 3.0, 1.0 / 3.0);
  const double b1 = 1.0 - 2.0 * kA1, b2 = 1.0 - 2.0 * kA2;
  sum += kW1 * (at(kA1, kA1) + at(b1, kA1) + at(kA1, b1));
  sum += kW2 * (at(kA2, kA2) + at(b2, kA2) + at(kA2, b2));
  return sum;
}

// θ / |a × b| for a = (-ui, 1), b = (-uj, 1), given c = |a × b| and d = a · b > 0 when
// c → 0. Stable as c → 0 (coincident vertices): the limit is 1/d, no 0/0.
inline double theta_over_cross(double c, double d) {
  if (c < 1e-6 * std::abs(d)) {
    double r = c / d;
    return (1.0 - r * r * (1.0 / 3.0)) / d;
  }
  return std::atan2(c, d) / c;
}

// cross2(a, b) with the products formed in extended precision.
inline double cross2_extended(glm::dvec2 a, glm::dvec2 b) {
  return static_cast<double>(static_cast<long double>(a.x) * b.y - static_cast<long double>(a.y) * b.x);
}
constexpr double kExtendedRatio =
    double(std::numeric_limits<long double>::epsilon()) / std::numeric_limits<double>::epsilon();

// Lambert's formula (Eq. 14): Σ_edges θ_ij (ω_i × ω_j)_z / |ω_i × ω_j| = ±2 × projected solid
// angle. With a_i = (-u_i, 1): a_i × a_j = (e_y, -e_x, cross2(u_i, u_j)), e = u_j - u_i, and
// a_i · a_j = 1 + u_i · u_j. Each term is the projected solid angle of the fan triangle
// (zenith, ω_i, ω_j), so they cancel when T is far from the zenith.
// cz = cross2(u_i, u_j) = cross2(s_i, s_j) / (αx αy) is taken from the exact inputs s; for
// an edge pointing almost at the lobe centre it cancels by ~|u_i||u_j| / |cz|, so
// `extended` forms it in extended precision. *error_scale receives the rounding-error
// scale of the sum in units of the double epsilon (a few ulps of each term plus the
// cancellation in cz, whose error is ~ε (|s_ix s_jy| + |s_iy s_jx|) / (αx αy)).
double lambert_sum(const UnitTriangle& t, bool extended, double* error_scale) {
  double sum = 0.0, err = 0.0;
  const double cz_ratio = extended ? kExtendedRatio : 1.0;
  for (int k = 0; k < 3; ++k) {
    const int j = k == 2 ? 0 : k + 1;
    const glm::dvec2 ui = t.u[k], uj = t.u[j], e = t.e[k];
    const double cz = (extended ? cross2_extended(t.s[k], t.s[j]) : cross2(t.s[k], t.s[j])) * t.inv_area_scale;
    const double c = std::sqrt(glm::dot(e, e) + cz * cz);
    const double d = 1.0 + glm::dot(ui, uj);
    const double toc = theta_over_cross(c, d);
    const double term = cz * toc;
    sum += term;
    const glm::dvec2 si = t.s[k], sj = t.s[j];
    const double cz_scale = (std::abs(si.x * sj.y) + std::abs(si.y * sj.x)) * t.inv_area_scale;
    err += std::abs(term) + cz_ratio * cz_scale * toc;
  }
  *error_scale = err;
  return sum;
}

// 7–15 Gauss–Kronrod on [a, b] for the integrand f; returns the Kronrod value and |K - G|.
template <class F>
void gauss_kronrod_15(const F& f, double a, double b, double* value, double* error) {
  static constexpr double kX[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                   0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                   0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                   0.207784955007898467600689403773245, 0.0};
  static constexpr double kWK[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
  static constexpr double kWG[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
  const double m = 0.5 * (a + b), h = 0.5 * (b - a);
  double fc = f(m);
  double k = kWK[7] * fc, g = kWG[3] * fc;
  for (int i = 0; i < 7; ++i) {
    double fs = f(m - h * kX[i]) + f(m + h * kX[i]);
    k += kWK[i] * fs;
    if (i & 1) g += kWG[i / 2] * fs;
  }
  *value = k * h;
  *error = std::abs((k - g) * h);
}

// Globally adaptive Gauss–Kronrod on [0, 1] with a fixed-size interval list (no
// allocation): bisect the interval with the largest error until the total error is below
// rel_tol · |total|.
template <class F>
double adaptive_integral_01(const F& f, double rel_tol) {
  constexpr int kMaxIntervals = 48;
  struct Interval {
    double a, b, value, error;
  };
  Interval list[kMaxIntervals];
  int n = 1;
  list[0].a = 0.0;
  list[0].b = 1.0;
  gauss_kronrod_15(f, 0.0, 1.0, &list[0].value, &list[0].error);
  double total = list[0].value, error = list[0].error;
  while (n < kMaxIntervals && error > rel_tol * std::abs(total) && error > 1e-300) {
    int worst = 0;
    for (int i = 1; i < n; ++i)
      if (list[i].error > list[worst].error) worst = i;
    Interval w = list[worst];
    double mid = 0.5 * (w.a + w.b);
    Interval l{w.a, mid, 0.0, 0.0}, r{mid, w.b, 0.0, 0.0};
    gauss_kronrod_15(f, l.a, l.b, &l.value, &l.error);
    gauss_kronrod_15(f, r.a, r.b, &r.value, &r.error);
    list[worst] = l;
    list[n++] = r;
    total = 0.0;
    error = 0.0;
    for (int i = 0; i < n; ++i) {
      total += list[i].value;
      error += list[i].error;
    }
  }
  return total;
}

// Mean of (1+|u|²)^-2 over a thin (or collinear) triangle. Coordinates: x along the longest
// edge A→B (length L), y across towards C (height h, possibly 0). The pushforward of the
// uniform measure on T onto the x axis is the tent density 2·tent(x)/L with its apex at the
// foot x_C of C; across, the cross-section at x is the segment [0, h·tent(x)], averaged
// with a Gauss–Legendre rule.
// ∫_0^1 w(τ) / Q(τ)² dτ for Q(τ) = 1 + |p + τ d|² = Aτ² + Bτ + C, with w(τ) = τ
// (rising) or 1 − τ (falling). Closed form: with Δ = 4AC − B² > 0 (Q has no real root),
//   J0 = ∫ dτ/Q  = (2/√Δ) [atan((2A + B)/√Δ) − atan(B/√Δ)]
//   I0 = ∫ dτ/Q² = [(2Aτ + B)/(Δ Q)]_0^1 + (2A/Δ) J0
//   I1 = ∫ τ dτ/Q² = [−(Bτ + 2C)/(Δ Q)]_0^1 − (B/Δ) J0.
void segment_moments(glm::dvec2 p, glm::dvec2 d, double* i0, double* i1) {
  const double A = glm::dot(d, d), B = 2.0 * glm::dot(p, d), C = 1.0 + glm::dot(p, p);
  if (A < 1e-4 * C) {
    // Short against ℓ: the closed form's brackets cancel (they are divided by Δ ~ |d|²).
    // 1/Q² is nearly constant: 3-point Gauss–Legendre, relative error ~ (|d|/ℓ)^6.
    constexpr double kX[3] = {0.11270166537925831148, 0.5, 0.88729833462074168852};
    constexpr double kW[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    *i0 = *i1 = 0.0;
    for (int q = 0; q < 3; ++q) {
      double f = 1.0 / sqr(A * kX[q] * kX[q] + B * kX[q] + C);
      *i0 += kW[q] * f;
      *i1 += kW[q] * kX[q] * f;
    }
    return;
  }
  // Δ = 4(|d|² (1 + |p|²) − (p·d)²) = 4(|d|² + (p × d)²): no cancellation.
  const double delta = 4.0 * (A + sqr(cross2(p, d)));
  const double root = std::sqrt(delta);
  const double x1 = (2.0 * A + B) / root, x0 = B / root;
  // atan(x1) − atan(x0) without cancellation: atan((x1 − x0)/(1 + x1 x0)), x1 − x0 = 2A/√Δ.
  const double num = 2.0 * A / root, den = 1.0 + x1 * x0;
  const double datan = den > 0.0 ? std::atan(num / den) : std::atan2(num, den);
  const double j0 = 2.0 / root * datan;
  const double q1 = A + B + C, q0 = C;
  *i0 = ((2.0 * A + B) / q1 - B / q0) / delta + 2.0 * A / delta * j0;
  *i1 = (-(B + 2.0 * C) / q1 + 2.0 * C / q0) / delta - B / delta * j0;
}

// thin_mean for a negligible width: the cross-section's midpoint runs along two straight
// pieces (a → foot of C, foot of C → b), weighted by the tent, so the mean has a closed
// form (segment_moments). Returns E[(1+|u|²)^-2] / 2 as thin_mean's integrals do.
double thin_mean_closed_form(glm::dvec2 a, glm::dvec2 dir, glm::dvec2 nrm, double h, double xc,
                             double len) {
  const double frac_left = xc / len;
  double mean = 0.0, i0, i1;
  if (frac_left > 0.0) {  // p(τ) = a + τ (xc dir + h/2 nrm), weight τ
    segment_moments(a, xc * dir + 0.5 * h * nrm, &i0, &i1);
    mean += frac_left * i1;
  }
  if (frac_left < 1.0) {  // p(τ) = a + xc dir + h/2 nrm + τ ((len − xc) dir − h/2 nrm), weight 1 − τ
    segment_moments(a + xc * dir + 0.5 * h * nrm, (len - xc) * dir - 0.5 * h * nrm, &i0, &i1);
    mean += (1.0 - frac_left) * (i0 - i1);
  }
  return mean;
}

double thin_mean(const UnitTriangle& t) {
  int k = 0;  // longest edge e[k] = u[k+1] - u[k]
  double best = glm::dot(t.e[0], t.e[0]);
  for (int i = 1; i < 3; ++i) {
    double l2 = glm::dot(t.e[i], t.e[i]);
    if (l2 > best) {
      best = l2;
      k = i;
    }
  }
  const glm::dvec2 a = t.u[k], ab = t.e[k], ac = -t.e[(k + 2) % 3];
  const double len = std::sqrt(best);
  const glm::dvec2 dir = ab / len, nrm(-dir.y, dir.x);
  const double h = glm::dot(ac, nrm);
  const double xc = std::clamp(glm::dot(ac, dir), 0.0, len);
  const double frac_left = xc / len;
  // Gauss–Legendre across the width: 1 point when the width is negligible (error
  // ~ (h/ℓ)²), else 3 points (error ~ (h/ℓ)^6).
  const bool wide = std::abs(h) > 1e-4 * t.ell;
  auto cross_mean = [&](double x, double height) {
    glm::dvec2 p = a + x * dir;
    if (!wide) return pstd_unnormalized(p + 0.5 * height * nrm);
    constexpr double kG = 0.38729833462074168852;  // √(3/5) / 2
    return (4.0 / 9.0) * pstd_unnormalized(p + 0.5 * height * nrm) +
           (5.0 / 18.0) * (pstd_unnormalized(p + (0.5 - kG) * height * nrm) +
                           pstd_unnormalized(p + (0.5 + kG) * height * nrm));
  };
  if (!wide) return 2.0 * thin_mean_closed_form(a, dir, nrm, h, xc, len);
  constexpr double kTol = 1e-7;  // |K15 - G7|: the true error is far smaller
  double mean = 0.0;
  if (frac_left > 0.0) {  // x = xc·τ, tent = τ
    auto left = [&](double tau) { return tau * cross_mean(xc * tau, h * tau); };
    mean += frac_left * adaptive_integral_01(left, kTol);
  }
  if (frac_left < 1.0) {  // x = xc + (L - xc)·τ, tent = 1 - τ
    auto right = [&](double tau) {
      return (1.0 - tau) * cross_mean(xc + (len - xc) * tau, h * (1.0 - tau));
    };
    mean += (1.0 - frac_left) * adaptive_integral_01(right, kTol);
  }
  return 2.0 * mean;
}

// Picks the evaluation path and returns ∫_T' Pstd du (integral) and E_b[Pstd] (mean).
// want_mean selects which one the caller needs (the other may be left unset).
void evaluate(const UnitTriangle& t, bool want_mean, double* integral, double* mean) {
  const double area = 0.5 * std::abs(t.cross);
  if (t.diameter2 < sqr(kQuadDiameter * t.ell)) {
    double m = quadrature_mean(t) * kInvPi;
    *mean = m;
    *integral = area * m;
    return;
  }
  // Width (height over the longest edge) = 2·area/diameter.
  const double diameter = std::sqrt(t.diameter2);
  if (2.0 * area < kThinWidth * t.ell * diameter) {
    double m = thin_mean(t) * kInvPi;
    *mean = m;
    *integral = area * m;
    return;
  }
  double err;
  double sum = lambert_sum(t, false, &err);
  if (std::abs(sum) < kLambertCondition * err) sum = lambert_sum(t, true, &err);
  if (std::abs(sum) < kLambertCondition * err) {
    double m = thin_mean(t) * kInvPi;
    *mean = m;
    *integral = area * m;
    return;
  }
  *integral = std::abs(sum) * (0.5 * kInvPi);  // Eq. 14: |Σ| / (2π)
  if (want_mean) *mean = *integral / area;
}

}  // namespace

double ggx_triangle_integral(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha) {
  // Degenerate in the caller's slope coordinates (collinear there may not be exactly
  // collinear after scaling by 1/α): no area, integral exactly 0. Also catches NaN input.
  if (!(cross2(s1 - s0, s2 - s0) != 0.0)) return 0.0;
  UnitTriangle t = make_unit_triangle(s0, s1, s2, alpha);
  if (!(t.cross != 0.0)) return 0.0;
  double integral = 0.0, mean = 0.0;
  evaluate(t, false, &integral, &mean);
  return integral;
}

double ggx_triangle_mean_density(glm::dvec2 s0, glm::dvec2 s1, glm::dvec2 s2, glm::dvec2 alpha) {
  UnitTriangle t = make_unit_triangle(s0, s1, s2, alpha);
  double integral = 0.0, mean = 0.0;
  evaluate(t, true, &integral, &mean);
  return mean / (alpha.x * alpha.y);  // E[P(s)] = E[Pstd(u)] / (αx αy)
}

float ggx_triangle_integral(glm::vec2 s0, glm::vec2 s1, glm::vec2 s2, glm::vec2 alpha) {
  return static_cast<float>(ggx_triangle_integral(glm::dvec2(s0), glm::dvec2(s1), glm::dvec2(s2),
                                                  glm::dvec2(alpha)));
}

float ggx_triangle_mean_density(glm::vec2 s0, glm::vec2 s1, glm::vec2 s2, glm::vec2 alpha) {
  return static_cast<float>(ggx_triangle_mean_density(glm::dvec2(s0), glm::dvec2(s1),
                                                      glm::dvec2(s2), glm::dvec2(alpha)));
}

}  // namespace glint
