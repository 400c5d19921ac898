// Sampling P restricted to a slope triangle (docs/method.md §3; paper §3.6): χ² against the pdf,
// normalization, importance quality, and the exact sample/pdf pairing.
#include <glint/core/rng.h>
#include <glint/ndf/slope.h>
#include <glint/ndf/triangle_integral.h>
#include <glint/ndf/triangle_sampling.h>
#include <gtest/gtest.h>

#include <cstdio>

#include "support/chi2.h"
#include "support/numerical_integration.h"

namespace glint {
namespace {

struct Case {
  const char* name;
  glm::dvec2 s[3];
  glm::dvec2 alpha;
  // Expected range of pdf / (P / ∫_T P). The bilinear cosine from the vertices is good
  // unless the lobe centre (the cosine maximum) is inside T or T reaches far into the tails;
  // there the estimator weight target/pdf is still bounded by 1/lo.
  double lo = 0.5, hi = 2.0;
};

// Triangles given in unit-roughness units u, mapped to slopes s = α u.
Case unit_case(const char* name, glm::dvec2 u0, glm::dvec2 u1, glm::dvec2 u2, glm::dvec2 alpha,
               double lo = 0.5, double hi = 2.0) {
  return Case{name, {u0 * alpha, u1 * alpha, u2 * alpha}, alpha, lo, hi};
}

// Equilateral triangle of diameter `diam` centred at c (unit-roughness units).
Case equilateral(const char* name, glm::dvec2 c, double diam, glm::dvec2 alpha) {
  glm::dvec2 v[3];
  for (int k = 0; k < 3; ++k) {
    double phi = 0.3 + 2.0 * kPi * k / 3.0;
    v[k] = c + diam / std::sqrt(3.0) * glm::dvec2(std::cos(phi), std::sin(phi));
  }
  return unit_case(name, v[0], v[1], v[2], alpha);
}

std::vector<Case> cases() {
  const glm::dvec2 a(0.2, 0.1);
  const double ell = std::sqrt(5.0);  // |(2, 1)|: the switch sits at diameter 0.01 ℓ
  return {
      equilateral("small (uniform branch)", glm::dvec2(0.3, 0.2), 0.005, a),
      unit_case("medium", glm::dvec2(0.2, -0.5), glm::dvec2(1.3, 0.1), glm::dvec2(-0.4, 0.7), a),
      unit_case("medium, off-centre", glm::dvec2(1.5, 0.2), glm::dvec2(2.6, 0.9), glm::dvec2(1.2, 1.4), a),
      unit_case("large, holds the peak", glm::dvec2(-40, -30), glm::dvec2(60, -20), glm::dvec2(-10, 70), a, 0.4, 40.0),
      unit_case("large, peak outside", glm::dvec2(2, 1), glm::dvec2(90, 10), glm::dvec2(30, 80), a),
      unit_case("far tail", glm::dvec2(480, 10), glm::dvec2(520, -15), glm::dvec2(505, 30), a),
      Case{"anisotropic 100:1", {{0.1, 0.002}, {-0.3, 0.01}, {0.2, -0.008}}, glm::dvec2(0.3, 0.003), 0.4, 2.0},
      Case{"anisotropic, off-centre", {{0.5, 0.004}, {0.8, 0.01}, {0.6, -0.002}}, glm::dvec2(0.3, 0.003)},
      equilateral("switch - 1%", glm::dvec2(2.0, 1.0), 0.0099 * ell, a),
      equilateral("switch + 1%", glm::dvec2(2.0, 1.0), 0.0101 * ell, a),
      unit_case("sliver 30 x 1e-4", glm::dvec2(-12, 0.3), glm::dvec2(18, 0.3), glm::dvec2(-2, 0.3001), a, 0.2, 5.0),
      unit_case("far radial sliver", glm::dvec2(300, 0.0), glm::dvec2(340, 0.5), glm::dvec2(320, 0.26), a),
  };
}

double area_of(const Case& c) { return 0.5 * std::abs(cross2(c.s[1] - c.s[0], c.s[2] - c.s[0])); }

// The uniform square parametrization of the triangle (a smooth χ² domain: no edges inside
// cells): ξ ↦ b = (r(1 - ξ1), r ξ1), r = √ξ0, with constant Jacobian area(T).
glm::dvec2 square_to_slope(const Case& c, glm::dvec2 xi) {
  double r = std::sqrt(xi.x);
  return c.s[0] + r * (1.0 - xi.y) * (c.s[1] - c.s[0]) + r * xi.y * (c.s[2] - c.s[0]);
}
glm::dvec2 barycentric_to_square(glm::dvec2 b) {
  double r = b.x + b.y;
  return glm::dvec2(r * r, r > 0.0 ? b.y / r : 0.0);
}

TEST(TriangleSampling, Chi2AgainstPdf) {
  const std::vector<Case> all = cases();
  for (size_t ci = 0; ci < all.size(); ++ci) {
    const Case& c = all[ci];
    Rng rng(77 + ci);
    const size_t n = 300000;
    const double area = area_of(c);
    std::vector<glm::dvec2> xs;
    xs.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      TriangleSlopeSample ts;
      ASSERT_TRUE(sample_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha,
                                      glm::dvec2(rng.next_double(), rng.next_double()), &ts));
      xs.push_back(barycentric_to_square(ts.barycentric));
    }
    auto pdf = [&](glm::dvec2 xi) {
      return pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, square_to_slope(c, xi)) * area;
    };
    test::Chi2Options opt;
    opt.test_count = int(all.size()) + 1;
    // The square pdf is steep near ξ0 = 0 when P peaks at vertex 0: adaptive cells.
    opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
    opt.simpson_tolerance = 1e-7;
    opt.simpson_max_depth = 12;
    test::Chi2Result r = test::chi2_test(xs, pdf, test::Chi2Domain{glm::dvec2(0.0), glm::dvec2(1.0), 24, 24}, opt);
    EXPECT_TRUE(r.passed) << c.name << "\n" << r.report;
    EXPECT_NEAR(r.pdf_integral, 1.0, 1e-4) << c.name;
    std::printf("[ chi2     ] %-24s p = %.4f (dof %d)\n", c.name, r.p_value, r.dof);
  }
}

