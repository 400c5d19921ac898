// tests/snee/test_caustic_envmap.cpp — environment maps as caustic lights: the bright set
// (its cells, its density, sampling against it), ownership of bright and dim directions,
// the precomputation's boxes, and PT + caustic NEE = PT under a sun blob over a rough mirror.
#include <glint/image/exr.h>
#include <glint/snee/caustic_envmap.h>
#include <glint/snee/caustic_precompute.h>
#include <glint/transport/caustic_nee.h>

#include "support/chi2.h"
#include "support/estimate.h"
#include "support/render.h"
#include "support/snee_agreement.h"
#include "support/scratch.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace glint {
namespace {

// A W × H lat-long map: `sky` over the upper half, `ground` over the lower, `sun` on the
// texels [x0, x1] × [y0, y1].
Image sky_image(int w, int h, float sky, float ground, float sun, int x0, int x1, int y0, int y1) {
  Image img;
  img.width = w;
  img.height = h;
  img.channels = 3;
  img.pixels.assign(size_t(w) * size_t(h) * 3, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool in_sun = x >= x0 && x <= x1 && y >= y0 && y <= y1;
      const glm::vec3 c = in_sun ? sun * glm::vec3(1.0f, 0.95f, 0.85f)
                                 : (y < h / 2 ? sky * glm::vec3(0.6f, 0.8f, 1.0f) : glm::vec3(ground));
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = c[k];
    }
  return img;
}

// Light-space direction at the texel coordinates (fx, fy) (pixel units; x + 0.5 is a centre).
glm::vec3 texel_direction(const glm::mat3& to_world, int w, int h, float fx, float fy) {
  return envmap_uv_to_world(to_world, glm::vec2(fx / float(w), fy / float(h)));
}

double cell_solid_angle(int y, int w, int h) {
  return 2.0 * kPi / w * (std::cos(kPi * y / h) - std::cos(kPi * (y + 1) / h));
}

glm::mat4 tilted() { return glm::rotate(glm::mat4(1.0f), 0.6f, glm::normalize(glm::vec3(0.3f, 1.0f, -0.4f))); }

// One bright texel: its cell and the ring of 8 around it are the bright set, which holds most
// of the map's power in their solid angle; a texel two cells away is not in it.
TEST(CausticEnvmap, BrightSetIsTheBrightTexelsAndTheirBilinearRing) {
  const int w = 32, h = 16;
  const EnvmapLight env = make_envmap_light(sky_image(w, h, 0.2f, 0.05f, 400.0f, 20, 20, 5, 5), tilted(), 1.0f, "t");
  const EnvmapBrightSet bright(env, 0.01f);
  ASSERT_EQ(bright.cell_count(), 9u);
  double omega = 0.0;
  for (int y = 4; y <= 6; ++y) omega += 3.0 * cell_solid_angle(y, w, h);
  EXPECT_NEAR(bright.solid_angle(), omega, 1e-6 * omega);
  EXPECT_GT(bright.power_share(), 0.8);
  EXPECT_LT(bright.power_share(), 1.0);
  for (int y = 3; y <= 7; ++y)
    for (int x = 18; x <= 22; ++x) {
      const glm::vec3 d = texel_direction(env.to_world, w, h, float(x) + 0.5f, float(y) + 0.5f);
      const bool ring = std::abs(x - 20) <= 1 && std::abs(y - 5) <= 1;
      EXPECT_EQ(bright.contains(d), ring) << x << ", " << y;
      EXPECT_EQ(bright.pdf(d) > 0.0f, ring) << x << ", " << y;
    }
  // The fraction decides: the sky (0.2 of a 400 sun) joins below 5e-4.
  EXPECT_EQ(EnvmapBrightSet(env, 1e-4f).cell_count(), size_t(w) * size_t(h));
  EXPECT_EQ(EnvmapBrightSet(env, 1.0f).cell_count(), 9u);

  // Every direction with radiance at fraction 0, but a cell whose probability rounds to 0
  // (1e-50 of the sun's) is left to the path tracer rather than owned and never drawn.
  Image faint = sky_image(w, h, 0.0f, 0.0f, 1e30f, 20, 20, 5, 5);
  faint.at(6, 10, 1) = 1e-20f;
  const EnvmapLight env2 = make_envmap_light(faint, tilted(), 1.0f, "t");
  const EnvmapBrightSet all(env2, 0.0f);
  EXPECT_EQ(all.cell_count(), 9u);
  const glm::vec3 d_faint = texel_direction(env2.to_world, w, h, 6.5f, 10.5f);
  EXPECT_GT(luminance(light_Le(Light(env2), d_faint)), 0.0f);
  EXPECT_FALSE(all.contains(d_faint));
  EXPECT_TRUE(all.contains(texel_direction(env2.to_world, w, h, 20.5f, 5.5f)));
}

// The density integrates to 1 over the sphere, sample() returns pdf() of its direction, and
// the directions follow the density (χ² in the map's (u, v), rotated light space).
TEST(CausticEnvmap, SampledDirectionsFollowTheDensity) {
  const int w = 32, h = 16;
  Image img = sky_image(w, h, 0.3f, 0.02f, 200.0f, 8, 10, 3, 4);
  img.at(9, 5, 0) = 900.0f;  // a hotter texel inside, an uneven second blob beside it
  img.at(14, 6, 1) = 60.0f;
  img.at(15, 6, 1) = 20.0f;
  const EnvmapLight env = make_envmap_light(img, tilted(), 1.0f, "t");
  const EnvmapBrightSet bright(env, 0.05f);
  ASSERT_FALSE(bright.empty());
  // ∫ p_ω dω = ∫∫ p_ω(d(u, v)) 2π² sin θ du dv, midpoints of 8 × 8 sub-cells per texel.
  double integral = 0.0;
  const int sub = 8;
  for (int y = 0; y < h * sub; ++y)
    for (int x = 0; x < w * sub; ++x) {
      const glm::vec2 uv((float(x) + 0.5f) / float(w * sub), (float(y) + 0.5f) / float(h * sub));
      const double st = std::sin(kPi * uv.y);
      integral += double(bright.pdf(envmap_uv_to_world(env.to_world, uv))) * 2.0 * kPi * kPi * st / double(w * h * sub * sub);
    }
  EXPECT_NEAR(integral, 1.0, 2e-3);

  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (int k = 0; k < 2000; ++k) {
    const auto s = bright.sample({uni(rng), uni(rng)});
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->pdf, bright.pdf(s->dir));
    EXPECT_TRUE(bright.contains(s->dir));
    EXPECT_NEAR(glm::length(s->dir), 1.0f, 1e-5f);
  }
  // χ² over the bright cells' bounding rectangle in (u, v), 2 × 2 cells per texel.
  auto to_uv = [&](glm::vec3 d) {
    float st = 0.0f;
    return glm::dvec2(envmap_world_to_uv(env.to_world, d, &st));
  };
  auto pdf_uv = [&](glm::dvec2 uv) {
    return double(bright.pdf(envmap_uv_to_world(env.to_world, glm::vec2(uv)))) * 2.0 * kPi * kPi * std::sin(kPi * uv.y);
  };
  test::Chi2Domain dom{{6.0 / w, 1.0 / h}, {17.0 / w, 8.0 / h}, 22, 14};
  const test::Chi2Result r = test::chi2_test(
      [&](size_t) {
        const auto s = bright.sample({uni(rng), uni(rng)});
        return s ? to_uv(s->dir) : glm::dvec2(std::nan(""));
      },
      200000, pdf_uv, dom);
  EXPECT_TRUE(r.passed) << r.report;
  EXPECT_NEAR(r.pdf_integral, 1.0, 2e-3);
  // Uniform directions: in the set exactly where the density is positive.
  for (int k = 0; k < 20000; ++k) {
    const glm::vec3 d = sample_uniform_sphere({uni(rng), uni(rng)});
    EXPECT_EQ(bright.contains(d), bright.pdf(d) > 0.0f);
  }
}

