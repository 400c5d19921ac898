// ∫_T P ds and ⟨P⟩_T against adaptive numerical integration (docs/method.md §2; paper Eq. 13–14).
#include <glint/core/rng.h>
#include <glint/ndf/slope.h>
#include <glint/ndf/triangle_integral.h>
#include <gtest/gtest.h>

#include <cstdio>

#include "support/numerical_integration.h"
#include "support/rel_err.h"

namespace glint {
namespace {

struct Tri {
  glm::dvec2 s[3];
  glm::dvec2 alpha;
};

double reference_integral(const Tri& t, double rel_tol = 1e-9) {
  auto f = [&](glm::dvec2 s) { return pdf_ggx_slope(s, t.alpha); };
  test::IntegrationOptions opt;
  opt.rel_tol = rel_tol;
  opt.max_regions = 400000;
  test::IntegrationResult r = test::integrate_triangle(f, t.s[0], t.s[1], t.s[2], opt);
  EXPECT_TRUE(r.converged);
  return r.value;
}

// E over uniform barycentrics of P(s(b)) as a 2D integral over the barycentric simplex:
// valid for degenerate triangles too.
double reference_mean(const Tri& t, double rel_tol = 1e-10) {
  auto f = [&](glm::dvec2 b) {
    glm::dvec2 s = t.s[0] + b.x * (t.s[1] - t.s[0]) + b.y * (t.s[2] - t.s[0]);
    return 2.0 * pdf_ggx_slope(s, t.alpha);
  };
  test::IntegrationOptions opt;
  opt.rel_tol = rel_tol;
  opt.max_regions = 400000;
  return test::integrate_triangle(f, glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(0, 1), opt).value;
}

using test::rel_err;

double log_uniform(Rng& rng, double lo, double hi) {
  return lo * std::pow(hi / lo, rng.next_double());
}

glm::dvec2 random_dir(Rng& rng) {
  double phi = 2.0 * kPi * rng.next_double();
  return glm::dvec2(std::cos(phi), std::sin(phi));
}

glm::dvec2 random_alpha(Rng& rng) {
  double ax = log_uniform(rng, 0.01, 1.0);
  double ay = std::clamp(ax * log_uniform(rng, 0.01, 100.0), 1e-3, 1.0);
  return rng.next_double() < 0.5 ? glm::dvec2(ax, ay) : glm::dvec2(ay, ax);
}

// A triangle given in unit-roughness space, mapped to slopes.
Tri from_unit(const glm::dvec2 u[3], glm::dvec2 alpha) {
  return Tri{{u[0] * alpha, u[1] * alpha, u[2] * alpha}, alpha};
}

struct ErrorTracker {
  double worst = 0.0;
  std::string where;
  void add(double e, const Tri& t) {
    if (e > worst) {
      worst = e;
      char buf[256];
      std::snprintf(buf, sizeof(buf), "s=(%a,%a) (%a,%a) (%a,%a) alpha=(%a,%a)", t.s[0].x,
                    t.s[0].y, t.s[1].x, t.s[1].y, t.s[2].x, t.s[2].y, t.alpha.x, t.alpha.y);
      where = buf;
    }
  }
};

TEST(TriangleIntegral, RandomTrianglesAllScales) {
  Rng rng(1234);
  ErrorTracker err, err_mean;
  const int n = 1500;
  for (int i = 0; i < n; ++i) {
    glm::dvec2 alpha = random_alpha(rng);
    double size = log_uniform(rng, 1e-6, 1e2);
    double dist;
    switch (i % 3) {
      case 0: dist = log_uniform(rng, 1e-3, 1e3); break;
      case 1: dist = 5.0 * rng.next_double(); break;
      default: dist = 1e3 * rng.next_double(); break;
    }
    glm::dvec2 c = dist * random_dir(rng);
    // Random shape: vertices in a disk of radius size/2, optionally stretched.
    double stretch = (i % 5 == 0) ? log_uniform(rng, 1.0, 1e3) : 1.0;
    glm::dvec2 axis = random_dir(rng);
    glm::dvec2 u[3];
    for (auto& v : u) {
      glm::dvec2 p = 0.5 * size * std::sqrt(rng.next_double()) * random_dir(rng);
      glm::dvec2 along = glm::dot(p, axis) * axis;
      v = c + along + (p - along) / stretch;
    }
    Tri t = from_unit(u, alpha);
    double ref = reference_integral(t);
    if (!(ref > 0.0)) continue;
    double v = ggx_triangle_integral(t.s[0], t.s[1], t.s[2], t.alpha);
    err.add(rel_err(v, ref), t);
    double area = 0.5 * std::abs(cross2(t.s[1] - t.s[0], t.s[2] - t.s[0]));
    double m = ggx_triangle_mean_density(t.s[0], t.s[1], t.s[2], t.alpha);
    err_mean.add(rel_err(m * area, ref), t);
  }
  std::printf("[ accuracy ] random triangles: worst relative error integral %.3g, mean %.3g\n", err.worst,
              err_mean.worst);
  EXPECT_LE(err.worst, 1e-4) << err.where;
  EXPECT_LE(err_mean.worst, 1e-4) << err_mean.where;
}

TEST(TriangleIntegral, Slivers) {
  Rng rng(99);
  ErrorTracker err, err_mean;
  for (int i = 0; i < 300; ++i) {
    glm::dvec2 alpha = (i % 2) ? random_alpha(rng) : glm::dvec2(0.2);
    double len = log_uniform(rng, 1.0, 1e2);
    double width = log_uniform(rng, 1e-6, 1e-2);
    double dist = (i % 3 == 0) ? 1e3 * rng.next_double() : (i % 3 == 1 ? 3.0 * rng.next_double() : log_uniform(rng, 1, 1e3));
    glm::dvec2 c = dist * random_dir(rng);
    // Orientation: random, radial or tangential to the lobe.
    glm::dvec2 dir = random_dir(rng);
    if (i % 4 == 1 && dist > 0) dir = glm::normalize(c);
    if (i % 4 == 2 && dist > 0) dir = glm::dvec2(-c.y, c.x) / glm::length(c);
    glm::dvec2 nrm(-dir.y, dir.x);
    double apex = rng.next_double();  // where the third vertex projects along the edge
    glm::dvec2 u[3] = {c - 0.5 * len * dir, c + 0.5 * len * dir, c + (apex - 0.5) * len * dir + width * nrm};
    Tri t = from_unit(u, alpha);
    double ref = reference_integral(t);
    double v = ggx_triangle_integral(t.s[0], t.s[1], t.s[2], t.alpha);
    err.add(rel_err(v, ref), t);
    double area = 0.5 * std::abs(cross2(t.s[1] - t.s[0], t.s[2] - t.s[0]));
    err_mean.add(rel_err(ggx_triangle_mean_density(t.s[0], t.s[1], t.s[2], t.alpha) * area, ref), t);
  }
  std::printf("[ accuracy ] slivers: worst relative error integral %.3g, mean %.3g\n", err.worst, err_mean.worst);
  EXPECT_LE(err.worst, 1e-4) << err.where;
  EXPECT_LE(err_mean.worst, 1e-4) << err_mean.where;
}

// Both sides of the diameter switch between the quadrature and Lambert (at 1% of ℓ).
TEST(TriangleIntegral, DiameterSwitchBothSides) {
  Rng rng(5);
  ErrorTracker err;
  for (double dist : {0.0, 0.5, 1.0, 3.0, 30.0, 300.0, 1000.0}) {
    for (double factor : {0.98, 0.999, 1.0, 1.001, 1.02}) {
      for (int rep = 0; rep < 6; ++rep) {
        glm::dvec2 alpha = rep < 3 ? glm::dvec2(0.1) : random_alpha(rng);
        glm::dvec2 c = dist * random_dir(rng);
        double ell = std::max(1.0, dist);
        double diam = 0.01 * ell * factor;
        // An equilateral-ish triangle whose longest edge is exactly `diam`.
        glm::dvec2 d = random_dir(rng), n(-d.y, d.x);
        glm::dvec2 u[3] = {c - 0.5 * diam * d, c + 0.5 * diam * d, c + (0.8 * diam * (rng.next_double() - 0.5)) * d + 0.6 * diam * n};
        // Re-centre so the centroid is at c (the switch uses the centroid).
        glm::dvec2 shift = c - (u[0] + u[1] + u[2]) / 3.0;
        for (auto& v : u) v += shift;
        Tri t = from_unit(u, alpha);
        double ref = reference_integral(t, 1e-11);
        double v = ggx_triangle_integral(t.s[0], t.s[1], t.s[2], t.alpha);
        err.add(rel_err(v, ref), t);
        double area = 0.5 * std::abs(cross2(t.s[1] - t.s[0], t.s[2] - t.s[0]));
        err.add(rel_err(ggx_triangle_mean_density(t.s[0], t.s[1], t.s[2], t.alpha) * area, ref), t);
      }
    }
  }
  std::printf("[ accuracy ] diameter switch: worst relative error %.3g\n", err.worst);
  EXPECT_LE(err.worst, 1e-6) << err.where;  // both paths are far better than 1e-4 here
}

TEST(TriangleIntegral, DegenerateIsZeroNeverNan) {
  const glm::dvec2 alpha(0.3, 0.1);
  const glm::dvec2 p(0.25, -0.5), q(0.75, 0.5), v(0.375, 0.25);
  const Tri cases[] = {
      {{p, p, p}, alpha},                           // all coincident
      {{p, p, q}, alpha},                           // two coincident
      {{p, q, q}, alpha},
      {{p, p + 4.0 * v, p + 10.0 * v}, alpha},      // collinear (exact in binary)
      {{p + 10.0 * v, p, p + 4.0 * v}, alpha},
      {{glm::dvec2(300.0, 100.0), glm::dvec2(300.0, 100.0), glm::dvec2(300.0, 100.0)}, alpha},
      {{glm::dvec2(300.0, 0.0), glm::dvec2(250.0, 0.0), glm::dvec2(-20.0, 0.0)}, alpha},
      {{glm::dvec2(0.0), glm::dvec2(0.0), glm::dvec2(0.0)}, alpha},
  };
  for (const Tri& t : cases) {
    EXPECT_EQ(ggx_triangle_integral(t.s[0], t.s[1], t.s[2], t.alpha), 0.0);
    double m = ggx_triangle_mean_density(t.s[0], t.s[1], t.s[2], t.alpha);
    EXPECT_TRUE(std::isfinite(m) && m > 0.0) << m;
    float fi = ggx_triangle_integral(glm::vec2(t.s[0]), glm::vec2(t.s[1]), glm::vec2(t.s[2]), glm::vec2(t.alpha));
    EXPECT_EQ(fi, 0.0f);
    // The mean of a coincident triangle is P at the point.
    if (t.s[0] == t.s[1] && t.s[1] == t.s[2]) {
      EXPECT_NEAR(m, pdf_ggx_slope(t.s[0], alpha), 1e-12 * m);
    }
  }
}

// Pushforward of the uniform triangle measure onto the line: a tent between the projected
// vertices with its apex at the middle one.
double tent_reference(double t0, double t1, double t2, const std::function<double(double)>& f) {
  double t[3] = {t0, t1, t2};
  std::sort(t, t + 3);
  double peak = 2.0 / (t[2] - t[0]);
  double v = 0.0;
  if (t[1] > t[0])
    v += test::integrate_1d([&](double x) { return f(x) * peak * (x - t[0]) / (t[1] - t[0]); }, t[0], t[1], {1e-12}).value;
  if (t[2] > t[1])
    v += test::integrate_1d([&](double x) { return f(x) * peak * (t[2] - x) / (t[2] - t[1]); }, t[1], t[2], {1e-12}).value;
  return v;
}

TEST(TriangleIntegral, MeanDensityOfCollinearTriangles) {
  ErrorTracker err;
  Rng rng(17);
  const glm::dvec2 alphas[] = {glm::dvec2(0.1), glm::dvec2(0.5, 0.02), glm::dvec2(0.03, 0.9)};
  for (const glm::dvec2 alpha : alphas) {
    for (int i = 0; i < 40; ++i) {
      // Dyadic points on a line, so the triangle is exactly collinear in binary.
      glm::dvec2 p = glm::round(glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5) * 64.0) / 16.0;
      glm::dvec2 v = glm::round(glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5) * 64.0) / 32.0;
      if (v == glm::dvec2(0.0)) v = glm::dvec2(0.5, 0.25);
      double t[3] = {std::round(20.0 * (rng.next_double() - 0.5)), std::round(20.0 * (rng.next_double() - 0.5)),
                     std::round(20.0 * (rng.next_double() - 0.5))};
      if (i % 5 == 0) t[1] = t[0];  // two coincident vertices
      if (t[0] == t[2] && t[1] == t[2]) t[2] += 3.0;
      Tri tri{{p + t[0] * v, p + t[1] * v, p + t[2] * v}, alpha};
      ASSERT_EQ(cross2(tri.s[1] - tri.s[0], tri.s[2] - tri.s[0]), 0.0);
      double m = ggx_triangle_mean_density(tri.s[0], tri.s[1], tri.s[2], alpha);
      auto f = [&](double x) { return pdf_ggx_slope(p + x * v, alpha); };
      double ref1d = tent_reference(t[0], t[1], t[2], f);
      if (i % 8 == 0) {  // cross-check the 1D reference against the 2D barycentric one
        double ref2d = reference_mean(tri, 1e-8);
        EXPECT_LE(rel_err(ref1d, ref2d), 1e-6);
      }
      err.add(rel_err(m, ref1d), tri);
      EXPECT_EQ(ggx_triangle_integral(tri.s[0], tri.s[1], tri.s[2], alpha), 0.0);
    }
  }
  // Far from the lobe and long (a brushed map's slopes along one line).
  for (double dist : {50.0, 500.0, 1000.0}) {
    glm::dvec2 alpha(0.25);
    Tri tri{{glm::dvec2(dist, -10.0), glm::dvec2(dist, 12.5), glm::dvec2(dist, 3.0)}, alpha};
    double m = ggx_triangle_mean_density(tri.s[0], tri.s[1], tri.s[2], alpha);
    err.add(rel_err(m, reference_mean(tri)), tri);
  }
  std::printf("[ accuracy ] collinear mean density: worst relative error %.3g\n", err.worst);
  EXPECT_LE(err.worst, 1e-6) << err.where;
}

