// tests/render/test_glint_bsdf.cpp — the glint conductor at one shading point (GlintBsdf):
// flat-map equality with the rough conductor, χ² of the sampler against its marginal
// density, the sample weight, the smooth (α = 0) mode, and the far-field limit of the
// linearized half vector; and the dielectric base (section 6): roughdielectric on a flat map,
// the BTDF's η² relation, χ² of reflection + transmission, a white furnace, and Eq. 24 for the
// generalized half vector against the exact footprint average.
#include <glint/core/frame.h>
#include <glint/core/rng.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/slope.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>
#include <glint/render/glint_bsdf.h>
#include <glint/render/glint_map.h>
#include <glint/render/microfacet.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/estimate.h"
#include "support/numerical_integration.h"

namespace glint {
namespace {

using test::dir_from;

const ConductorIor kCu = *conductor_ior("Cu");

std::shared_ptr<const GlintMap> flat_map() {
  static const auto map = std::make_shared<const GlintMap>(NormalMap(64, 64), "flat");
  return map;
}
// Bumps strong and small enough that a footprint of a few texels sees a real spread of
// slopes (the default bumps:128 are 64 texels wide: nearly a flat map at this footprint).
std::shared_ptr<const GlintMap> bumps_map() {
  static const auto map = std::make_shared<const GlintMap>(
      generate_normal_map(parse_generator_spec("bumps:128:seed=2:strength=0.3:feature=16")),
      "bumps");
  return map;
}

// A shading point with a tilted shading normal and a tangent not orthogonal to it (the
// frame's Gram–Schmidt matters), uv differentials of `duv` per pixel.
SurfaceInteraction make_si(glm::vec2 uv, float duv) {
  SurfaceInteraction si;
  si.p = glm::vec3(0.3f, -0.2f, 1.5f);
  si.ng = glm::vec3(0.0f, 0.0f, 1.0f);
  si.ns = glm::normalize(glm::vec3(0.15f, -0.1f, 1.0f));
  si.dpdu = glm::vec3(1.0f, 0.1f, 0.05f);
  si.dpdv = glm::vec3(-0.05f, 1.0f, 0.1f);
  si.uv = uv;
  si.diff.duvdx = glm::vec2(duv, 0.0f);
  si.diff.duvdy = glm::vec2(0.0f, duv);
  return si;
}
// As src/render/material.cpp builds it (resolve_glint receives this frame).
Frame frame_of(const SurfaceInteraction& si) { return Frame::from_normal_tangent(si.ns, si.dpdu); }

GlintParams make_params(std::shared_ptr<const GlintMap> map, glm::dvec2 alpha, NdfMode mode) {
  GlintParams p;
  p.map = std::move(map);
  p.alpha = alpha;
  p.mode = mode;
  p.eta = kCu.eta;
  p.k = kCu.k;
  return p;
}

// Uniform direction in the upper hemisphere of `frame`, not closer than ~3° to the horizon.
glm::vec3 random_upper(Rng& rng, const Frame& frame) {
  return frame.to_world(dir_from(0.05 + 0.95 * rng.next_double(), 2.0 * kPi * rng.next_double()));
}

double rel_diff(glm::vec3 a, glm::vec3 b) {
  double m = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double s = std::max(std::abs(double(a[c])), std::abs(double(b[c])));
    if (s > 0.0) m = std::max(m, std::abs(double(a[c]) - double(b[c])) / s);
  }
  return m;
}

// ---- 1. Flat map: the rough conductor exactly ------------------------------------------------
// On a flat map every slope triangle of the footprint is the single point h~, so P̄(h~) is
// P(h~) = D(h) cos⁴θh times W/Z summed to 1, and f = F G D / (4 cos θo cos θi).
//  * BruteForce: no clamp, exact everywhere.
//  * Rough: every triangle passes or fails the √19 α clamp together (they are the same
//    point), so either the deterministic sum is P(h~) and the residual is 0, or the sum is
//    0 and the residual — P at any footprint point, all equal to P(h~) — is exactly the
//    rest. So value = P(h~) for *every* residual draw, not only on average: we check each
//    of 200 pairs with its own random residual uniforms, and that both branches occur.
//  * Conservative (99.9% clamp, no residual — the paper's biased baseline): P(h~) inside
//    the clamp |h~/α| ≤ √999, exactly 0 outside it; we check both (and count them).
struct FlatCase {
  glm::dvec2 alpha;
  NdfMode mode;
};

TEST(GlintBsdfFlat, EqualsRoughConductor) {
  const std::vector<FlatCase> cases = {
      {{0.1, 0.1}, NdfMode::Rough},          {{0.1, 0.1}, NdfMode::Conservative},
      {{0.1, 0.1}, NdfMode::BruteForce},     {{0.05, 0.2}, NdfMode::Rough},
      {{0.05, 0.2}, NdfMode::Conservative},  {{0.05, 0.2}, NdfMode::BruteForce},
  };
  const SurfaceInteraction si = make_si({0.37f, 0.61f}, 0.02f);
  const Frame frame = frame_of(si);
  for (const FlatCase& c : cases) {
    const GlintParams params = make_params(flat_map(), c.alpha, c.mode);
    const GlintBsdf bsdf(params, si, frame);
    const RoughConductor rc{float(c.alpha.x), float(c.alpha.y), kCu.eta, kCu.k};
    Rng rng(17, 3);
    int residual_branch = 0, det_branch = 0, outside_clamp = 0;
    double worst = 0.0, worst_lin = 0.0;
    for (int i = 0; i < 200; ++i) {
      const glm::vec3 wo = random_upper(rng, frame), wi = random_upper(rng, frame);
      const glm::dvec3 ru(rng.next_double(), rng.next_double(), rng.next_double());
      const glm::vec3 wo_l = frame.to_local(wo), wi_l = frame.to_local(wi);
      glm::vec3 expected = rc.eval(wo_l, wi_l);
      const glm::dvec2 u = normal_to_slope(glm::dvec3(glm::normalize(wo_l + wi_l))) / c.alpha;
      const double u2 = glm::dot(u, u);
      if (c.mode == NdfMode::Conservative && u2 > sqr(kClampRadius999)) {
        expected = glm::vec3(0.0f);
        ++outside_clamp;
      }
      const GlintEval e = bsdf.eval(wo, wi, ru);
      const GlintEval el = bsdf.eval_linearized(wo, wi, DirectionSource{}, DirectionSource{}, ru);
      if (c.mode == NdfMode::Rough) {
        if (e.f_deterministic == glm::vec3(0.0f)) ++residual_branch;
        else ++det_branch;
        // Which branch: the clamp disk of radius √19 in u space.
        EXPECT_EQ(e.f_deterministic == glm::vec3(0.0f), u2 > sqr(kClampRadius95)) << i;
      }
      const double d = rel_diff(e.f, expected), dl = rel_diff(el.f, expected);
      worst = std::max(worst, d);
      worst_lin = std::max(worst_lin, dl);
      EXPECT_LE(d, 1e-4) << "eval " << to_string(c.mode) << " alpha=(" << c.alpha.x << ","
                         << c.alpha.y << ") i=" << i << " got " << e.f.x << " want " << expected.x;
      EXPECT_LE(dl, 1e-4) << "eval_linearized " << to_string(c.mode) << " i=" << i << " got "
                          << el.f.x << " want " << expected.x;
      EXPECT_TRUE(std::isfinite(e.pdf_mis) && e.pdf_mis >= 0.0f);
    }
    if (c.mode == NdfMode::Rough) {
      // Both branches exercised (random pairs put h~ beyond √19 α often for α ≤ 0.2).
      EXPECT_GT(residual_branch, 0);
      EXPECT_GT(det_branch, 0);
    }
    std::printf("flat %-12s alpha=(%.2f,%.2f) worst rel eval=%.2e lin=%.2e rough residual-branch=%d "
                "conservative outside-clamp=%d\n",
                to_string(c.mode), c.alpha.x, c.alpha.y, worst, worst_lin, residual_branch,
                outside_clamp);
  }
}

// ---- 2. χ² of sample() against its marginal density ------------------------------------------
// BruteForce (no clamp, no residual): pdf_mis uses P̄_det = P̄ = value, so it is exactly the
// marginal density of sample(): wi = reflect(wo, m), m ~ P̄, and dω_i = 4 |wo·h| cos³θh
// d(slope). Coordinates: (cos θi, φi) in the base frame, where the solid-angle pdf is also
// the pdf. Rejected samples (wo·m ≤ 0, wi below the horizon) go to the outside cell
// (pdf_normalized: outside the rectangle expects N (1 − Σ cells)). The rectangle is the
// whole hemisphere for α = 0.2 and a window around the lobe for α = 0.05 (so that the
// 40 × 40 cells resolve it). Separately, ∫ pdf dω over the whole hemisphere (adaptive
// cubature, converged to ~1e-4) must equal the acceptance rate (≤ 1) within 4 binomial σ
// + 2e-3.
struct Chi2Case {
  const char* name;
  bool bumps;
  double alpha;
};

using test::phi_of;

TEST(GlintBsdfSample, Chi2BruteForce) {
  const std::vector<Chi2Case> cases = {
      {"flat a=0.05", false, 0.05},
      {"flat a=0.2", false, 0.2},
      {"bumps a=0.05", true, 0.05},
      {"bumps a=0.2", true, 0.2},
  };
  const SurfaceInteraction si = make_si({0.41f, 0.23f}, 0.02f);
  const Frame frame = frame_of(si);
  // wo at θ = 0.7, φ = 4.4: the mirror lobe is around θ = 0.7, φ = 4.4 − π ≈ 1.26.
  const double theta_o = 0.7, phi_o = 4.4;
  const glm::vec3 wo = frame.to_world(dir_from(std::cos(theta_o), phi_o));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const size_t n = 200000;
  for (const Chi2Case& c : cases) {
    const GlintParams params =
        make_params(c.bumps ? bumps_map() : flat_map(), glm::dvec2(c.alpha), NdfMode::BruteForce);
    const GlintBsdf bsdf(params, si, frame);
    Rng rng(23, c.bumps ? 7 : 8);
    size_t accepted = 0;
    const bool window = c.alpha < 0.1;
    const double phi_r = phi_o - kPi, cos_r = std::cos(theta_o);
    test::Chi2Domain dom = window ? test::Chi2Domain{{cos_r - 0.4, phi_r - 1.2},
                                                     {std::min(1.0, cos_r + 0.4), phi_r + 1.2}, 40, 40}
                                  : test::Chi2Domain{{0.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40};
    test::Chi2Options opt;
    opt.test_count = int(cases.size());
    opt.resolution = 8;
    auto r = test::chi2_test(
        [&](size_t) {
          double u[5];
          for (double& x : u) x = rng.next_double();
          const auto s = bsdf.sample(wo, u);
          if (!s) return glm::dvec2(nan, nan);
          const glm::vec3 wi_l = frame.to_local(s->wi);
          if (!(wi_l.z > 0.0f)) return glm::dvec2(nan, nan);
          ++accepted;
          return glm::dvec2(wi_l.z, phi_of(wi_l));
        },
        n,
        [&](glm::dvec2 p) {
          if (p.x <= 0.0 || p.x > 1.0) return 0.0;
          return double(bsdf.pdf_mis(wo, frame.to_world(dir_from(p.x, p.y))));
        },
        dom, opt);
    EXPECT_TRUE(r.passed) << c.name << "\n" << r.report;
    const double acceptance = double(accepted) / double(n);
    const double se = std::sqrt(acceptance * (1.0 - acceptance) / double(n));
    // The cells (Gauss–Legendre 8×8 each, a smooth lobe: integration error ≪ 1e-3).
    if (window) {
      EXPECT_LE(r.pdf_integral, acceptance + 4.0 * se + 2e-3) << c.name;
      EXPECT_GT(r.pdf_integral, 0.9) << c.name;  // the window holds the lobe
    } else {
      EXPECT_NEAR(r.pdf_integral, acceptance, 4.0 * se + 2e-3) << c.name;
    }
    EXPECT_LE(acceptance, 1.0);
    // The whole hemisphere, adaptively (the lobe is narrow for α = 0.05).
    test::IntegrationOptions io;
    io.rel_tol = 1e-4;
    io.abs_tol = 1e-5;
    io.max_regions = 6000;
    const auto full = test::integrate_rectangle(
        [&](glm::dvec2 p) { return double(bsdf.pdf_mis(wo, frame.to_world(dir_from(p.x, p.y)))); },
        {0.0, 0.0}, {1.0, 2.0 * kPi}, io);
    EXPECT_NEAR(full.value, acceptance, 4.0 * se + 2e-3 + full.error) << c.name;
    EXPECT_LE(full.value, 1.0 + 2e-3 + full.error) << c.name;
    std::printf("chi2 %-14s p=%.4f cells=%.5f hemisphere=%.5f (err %.1e, %s) acceptance=%.5f±%.5f\n",
                c.name, r.p_value, r.pdf_integral, full.value, full.error,
                full.converged ? "converged" : "not converged", acceptance, se);
  }
}

// ---- 3. The sample weight ---------------------------------------------------------------------
// f |cos θi| / pdf = F(wo·m) G(wo, wi) |wo·m| / (cos θo cos θm) with m = normalize(wo + wi)
// recomputed from the returned direction (local frame), and it agrees with eval / pdf_mis at
// that direction (BruteForce: pdf_mis is the exact marginal, P̄ cancels).
TEST(GlintBsdfSample, WeightMatchesRecomputed) {
  const SurfaceInteraction si = make_si({0.71f, 0.12f}, 0.02f);
  const Frame frame = frame_of(si);
  for (bool bumps : {false, true}) {
    for (glm::dvec2 alpha : {glm::dvec2(0.1), glm::dvec2(0.05, 0.2)}) {
      for (NdfMode mode : {NdfMode::Rough, NdfMode::BruteForce}) {
        const GlintParams params = make_params(bumps ? bumps_map() : flat_map(), alpha, mode);
        const GlintBsdf bsdf(params, si, frame);
        const GgxDistribution ggx(float(alpha.x), float(alpha.y));
        Rng rng(31, 5);
        int checked = 0;
        double worst = 0.0, worst_eval = 0.0;
        for (int i = 0; i < 3000; ++i) {
          const glm::vec3 wo = random_upper(rng, frame);
          double u[5];
          for (double& x : u) x = rng.next_double();
          const auto s = bsdf.sample(wo, u);
          if (!s) continue;
          ASSERT_GT(s->pdf, 0.0f);
          EXPECT_FALSE(s->is_delta);
          const glm::vec3 wo_l = frame.to_local(wo), wi_l = frame.to_local(s->wi);
          ASSERT_GT(wi_l.z, 0.0f);
          EXPECT_NEAR(glm::length(s->wi), 1.0f, 1e-5f);
          if (wi_l.z < 1e-3f) continue;  // float grazing: 1/cos θi amplifies rounding
          const glm::vec3 m = glm::normalize(wo_l + wi_l);
          const float wo_m = glm::dot(wo_l, m);
          const glm::vec3 expected = fresnel_conductor(wo_m, kCu.eta, kCu.k) *
                                     (ggx.G(wo_l, wi_l) * std::abs(wo_m) / (wo_l.z * m.z));
          const glm::vec3 weight = s->f * std::abs(wi_l.z) / s->pdf;
          const double d = rel_diff(weight, expected);
          worst = std::max(worst, d);
          EXPECT_LE(d, 1e-3) << "bumps=" << bumps << " i=" << i;
          if (mode == NdfMode::BruteForce) {
            const GlintEval e = bsdf.eval(wo, s->wi, glm::dvec3(0.5));
            if (e.pdf_mis > 0.0f) {
              const double de = rel_diff(e.f * wi_l.z / e.pdf_mis, weight);
              worst_eval = std::max(worst_eval, de);
              EXPECT_LE(de, 2e-3) << "eval/pdf bumps=" << bumps << " i=" << i;
            } else {
              ADD_FAILURE() << "sampled direction with pdf_mis 0, bumps=" << bumps << " i=" << i;
            }
          }
          ++checked;
        }
        EXPECT_GT(checked, 1500);
        std::printf("weight bumps=%d alpha=(%.2f,%.2f) %-6s checked=%d worst=%.2e eval/pdf worst=%.2e\n",
                    int(bumps), alpha.x, alpha.y, to_string(mode), checked, worst, worst_eval);
      }
    }
  }
}

// ---- 4. Smooth (α = 0) on a bumps map -----------------------------------------------------------
// P̄ is a sum of per-triangle Jacobians W_i/Z · area/area(Δ~_i) (piecewise constant in
// slope space), so the density over wi has jumps but no singularity, and its support is
// bounded (a truncated footprint on a smooth map). ∫ pdf_mis dω is estimated by jittered
// (stratified, unbiased) sampling of (cos θ, φ) on 512 × 512 strata over the bounding box of
// 200k samples (padded), plus a 256 × 512 jittered pass over the rest of the hemisphere
// (must be ~0). The error is dominated by strata cut by the jumps, whose scatter over
// independent jitters (std. dev. ≈ 0.003) makes the tolerance 0.015 (≈ 4.5σ) coarse on
// purpose.
TEST(GlintBsdfSmooth, EvalFiniteAndPdfIntegratesToAcceptance) {
  const SurfaceInteraction si = make_si({0.52f, 0.77f}, 0.04f);
  const Frame frame = frame_of(si);
  const GlintParams params = make_params(bumps_map(), glm::dvec2(0.0), NdfMode::Rough);
  const GlintBsdf bsdf(params, si, frame);
  ASSERT_EQ(bsdf.query().mode, NdfMode::Smooth);

  Rng rng(41, 9);
  int nonzero = 0;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 wo = random_upper(rng, frame), wi = random_upper(rng, frame);
    const GlintEval e = bsdf.eval(wo, wi, glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double()));
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(e.f[c]) && e.f[c] >= 0.0f) << i;
      ASSERT_TRUE(std::isfinite(e.f_deterministic[c]) && e.f_deterministic[c] >= 0.0f) << i;
    }
    ASSERT_TRUE(std::isfinite(e.pdf_mis) && e.pdf_mis >= 0.0f) << i;
    const float p = bsdf.pdf_mis(wo, wi);
    ASSERT_TRUE(std::isfinite(p) && p >= 0.0f);
    if (e.f.x > 0.0f) ++nonzero;
  }
  std::printf("smooth random pairs with f > 0: %d / 2000\n", nonzero);

  // Grazing enough (θo = 1.3) that the bumps send some reflections below the horizon.
  const glm::vec3 wo = frame.to_world(dir_from(std::cos(1.3), 2.0));
  // Sampled directions: eval finite, ≥ 0; their (cos θ, φ) bounding box (the support of
  // the smooth density is bounded: a truncated footprint of a smooth map).
  size_t accepted = 0;
  const size_t n = 200000;
  glm::dvec2 lo(2.0, 10.0), hi(-2.0, -10.0);
  for (size_t i = 0; i < n; ++i) {
    double u[5];
    for (double& x : u) x = rng.next_double();
    const auto s = bsdf.sample(wo, u);
    if (!s) continue;
    const glm::vec3 wi_l = frame.to_local(s->wi);
    if (!(wi_l.z > 0.0f)) continue;
    ++accepted;
    const glm::dvec2 p(wi_l.z, phi_of(wi_l));
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    if (i % 100 == 0) {
      const GlintEval e = bsdf.eval(wo, s->wi, glm::dvec3(0.5));
      EXPECT_TRUE(std::isfinite(e.f.x) && e.f.x >= 0.0f);
      EXPECT_TRUE(std::isfinite(s->f.x) && s->f.x >= 0.0f);
    }
  }
  const double acceptance = double(accepted) / double(n);
  ASSERT_GT(accepted, 0u);
  lo = glm::max(lo - glm::dvec2(0.02, 0.05), glm::dvec2(0.0, 0.0));
  hi = glm::min(hi + glm::dvec2(0.02, 0.05), glm::dvec2(1.0, 2.0 * kPi));

  // Jittered (stratified) estimate of ∫ pdf_mis over [lo, hi] (nc × np strata), and of the
  // part of the hemisphere outside it (`outside` = true).
  auto integrate = [&](uint64_t seed, glm::dvec2 a, glm::dvec2 b, int nc, int np, bool outside) {
    Rng jr(seed, 1);
    double sum = 0.0;
    for (int i = 0; i < nc; ++i) {
      for (int j = 0; j < np; ++j) {
        const glm::dvec2 p(a.x + (b.x - a.x) * (i + jr.next_double()) / nc,
                           a.y + (b.y - a.y) * (j + jr.next_double()) / np);
        const bool in_box = p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
        if (outside && in_box) continue;
        sum += double(bsdf.pdf_mis(wo, frame.to_world(dir_from(p.x, p.y))));
      }
    }
    return sum * (b.x - a.x) * (b.y - a.y) / (double(nc) * np);
  };
  const double i1 = integrate(101, lo, hi, 512, 512, false);
  const double i2 = integrate(202, lo, hi, 512, 512, false);
  const double out = integrate(303, {0.0, 0.0}, {1.0, 2.0 * kPi}, 256, 512, true);
  std::printf("smooth: box cos[%.3f,%.3f] phi[%.3f,%.3f] acceptance=%.5f integral(jitter 1)=%.5f "
              "(jitter 2)=%.5f outside box=%.2e\n",
              lo.x, hi.x, lo.y, hi.y, acceptance, i1, i2, out);
  EXPECT_GT(acceptance, 0.5);
  EXPECT_LT(acceptance, 1.0);  // some reflections do go below the horizon here
  EXPECT_LE(out, 1e-3);
  const double kSmoothTolerance = 0.015;
  EXPECT_NEAR(i1 + out, acceptance, kSmoothTolerance);
  EXPECT_NEAR(i2 + out, acceptance, kSmoothTolerance);
}

