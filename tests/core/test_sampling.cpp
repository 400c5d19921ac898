// tests/core/test_sampling.cpp — χ² of every warp against its pdf, pdf normalisation,
// Distribution1D/2D (χ², pdf consistency, zero bins, all-zero input), MIS heuristics.
#include <glint/core/rng.h>
#include <glint/core/sampling.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/numerical_integration.h"
#include "support/random.h"

namespace glint {
namespace {

using test::dir_from;

using test::next2;
using test::phi_of;

constexpr size_t kWarpSamples = 200000;

// ---- warps: χ² --------------------------------------------------------------------------

TEST(SamplingWarps, UniformSphereChi2) {
  Rng rng(1, 2);
  test::Chi2Domain dom{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 30, 30};
  auto r = test::chi2_test(
      [&](size_t) {
        const glm::vec3 w = sample_uniform_sphere(next2(rng));
        return glm::dvec2(w.z, phi_of(w));
      },
      kWarpSamples, [&](glm::dvec2) { return double(pdf_uniform_sphere()); }, dom);
  EXPECT_TRUE(r.passed) << r.report;
}

TEST(SamplingWarps, UniformConeChi2) {
  for (float cos_max : {0.7f, -0.4f}) {
    Rng rng(3, 4);
    test::Chi2Domain dom{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 40, 20};
    test::Chi2Options opt;
    opt.test_count = 2;
    opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
    auto r = test::chi2_test(
        [&](size_t) {
          const glm::vec3 w = sample_uniform_cone(next2(rng), cos_max);
          return glm::dvec2(w.z, phi_of(w));
        },
        kWarpSamples,
        [&](glm::dvec2 p) { return double(pdf_uniform_cone(dir_from(p.x, p.y), cos_max)); },
        dom, opt);
    EXPECT_TRUE(r.passed) << "cos_max=" << cos_max << "\n" << r.report;
  }
}

// A tiny cone (θ_max ≈ 1.4 mrad): in (sin²θ, φ) coordinates, where dω = d(sin²θ) dφ/(2 cos θ),
// the samples keep full precision and must still be uniform in solid angle.
TEST(SamplingWarps, TinyConeChi2AndAccuracy) {
  const float cos_max = 1.0f - 0x1p-20f;  // exact in float
  const double one_minus = 0x1p-20;
  const double s2_max = one_minus * (2.0 - one_minus);
  Rng rng(5, 6);
  double max_norm_err = 0.0;
  test::Chi2Domain dom{{0.0, 0.0}, {s2_max, 2.0 * kPi}, 20, 20};
  auto r = test::chi2_test(
      [&](size_t) {
        const glm::vec3 w = sample_uniform_cone(next2(rng), cos_max);
        const glm::dvec3 wd(w);
        max_norm_err = std::max(max_norm_err, std::abs(glm::length(wd) - 1.0));
        return glm::dvec2(wd.x * wd.x + wd.y * wd.y, phi_of(w));
      },
      kWarpSamples,
      [&](glm::dvec2 p) {
        const double cos_t = std::sqrt(1.0 - p.x);
        return (p.x <= s2_max ? 1.0 / (2.0 * kPi * one_minus) : 0.0) / (2.0 * cos_t);
      },
      dom);
  EXPECT_TRUE(r.passed) << r.report;
  EXPECT_LT(max_norm_err, 2e-7);
  // Every sample inside the cone per the pdf.
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 w = sample_uniform_cone(next2(rng), cos_max);
    EXPECT_GT(pdf_uniform_cone(w, cos_max), 0.0f);
  }
  EXPECT_NEAR(pdf_uniform_cone({0, 0, 1}, cos_max), 1.0 / (2.0 * kPi * one_minus),
              1e-6 / (2.0 * kPi * one_minus));
}

TEST(SamplingWarps, CosineHemisphereChi2) {
  Rng rng(7, 8);
  test::Chi2Domain dom{{0.0, 0.0}, {1.0, 2.0 * kPi}, 30, 30};
  auto r = test::chi2_test(
      [&](size_t) {
        const glm::vec3 w = sample_cosine_hemisphere(next2(rng));
        return glm::dvec2(w.z, phi_of(w));
      },
      kWarpSamples,
      [&](glm::dvec2 p) { return double(pdf_cosine_hemisphere(dir_from(p.x, p.y))); },
      dom);
  EXPECT_TRUE(r.passed) << r.report;
}

TEST(SamplingWarps, DiskConcentricChi2) {
  Rng rng(9, 10);
  test::Chi2Domain dom{{-1.0, -1.0}, {1.0, 1.0}, 30, 30};
  test::Chi2Options opt;
  opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
  opt.simpson_tolerance = 1e-6;
  auto r = test::chi2_test(
      [&](size_t) { return glm::dvec2(sample_uniform_disk_concentric(next2(rng))); },
      kWarpSamples, [](glm::dvec2 p) { return glm::dot(p, p) <= 1.0 ? kInvPi : 0.0; }, dom, opt);
  EXPECT_TRUE(r.passed) << r.report;
}

TEST(SamplingWarps, TriangleChi2) {
  Rng rng(11, 12);
  test::Chi2Domain dom{{0.0, 0.0}, {1.0, 1.0}, 30, 30};
  test::Chi2Options opt;
  opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
  opt.simpson_tolerance = 1e-6;
  auto r = test::chi2_test(
      [&](size_t) {
        const glm::vec2 b = sample_uniform_triangle(next2(rng));
        EXPECT_GE(b.x, 0.0f);
        EXPECT_GE(b.y, 0.0f);
        EXPECT_LE(b.x + b.y, 1.0f);
        return glm::dvec2(b);
      },
      kWarpSamples, [](glm::dvec2 p) { return p.x + p.y <= 1.0 ? 2.0 : 0.0; }, dom, opt);
  EXPECT_TRUE(r.passed) << r.report;
}

// ---- warps: pdfs integrate to 1 ----------------------------------------------------------

// ∫ pdf dω over the sphere in (cos θ, φ) coordinates; the pdfs depend on cos θ only, so
// 2π ∫ pdf(cos θ) d cos θ.
double sphere_integral(const std::function<double(glm::vec3)>& pdf) {
  return 2.0 * kPi *
         test::integrate_1d([&](double z) { return pdf(dir_from(z, 0.3)); }, -1.0, 1.0,
                            {.rel_tol = 1e-9})
             .value;
}

TEST(SamplingWarps, PdfsIntegrateToOne) {
  EXPECT_NEAR(sphere_integral([](glm::vec3) { return double(pdf_uniform_sphere()); }),
              1.0, 1e-6);
  EXPECT_NEAR(
      sphere_integral([](glm::vec3 w) { return double(pdf_cosine_hemisphere(w)); }),
      1.0, 1e-6);
  for (float cos_max : {0.95f, 0.3f, -0.5f}) {
    EXPECT_NEAR(sphere_integral([&](glm::vec3 w) {
                  return double(pdf_uniform_cone(w, cos_max));
                }),
                1.0, 1e-5)
        << cos_max;
  }
  // The cosine pdf also in full 2D over (cos θ, φ), as the χ² test sees it.
  const double cos2d =
      test::integrate_rectangle(
          [](glm::dvec2 p) { return double(pdf_cosine_hemisphere(dir_from(p.x, p.y))); },
          {-1.0, 0.0}, {1.0, 2.0 * kPi}, {.rel_tol = 1e-8})
          .value;
  EXPECT_NEAR(cos2d, 1.0, 1e-5);
  // Disk: 1/π on the unit disk; triangle: 1/area = 2 on the barycentric triangle.
  const double disk = test::integrate_1d(
      [](double r) { return 2.0 * kPi * r * kInvPi; }, 0.0, 1.0).value;
  EXPECT_NEAR(disk, 1.0, 1e-9);
  const double tri = test::integrate_triangle([](glm::dvec2) { return 2.0; }, {0, 0}, {1, 0},
                                              {0, 1}).value;
  EXPECT_NEAR(tri, 1.0, 1e-9);
}

TEST(SamplingWarps, BoundaryInputs) {
  EXPECT_EQ(sample_uniform_disk_concentric({0.5f, 0.5f}), glm::vec2(0.0f));
  for (glm::vec2 u : {glm::vec2(0, 0), glm::vec2(0.99999994f, 0.99999994f), glm::vec2(0, 0.99999994f)}) {
    EXPECT_NEAR(glm::length(sample_uniform_sphere(u)), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(sample_cosine_hemisphere(u)), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(sample_uniform_cone(u, 0.5f)), 1.0f, 1e-6f);
    EXPECT_LE(glm::length(sample_uniform_disk_concentric(u)), 1.0f + 1e-6f);
    const glm::vec2 b = sample_uniform_triangle(u);
    EXPECT_TRUE(b.x >= 0 && b.y >= 0 && b.x + b.y <= 1.0f);
  }
}

// ---- Distribution1D ----------------------------------------------------------------------

TEST(SamplingDistribution1D, Chi2PdfAndZeroBins) {
  const std::vector<float> values = {1.0f, 0.0f, 3.0f, 0.0f, 0.0f, 2.0f, 0.5f, 0.0f};
  const Distribution1D d(values);
  const double sum = 6.5, n = double(values.size());
  ASSERT_EQ(d.size(), values.size());
  EXPECT_NEAR(d.integral(), sum / n, 1e-6);
  double pmf_sum = 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_NEAR(d.pmf(i), values[i] / sum, 1e-6) << i;
    pmf_sum += d.pmf(i);
  }
  EXPECT_NEAR(pmf_sum, 1.0, 1e-6);
  EXPECT_EQ(d.pmf(values.size()), 0.0f);