// The thin path's closed form (segment moments) across scales: segments 1e-2 α to 1e2 α
// long, up to 1e3 α from the lobe centre, all orientations, the middle vertex anywhere
// (also at an end).
TEST(TriangleIntegral, CollinearClosedFormAcrossScales) {
  ErrorTracker err;
  Rng rng(23);
  for (int i = 0; i < 3000; ++i) {
    glm::dvec2 alpha(std::pow(10.0, -3.0 + 2.0 * rng.next_double()), std::pow(10.0, -3.0 + 2.0 * rng.next_double()));
    double dist = std::pow(10.0, -1.0 + 4.0 * rng.next_double());  // in α
    double phi = 2.0 * kPi * rng.next_double(), psi = 2.0 * kPi * rng.next_double();
    glm::dvec2 p = dist * glm::dvec2(std::cos(phi), std::sin(phi)) * alpha;
    glm::dvec2 v = glm::dvec2(std::cos(psi), std::sin(psi)) * alpha;
    double len = std::pow(10.0, -2.0 + 4.0 * rng.next_double());
    double t[3] = {0.0, len, len * (i % 7 == 0 ? 1.0 : rng.next_double())};
    Tri tri{{p + t[0] * v, p + t[1] * v, p + t[2] * v}, alpha};
    double m = ggx_triangle_mean_density(tri.s[0], tri.s[1], tri.s[2], alpha);
    auto f = [&](double x) { return pdf_ggx_slope(p + x * v, alpha); };
    err.add(rel_err(m, tent_reference(t[0], t[1], t[2], f)), tri);
  }
  std::printf("[ accuracy ] collinear closed form across scales: worst relative error %.3g\n", err.worst);
  EXPECT_LE(err.worst, 1e-6) << err.where;
}

