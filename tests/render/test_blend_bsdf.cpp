// tests/render/test_blend_bsdf.cpp — Mitsuba's blendbsdf as BlendBsdf (render/bsdfs.h): the
// mixture's eval and pdf, χ² of its sampler (delta lobes' share included), sample/eval/pdf
// consistency, albedo as the blend of the albedos, reciprocity, scales.
#include <glint/core/rng.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "support/bsdf_checks.h"

namespace glint {
namespace {

using test::dir_theta;
using test::Estimate;

const ConductorIor kCu = *conductor_ior("Cu");

BlendBsdf blend(std::vector<std::pair<BsdfLobe, float>> lobes) {
  BlendBsdf b;
  for (auto& [l, w] : lobes) {
    b.lobes[size_t(b.count)].bsdf = l;
    b.lobes[size_t(b.count)].weight = w;
    ++b.count;
  }
  return b;
}

const RoughPlasticTables& plastic_tables() {
  static const RoughPlasticTables t = RoughPlasticTables::compute(0.2f, 1.5f);
  return t;
}

struct Named {
  std::string name;
  Bsdf bsdf;
};

std::vector<Named> blends() {
  return {
      {"0.3 diffuse + 0.7 roughconductor", blend({{Lambert{glm::vec3(0.7f)}, 0.3f},
                                                   {RoughConductor{0.25f, 0.25f, kCu.eta, kCu.k}, 0.7f}})},
      {"diffuse + mirror", blend({{Lambert{glm::vec3(0.9f)}, 0.6f}, {Conductor{}, 0.4f}})},
      {"roughplastic + plastic + diffuse",
       blend({{RoughPlastic::make(glm::vec3(0.4f), glm::vec3(1.0f), false, &plastic_tables()), 0.5f},
              {Plastic::make(glm::vec3(0.6f, 0.2f, 0.1f), glm::vec3(1.0f), 1.49f, false), 0.25f},
              {Lambert{glm::vec3(0.2f)}, 0.25f}})},
  };
}

TEST(BlendBsdf, EvalAndPdfAreTheMixture) {
  const Lambert a{glm::vec3(0.7f)};
  const RoughConductor b{0.25f, 0.25f, kCu.eta, kCu.k};
  BlendBsdf m = blend({{a, 0.3f}, {b, 0.7f}});
  m.lobes[1].reflect_scale = glm::vec3(0.5f, 1.0f, 0.25f);
  Rng rng(41, 42);
  for (int i = 0; i < 200; ++i) {
    glm::vec3 wo = test::uniform_sphere(rng), wi = test::uniform_sphere(rng);
    wo.z = std::abs(wo.z);
    wi.z = std::abs(wi.z);
    const glm::vec3 f = m.eval(wo, wi), fe = 0.3f * a.eval(wo, wi) + 0.7f * m.lobes[1].reflect_scale * b.eval(wo, wi);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], fe[c], 1e-6f * fe[c] + 1e-9f);
    EXPECT_NEAR(m.pdf(wo, wi), 0.3f * a.pdf(wo, wi) + 0.7f * b.pdf(wo, wi), 1e-6f * m.pdf(wo, wi) + 1e-9f);
  }
  EXPECT_FALSE(bsdf_is_delta(Bsdf{m}));
  EXPECT_TRUE(bsdf_is_delta(Bsdf{blend({{Conductor{}, 0.5f}, {Dielectric{1.5f}, 0.5f}})}));
  // Delta only when every lobe is: a diffuse part needs light sampling.
  EXPECT_FALSE(bsdf_is_delta(Bsdf{blend({{Lambert{}, 0.6f}, {Conductor{}, 0.4f}})}));
  // A lobe of weight 0 does not make the blend smooth, nor is it sampled.
  const BlendBsdf d = blend({{Lambert{}, 0.0f}, {Conductor{}, 1.0f}});
  EXPECT_TRUE(bsdf_is_delta(Bsdf{d}));
  for (float u : {0.0f, 0.3f, 0.99f}) EXPECT_TRUE(d.sample(dir_theta(0.4, 0.0), u, {0.5f, 0.5f})->is_delta);
}

TEST(BlendBsdf, SamplerChi2) {
  const auto bs = blends();
  const std::vector<glm::vec3> wos = {dir_theta(0.3, 0.3), dir_theta(1.2, 2.0)};
  for (const auto& nb : bs)
    for (glm::vec3 wo : wos) {
      const auto r = test::bsdf_chi2(nb.bsdf, wo, 43, int(bs.size() * wos.size()), 250000, 12);
      EXPECT_TRUE(r.passed) << nb.name << " wo.z=" << wo.z << "\n" << r.report;
      std::printf("chi2 %-34s wo.z=%+.3f p=%.4f pdf_integral=%.4f\n", nb.name.c_str(), wo.z, r.p_value,
                  r.pdf_integral);
    }
}

TEST(BlendBsdf, SampleMatchesEvalAndPdf) {
  for (const auto& nb : blends()) EXPECT_GT(test::expect_sample_matches_eval(nb.bsdf, nb.name, false), 8000) << nb.name;
}

// The blend's albedo is the blend of its lobes' albedos (same sample streams not needed:
// each is estimated independently).
TEST(BlendBsdf, AlbedoIsTheBlendOfAlbedos) {
  Rng rng(45, 46);
  const Lambert a{glm::vec3(0.7f)};
  const RoughConductor b{0.25f, 0.25f, kCu.eta, kCu.k};
  const Conductor c{kCu.eta, kCu.k};
  for (double th : {0.2, 1.0}) {
    const glm::vec3 wo = dir_theta(th, 0.5);
    const Estimate<> ea = test::albedo_by_sampling(Bsdf{a}, wo, 40000, rng);
    const Estimate<> eb = test::albedo_by_sampling(Bsdf{b}, wo, 40000, rng);
    const double ec = fresnel_conductor(wo.z, kCu.eta, kCu.k).y;
    const Estimate<> m = test::albedo_by_sampling(Bsdf{blend({{a, 0.2f}, {b, 0.5f}, {c, 0.3f}})}, wo, 40000, rng);
    const double ref = 0.2 * ea.mean + 0.5 * eb.mean + 0.3 * ec;
    const double se = std::hypot(m.stderr_, 0.2 * ea.stderr_, 0.5 * eb.stderr_);
    EXPECT_NEAR(m.mean, ref, 4.0 * se) << th;
    std::printf("blend albedo theta=%.1f %.4f±%.4f reference %.4f\n", th, m.mean, m.stderr_, ref);
  }
}

TEST(BlendBsdf, Reciprocity) {
  Rng rng(47, 48);
  for (const auto& nb : blends()) {
    for (int i = 0; i < 3000; ++i) {
      glm::vec3 wo = test::uniform_sphere(rng), wi = test::uniform_sphere(rng);
      wo.z = std::abs(wo.z);
      wi.z = std::abs(wi.z);
      if (wo.z < 1e-2f || wi.z < 1e-2f) continue;
      const glm::vec3 x = bsdf_eval(nb.bsdf, wo, wi), y = bsdf_eval(nb.bsdf, wi, wo);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(x[c], y[c], 1e-4f * std::max(x[c], y[c]) + 1e-7f) << nb.name;
    }
  }
}

}  // namespace
}  // namespace glint
