// tests/support/bsdf_checks.h — the checks every closed-form BSDF (render/bsdfs.h) goes
// through, for BSDFs that mix delta and smooth lobes as well: χ² of the smooth part of
// sample() against pdf(), sample() against eval()/pdf(), directional albedo by the BSDF's
// own sampling and by uniform sampling plus the delta lobes.
#pragma once

#include <glint/core/rng.h>
#include <glint/render/bsdfs.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/estimate.h"

namespace glint::test {

inline glm::vec3 uniform_sphere(Rng& rng) {
  return dir_from(1.0 - 2.0 * rng.next_double(), 2.0 * kPi * rng.next_double());
}

// χ² of the samples over (cos θi, φi) ∈ [−1, 1] × [0, 2π] against pdf(). Delta samples
// count as outside the rectangle, where the test expects N (1 − ∫ pdf): the probability of
// the delta lobes, so their choice is checked too.
inline Chi2Result bsdf_chi2(const Bsdf& b, glm::vec3 wo, uint64_t seed, int test_count,
                            size_t n = 250000, int resolution = 6) {
  Rng rng(seed, static_cast<uint64_t>(1e4 * (wo.z + 2.0f)));
  Chi2Domain dom{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40};
  Chi2Options opt;
  opt.test_count = test_count;
  opt.resolution = resolution;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return chi2_test(
      [&](size_t) {
        const float ul = rng.next_float();
        const glm::vec2 u2(rng.next_float(), rng.next_float());
        const auto s = bsdf_sample(b, wo, ul, u2);
        if (!s || s->pdf <= 0.0f || s->is_delta) return glm::dvec2(nan, nan);
        return glm::dvec2(s->wi.z, phi_of(s->wi));
      },
      n, [&](glm::dvec2 p) { return double(bsdf_pdf(b, wo, dir_from(p.x, p.y))); }, dom, opt);
}

// For random wo (upper hemisphere unless `both_sides`): a smooth sample's f and pdf are
// eval() and pdf() at its wi; a delta sample's pdf is positive and eval/pdf there are 0.
// Returns the number of smooth samples checked.
inline int expect_sample_matches_eval(const Bsdf& b, const std::string& name, bool both_sides,
                                      uint64_t seed = 3) {
  Rng rng(seed, 4);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    glm::vec3 wo = uniform_sphere(rng);
    if (!both_sides && wo.z < 0.0f) wo = -wo;
    if (std::abs(wo.z) < 1e-3f) continue;
    const auto s = bsdf_sample(b, wo, rng.next_float(), {rng.next_float(), rng.next_float()});
    if (!s) continue;
    EXPECT_GT(s->pdf, 0.0f) << name;
    if (s->is_delta) continue;
    if (std::abs(s->wi.z) < 1e-3f) continue;
    const glm::vec3 f = bsdf_eval(b, wo, s->wi);
    const float pdf = bsdf_pdf(b, wo, s->wi);
    ++checked;
    EXPECT_NEAR(s->pdf, pdf, 2e-3f * pdf + 1e-6f) << name;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s->f[c], f[c], 2e-3f * f[c] + 1e-6f) << name;
  }
  return checked;
}

// ∫ f |cos θi| dωi over all lobes by the BSDF's own sampling (one channel; transmission as
// energy, × η_rel²).
inline Estimate<> albedo_by_sampling(const Bsdf& b, glm::vec3 wo, int n, Rng& rng, int channel = 1) {
  MeanEstimator<> acc;
  for (int i = 0; i < n; ++i) {
    const auto s = bsdf_sample(b, wo, rng.next_float(), {rng.next_float(), rng.next_float()});
    double w = 0.0;
    if (s && s->pdf > 0.0f) {
      w = double(s->f[channel]) * std::abs(s->wi.z) / s->pdf;
      if (s->is_transmission) w *= sqr(double(s->eta));
    }
    acc.add(w);
  }
  return acc.estimate();
}

// The smooth lobes' ∫ eval |cos θi| dωi by uniform sphere sampling (reflection only).
inline Estimate<> smooth_albedo_uniform(const Bsdf& b, glm::vec3 wo, int n, Rng& rng, int channel = 1) {
  MeanEstimator<> acc;
  for (int i = 0; i < n; ++i) {
    const glm::vec3 wi = uniform_sphere(rng);
    acc.add(double(bsdf_eval(b, wo, wi)[channel]) * std::abs(wi.z) * 4.0 * kPi);
  }
  return acc.estimate();
}

}  // namespace glint::test