TEST(TriangleIntegral, MeanDensityOfThinTriangles) {
  // Width far below 1e-7 ℓ: the segment path; the mean must still match the 2D mean.
  ErrorTracker err;
  const glm::dvec2 alpha(0.2, 0.05);
  for (double width : {1e-12, 1e-9, 1e-8}) {
    for (double dist : {0.0, 2.0, 100.0}) {
      glm::dvec2 u[3] = {glm::dvec2(dist - 40.0, 1.0), glm::dvec2(dist + 60.0, 1.0), glm::dvec2(dist + 5.0, 1.0 + width)};
      Tri t = from_unit(u, alpha);
      double m = ggx_triangle_mean_density(t.s[0], t.s[1], t.s[2], t.alpha);
      err.add(rel_err(m, reference_mean(t, 1e-9)), t);
      double area = 0.5 * std::abs(cross2(t.s[1] - t.s[0], t.s[2] - t.s[0]));
      err.add(rel_err(ggx_triangle_integral(t.s[0], t.s[1], t.s[2], t.alpha), m * area), t);
    }
  }
  std::printf("[ accuracy ] thin mean density: worst relative error %.3g\n", err.worst);
  EXPECT_LE(err.worst, 1e-6) << err.where;
}

TEST(TriangleIntegral, AdditivityOfMidpointSplit) {
  Rng rng(2024);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    glm::dvec2 alpha = random_alpha(rng);
    double size = log_uniform(rng, 1e-5, 1e2);
    double dist = (i % 2) ? log_uniform(rng, 1e-2, 1e3) : 4.0 * rng.next_double();
    glm::dvec2 c = dist * random_dir(rng);
    glm::dvec2 u[3];
    for (auto& v : u) v = c + 0.5 * size * random_dir(rng) * std::sqrt(rng.next_double());
    Tri t = from_unit(u, alpha);
    const glm::dvec2 *s = t.s;
    glm::dvec2 m01 = 0.5 * (s[0] + s[1]), m12 = 0.5 * (s[1] + s[2]), m20 = 0.5 * (s[2] + s[0]);
    double whole = ggx_triangle_integral(s[0], s[1], s[2], alpha);
    double parts = ggx_triangle_integral(s[0], m01, m20, alpha) + ggx_triangle_integral(m01, s[1], m12, alpha) +
                   ggx_triangle_integral(m20, m12, s[2], alpha) + ggx_triangle_integral(m12, m20, m01, alpha);
    if (whole > 0.0) worst = std::max(worst, rel_err(parts, whole));
  }
  std::printf("[ accuracy ] additivity: worst relative difference %.3g\n", worst);
  EXPECT_LE(worst, 1e-4);
}

