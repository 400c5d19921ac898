// tests/render/test_slope_lobe.cpp — the slope-translated GGX conductor: reduction to
// RoughConductor at n~ = 0, every Jacobian of the model checked by finite differences,
// χ² of the sampler, normalisation of D_t and of the pdf, white furnace, reciprocity.
#include <glint/core/rng.h>
#include <glint/ndf/slope.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>
#include <glint/render/microfacet.h>
#include <glint/render/slope_lobe.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/estimate.h"
#include "support/numerical_integration.h"
#include "support/rel_err.h"

namespace glint {
namespace {

using test::dir_from;
using test::Estimate;
using test::MeanEstimator;
using test::rel_err;
using test::dir_theta;
glm::vec3 upper_hemisphere(Rng& rng) {
  return dir_from(rng.next_double(), 2.0 * kPi * rng.next_double());
}

const ConductorIor kMirror = *conductor_ior("none");
const ConductorIor kCu = *conductor_ior("Cu");

struct Alpha {
  float u, v;
};
const std::vector<glm::vec2> kSlopes = {{0.0f, 0.0f}, {0.3f, -0.1f}, {1.0f, 0.5f}};
const std::vector<Alpha> kAlphas = {{0.05f, 0.05f}, {0.3f, 0.3f}, {0.1f, 0.4f}};
const std::vector<glm::vec3> kWos = {dir_theta(0.2, 0.3), dir_theta(1.0, 1.9),
                                     dir_theta(1.4, 4.0)};

SlopeTranslatedConductor lobe(glm::vec2 s, Alpha a, const ConductorIor& ior = kMirror) {
  return SlopeTranslatedConductor{s, a.u, a.v, ior.eta, ior.k};
}
std::string name(const SlopeTranslatedConductor& b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "n~=(%.2f,%.2f) a=(%.2f,%.2f)", b.slope.x, b.slope.y,
                b.alpha_x, b.alpha_y);
  return buf;
}

// ---- (1) n~ = 0: the model is RoughConductor (eval), with the D-sampling pdf ---------------
TEST(SlopeLobe, ZeroSlopeEqualsRoughConductor) {
  Rng rng(21, 22);
  for (Alpha a : {Alpha{0.3f, 0.3f}, Alpha{0.1f, 0.4f}, Alpha{0.05f, 0.05f}}) {
    const SlopeTranslatedConductor st = lobe({0.0f, 0.0f}, a, kCu);
    const RoughConductor rc{a.u, a.v, kCu.eta, kCu.k};
    const GgxDistribution mf(a.u, a.v);
    int nonzero = 0;
    for (int n = 0; n < 20000; ++n) {
      const glm::vec3 wo = upper_hemisphere(rng), wi = upper_hemisphere(rng);
      if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
      const glm::vec3 f = st.eval(wo, wi), g = rc.eval(wo, wi);
      for (int c = 0; c < 3; ++c) EXPECT_LE(rel_err(f[c], g[c], 1e-30), 1e-4) << name(st) << " c=" << c;
      const glm::vec3 h = glm::normalize(wo + wi);
      // D_t is GGX's D (Heitz 2014 Eq. 85) ...
      EXPECT_LE(rel_err(st.D(glm::dvec3(h)), mf.D(h), 1e-30), 1e-4) << name(st);
      // ... and the pdf is the classical D-sampling one, D cos θh / (4 |wo·h|). It is NOT
      // RoughConductor::pdf, which samples visible normals.
      const double ref = double(mf.D(h)) * h.z / (4.0 * std::abs(glm::dot(wo, h)));
      EXPECT_LE(rel_err(st.pdf(wo, wi), ref, 1e-30), 1e-4) << name(st);
      if (f.y > 0) ++nonzero;
    }
    EXPECT_GT(nonzero, 15000);
  }
  // Below the base surface: black, no density, no sample.
  const SlopeTranslatedConductor st = lobe({0.3f, -0.1f}, {0.3f, 0.3f});
  const glm::vec3 w = dir_theta(0.5, 1.0);
  EXPECT_EQ(st.eval(w, -w).x, 0.0f);
  EXPECT_EQ(st.pdf(-w, w), 0.0f);
  EXPECT_FALSE(st.sample(-w, 0.5f, {0.5f, 0.5f}));
}

// ---- Jacobians by central finite differences ------------------------------------------------
// The sampler is the chain s ↦ m~ = n~ + s ↦ m = slope_to_normal(m~) ↦ wi = reflect(wo, m).
//   gnomonic map:   dω_m / dA(m~) = cos³θm
//   reflection:     dω_i / dω_m   = 4 |wo·m|
//   together:       pdf(wi) · dω_i / dA(s) = P(s)     (the sampler's density in s)
TEST(SlopeLobe, JacobiansMatchFiniteDifferences) {
  Rng rng(31, 32);
  const auto area = [](auto&& map, glm::dvec2 s) {  // |∂x/∂sx × ∂x/∂sy| of a map to S²
    const double e = 1e-6;
    const glm::dvec3 dx = (map(s + glm::dvec2(e, 0)) - map(s - glm::dvec2(e, 0))) / (2 * e);
    const glm::dvec3 dy = (map(s + glm::dvec2(0, e)) - map(s - glm::dvec2(0, e))) / (2 * e);
    return glm::length(glm::cross(dx, dy));
  };
  int checked = 0;
  for (glm::vec2 ns : kSlopes) {
    for (Alpha a : kAlphas) {
      const SlopeTranslatedConductor st = lobe(ns, a);
      for (int n = 0; n < 300; ++n) {
        const glm::dvec3 wo(upper_hemisphere(rng));
        const glm::dvec2 s = sample_ggx_slope(glm::dvec2(rng.next_double(), rng.next_double()),
                                              glm::dvec2(a.u, a.v));
        const glm::dvec2 mt = glm::dvec2(ns) + s;
        const auto to_m = [](glm::dvec2 x) { return slope_to_normal(x); };
        const glm::dvec3 m = to_m(mt);
        const auto to_wi = [&](glm::dvec2 x) {
          const glm::dvec3 mm = slope_to_normal(x);
          return 2.0 * glm::dot(wo, mm) * mm - wo;
        };
        const double jm = area(to_m, mt), ji = area(to_wi, mt);
        EXPECT_LE(rel_err(jm, m.z * m.z * m.z, 1e-30), 1e-5) << "gnomonic, m.z=" << m.z;
        const double cos_om = glm::dot(wo, m);
        if (cos_om < 1e-3 || m.z < 0.05) continue;
        EXPECT_LE(rel_err(ji / jm, 4.0 * cos_om, 1e-30), 1e-4) << "reflection, wo·m=" << cos_om;
        // The slope density maps onto D_t: D_t(m) cos⁴θm = P(m~ − n~).
        const double P = pdf_ggx_slope(s, glm::dvec2(a.u, a.v));
        EXPECT_LE(rel_err(st.D(m) * sqr(m.z * m.z), P, 1e-30), 1e-9);
        const glm::dvec3 wi = to_wi(mt);
        if (wi.z < 1e-3) continue;
        EXPECT_LE(rel_err(double(st.pdf(glm::vec3(wo), glm::vec3(wi))) * ji, P, 1e-30), 2e-3)
            << name(st) << " wo·m=" << cos_om << " wi.z=" << wi.z;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

// ---- sample() agrees with eval() and pdf() -------------------------------------------------
TEST(SlopeLobe, SampleMatchesEvalAndPdf) {
  Rng rng(41, 42);
  for (glm::vec2 ns : kSlopes) {
    for (Alpha a : kAlphas) {
      const SlopeTranslatedConductor st = lobe(ns, a, kCu);
      int checked = 0;
      for (int n = 0; n < 5000; ++n) {
        const glm::vec3 wo = upper_hemisphere(rng);
        if (wo.z < 1e-2f) continue;
        const auto s = st.sample(wo, rng.next_float(), {rng.next_float(), rng.next_float()});
        if (!s) continue;
        EXPECT_FALSE(s->is_delta);
        EXPECT_GT(s->wi.z, 0.0f);
        if (s->wi.z < 1e-2f) continue;
        const float pdf = st.pdf(wo, s->wi);
        const glm::vec3 f = st.eval(wo, s->wi);
        EXPECT_NEAR(s->pdf, pdf, 2e-3f * pdf + 1e-6f) << name(st);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(s->f[c], f[c], 2e-3f * f[c] + 1e-6f) << name(st);
        }
        ++checked;
      }
      EXPECT_GT(checked, 1000) << name(st);
    }
  }
}

// ---- (2) χ² of sample() against pdf(), wi as (cos θi, φi) ∈ [0,1]×[0,2π] ---------------------
// In these coordinates the solid-angle pdf is also the coordinate pdf. Rejected samples
// land in the "outside" cell, whose expected count N (1 − ∫ pdf) tests the rejection mass.
TEST(SlopeLobe, SamplerChi2) {
  const int count = int(kSlopes.size() * kAlphas.size() * kWos.size());
  for (glm::vec2 ns : kSlopes) {
    for (Alpha a : kAlphas) {
      const SlopeTranslatedConductor st = lobe(ns, a);
      for (glm::vec3 wo : kWos) {
        Rng rng(11, static_cast<uint64_t>(1e4 * (wo.z + 2.0f)));
        test::Chi2Domain dom{{0.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40};
        test::Chi2Options opt;
        opt.test_count = count;
        // Narrow lobes (α = 0.05 near grazing is narrower than a cell in φ): integrate the
        // pdf adaptively, fixed Gauss–Legendre overestimates the peak's mass there.
        if (a.u < 0.1f) {
          opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
          opt.simpson_tolerance = 1e-5;
        } else {
          opt.resolution = 8;
        }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        auto r = test::chi2_test(
            [&](size_t) {
              const float ul = rng.next_float();
              const glm::vec2 u2(rng.next_float(), rng.next_float());
              const auto s = st.sample(wo, ul, u2);
              if (!s || s->pdf <= 0.0f) return glm::dvec2(nan, nan);
              double phi = std::atan2(double(s->wi.y), double(s->wi.x));
              if (phi < 0) phi += 2.0 * kPi;
              return glm::dvec2(s->wi.z, phi);
            },
            150000, [&](glm::dvec2 p) { return double(st.pdf(wo, dir_from(p.x, p.y))); }, dom,
            opt);
        EXPECT_TRUE(r.passed) << name(st) << " wo.z=" << wo.z << "\n" << r.report;
        std::printf("chi2 %-28s wo.z=%.3f p=%.4f pdf_integral=%.4f\n", name(st).c_str(),
                    double(wo.z), r.p_value, r.pdf_integral);
      }
    }
  }
}

// ---- (3) normalisation: ∫ D_t cos θm dω = 1; ∫ pdf dωi = P(accepted) ≤ 1 ---------------------
double hemisphere_integral(const std::function<double(glm::vec3)>& f, double rel_tol) {
  test::IntegrationOptions o;
  o.rel_tol = rel_tol;
  return test::integrate_rectangle(
             [&](glm::dvec2 p) { return f(dir_from(p.x, p.y)); }, {0.0, 0.0}, {1.0, 2.0 * kPi}, o)
      .value;
}

TEST(SlopeLobe, NormalDistributionIsNormalised) {
  // The gnomonic map covers the whole open upper hemisphere, so ∫ D_t cos θm dω =
  // ∫ P(m~ − n~) dA = 1 for every tilt — including n~ = (1, 0.5), whose peak is 48° off z.
  for (glm::vec2 ns : kSlopes) {
    for (Alpha a : {Alpha{0.3f, 0.3f}, Alpha{0.1f, 0.4f}}) {
      const SlopeTranslatedConductor st = lobe(ns, a);
      const double v =
          hemisphere_integral([&](glm::vec3 m) { return st.D(glm::dvec3(m)) * m.z; }, 1e-6);
      EXPECT_NEAR(v, 1.0, 2e-4) << name(st);
      std::printf("int D_t cos = %.6f  %s\n", v, name(st).c_str());
    }
  }
}

TEST(SlopeLobe, PdfIntegratesToAcceptanceProbability) {
  // Analytic: n~ = 0, wo = z ⇒ accepted iff θm < 45° ⇔ |s| < 1 ⇒ P = 1 / (1 + α²).
  for (float al : {0.3f, 0.6f}) {
    const SlopeTranslatedConductor st = lobe({0.0f, 0.0f}, {al, al});
    const glm::vec3 wo(0, 0, 1);
    const double v = hemisphere_integral([&](glm::vec3 wi) { return st.pdf(wo, wi); }, 1e-7);
    EXPECT_NEAR(v, 1.0 / (1.0 + al * al), 2e-4) << name(st);
  }
  // General: the integral equals the sampler's acceptance rate (binomial noise).
  Rng rng(51, 52);
  for (glm::vec2 ns : kSlopes) {
    for (Alpha a : {Alpha{0.3f, 0.3f}, Alpha{0.1f, 0.4f}}) {
      const SlopeTranslatedConductor st = lobe(ns, a);
      for (glm::vec3 wo : kWos) {
        const double v = hemisphere_integral([&](glm::vec3 wi) { return st.pdf(wo, wi); }, 1e-6);
        const int n = 100000;
        int acc = 0;
        for (int j = 0; j < n; ++j)
          if (st.sample(wo, 0.5f, {rng.next_float(), rng.next_float()})) ++acc;
        const double p = double(acc) / n, sd = std::sqrt(p * (1 - p) / n);
        EXPECT_LE(v, 1.0 + 1e-4) << name(st);
        EXPECT_NEAR(v, p, 4.0 * sd + 1e-3) << name(st) << " wo.z=" << wo.z;
        std::printf("int pdf = %.5f accepted = %.5f±%.5f  %s wo.z=%.3f\n", v, p, sd,
                    name(st).c_str(), wo.z);
      }
    }
  }
}

// ---- (4) white furnace (perfect mirror F = 1) ------------------------------------------------
Estimate<> furnace_own(const SlopeTranslatedConductor& b, glm::vec3 wo, int n, Rng& rng) {
  MeanEstimator<> acc;
  for (int i = 0; i < n; ++i) {
    const auto s = b.sample(wo, rng.next_float(), {rng.next_float(), rng.next_float()});
    const double w = (s && s->pdf > 0) ? double(s->f.y) * s->wi.z / s->pdf : 0.0;
    acc.add(w);
  }
  return acc.estimate();
}
Estimate<> furnace_cosine(const SlopeTranslatedConductor& b, glm::vec3 wo, int n, Rng& rng) {
  MeanEstimator<> acc;  // wi ~ cos θ / π (Malley), weight f π
  for (int i = 0; i < n; ++i) {
    const double r = std::sqrt(rng.next_double()), phi = 2 * kPi * rng.next_double();
    const glm::vec3 wi = dir_from(std::sqrt(std::max(0.0, 1 - r * r)), phi);
    const double w = double(b.eval(wo, wi).y) * kPi;
    acc.add(w);
  }
  return acc.estimate();
}
// Upper bound with G2 → 1 and no horizon loss: ∫ D_t max(0, wo·m) dω_m / cos θo
// = E_{s~P}[max(0, wo·m) / cos θm] / cos θo  (D_t dω_m = P dA / cos θm).
double projected_area_ratio(const SlopeTranslatedConductor& b, glm::vec3 wo, int n, Rng& rng) {
  double s1 = 0;
  for (int i = 0; i < n; ++i) {
    const glm::dvec2 s = sample_ggx_slope(glm::dvec2(rng.next_double(), rng.next_double()),
                                          glm::dvec2(b.alpha_x, b.alpha_y));
    const glm::dvec3 m = slope_to_normal(glm::dvec2(b.slope) + s);
    s1 += std::max(0.0, glm::dot(glm::dvec3(wo), m)) / m.z;
  }
  return s1 / n / wo.z;
}

TEST(SlopeLobe, WhiteFurnace) {
  // conductor_ior("none") = (η 0, k 1) is a perfect mirror: F ≡ 1.
  for (float c : {0.0f, 0.3f, 0.7f, 1.0f})
    EXPECT_NEAR(fresnel_conductor(c, kMirror.eta, kMirror.k).y, 1.0f, 1e-6f);
  Rng rng(61, 62);
  for (glm::vec2 ns : kSlopes) {
    for (Alpha a : kAlphas) {
      const SlopeTranslatedConductor st = lobe(ns, a);
      for (glm::vec3 wo : kWos) {
        const Estimate<> e = furnace_own(st, wo, 40000, rng);
        const Estimate<> u = furnace_cosine(st, wo, 60000, rng);
        const double bound = projected_area_ratio(st, wo, 20000, rng);
        std::printf("furnace %-28s wo.z=%.3f own=%.4f±%.4f cos=%.4f±%.4f area-bound=%.4f\n",
                    name(st).c_str(), wo.z, e.mean, e.stderr_, u.mean, u.stderr_, bound);
        // Narrow lobes make the cosine-sampled estimate noisy and heavy-tailed: compare it
        // only where it is informative.
        if (a.u >= 0.1f) {
          EXPECT_NEAR(e.mean, u.mean, 5.0 * std::hypot(e.stderr_, u.stderr_) + 2e-3) << name(st);
        }
        EXPECT_LE(e.mean, bound * (1.0 + 2e-2) + 4.0 * e.stderr_) << name(st);
        // Energy conservation w.r.t. the base plane holds for the untranslated lobe only.
        if (ns == glm::vec2(0.0f)) {
          EXPECT_LE(e.mean, 1.0 + 4.0 * e.stderr_ + 1e-4) << name(st);
        }
      }
    }
  }
  // Documented non-conservation of a translated lobe (see the header): seen along the map
  // normal, a smooth tilted lobe reflects ≈ 1 + |n~|² = 2.25 of the base-plane irradiance.
  {
    const SlopeTranslatedConductor st = lobe({1.0f, 0.5f}, {0.05f, 0.05f});
    const glm::vec3 wo = glm::normalize(glm::vec3(-1.0f, -0.5f, 1.0f));
    const Estimate<> e = furnace_own(st, wo, 40000, rng);
    std::printf("furnace tilted, wo = map normal: %.4f±%.4f (1+|n~|^2 = 2.25)\n", e.mean,
                e.stderr_);
    EXPECT_GT(e.mean, 2.0);
    EXPECT_LT(e.mean, 2.25 + 4.0 * e.stderr_);
  }
}

// ---- (5) reciprocity -------------------------------------------------------------------------
TEST(SlopeLobe, Reciprocity) {
  Rng rng(71, 72);
  for (glm::vec2 ns : kSlopes) {
    for (Alpha a : kAlphas) {
      const SlopeTranslatedConductor st = lobe(ns, a, kCu);
      int nonzero = 0;
      for (int n = 0; n < 5000; ++n) {
        const glm::vec3 wo = upper_hemisphere(rng), wi = upper_hemisphere(rng);
        if (wo.z < 1e-2f || wi.z < 1e-2f) continue;
        const glm::vec3 f = st.eval(wo, wi), g = st.eval(wi, wo);
        if (f.y > 0) ++nonzero;
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(f[c], g[c], 1e-5f * std::max(f[c], g[c]) + 1e-30f) << name(st);
      }
      EXPECT_GT(nonzero, 2000) << name(st);
    }
  }
}

// ---- Dielectric baseline (SlopeTranslatedDielectric) --------------------------------------------
// n~ = 0: roughdielectric's eval (both sides, reflection and transmission) and the
// D-sampling pdf; for tilted n~: the sample weight equals eval·|cos θi|/pdf, χ² of the sampler
// over the sphere (wo above and below); α = 0 with n~ = 0 is the smooth Dielectric.
TEST(SlopeLobeDielectric, ZeroSlopeEqualsRoughDielectricAndSamplerMatches) {
  const float eta = 1.5f;
  Rng rng(31, 32);
  const SlopeTranslatedDielectric flat{{0.0f, 0.0f}, 0.2f, 0.2f, eta};
  const RoughDielectric rd{0.2f, 0.2f, eta};
  int nonzero = 0;
  for (int n = 0; n < 20000; ++n) {
    glm::vec3 wo = upper_hemisphere(rng), wi = upper_hemisphere(rng);
    if (n % 2) wo.z = -wo.z;
    if (n % 4 < 2) wi.z = -wi.z;
    if (std::abs(wo.z) < 1e-2f || std::abs(wi.z) < 1e-2f) continue;
    const auto hv = dielectric_half(glm::dvec3(wo), glm::dvec3(wi), eta);
    // Skip microfacet-grazing pairs (refraction at the critical angle: ill-conditioned F).
    if (hv && std::min(std::abs(glm::dot(hv->h, glm::dvec3(wo))), std::abs(glm::dot(hv->h, glm::dvec3(wi)))) < 0.03)
      continue;
    const float f = flat.eval(wo, wi).x, g = rd.eval(wo, wi).x;
    EXPECT_LE(rel_err(f, g, 1e-30), 2e-4) << "wo.z=" << wo.z << " wi.z=" << wi.z;
    nonzero += f > 0.0f;
  }
  EXPECT_GT(nonzero, 5000);
  // α = 0, n~ = 0: the smooth Dielectric's samples (reflection and refraction).
  const SlopeTranslatedDielectric smooth{{0.0f, 0.0f}, 0.0f, 0.0f, eta};
  const Dielectric d{eta};
  for (float wz : {0.8f, -0.8f}) {
    const glm::vec3 wo = glm::normalize(glm::vec3(0.3f, 0.4f, wz));
    for (float u : {0.01f, 0.9f}) {
      const auto a = smooth.sample(wo, u, glm::vec2(0.5f)), b = d.sample(wo, u, glm::vec2(0.5f));
      ASSERT_TRUE(a && b);
      EXPECT_TRUE(a->is_delta);
      EXPECT_EQ(a->is_transmission, b->is_transmission);
      EXPECT_NEAR(glm::length(a->wi - b->wi), 0.0f, 1e-5f);
      EXPECT_LE(rel_err(a->f.x * std::abs(a->wi.z) / a->pdf, b->f.x * std::abs(b->wi.z) / b->pdf, 1e-30), 1e-5);
    }
  }
  // Tilted lobe: weight = eval cos / pdf and χ² over the sphere, wo above and below.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (float wz : {1.0f, -1.0f}) {
    const SlopeTranslatedDielectric st{{0.3f, -0.1f}, 0.25f, 0.25f, eta};
    const glm::vec3 wo = dir_theta(0.5, 1.0) * glm::vec3(1.0f, 1.0f, wz);
    test::Chi2Options opt;
    opt.test_count = 2;
    double worst = 0.0;
    const auto r = test::chi2_test(
        [&](size_t) {
          const float u_lobe = float(rng.next_double());
          const auto smp = st.sample(wo, u_lobe, glm::vec2(float(rng.next_double()), float(rng.next_double())));
          if (!smp) return glm::dvec2(nan, nan);
          if (std::abs(smp->wi.z) > 1e-2f)
            worst = std::max(worst, rel_err(smp->f.x * std::abs(smp->wi.z) / smp->pdf,
                                            st.eval(wo, smp->wi).x * std::abs(smp->wi.z) / st.pdf(wo, smp->wi), 1e-30));
          double phi = std::atan2(double(smp->wi.y), double(smp->wi.x));
          return glm::dvec2(smp->wi.z, phi < 0.0 ? phi + 2.0 * kPi : phi);
        },
        100000, [&](glm::dvec2 p) { return double(st.pdf(wo, dir_from(p.x, p.y))); },
        test::Chi2Domain{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40}, opt);
    EXPECT_TRUE(r.passed) << "wo.z=" << wo.z << "\n" << r.report;
    EXPECT_LE(worst, 1e-4);
    std::printf("slope dielectric wo.z=%+.2f chi2 p=%.4f cells=%.4f weight worst=%.1e\n", wo.z, r.p_value,
                r.pdf_integral, worst);
  }
}

}  // namespace
}  // namespace glint