// ---- 5. Linearization: a source 10⁶ units away is a source at infinity -------------------------
// Eq. 24's ∂h~/∂u scales as 1/distance: at 10⁶ it shifts the slope triangles by ~1e-8 and
// eval_linearized must equal the at-infinity value (which itself equals eval at fixed h, up
// to h computed in double vs float). A near source (distance 2) must change some values
// (the test is not vacuous).
TEST(GlintBsdfLinearized, FarSourceEqualsInfinity) {
  const SurfaceInteraction si = make_si({0.19f, 0.44f}, 0.03f);
  const Frame frame = frame_of(si);
  for (NdfMode mode : {NdfMode::Rough, NdfMode::BruteForce}) {
    const GlintParams params = make_params(bumps_map(), glm::dvec2(0.1), mode);
    const GlintBsdf bsdf(params, si, frame);
    Rng rng(53, 2);
    int compared = 0, changed_near = 0;
    double worst_far = 0.0, worst_fixed = 0.0;
    for (int i = 0; i < 300; ++i) {
      const glm::vec3 wo = random_upper(rng, frame);
      // Half of the pairs near the mirror direction of the mean bump normal, where f is large.
      glm::vec3 wi = random_upper(rng, frame);
      if (i % 2 == 0) wi = glm::normalize(reflect_dir(wo, frame.n) + 0.3f * (wi - frame.n * glm::dot(wi, frame.n)));
      if (!(glm::dot(wi, frame.n) > 0.05f)) continue;
      const glm::dvec3 ru(rng.next_double(), rng.next_double(), rng.next_double());
      const DirectionSource inf{};
      const DirectionSource far_o{si.p + 1e6f * wo, false}, far_i{si.p + 1e6f * wi, false};
      const DirectionSource near_o{si.p + 2.0f * wo, false}, near_i{si.p + 2.0f * wi, false};
      const GlintEval a = bsdf.eval_linearized(wo, wi, inf, inf, ru);
      const GlintEval b = bsdf.eval_linearized(wo, wi, far_o, far_i, ru);
      const GlintEval e = bsdf.eval(wo, wi, ru);
      const GlintEval nr = bsdf.eval_linearized(wo, wi, near_o, near_i, ru);
      const double scale = std::max({double(a.f.x), double(b.f.x), 1e-6});
      if (a.f.x > 1e-6f) ++compared;
      const double dfar = std::abs(double(a.f.x) - double(b.f.x)) / scale;
      const double dfix = std::abs(double(a.f.x) - double(e.f.x)) / std::max(scale, double(e.f.x));
      worst_far = std::max(worst_far, dfar);
      worst_fixed = std::max(worst_fixed, dfix);
      EXPECT_LE(dfar, 1e-3) << to_string(mode) << " i=" << i << " inf=" << a.f.x << " far=" << b.f.x;
      EXPECT_LE(rel_diff(a.f_deterministic, b.f_deterministic), 1e-3) << to_string(mode) << " i=" << i;
      EXPECT_LE(dfix, 1e-3) << to_string(mode) << " i=" << i << " inf=" << a.f.x << " fixed=" << e.f.x;
      if (std::abs(double(nr.f.x) - double(a.f.x)) > 1e-3 * scale) ++changed_near;
    }
    EXPECT_GT(compared, 50) << to_string(mode);
    EXPECT_GT(changed_near, 0) << to_string(mode);
    std::printf("linearized %-6s compared(f>0)=%d worst far-vs-inf=%.2e inf-vs-fixed=%.2e near-changed=%d\n",
                to_string(mode), compared, worst_far, worst_fixed, changed_near);
  }
}

