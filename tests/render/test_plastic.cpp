// tests/render/test_plastic.cpp — Mitsuba's plastic and roughplastic (render/plastic.h,
// render/rough_plastic.h): the diffuse Fresnel reflectance, χ² of the samplers (the delta
// lobe's probability included), sample/eval/pdf consistency, white furnace and albedo
// against numerically integrated references, reciprocity, the coating's tables.
#include <glint/core/rng.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "support/bsdf_checks.h"
#include "support/numerical_integration.h"

namespace glint {
namespace {

using test::dir_theta;
using test::Estimate;

// The test's own F_dr = 2 ∫ F μ dμ (adaptive Gauss–Kronrod, not the library's Simpson).
double fdr_reference(float eta) {
  return test::integrate_1d([&](double mu) { return 2.0 * fresnel_dielectric(float(mu), eta) * mu; }, 0.0, 1.0,
                            {.rel_tol = 1e-10})
      .value;
}

TEST(Plastic, DiffuseFresnelReflectance) {
  for (float eta : {1.49f, 1.0f / 1.49f, 1.33f, 1.0f / 1.33f, 2.4f, 1.0f / 2.4f}) {
    const double f = fresnel_diffuse_reflectance(eta), ref = fdr_reference(eta);
    std::printf("F_dr(%.4f) = %.7f (reference %.7f)\n", eta, f, ref);
    EXPECT_NEAR(f, ref, 1e-6) << eta;
  }
  // Reciprocity of the interface: η² (1 − F_dr(1/η)) = 1 − F_dr(η).
  for (float eta : {1.2f, 1.49f, 2.0f}) {
    EXPECT_NEAR(eta * eta * (1.0 - fresnel_diffuse_reflectance(1.0f / eta)),
                1.0 - fresnel_diffuse_reflectance(eta), 2e-6) << eta;
  }
  // Mitsuba's fits (Egan & Hilgeman 1973 inside, d'Eon & Irving 2011 outside) at η = 1.49.
  const double x = 1.0 / 1.49, ix = 1.49;
  const double egan = -1.4399 * x * x + 0.7099 * x + 0.6681 + 0.0636 / x;
  const double deon = 0.919317 - 3.4793 / ix + 6.75335 / (ix * ix) - 7.80989 / std::pow(ix, 3) +
                      4.98554 / std::pow(ix, 4) - 1.36881 / std::pow(ix, 5);
  EXPECT_NEAR(fresnel_diffuse_reflectance(1.0f / 1.49f), egan, 2e-3 * egan);
  EXPECT_NEAR(fresnel_diffuse_reflectance(1.49f), deon, 2e-3 * deon);
}

// Tables shared by the rough plastics below (RoughPlastic points to them).
const RoughPlasticTables& tables(float alpha, float eta) {
  static std::vector<std::unique_ptr<RoughPlasticTables>> cache;
  for (const auto& t : cache)
    if (t->alpha == alpha && t->eta == eta) return *t;
  cache.push_back(std::make_unique<RoughPlasticTables>(RoughPlasticTables::compute(alpha, eta)));
  return *cache.back();
}

struct Named {
  std::string name;
  Bsdf bsdf;
};

std::vector<Named> plastics() {
  const glm::vec3 rho(0.8f, 0.5f, 0.2f);
  return {
      {"Plastic 1.49", Plastic::make(rho, glm::vec3(1.0f), 1.49f, false)},
      {"Plastic 1.8 nonlinear ks=0.3", Plastic::make(rho, glm::vec3(0.3f), 1.8f, true)},
      {"RoughPlastic a=0.1", RoughPlastic::make(rho, glm::vec3(1.0f), false, &tables(0.1f, 1.49f))},
      {"RoughPlastic a=0.35 nonlinear", RoughPlastic::make(rho, glm::vec3(0.6f), true, &tables(0.35f, 1.49f))},
      {"RoughPlastic a=0.7 eta=2", RoughPlastic::make(glm::vec3(0.3f), glm::vec3(1.0f), false, &tables(0.7f, 2.0f))},
  };
}

std::vector<glm::vec3> wos() { return {dir_theta(0.2, 0.3), dir_theta(1.0, 1.9), dir_theta(1.4, 4.0)}; }

TEST(Plastic, SamplersChi2) {
  const auto bs = plastics();
  const int count = int(bs.size() * wos().size());
  for (const auto& nb : bs)
    for (glm::vec3 wo : wos()) {
      // The α = 0.1 coating is narrow: integrate the pdf with more points per cell.
      const auto r = test::bsdf_chi2(nb.bsdf, wo, 17, count, 250000, 16);
      EXPECT_TRUE(r.passed) << nb.name << " wo.z=" << wo.z << "\n" << r.report;
      std::printf("chi2 %-32s wo.z=%+.3f p=%.4f pdf_integral=%.4f\n", nb.name.c_str(), wo.z, r.p_value,
                  r.pdf_integral);
    }
}

TEST(Plastic, SampleMatchesEvalAndPdf) {
  for (const auto& nb : plastics()) EXPECT_GT(test::expect_sample_matches_eval(nb.bsdf, nb.name, false), 8000) << nb.name;
  // The delta lobe: the mirror direction, weight ks F / P_spec.
  const Plastic p = Plastic::make(glm::vec3(0.5f), glm::vec3(0.7f), 1.49f, false);
  for (double th : {0.1, 0.8, 1.5}) {
    const glm::vec3 wo = dir_theta(th, 0.7);
    const float p_spec = p.specular_probability(wo.z);
    const auto s = p.sample(wo, 0.5f * p_spec, {0.3f, 0.6f});
    ASSERT_TRUE(s && s->is_delta);
    EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
    EXPECT_NEAR(s->wi.y, -wo.y, 1e-6f);
    EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
    EXPECT_FLOAT_EQ(s->pdf, p_spec);
    EXPECT_NEAR(s->f.x * s->wi.z / s->pdf, 0.7f * fresnel_dielectric(wo.z, 1.49f) / p_spec, 1e-5f);
    EXPECT_FALSE(p.sample(wo, std::min(1.0f, p_spec + 1e-3f), {0.3f, 0.6f})->is_delta);
  }
  EXPECT_FALSE(bsdf_is_delta(Bsdf{p}));
}

// A white, lossless smooth plastic reflects everything: F + (1 − F)(1 − F_dr,ext)/(η²(1 − F_dr)) = 1,
// both by its own sampling and by quadrature of eval plus the delta lobe.
TEST(Plastic, WhitePlasticConservesEnergy) {
  Rng rng(21, 22);
  for (float eta : {1.49f, 1.8f})
    for (bool nonlinear : {false, true}) {
      const Plastic p = Plastic::make(glm::vec3(1.0f), glm::vec3(1.0f), eta, nonlinear);
      for (double mu : {0.05, 0.3, 0.7, 1.0}) {
        const glm::vec3 wo = test::dir_from(mu, 0.4);
        // eval is isotropic: ∫ f cos dω = 2π ∫ f(μi) μi dμi.
        const double smooth = 2.0 * kPi * test::integrate_1d([&](double mi) {
          return double(p.eval(wo, test::dir_from(mi, 1.0)).y) * mi;
        }, 0.0, 1.0).value;
        const double total = smooth + fresnel_dielectric(wo.z, eta);
        EXPECT_NEAR(total, 1.0, 1e-5) << eta << " " << mu;
        const Estimate<> e = test::albedo_by_sampling(Bsdf{p}, wo, 40000, rng);
        EXPECT_NEAR(e.mean, 1.0, 4.0 * e.stderr_ + 1e-5) << eta << " " << mu;
        std::printf("white plastic eta=%.2f nonlinear=%d mu=%.2f quadrature=%.7f sampled=%.5f±%.5f\n", eta,
                    int(nonlinear), mu, total, e.mean, e.stderr_);
      }
    }
}

// A coloured plastic: the albedo per channel against the closed form built on the test's own
// F_dr integrals, ks F + (1 − F) ρ' (1 − F_dr,ext)/η², ρ' = ρ/(1 − F_dr) or ρ/(1 − ρ F_dr).
TEST(Plastic, AlbedoMatchesNumericalReference) {
  Rng rng(23, 24);
  const glm::vec3 rho(0.8f, 0.5f, 0.2f);
  const float ks = 0.7f, eta = 1.49f;
  const double fdr_int = fdr_reference(1.0f / eta), fdr_ext = fdr_reference(eta);
  for (bool nonlinear : {false, true}) {
    const Plastic p = Plastic::make(rho, glm::vec3(ks), eta, nonlinear);
    for (double mu : {0.1, 0.5, 0.9}) {
      const glm::vec3 wo = test::dir_from(mu, 2.0);
      const double F = fresnel_dielectric(float(mu), eta);
      for (int c = 0; c < 3; ++c) {
        const double rp = nonlinear ? rho[c] / (1.0 - rho[c] * fdr_int) : rho[c] / (1.0 - fdr_int);
        const double ref = ks * F + (1.0 - F) * rp * (1.0 - fdr_ext) / (eta * eta);
        const Estimate<> e = test::albedo_by_sampling(Bsdf{p}, wo, 40000, rng, c);
        EXPECT_NEAR(e.mean, ref, 4.0 * e.stderr_ + 1e-5) << nonlinear << " " << mu << " " << c;
        EXPECT_LE(e.mean, 1.0 + 4.0 * e.stderr_);
        if (c == 0)
          std::printf("plastic nonlinear=%d mu=%.1f red: sampled %.5f±%.5f reference %.5f\n", int(nonlinear), mu,
                      e.mean, e.stderr_, ref);
      }
    }
  }
}

// Rough plastic: never above 1; white, it reflects R(μ) + T(μ) of its coating (the base
// returns all it receives, by the interface's reciprocity), its own sampling and uniform
// sampling agree.
TEST(Plastic, RoughPlasticEnergyBound) {
  Rng rng(25, 26);
  for (float alpha : {0.05f, 0.3f, 0.7f}) {
    const RoughPlastic p = RoughPlastic::make(glm::vec3(1.0f), glm::vec3(1.0f), false, &tables(alpha, 1.49f));
    for (double mu : {0.05, 0.3, 0.7, 1.0}) {
      const glm::vec3 wo = test::dir_from(mu, 0.4);
      const Estimate<> a = test::albedo_by_sampling(Bsdf{p}, wo, 40000, rng);
      const Estimate<> b = test::smooth_albedo_uniform(Bsdf{p}, wo, 200000, rng);
      const double ref = RoughPlasticTables::reflectance(alpha, 1.49f, float(mu)) +
                         RoughPlasticTables::transmittance_of(alpha, 1.49f, float(mu));
      std::printf("white roughplastic a=%.2f mu=%.2f own=%.4f±%.4f uniform=%.4f±%.4f R+T=%.4f\n", alpha, mu,
                  a.mean, a.stderr_, b.mean, b.stderr_, ref);
      EXPECT_LE(a.mean, 1.0 + 4.0 * a.stderr_) << alpha << " " << mu;
      EXPECT_NEAR(a.mean, b.mean, 5.0 * std::hypot(a.stderr_, b.stderr_) + 1e-3) << alpha << " " << mu;
      EXPECT_NEAR(a.mean, ref, 4.0 * a.stderr_ + 3e-3) << alpha << " " << mu;
    }
  }
  // α = 0.01 against the smooth plastic (coloured, so both lobes matter).
  const glm::vec3 rho(0.8f, 0.5f, 0.2f);
  const RoughPlastic r = RoughPlastic::make(rho, glm::vec3(1.0f), false, &tables(0.01f, 1.49f));
  const Plastic s = Plastic::make(rho, glm::vec3(1.0f), 1.49f, false);
  for (double mu : {0.3, 0.8}) {
    const glm::vec3 wo = test::dir_from(mu, 0.4);
    const Estimate<> a = test::albedo_by_sampling(Bsdf{r}, wo, 40000, rng, 2);
    const Estimate<> b = test::albedo_by_sampling(Bsdf{s}, wo, 40000, rng, 2);
    EXPECT_NEAR(a.mean, b.mean, 5.0 * std::hypot(a.stderr_, b.stderr_) + 2e-3) << mu;
  }
}

// At α → 0 the tables become the smooth interface's: T(μ) = 1 − F(μ), R_int = F_dr(1/η).
TEST(Plastic, RoughTablesApproachTheSmoothInterface) {
  const RoughPlasticTables& t = tables(0.002f, 1.49f);
  for (float mu : {0.1f, 0.3f, 0.6f, 1.0f})
    EXPECT_NEAR(t.transmittance_at(mu), 1.0f - fresnel_dielectric(mu, 1.49f), 2e-3f) << mu;
  EXPECT_NEAR(t.internal_reflectance, fresnel_diffuse_reflectance(1.0f / 1.49f), 3e-3);
  std::printf("a=0.002: R_int %.5f, smooth F_dr %.5f\n", t.internal_reflectance,
              fresnel_diffuse_reflectance(1.0f / 1.49f));
  // Rough: reflectance + transmittance ≤ 1 (masking loses a little); the tables obey the
  // interface's reciprocity, 2 ∫ T μ dμ (from outside) = η² (1 − R_int) (T_int from inside).
  for (float alpha : {0.1f, 0.5f}) {
    for (float mu : {0.2f, 0.7f}) {
      const double R = RoughPlasticTables::reflectance(alpha, 1.49f, mu);
      const double T = RoughPlasticTables::transmittance_of(alpha, 1.49f, mu);
      EXPECT_LE(R + T, 1.0 + 1e-4) << alpha << " " << mu;
      std::printf("a=%.2f mu=%.1f: R %.5f T %.5f\n", alpha, mu, R, T);
    }
    const RoughPlasticTables& tb = tables(alpha, 1.49f);
    const double outside = test::integrate_1d([&](double mu) { return 2.0 * tb.transmittance_at(float(mu)) * mu; },
                                              0.0, 1.0, {.rel_tol = 1e-8}).value;
    const double inside = 1.49 * 1.49 * (1.0 - tb.internal_reflectance);
    std::printf("a=%.2f: R_int %.5f, 2∫Tμdμ %.5f, η²(1 − R_int) %.5f\n", alpha, tb.internal_reflectance, outside,
                inside);
    EXPECT_NEAR(outside, inside, 2e-3) << alpha;
  }
}

TEST(Plastic, Reciprocity) {
  Rng rng(27, 28);
  for (const auto& nb : plastics()) {
    int nonzero = 0;
    for (int i = 0; i < 5000; ++i) {
      glm::vec3 wo = test::uniform_sphere(rng), wi = test::uniform_sphere(rng);
      wo.z = std::abs(wo.z);
      wi.z = std::abs(wi.z);
      if (wo.z < 1e-2f || wi.z < 1e-2f) continue;
      const glm::vec3 a = bsdf_eval(nb.bsdf, wo, wi), b = bsdf_eval(nb.bsdf, wi, wo);
      if (a.y > 0) ++nonzero;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-4f * std::max(a[c], b[c]) + 1e-7f) << nb.name;
    }
    EXPECT_GT(nonzero, 4000) << nb.name;
    // Opaque: nothing below.
    EXPECT_EQ(bsdf_eval(nb.bsdf, dir_theta(0.5, 0.0), dir_theta(2.5, 1.0)).x, 0.0f);
    EXPECT_FALSE(bsdf_sample(nb.bsdf, dir_theta(2.5, 1.0), 0.5f, {0.5f, 0.5f}));
  }
}

}  // namespace
}  // namespace glint
