// tests/render/test_microfacet.cpp — GGX normalisation, the projected-area identity, VNDF χ².
#include <glint/core/rng.h>
#include <glint/render/fresnel.h>
#include <glint/render/microfacet.h>

#include <gtest/gtest.h>

#include <complex>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/numerical_integration.h"

namespace glint {
namespace {

using test::dir_from;
glm::vec3 dir_theta_phi(double theta, double phi) { return dir_from(std::cos(theta), phi); }

// ∫ over the upper hemisphere in (cos θ, φ) coordinates: dω = dcosθ dφ.
double integrate_hemisphere(const std::function<double(glm::vec3)>& f) {
  return test::integrate_rectangle([&](glm::dvec2 p) { return f(dir_from(p.x, p.y)); },
                                   {0.0, 0.0}, {1.0, 2.0 * kPi}, {.rel_tol = 1e-5, .max_regions = 400000})
      .value;
}

struct Alphas {
  float ax, ay;
};
const Alphas kAlphas[] = {{0.5f, 0.5f}, {0.2f, 0.2f}, {0.1f, 0.4f}, {0.8f, 0.3f}};

TEST(Microfacet, DIsNormalisedProjected) {
  for (auto a : kAlphas) {
    const GgxDistribution mf(a.ax, a.ay);
    const double v = integrate_hemisphere([&](glm::vec3 wm) { return mf.D(wm) * wm.z; });
    EXPECT_NEAR(v, 1.0, 2e-3) << a.ax << " " << a.ay;
  }
}

TEST(Microfacet, ProjectedAreaIdentity) {
  for (auto a : kAlphas) {
    const GgxDistribution mf(a.ax, a.ay);
    for (double theta : {0.0, 0.9, 1.5}) {
      const glm::vec3 wo = dir_theta_phi(theta, 0.7);
      const double v = integrate_hemisphere([&](glm::vec3 wm) {
        return mf.G1(wo) * std::max(0.0f, glm::dot(wo, wm)) * mf.D(wm);
      });
      EXPECT_NEAR(v, wo.z, 3e-3) << a.ax << " " << a.ay << " θ=" << theta;
      // and the visible-normal pdf integrates to 1
      const double p = integrate_hemisphere([&](glm::vec3 wm) { return mf.pdf_visible_normal(wo, wm); });
      EXPECT_NEAR(p, 1.0, 1e-2);  // looser: the kink at wo·wm = 0 is divided by cos θo
    }
  }
}

TEST(Microfacet, LambdaSymmetricAndG1Limits) {
  const GgxDistribution mf(0.3f, 0.6f);
  const glm::vec3 w = dir_theta_phi(0.8, 1.1);
  EXPECT_FLOAT_EQ(mf.Lambda(w), mf.Lambda(glm::vec3(w.x, w.y, -w.z)));
  EXPECT_NEAR(mf.G1(glm::vec3(0, 0, 1)), 1.0f, 1e-6f);
  EXPECT_LT(mf.G1(dir_theta_phi(1.55, 0.0)), 0.5f);
}

TEST(Microfacet, VisibleNormalSamplerChi2) {
  struct Case {
    float ax, ay;
    double theta, phi;
  };
  const Case cases[] = {{0.5f, 0.5f, 0.3, 0.0}, {0.3f, 0.3f, 1.2, 2.0}, {0.2f, 0.6f, 0.9, 0.8},
                        {0.7f, 0.25f, 1.45, 4.0}, {0.5f, 0.5f, 2.5, 1.0} /* wo below */};
  const int n_tests = static_cast<int>(std::size(cases));
  for (const auto& c : cases) {
    const GgxDistribution mf(c.ax, c.ay);
    const glm::vec3 wo = dir_theta_phi(c.theta, c.phi);
    const glm::vec3 wo_up = wo.z < 0 ? -wo : wo;
    Rng rng(7, static_cast<uint64_t>(c.theta * 1000));
    test::Chi2Domain dom{{0.0, 0.0}, {1.0, 2.0 * kPi}, 24, 48};
    test::Chi2Options opt;
    opt.test_count = n_tests;
    auto r = test::chi2_test(
        [&](size_t) {
          const glm::vec3 wm = mf.sample_visible_normal(wo, {rng.next_float(), rng.next_float()});
          double phi = std::atan2(static_cast<double>(wm.y), static_cast<double>(wm.x));
          if (phi < 0) phi += 2.0 * kPi;
          return glm::dvec2(wm.z, phi);
        },
        300000, [&](glm::dvec2 p) { return double(mf.pdf_visible_normal(wo_up, dir_from(p.x, p.y))); },
        dom, opt);
    EXPECT_TRUE(r.passed) << r.report;
    std::printf("VNDF chi2 a=(%.2f,%.2f) theta=%.2f: p=%.4f\n", c.ax, c.ay, c.theta, r.p_value);
  }
}

// ---- Fresnel ------------------------------------------------------------------------------
TEST(Fresnel, DielectricNormalIncidenceAndTir) {
  for (float eta : {1.33f, 1.5f, 2.4f}) {
    const float f0 = sqr((eta - 1) / (eta + 1));
    EXPECT_NEAR(fresnel_dielectric(1.0f, eta), f0, 1e-6f);
    EXPECT_NEAR(fresnel_dielectric(-1.0f, eta), f0, 1e-6f);  // from inside: same at normal
    const float crit = std::sqrt(1.0f - 1.0f / (eta * eta));  // cos θ_c from inside
    EXPECT_FLOAT_EQ(fresnel_dielectric(-(crit - 1e-3f), eta), 1.0f);  // beyond the critical angle
    EXPECT_LT(fresnel_dielectric(-(crit + 1e-2f), eta), 1.0f);
    EXPECT_NEAR(fresnel_dielectric(1e-4f, eta), 1.0f, 1e-3f);  // grazing from outside
  }
  EXPECT_FLOAT_EQ(fresnel_dielectric(0.5f, 1.0f), 0.0f);  // index matched
}

TEST(Fresnel, ConductorLimitsAndNamedMetals) {
  const auto au = conductor_ior("Au"), ag = conductor_ior("Ag"), cu = conductor_ior("Cu");
  ASSERT_TRUE(au && ag && cu);
  EXPECT_FALSE(conductor_ior("Unobtainium"));
  for (const char* name : {"Au", "Ag", "Cu", "Al", "Cr"}) {
    const auto c = conductor_ior(name);
    ASSERT_TRUE(c) << name;
    const glm::vec3 g = fresnel_conductor(1e-4f, c->eta, c->k);
    for (int i = 0; i < 3; ++i) EXPECT_GT(g[i], 0.99f) << name;
    const glm::vec3 f0 = fresnel_conductor(1.0f, c->eta, c->k);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(f0[i], 0.3f) << name;
      EXPECT_LE(f0[i], 1.0f) << name;
      // Analytic normal incidence: ((n−1)² + k²) / ((n+1)² + k²).
      const float n = c->eta[i], k = c->k[i];
      EXPECT_NEAR(f0[i], (sqr(n - 1) + k * k) / (sqr(n + 1) + k * k), 1e-5f);
    }
  }
  const glm::vec3 ag0 = fresnel_conductor(1.0f, ag->eta, ag->k);
  for (int i = 0; i < 3; ++i) EXPECT_GT(ag0[i], 0.9f);
  const glm::vec3 au0 = fresnel_conductor(1.0f, au->eta, au->k);
  EXPECT_GT(au0.x, au0.z + 0.2f);
  const glm::vec3 cu0 = fresnel_conductor(1.0f, cu->eta, cu->k);
  EXPECT_GT(cu0.x, cu0.z);
  const auto mirror = conductor_ior("none");
  ASSERT_TRUE(mirror);
  for (float c : {1.0f, 0.5f, 0.1f}) EXPECT_NEAR(fresnel_conductor(c, mirror->eta, mirror->k).y, 1.0f, 1e-5f);
}

// The real-arithmetic closed form equals the complex Fresnel equations (Snell's law with
// n = η + ik, both polarizations), evaluated here in double complex arithmetic.
TEST(Fresnel, ConductorClosedFormEqualsComplexFresnel) {
  using C = std::complex<double>;
  double worst = 0.0;
  for (double eta : {0.05, 0.2, 1.0, 1.66, 4.4})
    for (double k : {0.0, 0.5, 2.0, 4.8, 9.2})
      for (int i = 0; i <= 200; ++i) {
        const double c = double(float(i / 200.0));  // the argument the float API sees
        const C n(eta, k);
        const C cos_t = std::sqrt(1.0 - C(1.0 - c * c) / (n * n));
        const double r_parl = std::norm((n * c - cos_t) / (n * c + cos_t));
        const double r_perp = std::norm((c - n * cos_t) / (c + n * cos_t));
        const double expected = 0.5 * (r_parl + r_perp);
        const double got = fresnel_conductor(float(c), float(eta), float(k));
        worst = std::max(worst, std::abs(got - expected));
      }
  EXPECT_LT(worst, 2e-6);
}

}  // namespace
}  // namespace glint
