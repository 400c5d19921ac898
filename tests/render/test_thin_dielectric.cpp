// tests/render/test_thin_dielectric.cpp — Mitsuba's thindielectric (render/thin_dielectric.h):
// the reflectance against the summed series of internal bounces, energy, directions, lobe
// frequencies, both sides alike.
#include <glint/core/rng.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>

#include <gtest/gtest.h>

#include <cstdio>

#include "support/directions.h"

namespace glint {
namespace {

using test::dir_theta;

// R + T R T + T R R R T + …: the paths in the sheet summed term by term.
double series_reflectance(double R) {
  const double T = 1.0 - R;
  double sum = R, term = T * R * T;
  for (int k = 0; k < 10000 && term > 1e-15; ++k) {
    sum += term;
    term *= R * R;
  }
  return sum;
}

TEST(ThinDielectric, ReflectanceIsTheSeriesOfInternalBounces) {
  const ThinDielectric t{1.5f};
  for (double th : {0.0, 0.5, 1.0, 1.4, 1.55}) {
    const float mu = float(std::cos(th));
    const double R = fresnel_dielectric(mu, 1.5f);
    EXPECT_NEAR(t.reflectance(mu), series_reflectance(R), 2e-6) << th;
    std::printf("thindielectric theta=%.2f R=%.5f R'=%.5f\n", th, R, t.reflectance(mu));
  }
  // η = 1: no interface, everything passes.
  EXPECT_EQ(ThinDielectric{1.0f}.reflectance(0.6f), 0.0f);
}

TEST(ThinDielectric, SamplesReflectOrPassStraightThroughFromBothSides) {
  const ThinDielectric t{1.5f};
  for (double th : {0.3, 1.1, kPi - 0.3, kPi - 1.1}) {
    const glm::vec3 wo = dir_theta(th, 0.8);
    const float R = t.reflectance(std::abs(wo.z));
    const auto r = t.sample(wo, 0.5f * R, {});
    const auto p = t.sample(wo, 0.5f * (1.0f + R), {});
    ASSERT_TRUE(r && p);
    EXPECT_TRUE(r->is_delta && p->is_delta);
    EXPECT_FALSE(r->is_transmission);
    EXPECT_TRUE(p->is_transmission);
    EXPECT_NEAR(r->wi.x, -wo.x, 1e-6f);
    EXPECT_NEAR(r->wi.z, wo.z, 1e-6f);
    EXPECT_EQ(p->wi, -wo);
    EXPECT_EQ(p->eta, 1.0f);
    // Weights: R'/R' and T'/T' — the sheet loses nothing.
    EXPECT_NEAR(r->f.x * std::abs(r->wi.z) / r->pdf, 1.0f, 1e-5f);
    EXPECT_NEAR(p->f.x * std::abs(p->wi.z) / p->pdf, 1.0f, 1e-5f);
    EXPECT_NEAR(r->pdf + p->pdf, 1.0f, 1e-6f);
    EXPECT_NEAR(r->pdf, R, 1e-6f);
  }
  EXPECT_TRUE(bsdf_is_delta(Bsdf{t}));
  EXPECT_EQ(bsdf_eval(Bsdf{t}, dir_theta(0.3, 0), dir_theta(kPi - 0.3, kPi)).x, 0.0f);
  // The same from below as from above.
  EXPECT_FLOAT_EQ(t.reflectance(-0.4f), t.reflectance(0.4f));
}

TEST(ThinDielectric, ReflectsWithProbabilityRPrime) {
  const ThinDielectric t{1.5f};
  Rng rng(31, 32);
  for (double th : {0.2, 1.3}) {
    const glm::vec3 wo = dir_theta(th, 0.1);
    const double R = t.reflectance(wo.z);
    const int n = 200000;
    int reflected = 0;
    for (int i = 0; i < n; ++i) reflected += !t.sample(wo, rng.next_float(), {})->is_transmission;
    const double se = std::sqrt(R * (1.0 - R) / n);
    EXPECT_NEAR(double(reflected) / n, R, 4.0 * se) << th;
  }
}

}  // namespace
}  // namespace glint