// ---- 6. Dielectric base ----------------------------------------------------------------------
constexpr float kGlassEta = 1.5f;

GlintParams make_dielectric(std::shared_ptr<const GlintMap> map, glm::dvec2 alpha, NdfMode mode) {
  GlintParams p = make_params(std::move(map), alpha, mode);
  p.dielectric_eta = kGlassEta;
  return p;
}

// Uniform direction on the whole sphere around `frame`, not closer than ~3° to its horizon.
glm::vec3 random_sphere(Rng& rng, const Frame& frame) {
  const glm::vec3 w = random_upper(rng, frame);
  return rng.next_double() < 0.5 ? w : w - 2.0f * glm::dot(w, frame.n) * frame.n;
}

// A direction nearly tangent to the microfacet h: refraction there is at the critical angle,
// where 1 − F has an infinite derivative, so float rounding of the directions (1e-7) changes
// f by percents. Comparisons skip these pairs.
bool ill_conditioned(glm::vec3 wo_l, glm::vec3 wi_l) {
  const auto hv = dielectric_half(glm::dvec3(wo_l), glm::dvec3(wi_l), kGlassEta);
  if (!hv) return false;
  return std::min(std::abs(glm::dot(hv->h, glm::dvec3(wo_l))), std::abs(glm::dot(hv->h, glm::dvec3(wi_l)))) < 0.03;
}