// The sun blob's scene: a rough silver mirror (1 × 1, y = 0) on a diffuse floor; the sun,
// 28° high towards +x, reflects up and towards −x onto a diffuse ceiling (y = 1, x < −0.5,
// facing down), which sees the sun and the sky only through the mirror (directly: the floor
// and the map's dim ground); the camera looks up at it. The sky is bright enough that its
// light through the mirror (the path tracer's) is a few per cent of the image.
struct SunScene {
  std::unique_ptr<Scene> scene;
  size_t envmap = 0;  // its light index
  static constexpr int kW = 64, kH = 32;
};

SunScene sun_scene(const std::string& dir, const std::string& extra = "") {
  // φ = π/2 (u = 1/4) is +x; θ ≈ 62° (v ≈ 0.34): the blob covers texels 15–16, rows 10–11.
  const std::string path = dir + "/sun.exr";
  write_exr(path, sky_image(SunScene::kW, SunScene::kH, 1.0f, 0.02f, 300.0f, 15, 16, 10, 11));
  const std::string body =
      "<emitter type=\"envmap\"><string name=\"filename\" value=\"" + path + "\"/></emitter>\n" + extra +
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/><rotate x=\"1\" angle=\"-90\"/>"
      "</transform><bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.15\"/>"
      "<string name=\"material\" value=\"Ag\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/><rotate x=\"1\" angle=\"-90\"/>"
      "<translate y=\"-0.01\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.5\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale x=\"1.25\" y=\"1.5\"/><rotate x=\"1\" angle=\"90\"/>"
      "<translate x=\"-1.75\" y=\"1\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n";
  const std::string xml = test::scene_xml(body, "-1.7, 0.15, 0", "-1.7, 1, 0", 16, 16, 90, 4, "box", "1, 0, 0");
  SunScene s;
  s.scene = Scene::load(parse_scene_string(xml, dir, {}, "sun.xml"));
  for (size_t i = 0; i < s.scene->lights().size(); ++i)
    if (std::holds_alternative<EnvmapLight>(s.scene->lights()[i])) s.envmap = i;
  return s;
}