  Rng rng(21, 22);
  test::Chi2Domain dom{{0.0, 0.0}, {1.0, 1.0}, 16, 4};  // cell edges on the bin edges
  auto r = test::chi2_test(
      [&](size_t) {
        float pdf = 0.0f;
        size_t bin = 99;
        const float x = d.sample_continuous(rng.next_float(), &pdf, &bin);
        EXPECT_GT(values[bin], 0.0f);
        EXPECT_EQ(bin, size_t(x * n));
        EXPECT_NEAR(pdf, d.pdf_continuous(x), 1e-6f);
        EXPECT_NEAR(pdf, values[bin] / (sum / n), 1e-5);
        return glm::dvec2(x, rng.next_double());
      },
      100000,
      [&](glm::dvec2 p) { return values[std::min(size_t(p.x * n), values.size() - 1)] / (sum / n); },
      dom);
  EXPECT_TRUE(r.passed) << r.report;

  // Discrete sampling, every u on a fine grid and on the cdf steps: never a zero bin, pmf
  // as reported, remapped u in [0, 1).
  std::vector<float> steps = {0.0f, 0.99999994f, 1.0f, -0.0f};
  float c = 0.0f;
  for (size_t i = 0; i < values.size(); ++i) {
    c += d.pmf(i);
    steps.push_back(c);
    steps.push_back(std::nextafter(c, 0.0f));
    steps.push_back(std::nextafter(c, 2.0f));
  }
  for (int i = 0; i < 20000; ++i) steps.push_back(float(i) / 20000.0f);
  std::vector<double> remap_mean(values.size(), 0.0), counts(values.size(), 0.0);
  for (float u : steps) {
    float pmf = -1.0f, ur = -1.0f;
    const size_t i = d.sample_discrete(u, &pmf, &ur);
    ASSERT_LT(i, values.size());
    EXPECT_GT(values[i], 0.0f) << "u=" << u;
    EXPECT_EQ(pmf, d.pmf(i));
    EXPECT_GE(ur, 0.0f);
    EXPECT_LT(ur, 1.0f);
    remap_mean[i] += ur;
    counts[i] += 1.0;
  }
  for (size_t i = 0; i < values.size(); ++i)
    if (counts[i] > 1000) {
      EXPECT_NEAR(remap_mean[i] / counts[i], 0.5, 0.02) << i;
    }
  // Leading and trailing zero bins: u = 0 and u → 1 must not land in them.
  const std::vector<float> edges = {0.0f, 0.0f, 2.0f, 0.0f, 1.0f, 0.0f, 0.0f};
  const Distribution1D de(edges);
  for (float u : {0.0f, 1e-30f, 0.5f, 2.0f / 3.0f, std::nextafter(2.0f / 3.0f, 1.0f), 0.99999994f,
                  1.0f}) {
    float pmf = 0.0f, pdf = 0.0f;
    size_t bin = 99;
    EXPECT_GT(edges[de.sample_discrete(u, &pmf)], 0.0f) << u;
    EXPECT_GT(pmf, 0.0f) << u;
    const float x = de.sample_continuous(u, &pdf, &bin);
    EXPECT_GT(edges[bin], 0.0f) << u;
    EXPECT_GT(pdf, 0.0f) << u;
    EXPECT_EQ(de.pdf_continuous(x), pdf) << u;
  }
  // pdf_continuous outside [0, 1) and in zero bins.
  EXPECT_EQ(d.pdf_continuous(-0.1f), 0.0f);
  EXPECT_EQ(d.pdf_continuous(1.0f), 0.0f);
  EXPECT_EQ(d.pdf_continuous(1.5f / 8.0f), 0.0f);
}