// Flat map: the glint dielectric is roughdielectric pointwise (reflection and transmission,
// wo and wi on both sides), at fixed h and linearized (sources at infinity), for every
// residual draw (the argument of test 1).
TEST(GlintBsdfDielectric, FlatEqualsRoughDielectric) {
  const SurfaceInteraction si = make_si({0.37f, 0.61f}, 0.02f);
  const Frame frame = frame_of(si);
  for (glm::dvec2 alpha : {glm::dvec2(0.1), glm::dvec2(0.05, 0.2)}) {
    for (NdfMode mode : {NdfMode::Rough, NdfMode::BruteForce}) {
      const GlintParams params = make_dielectric(flat_map(), alpha, mode);
      const GlintBsdf bsdf(params, si, frame);
      const RoughDielectric rd{float(alpha.x), float(alpha.y), kGlassEta};
      Rng rng(61, 4);
      int counts[2][2] = {{0, 0}, {0, 0}};  // [wo below][transmission], f > 0
      double worst = 0.0;
      for (int i = 0; i < 2000; ++i) {
        const glm::vec3 wo = random_sphere(rng, frame);
        // Half of the pairs near the refraction or mirror direction, where f is large.
        glm::vec3 wi = random_sphere(rng, frame);
        const glm::vec3 wo_l = frame.to_local(wo);
        if (i % 2 == 0) {
          float etap = 1.0f;
          const auto t = refract_dir(wo_l, glm::vec3(0, 0, 1), kGlassEta, &etap);
          const glm::vec3 c = i % 4 == 0 && t ? *t : glm::vec3(-wo_l.x, -wo_l.y, wo_l.z);
          wi = frame.to_world(glm::normalize(c + 0.3f * frame.to_local(wi)));
        }
        const glm::vec3 wi_l = frame.to_local(wi);
        if (std::abs(wi_l.z) < 0.05f || ill_conditioned(wo_l, wi_l)) continue;
        const glm::dvec3 ru(rng.next_double(), rng.next_double(), rng.next_double());
        const glm::vec3 expected = rd.eval(wo_l, wi_l);
        const GlintEval e = bsdf.eval(wo, wi, ru);
        const GlintEval el = bsdf.eval_linearized(wo, wi, DirectionSource{}, DirectionSource{}, ru);
        const double d = std::max(rel_diff(e.f, expected), rel_diff(el.f, expected));
        worst = std::max(worst, d);
        EXPECT_LE(d, 2e-4) << to_string(mode) << " i=" << i << " wo.z=" << wo_l.z << " wi.z=" << wi_l.z
                           << " got " << e.f.x << " / " << el.f.x << " want " << expected.x;
        EXPECT_TRUE(std::isfinite(e.pdf_mis) && e.pdf_mis >= 0.0f);
        if (expected.x > 0.0f) ++counts[wo_l.z < 0.0f][wo_l.z * wi_l.z < 0.0f];
      }
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) EXPECT_GT(counts[a][b], 50) << "side " << a << " transmission " << b;
      std::printf("dielectric flat %-10s alpha=(%.2f,%.2f) worst rel=%.2e f>0: above R/T %d/%d below R/T %d/%d\n",
                  to_string(mode), alpha.x, alpha.y, worst, counts[0][0], counts[0][1], counts[1][0], counts[1][1]);
    }
  }
}