SneeSettings sun_settings() {
  SneeSettings s;
  s.rays_rough = 512;
  return s;
}

// The precomputation: the envmap has boxes (each mirror triangle's reflection, on the
// ceiling) and its bright set; a constant light beside it has none.
TEST(CausticEnvmap, PrecomputationMakesBoxesForTheEnvmap) {
  const SunScene s = sun_scene(test::scratch_dir("caustic_envmap"),
                               "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.01\"/></emitter>\n");
  const CausticMap map = precompute_caustics(*s.scene, sun_settings());
  ASSERT_EQ(map.lights().size(), 1u);
  const CausticLight* cl = map.light(s.envmap);
  ASSERT_NE(cl, nullptr);
  EXPECT_EQ(cl->envmap.cell_count(), 16u);  // the 2 × 2 blob and its ring
  ASSERT_EQ(map.casters().size(), 2u);
  for (uint32_t c = 0; c < 2; ++c) {
    const int32_t b = cl->box_of[2 * c];
    ASSERT_GE(b, 0) << "caster " << c;
    const CausticBox& box = cl->bvh.boxes()[size_t(b)];
    EXPECT_GT(box.irradiance, 0.0f);
    EXPECT_NEAR(0.5f * (box.lower.y + box.upper.y), 1.0f, 1e-3f);  // on the ceiling, padded
    EXPECT_LT(0.5f * (box.lower.x + box.upper.x), -0.5f);
    EXPECT_EQ(cl->box_of[2 * c + 1], -1);  // a conductor: no refraction
  }
}

