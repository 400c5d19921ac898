// tests/render/test_bsdfs.cpp — χ² of every non-delta BSDF sampler, sample/eval/pdf
// consistency, white furnace, reciprocity.
#include <glint/core/rng.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/estimate.h"

namespace glint {
namespace {

using test::dir_from;
using test::Estimate;
using test::MeanEstimator;
using test::dir_theta;
glm::vec3 uniform_sphere(Rng& rng) {
  return dir_from(1.0 - 2.0 * rng.next_double(), 2.0 * kPi * rng.next_double());
}

struct NamedBsdf {
  std::string name;
  Bsdf bsdf;
};

const ConductorIor kMirror = *conductor_ior("none");
const ConductorIor kCu = *conductor_ior("Cu");

std::vector<NamedBsdf> non_delta_bsdfs() {
  return {
      {"Lambert", Lambert{glm::vec3(0.8f)}},
      {"RoughConductor a=0.3", RoughConductor{0.3f, 0.3f, kCu.eta, kCu.k}},
      {"RoughConductor a=(0.15,0.5)", RoughConductor{0.15f, 0.5f, kMirror.eta, kMirror.k}},
      {"RoughDielectric a=0.3 eta=1.5", RoughDielectric{0.3f, 0.3f, 1.5f}},
      {"RoughDielectric a=(0.2,0.5) eta=1.33", RoughDielectric{0.2f, 0.5f, 1.33f}},
      {"RoughDielectric a=0.5 eta=1/1.5", RoughDielectric{0.5f, 0.5f, 1.0f / 1.5f}},
  };
}
bool is_dielectric(const Bsdf& b) {
  return std::holds_alternative<RoughDielectric>(b) || std::holds_alternative<Dielectric>(b);
}
std::vector<glm::vec3> test_wos(const Bsdf& b) {
  std::vector<glm::vec3> w = {dir_theta(0.2, 0.3), dir_theta(1.0, 1.9), dir_theta(1.4, 4.0)};
  if (is_dielectric(b)) {  // from inside as well
    w.push_back(dir_theta(kPi - 0.3, 0.5));
    w.push_back(dir_theta(kPi - 1.1, 2.5));
  }
  return w;
}

// ---- χ²: (cos θi, φi) ∈ [−1,1]×[0,2π], where the solid-angle pdf is also the pdf. ----------
TEST(Bsdfs, SamplersChi2) {
  const auto bsdfs = non_delta_bsdfs();
  int count = 0;
  for (const auto& nb : bsdfs) count += static_cast<int>(test_wos(nb.bsdf).size());
  for (const auto& nb : bsdfs) {
    for (glm::vec3 wo : test_wos(nb.bsdf)) {
      Rng rng(11, static_cast<uint64_t>(1e4 * (wo.z + 2.0f)));
      test::Chi2Domain dom{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40};
      test::Chi2Options opt;
      opt.test_count = count;
      // The transmission lobe for η near 1 is narrow: integrate the pdf adaptively.
      if (is_dielectric(nb.bsdf)) opt.resolution = 32;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      auto r = test::chi2_test(
          [&](size_t) {
            const float ul = rng.next_float();
            const glm::vec2 u2(rng.next_float(), rng.next_float());
            const auto s = bsdf_sample(nb.bsdf, wo, ul, u2);
            if (!s || s->pdf <= 0.0f) return glm::dvec2(nan, nan);
            double phi = std::atan2(double(s->wi.y), double(s->wi.x));
            if (phi < 0) phi += 2.0 * kPi;
            return glm::dvec2(s->wi.z, phi);
          },
          250000, [&](glm::dvec2 p) { return double(bsdf_pdf(nb.bsdf, wo, dir_from(p.x, p.y))); },
          dom, opt);
      EXPECT_TRUE(r.passed) << nb.name << " wo.z=" << wo.z << "\n" << r.report;
      std::printf("chi2 %-38s wo.z=%+.3f p=%.4f pdf_integral=%.4f\n", nb.name.c_str(), wo.z,
                  r.p_value, r.pdf_integral);
    }
  }
}

// ---- sample() agrees with eval() and pdf() at the sampled direction -----------------------
TEST(Bsdfs, SampleMatchesEvalAndPdf) {
  for (const auto& nb : non_delta_bsdfs()) {
    Rng rng(3, 4);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
      const glm::vec3 wo = is_dielectric(nb.bsdf) ? uniform_sphere(rng) : [&] {
        glm::vec3 w = uniform_sphere(rng);
        return w.z < 0 ? -w : w;
      }();
      if (std::abs(wo.z) < 1e-3f) continue;
      const auto s = bsdf_sample(nb.bsdf, wo, rng.next_float(), {rng.next_float(), rng.next_float()});
      if (!s) continue;
      ASSERT_FALSE(s->is_delta);
      const glm::vec3 f = bsdf_eval(nb.bsdf, wo, s->wi);
      const float pdf = bsdf_pdf(nb.bsdf, wo, s->wi);
      if (std::abs(s->wi.z) < 1e-3f) continue;
      ++checked;
      EXPECT_NEAR(s->pdf, pdf, 2e-3f * pdf + 1e-6f) << nb.name;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(s->f[c], f[c], 2e-3f * f[c] + 1e-6f) << nb.name;
    }
    EXPECT_GT(checked, 15000) << nb.name;
  }
}

// ---- white furnace ------------------------------------------------------------------------
// ∫ f |cos θi| dωi, with transmission counted as energy (× η_rel², undoing the radiance
// 1/η_rel² factor), so that a lossless interface gives exactly 1.
Estimate<> furnace_own(const Bsdf& b, glm::vec3 wo, int n, Rng& rng) {
  MeanEstimator<> acc;
  for (int i = 0; i < n; ++i) {
    const auto s = bsdf_sample(b, wo, rng.next_float(), {rng.next_float(), rng.next_float()});
    double w = 0;
    if (s && s->pdf > 0) {
      w = double(s->f.y) * std::abs(s->wi.z) / s->pdf;
      if (s->is_transmission) w *= sqr(double(s->eta));
    }
    acc.add(w);
  }
  return acc.estimate();
}
Estimate<> furnace_uniform(const Bsdf& b, glm::vec3 wo, int n, Rng& rng, float eta) {
  MeanEstimator<> acc;
  for (int i = 0; i < n; ++i) {
    const glm::vec3 wi = uniform_sphere(rng);
    double w = double(bsdf_eval(b, wo, wi).y) * std::abs(wi.z) * 4.0 * kPi;
    if (wi.z * wo.z < 0) w *= sqr(double(wo.z > 0 ? eta : 1.0f / eta));
    acc.add(w);
  }
  return acc.estimate();
}

TEST(Bsdfs, WhiteFurnace) {
  Rng rng(5, 6);
  // Lossless references: exactly 1.
  const std::vector<NamedBsdf> lossless = {
      {"Lambert albedo 1", Lambert{glm::vec3(1.0f)}},
      {"Conductor mirror", Conductor{kMirror.eta, kMirror.k}},
      {"Dielectric 1.5", Dielectric{1.5f}},
      {"Dielectric 1/1.5", Dielectric{1.0f / 1.5f}},
  };
  for (const auto& nb : lossless) {
    for (glm::vec3 wo : test_wos(nb.bsdf)) {
      const Estimate<> e = furnace_own(nb.bsdf, wo, 20000, rng);
      EXPECT_NEAR(e.mean, 1.0, 4.0 * e.stderr_ + 1e-4) << nb.name << " wo.z=" << wo.z;
      std::printf("furnace %-20s wo.z=%+.3f own=%.5f±%.5f\n", nb.name.c_str(), wo.z, e.mean, e.stderr_);
    }
  }
  // Smooth dielectric: R + T = 1 exactly, both sides, with and without TIR.
  for (float eta : {1.5f, 1.0f / 1.5f}) {
    const Dielectric d{eta};
    for (double th : {0.1, 0.7, 1.2, kPi - 0.1, kPi - 0.7, kPi - 1.2}) {
      const glm::vec3 wo = dir_theta(th, 0.4);
      const auto r = d.sample(wo, 0.0f, {});
      const auto t = d.sample(wo, 0.99999f, {});
      ASSERT_TRUE(r && t);
      const double R = r->f.x * std::abs(r->wi.z);
      const double T = t->is_transmission ? t->f.x * std::abs(t->wi.z) * sqr(t->eta) : 0.0;
      EXPECT_NEAR(R + T, 1.0, 1e-5) << eta << " " << th;
    }
  }
  // Lossy: Cu, and single-scattering microfacet models (energy lost to masking): ≤ 1.
  // Lower bounds: GGX single scattering loses energy to multiple scattering; at normal
  // incidence a perfect-mirror GGX reflects E = 1 − ln 2 at α = 1 (analytic, below),
  // ≈ 0.97 at α = 0.15, ≈ 0.69 at α = 0.5 (quadrature). Rough dielectric seen from outside
  // (η > 1) is dominated by transmission and loses < 10% for α = 0.3, |cos θo| ≥ 0.5;
  // from inside, TIR-reflected light that would need a second bounce is lost (up to ~30%).
  for (const auto& nb : non_delta_bsdfs()) {
    const float eta = std::holds_alternative<RoughDielectric>(nb.bsdf)
                          ? std::get<RoughDielectric>(nb.bsdf).eta
                          : 1.0f;
    for (glm::vec3 wo : test_wos(nb.bsdf)) {
      const Estimate<> a = furnace_own(nb.bsdf, wo, 40000, rng);
      const Estimate<> b = furnace_uniform(nb.bsdf, wo, 100000, rng, eta);
      std::printf("furnace %-38s wo.z=%+.3f own=%.4f±%.4f uniform=%.4f±%.4f\n", nb.name.c_str(),
                  wo.z, a.mean, a.stderr_, b.mean, b.stderr_);
      EXPECT_LE(a.mean, 1.0 + 4.0 * a.stderr_ + 1e-4) << nb.name;
      EXPECT_LE(b.mean, 1.0 + 4.0 * b.stderr_ + 1e-4) << nb.name;
      EXPECT_NEAR(a.mean, b.mean, 5.0 * std::hypot(a.stderr_, b.stderr_) + 1e-3) << nb.name;
      if (nb.name == "RoughDielectric a=0.3 eta=1.5" && wo.z >= 0.5f) {
        EXPECT_GE(a.mean, 0.9) << nb.name << " wo.z=" << wo.z;
      }
    }
  }
  // Analytic single-scattering albedo of a perfect-mirror GGX at α = 1, normal incidence:
  // D = 1/π, G1 = 2μ/(1+μ) ⇒ E = ∫0^1 μ/(1+μ) dμ = 1 − ln 2.
  {
    const Bsdf rc = RoughConductor{1.0f, 1.0f, kMirror.eta, kMirror.k};
    const Estimate<> e = furnace_own(rc, glm::vec3(0, 0, 1), 100000, rng);
    EXPECT_NEAR(e.mean, 1.0 - std::log(2.0), 4.0 * e.stderr_ + 1e-4);
    std::printf("furnace mirror GGX a=1 normal: %.4f±%.4f (1-ln2 = %.4f)\n", e.mean, e.stderr_,
                1.0 - std::log(2.0));
    const Bsdf rc15 = RoughConductor{0.15f, 0.15f, kMirror.eta, kMirror.k};
    EXPECT_GE(furnace_own(rc15, glm::vec3(0, 0, 1), 20000, rng).mean, 0.95);
  }
}

// ---- reciprocity --------------------------------------------------------------------------
TEST(Bsdfs, Reciprocity) {
  Rng rng(9, 10);
  for (const auto& nb : non_delta_bsdfs()) {
    const bool diel = is_dielectric(nb.bsdf);
    const float eta = diel ? std::get<RoughDielectric>(nb.bsdf).eta : 1.0f;
    int nonzero = 0;
    for (int i = 0; i < 5000; ++i) {
      glm::vec3 wo = uniform_sphere(rng), wi = uniform_sphere(rng);
      if (!diel) {
        wo.z = std::abs(wo.z);
        wi.z = std::abs(wi.z);
      }
      if (std::abs(wo.z) < 1e-2f || std::abs(wi.z) < 1e-2f) continue;
      const double f_oi = bsdf_eval(nb.bsdf, wo, wi).y, f_io = bsdf_eval(nb.bsdf, wi, wo).y;
      // Radiance transport: f(wo, wi) / η_o² = f(wi, wo) / η_i² (η on each direction's side).
      const double eo = wo.z > 0 ? 1.0 : eta, ei = wi.z > 0 ? 1.0 : eta;
      const double lhs = f_oi / (eo * eo), rhs = f_io / (ei * ei);
      if (lhs > 0) ++nonzero;
      // Absolute slack for float rounding near the critical angle, where T(cos) is steep.
      EXPECT_NEAR(lhs, rhs, 1e-3 * std::max(lhs, rhs) + 1e-5)
          << nb.name << " wo=" << wo.x << "," << wo.y << "," << wo.z << " wi=" << wi.x << ","
          << wi.y << "," << wi.z;
    }
    EXPECT_GT(nonzero, 1000) << nb.name;
  }
}

TEST(Bsdfs, DeltaLobesAndVariantDispatch) {
  const Bsdf mirror = Conductor{kMirror.eta, kMirror.k};
  EXPECT_TRUE(bsdf_is_delta(mirror));
  const glm::vec3 wo = dir_theta(0.5, 1.0);
  const auto s = bsdf_sample(mirror, wo, 0.3f, {0.1f, 0.2f});
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->is_delta);
  EXPECT_FLOAT_EQ(s->pdf, 1.0f);
  EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
  EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
  EXPECT_EQ(bsdf_pdf(mirror, wo, s->wi), 0.0f);
  // Smooth dielectric refraction obeys Snell's law.
  const Dielectric d{1.5f};
  const auto t = d.sample(wo, 0.9999f, {});
  ASSERT_TRUE(t && t->is_transmission);
  const float sin_o = std::sqrt(1 - wo.z * wo.z), sin_i = std::sqrt(1 - t->wi.z * t->wi.z);
  EXPECT_NEAR(sin_o, 1.5f * sin_i, 1e-5f);
  EXPECT_LT(t->wi.z, 0.0f);
  EXPECT_FLOAT_EQ(t->eta, 1.5f);
  // Opaque BSDFs are black below the surface.
  EXPECT_EQ(bsdf_eval(Bsdf{Lambert{}}, wo, -wo).x, 0.0f);
  EXPECT_FALSE(bsdf_sample(Bsdf{Lambert{}}, -wo, 0.5f, {0.5f, 0.5f}));
}

}  // namespace
}  // namespace glint