// The BTDF's η² relation (bsdfs.h): f(wo, wi)/η_o² = f(wi, wo)/η_i², η_o, η_i the IORs on
// the sides of wo, wi — on a bumps map, at fixed h (the same h~ both ways) and rough/smooth.
TEST(GlintBsdfDielectric, ReciprocityEtaSquared) {
  const SurfaceInteraction si = make_si({0.52f, 0.31f}, 0.03f);
  const Frame frame = frame_of(si);
  for (double a : {0.1, 0.0}) {
    const GlintParams params = make_dielectric(bumps_map(), glm::dvec2(a), NdfMode::BruteForce);
    const GlintBsdf bsdf(params, si, frame);
    Rng rng(67, 1);
    int nonzero = 0;
    double worst = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const glm::vec3 wo = random_upper(rng, frame);
      float etap = 1.0f;
      const auto t = refract_dir(frame.to_local(wo), glm::vec3(0, 0, 1), kGlassEta, &etap);
      glm::vec3 wi = frame.to_world(glm::normalize(*t + 0.25f * frame.to_local(random_upper(rng, frame))));
      if (!(glm::dot(wi, frame.n) < -0.05f)) continue;
      const bool swap = i % 2 == 1;  // wo inside half of the time
      const glm::vec3 a_dir = swap ? wi : wo, b_dir = swap ? wo : wi;
      if (ill_conditioned(frame.to_local(a_dir), frame.to_local(b_dir))) continue;
      const double eta_a = glm::dot(a_dir, frame.n) > 0.0f ? 1.0 : kGlassEta;
      const double eta_b = glm::dot(b_dir, frame.n) > 0.0f ? 1.0 : kGlassEta;
      const double f_ab = bsdf.eval(a_dir, b_dir, glm::dvec3(0.5)).f.x / sqr(eta_a);
      const double f_ba = bsdf.eval(b_dir, a_dir, glm::dvec3(0.5)).f.x / sqr(eta_b);
      if (f_ab <= 0.0 && f_ba <= 0.0) continue;
      ++nonzero;
      const double d = std::abs(f_ab - f_ba) / std::max(f_ab, f_ba);
      worst = std::max(worst, d);
      EXPECT_LE(d, 1e-3) << "alpha=" << a << " i=" << i << " " << f_ab << " vs " << f_ba;
    }
    EXPECT_GT(nonzero, 100) << "alpha=" << a;
    std::printf("dielectric reciprocity alpha=%.2f pairs with f>0=%d worst rel=%.2e\n", a, nonzero, worst);
  }
}