// Ownership: a path through the mirror to a bright direction is caustic NEE's (emission
// weight 0 after BSDF sampling), through a dim texel — the sky beside the sun, or just
// outside the bright ring — the path tracer's (its standard weight).
TEST(CausticEnvmap, DimDirectionsStayWithThePathTracer) {
  const SunScene s = sun_scene(test::scratch_dir("caustic_envmap"));
  const SneeSettings settings = sun_settings();
  const CausticMap map = precompute_caustics(*s.scene, settings);
  const CausticLight* cl = map.light(s.envmap);
  ASSERT_NE(cl, nullptr);
  const CausticBox& box = cl->bvh.boxes()[0];
  const glm::vec3 p_v = 0.5f * (box.lower + box.upper);
  const glm::mat3 to_world = std::get<EnvmapLight>(s.scene->lights()[s.envmap]).to_world;
  const int w = SunScene::kW, h = SunScene::kH;
  auto dir = [&](float fx, float fy) { return texel_direction(to_world, w, h, fx, fy); };
  const glm::vec3 sun = dir(16.0f, 11.0f), ring = dir(14.5f, 10.5f), outside = dir(13.5f, 10.5f),
                  sky = dir(48.0f, 11.0f);
  const int64_t c = box.triangle;
  EXPECT_TRUE(map.owns(s.envmap, c, p_v, sun, glm::vec3(0.0f)));
  EXPECT_TRUE(map.owns(s.envmap, c, p_v, ring, glm::vec3(0.0f)));
  EXPECT_FALSE(map.owns(s.envmap, c, p_v, outside, glm::vec3(0.0f)));
  EXPECT_FALSE(map.owns(s.envmap, c, p_v, sky, glm::vec3(0.0f)));
  EXPECT_FALSE(map.owns(s.envmap, c, glm::vec3(5.0f, 1.0f, 5.0f), sun, glm::vec3(0.0f)));  // outside the box

  const StandardNee standard;
  const CausticNee<StandardNee> snee(standard, standard, map, settings, -1);
  const PrevVertex prev = test::caster_vertex(map, box, 2 /* the ceiling */, glm::vec3(0.0f), p_v);
  ASSERT_TRUE(s.scene->material_of(prev.mesh_before).is_receiver());
  const int li = static_cast<int>(s.envmap);
  EXPECT_EQ(snee.emission_weight(*s.scene, prev, li, sun, glm::vec3(0.0f), glm::vec3(0.0f)), 0.0f);
  for (const glm::vec3& d : {outside, sky})
    EXPECT_EQ(snee.emission_weight(*s.scene, prev, li, d, glm::vec3(0.0f), glm::vec3(0.0f)),
              standard.emission_weight(*s.scene, prev, li, d, glm::vec3(0.0f), glm::vec3(0.0f)));
  // Every direction the estimator draws is owned there (same side of the mirror as p_v).
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (int k = 0; k < 1000; ++k) {
    const CausticLightPoint lp = cl->envmap.light_point({uni(rng), uni(rng)});
    ASSERT_TRUE(lp.ok);
    EXPECT_TRUE(map.owns(s.envmap, c, p_v, lp.end.dir, glm::vec3(0.0f)));
  }
}

// PT + caustic NEE converges to PT under the sun blob: block means agree within a few
// standard errors over independent seeds, the totals within 1%; and caustic NEE carries a
// real share of the ceiling's light (else the agreement would be empty).
TEST(CausticEnvmap, RoughMirrorUnderASunAgreesWithThePathTracer) {
  const SunScene s = sun_scene(test::scratch_dir("caustic_envmap"));
  const SneeSettings settings = sun_settings();
  const CausticMap map = precompute_caustics(*s.scene, settings);
  ASSERT_NE(map.light(s.envmap), nullptr);
  // The path tracer's caustic through the mirror is the noisier (and 30× cheaper) estimate.
  const double total_pt = test::expect_snee_agrees_with_pt(*s.scene, map, settings, 8, 2048, 128, 0.01);

  // Caustic NEE alone at ceiling points under the camera against the whole image's mean.
  test::MeanEstimator<> snee_part;
  uint64_t rays = 0;
  for (int i = 0; i < 16; ++i) {
    RayDifferential rd;
    rd.ray.o = glm::vec3(-2.4f + 0.1f * float(i), 0.5f, 0.05f * float(i % 5) - 0.1f);
    rd.ray.d = glm::vec3(0.0f, 1.0f, 0.0f);
    SurfaceInteraction si;
    ASSERT_TRUE(s.scene->intersect(rd, &si));
    const ShadingBsdf bsdf = s.scene->material_of(si.mesh_id).at(si);
    for (int k = 0; k < 64; ++k) {
      PathSampler sampler(11, uint64_t(i), uint64_t(k), SamplerType::Independent, 64);
      const glm::vec3 L = caustic_radiance(*s.scene, map, settings, si, bsdf, sampler, &rays);
      snee_part.add(double(L.x + L.y + L.z));
    }
  }
  const double pixel_mean = total_pt / double(16 * 16);
  std::printf("envmap sun: caustic NEE's radiance %.4g against the image's mean %.4g\n", snee_part.estimate().mean,
              pixel_mean);
  EXPECT_GT(snee_part.estimate().mean, 0.2 * pixel_mean);
}

// The scene parameter.
TEST(CausticEnvmap, FractionIsAScenePathParameter) {
  const SceneDesc d = parse_scene_string(
      test::wrap_scene("<integrator type=\"path\"><float name=\"snee_env_fraction\" value=\"0.25\"/></integrator>\n"),
      GLINT_SOURCE_DIR "/tests/data/scenes", {}, "p.xml");
  EXPECT_EQ(d.integrator.snee.env_fraction, 0.25f);
  EXPECT_EQ(SneeSettings{}.env_fraction, 0.01f);
}

}  // namespace
}  // namespace glint