// The square [-L, L]² (unit roughness) tiled by triangles of all sizes and shapes (fine at
// the centre, hundreds of α at the rim) sums to the square's mass.
TEST(TriangleIntegral, TiledPlaneSumsToOne) {
  const double L = 1e4;
  // Exact mass of the square: inner integral in closed form, outer numerically.
  auto strip = [&](double x) {
    double a2 = 1.0 + x * x, a = std::sqrt(a2);
    return (L / (a2 * (a2 + L * L)) + std::atan(L / a) / (a2 * a)) / kPi;
  };
  const double mass = test::integrate_1d(strip, -L, L, {1e-13}).value;
  EXPECT_NEAR(mass, 1.0, 3e-8);
  for (glm::dvec2 alpha : {glm::dvec2(1.0), glm::dvec2(0.3, 0.004)}) {
    const int n = 200;
    const double c = 9.0;
    std::vector<double> x(n + 1);
    for (int k = 0; k <= n; ++k) x[k] = L * std::sinh(c * (2.0 * k / n - 1.0)) / std::sinh(c);
    long double sum = 0.0L;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        glm::dvec2 p00(x[i], x[j]), p10(x[i + 1], x[j]), p01(x[i], x[j + 1]), p11(x[i + 1], x[j + 1]);
        p00 *= alpha;
        p10 *= alpha;
        p01 *= alpha;
        p11 *= alpha;
        sum += ggx_triangle_integral(p00, p10, p11, alpha);
        sum += ggx_triangle_integral(p00, p11, p01, alpha);
      }
    }
    std::printf("[ accuracy ] tiled square: sum %.12f vs mass %.12f\n", double(sum), mass);
    EXPECT_NEAR(double(sum), mass, 1e-7);
  }
}