// χ² of sample() (reflection + transmission) against pdf_mis (BruteForce: the exact marginal)
// over the whole sphere in (cos θi, φi), wo above and below, flat and bumps; and the sample
// weight equals eval·|cos θi|/pdf_mis at the sampled direction.
TEST(GlintBsdfDielectric, Chi2AndWeight) {
  const SurfaceInteraction si = make_si({0.41f, 0.23f}, 0.02f);
  const Frame frame = frame_of(si);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const size_t n = 200000;
  struct Case {
    const char* name;
    bool bumps, below;
  };
  const std::vector<Case> cases = {{"flat above", false, false}, {"bumps above", true, false},
                                   {"bumps below", true, true}};
  for (const Case& c : cases) {
    const GlintParams params = make_dielectric(c.bumps ? bumps_map() : flat_map(), glm::dvec2(0.25), NdfMode::BruteForce);
    const GlintBsdf bsdf(params, si, frame);
    // θo = 0.5 (below: the critical angle of glass is 0.73, so some of it refracts out).
    const glm::vec3 wo_l = dir_from(std::cos(0.5), 4.4) * glm::vec3(1.0f, 1.0f, c.below ? -1.0f : 1.0f);
    const glm::vec3 wo = frame.to_world(wo_l);
    Rng rng(72, c.bumps + 2 * c.below);
    size_t accepted = 0, transmitted = 0, weight_checked = 0;
    double worst_weight = 0.0;
    test::Chi2Options opt;
    opt.test_count = int(cases.size());
    opt.resolution = 6;
    auto r = test::chi2_test(
        [&](size_t k) {
          double u[5];
          for (double& x : u) x = rng.next_double();
          const auto s = bsdf.sample(wo, u, rng.next_double());
          if (!s) return glm::dvec2(nan, nan);
          const glm::vec3 wi_l = frame.to_local(s->wi);
          ++accepted;
          transmitted += s->is_transmission;
          EXPECT_EQ(s->is_transmission, wi_l.z * wo_l.z < 0.0f);
          if (k % 50 == 0 && std::abs(wi_l.z) > 1e-2f) {
            const GlintEval e = bsdf.eval(wo, s->wi, glm::dvec3(0.5));
            const glm::vec3 weight = s->f * std::abs(wi_l.z) / s->pdf;
            if (e.pdf_mis > 0.0f) {
              const double d = rel_diff(e.f * std::abs(wi_l.z) / e.pdf_mis, weight);
              worst_weight = std::max(worst_weight, d);
              EXPECT_LE(d, 2e-3) << c.name << " k=" << k;
              ++weight_checked;
            }
          }
          return glm::dvec2(wi_l.z, phi_of(wi_l));
        },
        n,
        [&](glm::dvec2 p) { return double(bsdf.pdf_mis(wo, frame.to_world(dir_from(p.x, p.y)))); },
        test::Chi2Domain{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40}, opt);
    EXPECT_TRUE(r.passed) << c.name << "\n" << r.report;
    EXPECT_GT(transmitted, n / 10) << c.name;
    EXPECT_GT(weight_checked, 500u) << c.name;
    const double acceptance = double(accepted) / double(n);
    EXPECT_NEAR(r.pdf_integral, acceptance, 4.0 * std::sqrt(acceptance * (1 - acceptance) / n) + 3e-3) << c.name;
    std::printf("dielectric chi2 %-12s p=%.4f cells=%.5f acceptance=%.5f transmitted=%.3f weight worst=%.2e\n",
                c.name, r.p_value, r.pdf_integral, acceptance, double(transmitted) / n, worst_weight);
  }
}

// White furnace (single scattering, lossless dielectric): the energy albedo
// ∫ f_r cos + (η_i/η_o)² ∫ f_t cos (the flux; 1/η² is radiance compression) ≤ 1, ≈ 1 on a
// flat map at normal incidence, from both sides, and equal to roughdielectric's (the same
// integrand, estimated with its own visible-normal sampler). Smooth: exactly R + T = 1.
// Rougher lobes, and light from inside, reflect less than 1: refraction widens the lobe
// towards the horizon, where masking and single scattering lose energy.
TEST(GlintBsdfDielectric, WhiteFurnace) {
  const SurfaceInteraction si = make_si({0.62f, 0.17f}, 0.02f);
  const Frame frame = frame_of(si);
  const int n = 40000;
  auto energy = [&](auto&& sample_weight, uint64_t seed, double* reflected) {
    Rng rng(73, seed);
    test::MeanEstimator<> acc;
    double refl = 0.0;
    for (int k = 0; k < n; ++k) {
      bool transmitted = false;
      const double w = sample_weight(rng, &transmitted);
      acc.add(w);
      if (!transmitted) refl += w;
    }
    *reflected = refl / n;
    const test::Estimate<> e = acc.estimate();
    return glm::dvec2(e.mean, e.stderr_);
  };
  for (double a : {0.0, 0.05, 0.2}) {
    const GlintParams params = make_dielectric(flat_map(), glm::dvec2(a), NdfMode::Rough);
    const GlintBsdf bsdf(params, si, frame);
    const RoughDielectric rd{float(a), float(a), kGlassEta};
    for (float side : {1.0f, -1.0f}) {
      const glm::vec3 wo = side * frame.n;
      double refl = 0.0, refl_rd = 0.0;
      const glm::dvec2 e = energy(
          [&](Rng& rng, bool* t) {
            double u[5];
            for (double& x : u) x = rng.next_double();
            const auto s = bsdf.sample(wo, u, rng.next_double());
            if (!s) return 0.0;
            *t = s->is_transmission;
            return s->f.x * std::abs(glm::dot(s->wi, frame.n)) / s->pdf * (*t ? sqr(double(s->eta)) : 1.0);
          },
          side > 0.0f ? 1 : 2, &refl);
      const glm::dvec2 er = energy(
          [&](Rng& rng, bool* t) {
            const float u_lobe = float(rng.next_double());
            const glm::vec2 u2(float(rng.next_double()), float(rng.next_double()));
            const auto s = rd.sample(glm::vec3(0.0f, 0.0f, side), u_lobe, u2);
            if (!s) return 0.0;
            *t = s->is_transmission;
            return s->f.x * std::abs(s->wi.z) / s->pdf * (*t ? sqr(double(s->eta)) : 1.0);
          },
          side > 0.0f ? 3 : 4, &refl_rd);
      const double R0 = sqr((kGlassEta - 1.0) / (kGlassEta + 1.0));
      EXPECT_LE(e.x, 1.0 + 4.0 * e.y + 1e-5) << "alpha=" << a << " side=" << side;
      EXPECT_GE(e.x, a == 0.0 ? 1.0 - 1e-5 : a <= 0.05 ? 0.99 : 0.93) << "alpha=" << a << " side=" << side;
      EXPECT_NEAR(refl, R0, a == 0.0 ? 0.01 : 0.02) << "alpha=" << a << " side=" << side;
      if (a > 0.0) {  // (roughdielectric with α = 0 is the delta Dielectric: not comparable)
        EXPECT_NEAR(e.x, er.x, 4.0 * std::hypot(e.y, er.y) + 1e-4) << "alpha=" << a << " side=" << side;
      }
      std::printf("dielectric furnace alpha=%.2f side=%+.0f energy=%.5f±%.5f (roughdielectric %.5f±%.5f) "
                  "reflected=%.4f (R0 %.4f)\n", a, side, e.x, e.y, er.x, er.y, refl, R0);
    }
  }
}

