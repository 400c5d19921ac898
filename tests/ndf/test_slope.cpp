// Slope space and the GGX slope density (docs/method.md §1; paper §3.3).
#include <glint/core/rng.h>
#include <glint/ndf/slope.h>
#include <gtest/gtest.h>

#include "support/chi2.h"
#include "support/numerical_integration.h"

namespace glint {
namespace {

using test::integrate_1d;

// ∫ f over the plane in unit-roughness polar coordinates, r = t/(1-t) maps [0,1) to [0,∞).
double integrate_plane_polar(const std::function<double(glm::dvec2)>& f_u, double r_max = -1.0) {
  auto radial = [&](double phi) {
    glm::dvec2 dir(std::cos(phi), std::sin(phi));
    if (r_max > 0.0)
      return integrate_1d([&](double r) { return f_u(r * dir) * r; }, 0.0, r_max, {1e-12}).value;
    return integrate_1d(
               [&](double t) {
                 if (t >= 1.0) return 0.0;
                 double r = t / (1.0 - t);
                 return f_u(r * dir) * r / sqr(1.0 - t);
               },
               0.0, 1.0, {1e-12})
        .value;
  };
  return integrate_1d(radial, 0.0, 2.0 * kPi, {1e-11}).value;
}

TEST(Slope, NormalSlopeRoundTrip) {
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    double theta = 0.5 * kPi * 0.999 * rng.next_double(), phi = 2.0 * kPi * rng.next_double();
    glm::dvec3 m(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    glm::dvec2 s = normal_to_slope(m);
    glm::dvec3 m2 = slope_to_normal(s);
    EXPECT_NEAR(glm::length(m2 - m), 0.0, 1e-12);
    glm::dvec2 s2 = normal_to_slope(slope_to_normal(s));
    EXPECT_NEAR(glm::length(s2 - s), 0.0, 1e-12 * (1.0 + glm::length(s)));
    // Slope is tanθ in the direction opposite to m's tilt.
    EXPECT_NEAR(glm::length(s), std::tan(theta), 1e-9 * (1.0 + std::tan(theta)));
  }
}

TEST(Slope, DensityIntegratesToOneAnisotropic) {
  for (glm::dvec2 alpha : {glm::dvec2(0.3, 0.05), glm::dvec2(1.0, 1.0), glm::dvec2(0.01, 0.8)}) {
    // In s space: s = α ⊙ u, ds = αx αy du.
    auto f = [&](glm::dvec2 u) { return pdf_ggx_slope(alpha * u, alpha) * alpha.x * alpha.y; };
    EXPECT_NEAR(integrate_plane_polar(f), 1.0, 1e-8) << alpha.x << " " << alpha.y;
  }
}

TEST(Slope, NdfProjectedNormalization) {
  for (glm::dvec2 alpha : {glm::dvec2(0.3, 0.1), glm::dvec2(0.8, 0.5)}) {
    // ∫ D(m) cosθ dω over the hemisphere, θ ∈ [0, π/2], φ ∈ [0, 2π).
    auto ring = [&](double phi) {
      return integrate_1d(
                 [&](double theta) {
                   glm::dvec3 m(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                std::cos(theta));
                   return ggx_ndf(m, alpha) * std::cos(theta) * std::sin(theta);
                 },
                 0.0, 0.5 * kPi, {1e-11})
          .value;
    };
    EXPECT_NEAR(integrate_1d(ring, 0.0, 2.0 * kPi, {1e-10}).value, 1.0, 1e-7);
  }
}

TEST(Slope, ClampRadiiMasses) {
  auto pstd = [](glm::dvec2 u) { return pdf_ggx_slope(u, glm::dvec2(1.0)); };
  EXPECT_NEAR(integrate_plane_polar(pstd, kClampRadius95), 0.95, 1e-9);
  EXPECT_NEAR(integrate_plane_polar(pstd, kClampRadius999), 0.999, 1e-9);
  EXPECT_NEAR(clamp_radius_for_mass(0.95), kClampRadius95, 1e-12);
  EXPECT_NEAR(clamp_radius_for_mass(0.999), kClampRadius999, 1e-12);
  // Anisotropic: the ellipse |u| < r in slope space holds the same mass.
  glm::dvec2 alpha(0.4, 0.07);
  auto f = [&](glm::dvec2 u) { return pdf_ggx_slope(alpha * u, alpha) * alpha.x * alpha.y; };
  EXPECT_NEAR(integrate_plane_polar(f, kClampRadius95), 0.95, 1e-9);
}

TEST(Slope, SampleChi2) {
  // The sampler is scale-equivariant, so the two lobes get different seeds and grids (the
  // p-values over seeds are uniform).
  struct Setup {
    glm::dvec2 alpha;
    uint64_t seed;
    double extent;  // domain half-width in α; the rest of the mass is the outside cell
    int cells;
  };
  const Setup setups[] = {{glm::dvec2(0.3, 0.3), 1, 4.0, 30}, {glm::dvec2(0.5, 0.05), 8, 3.0, 24}};
  for (const Setup& st : setups) {
    Rng rng(st.seed);
    const glm::dvec2 alpha = st.alpha;
    test::Chi2Domain dom{-st.extent * alpha, st.extent * alpha, st.cells, st.cells};
    auto sampler = [&](size_t) {
      return sample_ggx_slope(glm::dvec2(rng.next_double(), rng.next_double()), alpha);
    };
    auto pdf = [&](glm::dvec2 s) { return pdf_ggx_slope(s, alpha); };
    test::Chi2Options opt;
    opt.test_count = 2;
    test::Chi2Result r = test::chi2_test(sampler, 400000, pdf, dom, opt);
    EXPECT_TRUE(r.passed) << r.report;
    std::printf("[ chi2     ] sample_ggx_slope alpha=(%g,%g): p = %.4f (dof %d)\n", alpha.x, alpha.y,
                r.p_value, r.dof);
  }
}

// The χ² machinery itself: a wrong pdf must be rejected, a right one accepted.
TEST(Chi2Support, DetectsWrongPdfAndGammaValues) {
  EXPECT_NEAR(test::chi2_survival(2.0, 2), std::exp(-1.0), 1e-14);
  EXPECT_NEAR(test::chi2_survival(3.84145882069412, 1), 0.05, 1e-9);
  EXPECT_NEAR(test::chi2_survival(124.342, 100), 0.05, 1e-4);
  Rng rng(3);
  std::vector<glm::dvec2> xs(200000);
  for (auto& x : xs) x = glm::dvec2(std::sqrt(rng.next_double()), rng.next_double());  // pdf 2x
  test::Chi2Domain dom{glm::dvec2(0.0), glm::dvec2(1.0), 20, 20};
  auto good = [](glm::dvec2 p) { return 2.0 * p.x; };
  auto bad = [](glm::dvec2 p) { return 1.9 * p.x + 0.05; };
  test::Chi2Result rg = test::chi2_test(xs, good, dom);
  test::Chi2Result rb = test::chi2_test(xs, bad, dom);
  EXPECT_TRUE(rg.passed) << rg.report;
  EXPECT_FALSE(rb.passed) << rb.report;
  EXPECT_NE(rb.report.find("worst cells"), std::string::npos);
  test::Chi2Options simpson;
  simpson.integrator = test::Chi2Integrator::AdaptiveSimpson;
  EXPECT_TRUE(test::chi2_test(xs, good, dom, simpson).passed);
}

}  // namespace
}  // namespace glint