// Directly in slope space, cells cut by the triangle's edges (adaptive integration).
TEST(TriangleSampling, Chi2InSlopeSpace) {
  const Case c = unit_case("medium", glm::dvec2(0.2, -0.5), glm::dvec2(1.3, 0.1), glm::dvec2(-0.4, 0.7),
                           glm::dvec2(0.2, 0.1));
  Rng rng(5);
  auto sampler = [&](size_t) {
    TriangleSlopeSample ts;
    sample_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, glm::dvec2(rng.next_double(), rng.next_double()), &ts);
    return ts.s;
  };
  auto pdf = [&](glm::dvec2 s) { return pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, s); };
  glm::dvec2 lo = glm::min(glm::min(c.s[0], c.s[1]), c.s[2]), hi = glm::max(glm::max(c.s[0], c.s[1]), c.s[2]);
  test::Chi2Options opt;
  opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
  opt.simpson_tolerance = 1e-6;
  opt.simpson_max_depth = 10;
  test::Chi2Result r = test::chi2_test(sampler, 200000, pdf, test::Chi2Domain{lo, hi, 16, 16}, opt);
  EXPECT_TRUE(r.passed) << r.report;
  std::printf("[ chi2     ] slope space, medium       p = %.4f (dof %d)\n", r.p_value, r.dof);
}

TEST(TriangleSampling, PdfIntegratesToOneOverTriangle) {
  for (const Case& c : cases()) {
    auto pdf = [&](glm::dvec2 s) { return pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, s); };
    test::IntegrationOptions opt;
    opt.rel_tol = 1e-8;
    opt.max_regions = 100000;
    test::IntegrationResult r = test::integrate_triangle(pdf, c.s[0], c.s[1], c.s[2], opt);
    EXPECT_NEAR(r.value, 1.0, 1e-6) << c.name;
  }
}