// Eq. 24 for the generalized half vector against the exact footprint average: on a flat map
// with a narrow lobe (α = 0.01) and near sources, P̄ at the linearized h~(t) must match the mean
// of P(h~_exact(t)) over t ~ W, with h~_exact from the directions towards the two source
// points seen from each footprint point p(t) = p + dp/du Δu + dp/dv Δv (Monte
// Carlo over 400k points, ~0.3% noise; second-order terms are far smaller here). A wrong ∂h~/∂u (e.g. without
// etap on ∂wi) moves the transmission result by tens of percent. Reflection for comparison.
TEST(GlintBsdfDielectric, LinearizedMatchesFootprintAverage) {
  SurfaceInteraction si = make_si({0.3f, 0.7f}, 0.05f);
  const Frame frame = frame_of(si);
  const glm::dvec2 alpha(0.01);
  const GlintParams params = make_dielectric(flat_map(), alpha, NdfMode::BruteForce);
  const GlintBsdf bsdf(params, si, frame);
  const FootprintKernel& kernel = bsdf.kernel();
  const glm::vec3 wo = frame.to_world(glm::normalize(glm::vec3(0.3f, -0.2f, 0.9f)));
  const glm::vec3 src_o = si.p + 1.5f * wo;
  float etap = 1.0f;
  const glm::vec3 wt = frame.to_world(*refract_dir(frame.to_local(wo), glm::vec3(0, 0, 1), kGlassEta, &etap));
  const glm::vec3 wr = reflect_dir(wo, frame.n);
  for (const glm::vec3 wi : {wt, wr}) {
    const glm::vec3 src_i = si.p + 1.0f * wi;
    const GlintEval lin = bsdf.eval_linearized(wo, wi, {src_o, false}, {src_i, false}, glm::dvec3(0.5));
    const GlintEval fixed = bsdf.eval(wo, wi, glm::dvec3(0.5));
    auto slope_at = [&](glm::dvec2 t) {
      const glm::dvec2 d = (t - kernel.centre()) / glm::dvec2(kernel.width(), kernel.height());
      const glm::vec3 p = si.p + si.dpdu * float(d.x) + si.dpdv * float(d.y);
      const auto hv = dielectric_half(glm::dvec3(frame.to_local(glm::normalize(src_o - p))),
                                      glm::dvec3(frame.to_local(glm::normalize(src_i - p))), kGlassEta);
      return hv ? normal_to_slope(hv->h) : glm::dvec2(1e9);
    };
    const double p_centre = pdf_ggx_slope(slope_at(kernel.centre()), alpha);
    Rng rng(83, 1);
    double sum = 0.0;
    const int n = 400000;
    for (int k = 0; k < n; ++k) {
      const FootprintSample fs = kernel.sample(glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double()));
      sum += pdf_ggx_slope(slope_at(fs.t), alpha);
    }
    const double expected = double(fixed.f.x) * (sum / n) / p_centre;
    const bool transmission = glm::dot(wi, frame.n) < 0.0f;
    std::printf("dielectric linearized %s: eval_linearized=%.5g footprint average=%.5g fixed h=%.5g\n",
                transmission ? "transmission" : "reflection", lin.f.x, expected, fixed.f.x);
    EXPECT_NEAR(lin.f.x, expected, 0.03 * expected) << (transmission ? "transmission" : "reflection");
    // Not vacuous: the footprint's spread of h~ matters at this α.
    EXPECT_LT(expected, 0.8 * fixed.f.x);
  }
}

// Linearized transmission: sources 10⁶ away equal sources at infinity; near ones change it.
TEST(GlintBsdfDielectric, LinearizedFarSourceEqualsInfinity) {
  const SurfaceInteraction si = make_si({0.19f, 0.44f}, 0.03f);
  const Frame frame = frame_of(si);
  const GlintParams params = make_dielectric(bumps_map(), glm::dvec2(0.1), NdfMode::BruteForce);
  const GlintBsdf bsdf(params, si, frame);
  Rng rng(79, 2);
  int compared = 0, changed_near = 0;
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 wo = random_upper(rng, frame);
    float etap = 1.0f;
    const auto t = refract_dir(frame.to_local(wo), glm::vec3(0, 0, 1), kGlassEta, &etap);
    const glm::vec3 wi = frame.to_world(glm::normalize(*t + 0.2f * frame.to_local(random_upper(rng, frame))));
    if (!(glm::dot(wi, frame.n) < -0.05f)) continue;
    const DirectionSource inf{};
    const DirectionSource far_o{si.p + 1e6f * wo, false}, far_i{si.p + 1e6f * wi, false};
    const DirectionSource near_o{si.p + 2.0f * wo, false}, near_i{si.p + 2.0f * wi, false};
    const GlintEval a = bsdf.eval_linearized(wo, wi, inf, inf, glm::dvec3(0.5));
    const GlintEval b = bsdf.eval_linearized(wo, wi, far_o, far_i, glm::dvec3(0.5));
    const GlintEval nr = bsdf.eval_linearized(wo, wi, near_o, near_i, glm::dvec3(0.5));
    const double scale = std::max({double(a.f.x), double(b.f.x), 1e-6});
    if (a.f.x > 1e-6f) ++compared;
    EXPECT_LE(std::abs(double(a.f.x) - double(b.f.x)) / scale, 1e-3) << i;
    if (std::abs(double(nr.f.x) - double(a.f.x)) > 1e-3 * scale) ++changed_near;
  }
  EXPECT_GT(compared, 50);
  EXPECT_GT(changed_near, 0);
}