TEST(TriangleIntegral, FloatOverloadsPromote) {
  // Inputs are dyadic with <= 20 bits so they are exact in float: an optimizer may elide a
  // double -> float -> double round trip of the test inputs themselves (GCC 12 at -O3).
  auto dyadic = [](double x) { return float(std::ldexp(std::round(std::ldexp(x, 20)), -20)); };
  Rng rng(8);
  for (int i = 0; i < 200; ++i) {
    glm::vec2 alpha(dyadic(log_uniform(rng, 0.05, 1.0)), dyadic(log_uniform(rng, 0.05, 1.0)));
    glm::vec2 s[3];
    for (auto& v : s) v = glm::vec2(dyadic(rng.next_double() - 0.5), dyadic(rng.next_double() - 0.5));
    double d = ggx_triangle_integral(glm::dvec2(s[0]), glm::dvec2(s[1]), glm::dvec2(s[2]), glm::dvec2(alpha));
    EXPECT_EQ(ggx_triangle_integral(s[0], s[1], s[2], alpha), float(d));
    double md = ggx_triangle_mean_density(glm::dvec2(s[0]), glm::dvec2(s[1]), glm::dvec2(s[2]), glm::dvec2(alpha));
    EXPECT_EQ(ggx_triangle_mean_density(s[0], s[1], s[2], alpha), float(md));
  }
}

TEST(TriangleIntegral, VertexOrderIsFree) {
  Rng rng(31);
  for (int i = 0; i < 200; ++i) {
    glm::dvec2 alpha = random_alpha(rng);
    glm::dvec2 c = log_uniform(rng, 1e-2, 1e2) * random_dir(rng);
    double size = log_uniform(rng, 1e-4, 1e1);
    glm::dvec2 s[3];
    for (auto& v : s) v = (c + size * random_dir(rng)) * alpha;
    double a = ggx_triangle_integral(s[0], s[1], s[2], alpha);
    EXPECT_NEAR(ggx_triangle_integral(s[2], s[1], s[0], alpha), a, 1e-9 * a);
    EXPECT_NEAR(ggx_triangle_integral(s[1], s[2], s[0], alpha), a, 1e-9 * a);
  }
}

}  // namespace
}  // namespace glint