// pdf / (P / ∫_T P): how well the bilinear-warped spherical sampler follows P.
TEST(TriangleSampling, ImportanceQuality) {
  for (const Case& c : cases()) {
    const double integral = ggx_triangle_integral(c.s[0], c.s[1], c.s[2], c.alpha);
    Rng rng(3);
    double lo = 1e300, hi = 0.0;
    for (int i = 0; i < 20000; ++i) {
      glm::dvec2 s = square_to_slope(c, glm::dvec2(rng.next_double(), rng.next_double()));
      double ratio = pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, s) / (pdf_ggx_slope(s, c.alpha) / integral);
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
    }
    std::printf("[ quality  ] %-24s pdf/target in [%.3f, %.3f]\n", c.name, lo, hi);
    EXPECT_GE(lo, c.lo) << c.name;
    EXPECT_LE(hi, c.hi) << c.name;
  }
}

TEST(TriangleSampling, SamplesInsideAndPairedWithPdf) {
  for (const Case& c : cases()) {
    Rng rng(9);
    double worst_pdf = 0.0, worst_bary = 0.0;
    const double scale = glm::length(c.s[1] - c.s[0]) + glm::length(c.s[2] - c.s[0]);
    for (int i = 0; i < 20000; ++i) {
      glm::dvec2 u(rng.next_double(), rng.next_double());
      if (i < 4) u = glm::dvec2(i & 1 ? 0.9999999 : 0.0, i & 2 ? 0.9999999 : 0.0);  // corners
      TriangleSlopeSample ts;
      ASSERT_TRUE(sample_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, u, &ts));
      const glm::dvec2 b = ts.barycentric;
      EXPECT_TRUE(b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-15) << c.name << " " << b.x << " " << b.y;
      glm::dvec2 s = c.s[0] + b.x * (c.s[1] - c.s[0]) + b.y * (c.s[2] - c.s[0]);
      worst_bary = std::max(worst_bary, glm::length(s - ts.s) / scale);
      double p = pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, ts.s);
      ASSERT_GT(p, 0.0) << c.name;
      worst_pdf = std::max(worst_pdf, std::abs(p - ts.pdf) / ts.pdf);
    }
    EXPECT_LE(worst_bary, 1e-14) << c.name;
    EXPECT_LE(worst_pdf, 1e-6) << c.name;
  }
}

TEST(TriangleSampling, PdfZeroOutsideAndDegenerate) {
  for (const Case& c : cases()) {
    glm::dvec2 ctr = (c.s[0] + c.s[1] + c.s[2]) / 3.0;
    for (int k = 0; k < 3; ++k) {
      glm::dvec2 out = c.s[k] + 0.01 * (c.s[k] - ctr);  // just beyond a vertex
      EXPECT_EQ(pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, out), 0.0) << c.name;
      glm::dvec2 mid = 0.5 * (c.s[k] + c.s[(k + 1) % 3]);
      EXPECT_EQ(pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, mid + 0.01 * (mid - ctr)), 0.0) << c.name;
      EXPECT_GT(pdf_ggx_triangle(c.s[0], c.s[1], c.s[2], c.alpha, mid), 0.0) << c.name;  // closed
    }
  }
  const glm::dvec2 alpha(0.2, 0.1), p(0.25, -0.5), v(0.375, 0.25);
  const glm::dvec2 degenerate[][3] = {{p, p, p}, {p, p, p + v}, {p, p + 4.0 * v, p + 10.0 * v}};
  for (const auto& t : degenerate) {
    TriangleSlopeSample ts;
    ts.pdf = -1.0;
    EXPECT_FALSE(sample_ggx_triangle(t[0], t[1], t[2], alpha, glm::dvec2(0.3, 0.6), &ts));
    EXPECT_EQ(ts.pdf, -1.0);  // left unchanged
    EXPECT_EQ(pdf_ggx_triangle(t[0], t[1], t[2], alpha, p), 0.0);
    EXPECT_EQ(pdf_ggx_triangle(t[0], t[1], t[2], alpha, p + v), 0.0);
  }
}

}  // namespace
}  // namespace glint