// ---- Plain normal mapping where filtering cannot help (GlintBsdf::choose) -----------------
// The lobe is α widened by the footprint's slope range r (the tree's bounds): a sphere light
// seen under a solid angle well above a quarter of the lobe's (4π a_x a_y) leaves the hit to
// plain normal mapping, a small one does not, nor does a delta light in the scene (an
// environment map does not count); a lobe whose 95% clamp radius covers r (a flat map, or α
// large) goes to plain normal mapping, and so does a footprint thinner than 1/8 texel,
// whatever the lights; one of 0.3 texel is refined, not widened.
TEST(GlintBsdfChoice, PlainUnderLightsWiderThanTheLobeOrLobesWiderThanTheSlopesOrBelowATexel) {
  const SurfaceInteraction si = make_si(glm::vec2(0.4f), 0.05f);  // 3.2 texels per pixel
  GlintParams params = make_params(bumps_map(), glm::dvec2(0.02), NdfMode::Rough);
  const Footprint f = Footprint::from_differentials(glm::dvec2(si.uv), glm::dvec2(si.diff.duvdx),
                                                    glm::dvec2(si.diff.duvdy), params.footprint_sigma);
  const FootprintKernel k(f, 128, 128, FootprintLattice{0.0, glm::dvec2(0.5), 8});
  const glm::dvec2 r = footprint_slope_half_range(params.map->tree(), k);
  ASSERT_GT(std::min(r.x, r.y), kClampRadius95 * 0.02) << "the bumps must be steeper than the lobe";
  const glm::dvec2 a = glm::sqrt(params.alpha * params.alpha + r * r);
  const double quarter_lobe = kPi * a.x * a.y;  // a quarter of 4π a_x a_y
  auto with_light = [&](double solid_angle, bool delta, const SurfaceInteraction& at) {
    auto lights = std::make_shared<LightExtents>();
    // A sphere at distance 3 subtending `solid_angle` (2π(1 − cos θ)).
    const double cos_t = 1.0 - solid_angle / (2.0 * kPi);
    lights->finite.emplace_back(at.p + glm::vec3(0.0f, 0.0f, 3.0f), float(3.0 * std::sqrt(1.0 - cos_t * cos_t)));
    lights->has_delta = delta;
    params.lights = lights;
    return GlintBsdf::choose(params, at, nullptr).how;
  };
  using E = GlintBsdf::Estimator;
  EXPECT_EQ(with_light(2.0 * quarter_lobe, false, si), E::LightsTooWide);
  EXPECT_EQ(with_light(0.5 * quarter_lobe, false, si), E::Filter);
  EXPECT_EQ(with_light(2.0 * quarter_lobe, true, si), E::Filter) << "a delta light keeps the glints";
  params.lights = nullptr;
  EXPECT_EQ(GlintBsdf::choose(params, si, nullptr).how, E::Filter) << "no light extents: glints";
  EXPECT_FALSE(GlintBsdf::choose(params, si, nullptr).per_pixel) << "no pixel: the hit's own footprint";
  // A lobe wider than the slopes: plain, whatever the lights.
  params.alpha = glm::dvec2(1.01 * std::max(r.x, r.y) / kClampRadius95);
  EXPECT_EQ(with_light(0.0, true, si), E::LobeCoversSlopes);
  params.map = flat_map();
  params.alpha = glm::dvec2(0.02);
  EXPECT_EQ(with_light(0.0, true, si), E::LobeCoversSlopes) << "a flat map is the rough conductor";
  params.map = bumps_map();
  const SurfaceInteraction close = make_si(glm::vec2(0.4f), 0.005f);   // 0.3 texels per pixel
  const SurfaceInteraction closer = make_si(glm::vec2(0.4f), 0.001f);  // 0.06 texels per pixel
  EXPECT_EQ(with_light(0.0, true, close), E::Filter) << "a footprint of a fraction of a texel is refined";
  EXPECT_EQ(with_light(0.0, true, closer), E::BelowATexel);
}

// The proxy lobe follows the footprint: its width grows with the footprint's slope spread,
// and it stays a density (at most 1 over the hemisphere, the rest below the horizon).
TEST(GlintBsdfChoice, ProxyDensityFollowsTheFootprint) {
  const GlintParams params = make_params(bumps_map(), glm::dvec2(0.02), NdfMode::Rough);
  const SurfaceInteraction small = make_si(glm::vec2(0.37f, 0.61f), 0.02f);
  const SurfaceInteraction large = make_si(glm::vec2(0.37f, 0.61f), 0.2f);
  const GlintBsdf a(params, small, frame_of(small)), b(params, large, frame_of(large));
  const glm::vec3 wo = frame_of(small).to_world(glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f)));
  Rng rng(5);
  double peak_a = 0.0, peak_b = 0.0, integral = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    // Uniform in cos θ over the hemisphere of the base frame: density 1/(2π).
    const glm::vec3 wi = frame_of(small).to_world(dir_from(rng.next_double(), 2.0 * kPi * rng.next_double()));
    const double pa = a.pdf_mis_proxy(wo, wi), pb = b.pdf_mis_proxy(wo, wi);
    peak_a = std::max(peak_a, pa);
    peak_b = std::max(peak_b, pb);
    integral += pa * 2.0 * kPi / kN;
  }
  EXPECT_LT(peak_b, 0.8 * peak_a) << "the larger footprint sees more of the bumps: a wider proxy";
  // Uniform samples of a peaked density: a few percent of Monte Carlo error.
  EXPECT_LT(integral, 1.05);
  EXPECT_GT(integral, 0.5);
}

}  // namespace
}  // namespace glint