TEST(SamplingDistribution1D, AllZeroIsUniform) {
  const Distribution1D d(std::vector<float>(5, 0.0f));
  EXPECT_EQ(d.integral(), 0.0f);
  for (size_t i = 0; i < 5; ++i) EXPECT_NEAR(d.pmf(i), 0.2f, 1e-6f);
  Rng rng(1, 1);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) {
    float pdf = 0.0f;
    size_t bin = 0;
    const float x = d.sample_continuous(rng.next_float(), &pdf, &bin);
    EXPECT_NEAR(pdf, 1.0f, 1e-5f);
    EXPECT_NEAR(d.pdf_continuous(x), 1.0f, 1e-5f);
    ++counts[bin];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
  // Single bin; empty distribution does not crash.
  const Distribution1D one({2.0f});
  float pmf = 0.0f;
  EXPECT_EQ(one.sample_discrete(0.7f, &pmf), 0u);
  EXPECT_EQ(pmf, 1.0f);
  const Distribution1D empty;
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_EQ(empty.pmf(0), 0.0f);
  EXPECT_EQ(empty.sample_discrete(0.5f, &pmf), 0u);
  EXPECT_EQ(pmf, 0.0f);
}

// ---- Distribution2D ----------------------------------------------------------------------

TEST(SamplingDistribution2D, Chi2PdfAndZeroCells) {
  const int nu = 6, nv = 4;
  std::vector<float> values = {
      1, 2, 0, 0, 4, 1,  //
      0, 0, 0, 0, 0, 0,  // a zero row
      3, 0, 1, 8, 0, 2,  //
      0, 5, 0, 0, 1, 0,
  };
  const Distribution2D d(values, nu, nv);
  double sum = 0.0;
  for (float v : values) sum += v;
  const double mean = sum / (nu * nv);
  EXPECT_NEAR(d.integral(), mean, 1e-5);
  auto ref = [&](glm::dvec2 p) {
    const int iu = std::min(int(p.x * nu), nu - 1), iv = std::min(int(p.y * nv), nv - 1);
    return values[size_t(iv * nu + iu)] / mean;
  };
  Rng rng(31, 32);
  test::Chi2Domain dom{{0.0, 0.0}, {1.0, 1.0}, 2 * nu, 2 * nv};
  auto r = test::chi2_test(
      [&](size_t) {
        float pdf = 0.0f;
        const glm::vec2 p = d.sample(next2(rng), &pdf);
        EXPECT_GT(pdf, 0.0f);
        EXPECT_NEAR(pdf, d.pdf(p), 1e-5f * pdf);
        EXPECT_NEAR(pdf, ref(glm::dvec2(p)), 1e-4 * pdf);
        return glm::dvec2(p);
      },
      100000, ref, dom);
  EXPECT_TRUE(r.passed) << r.report;
  // pdf matches the normalized values everywhere, and integrates to 1.
  for (int iv = 0; iv < nv; ++iv)
    for (int iu = 0; iu < nu; ++iu) {
      const glm::vec2 p((float(iu) + 0.3f) / float(nu), (float(iv) + 0.6f) / float(nv));
      EXPECT_NEAR(d.pdf(p), ref(glm::dvec2(p)), 1e-5);
    }
  const double total = test::integrate_rectangle([&](glm::dvec2 p) { return double(d.pdf(glm::vec2(p))); },
                                                 {0, 0}, {1, 1}, {.rel_tol = 1e-4}).value;
  EXPECT_NEAR(total, 1.0, 1e-3);
  EXPECT_EQ(d.pdf({1.2f, 0.5f}), 0.0f);
}

TEST(SamplingDistribution2D, AllZeroIsUniform) {
  const Distribution2D d(std::vector<float>(12, 0.0f), 4, 3);
  EXPECT_EQ(d.integral(), 0.0f);
  Rng rng(3, 3);
  for (int i = 0; i < 1000; ++i) {
    float pdf = 0.0f;
    const glm::vec2 p = d.sample(next2(rng), &pdf);
    EXPECT_NEAR(pdf, 1.0f, 1e-5f);
    EXPECT_NEAR(d.pdf(p), 1.0f, 1e-5f);
    EXPECT_TRUE(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1);
  }
}

// ---- MIS heuristics ----------------------------------------------------------------------

TEST(SamplingMis, Heuristics) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_FLOAT_EQ(balance_heuristic(1.0f, 3.0f), 0.25f);
  EXPECT_FLOAT_EQ(power_heuristic(1.0f, 3.0f), 0.1f);
  EXPECT_FLOAT_EQ(balance_heuristic(2.0f, 2.0f) + balance_heuristic(2.0f, 2.0f), 1.0f);
  EXPECT_FLOAT_EQ(power_heuristic(0.3f, 0.7f) + power_heuristic(0.7f, 0.3f), 1.0f);
  EXPECT_EQ(balance_heuristic(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(power_heuristic(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(balance_heuristic(0.0f, 5.0f), 0.0f);
  EXPECT_EQ(power_heuristic(5.0f, 0.0f), 1.0f);
  EXPECT_EQ(balance_heuristic(inf, 5.0f), 1.0f);
  EXPECT_EQ(power_heuristic(inf, inf), 1.0f);
  EXPECT_EQ(power_heuristic(5.0f, inf), 0.0f);
  EXPECT_EQ(balance_heuristic(5.0f, inf), 0.0f);
  // Large finite pdfs do not overflow to NaN.
  EXPECT_NEAR(power_heuristic(1e30f, 1e30f), 0.5f, 1e-6f);
  EXPECT_NEAR(balance_heuristic(3e38f, 3e38f), 0.5f, 1e-6f);
}

}  // namespace
}  // namespace glint
