// tests/transport/test_path_tracer.cpp — the integrator against closed forms: white
// furnaces, direct light from point/spot/directional/sphere emitters on a diffuse plane,
// and NEE-only / BSDF-only / MIS agreement.
#include "support/estimate.h"
#include "support/render.h"

#include <glint/core/math.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace glint::test {
namespace {

double channel_mean(const Image& img, int x0, int y0, int x1, int y1, int c) {
  double s = 0.0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) s += img.at(x, y, c);
  return s / double((x1 - x0) * (y1 - y0));
}

// A convex diffuse object under constant radiance 1 reflects exactly its albedo, a glass
// one transmits everything (lossless): white furnaces through the whole integrator.
std::string furnace_scene(const std::string& bsdf, const std::string& sampler = "independent") {
  return scene_xml("<emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n"
                   "<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/>" + bsdf + "</shape>\n",
                   "0, 0, 4", "0, 0, 0", 16, 16, 12.0, -1, "box", "0, 1, 0", sampler);
}

TEST(PathTracerFurnace, DiffuseSphereReflectsItsAlbedo) {
  const auto scene = load_scene_xml(furnace_scene(
      "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8, 0.5, 0.2\"/></bsdf>"));
  const Image img = render_image(*scene, 256);
  // The 16x16 image at 12° sees only the sphere (radius 1 at distance 4 subtends ±14.5°).
  EXPECT_NEAR(channel_mean(img, 0, 0, 16, 16, 0), 0.8, 0.006);
  EXPECT_NEAR(channel_mean(img, 0, 0, 16, 16, 1), 0.5, 0.004);
  EXPECT_NEAR(channel_mean(img, 0, 0, 16, 16, 2), 0.2, 0.002);
}

// The low-discrepancy sampler (every dimension pair of a path from scrambled Sobol points)
// keeps the furnaces exact: diffuse (multiple bounces, Russian roulette) and glass (Dirac
// chains of every length).
TEST(PathTracerFurnace, LowDiscrepancySamplerKeepsTheFurnaces) {
  const auto diffuse = load_scene_xml(furnace_scene(
      "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8, 0.5, 0.2\"/></bsdf>", "ldsampler"));
  const Image d = render_image(*diffuse, 256);
  EXPECT_NEAR(channel_mean(d, 0, 0, 16, 16, 0), 0.8, 0.006);
  EXPECT_NEAR(channel_mean(d, 0, 0, 16, 16, 1), 0.5, 0.004);
  EXPECT_NEAR(channel_mean(d, 0, 0, 16, 16, 2), 0.2, 0.002);
  const auto glass = load_scene_xml(furnace_scene(
      "<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/></bsdf>",
      "ldsampler"));
  const Image g = render_image(*glass, 128);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel_mean(g, 0, 0, 16, 16, c), 1.0, 0.01);
}

TEST(PathTracerFurnace, GlassSphereIsLossless) {
  const auto scene = load_scene_xml(furnace_scene(
      "<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.5\"/>"
      "<float name=\"ext_ior\" value=\"1\"/></bsdf>"));
  const Image img = render_image(*scene, 128);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel_mean(img, 0, 0, 16, 16, c), 1.0, 0.01);
}

TEST(PathTracerFurnace, RoughGlassSphereIsNearlyLossless) {
  // Single-scattering GGX loses a little energy at α = 0.2 (no multiple scattering).
  const auto scene = load_scene_xml(furnace_scene(
      "<bsdf type=\"roughdielectric\"><float name=\"int_ior\" value=\"1.5\"/>"
      "<float name=\"ext_ior\" value=\"1\"/><float name=\"alpha\" value=\"0.2\"/></bsdf>"));
  const Image img = render_image(*scene, 128);
  const double m = channel_mean(img, 0, 0, 16, 16, 0);
  EXPECT_LT(m, 1.01);
  EXPECT_GT(m, 0.9);
}

TEST(PathTracerFurnace, RoughMirrorLosesOnlyTheSingleScatteringDeficit) {
  // A perfect-mirror GGX reflects E ≈ 0.97 at α = 0.15 near normal incidence (the rest
  // needs multiple scattering; tests/render/test_bsdfs.cpp); the view sees normals ≤ 36°.
  const auto scene = load_scene_xml(furnace_scene(
      "<bsdf type=\"roughconductor\"><string name=\"material\" value=\"none\"/>"
      "<float name=\"alpha\" value=\"0.15\"/></bsdf>"));
  const Image img = render_image(*scene, 128);
  const double m = channel_mean(img, 0, 0, 16, 16, 0);
  EXPECT_LT(m, 1.003);
  EXPECT_GT(m, 0.95);
}

// A closed emitting enclosure: a cube, its inside faces diffuse (albedo ρ) and emitting Le.
// Every direction from every point meets the enclosure, so L = Le + ρ L everywhere:
// L = Le / (1 − ρ). At ρ = 0.9 two thirds of that comes from paths deeper than the
// default Russian-roulette depth, so the roulette's survival weight, NEE on an emitter that
// is also the receiver, and the MIS of both against BSDF-sampled emission are all in it.
// Each pixel (box filter) is an independent estimate of the same value: the test resolves a
// bias of 1% at more than 5 standard errors.
void expect_enclosure_radiance(const std::string& sampler) {
  const auto scene = load_scene_xml(scene_xml(
      "<shape type=\"cube\"><boolean name=\"flip_normals\" value=\"true\"/>"
      "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.9, 0.7, 0.3\"/></bsdf>"
      "<emitter type=\"area\"><rgb name=\"radiance\" value=\"1\"/></emitter></shape>\n",
      "0.1, 0.2, -0.3", "1, 0.4, 0.5", 32, 32, 70.0, -1, "box", "0, 1, 0", sampler));
  const Image img = render_image(*scene, 256);
  const double rho[3] = {0.9, 0.7, 0.3};
  for (int c = 0; c < 3; ++c) {
    MeanEstimator<> pixels;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) pixels.add(img.at(x, y, c));
    const Estimate<> e = pixels.estimate(StderrDivisor::NMinus1);
    const double expected = 1.0 / (1.0 - rho[c]);
    EXPECT_NEAR(e.mean, expected, 4.0 * e.stderr_) << sampler << ", channel " << c << ": " << e.mean
                                                   << " ± " << e.stderr_ << ", expected " << expected;
    EXPECT_LT(5.0 * e.stderr_, 0.01 * expected) << sampler << ", channel " << c << ": too noisy";
  }
}

TEST(PathTracerFurnace, EmittingEnclosureHoldsLeOverOneMinusAlbedo) { expect_enclosure_radiance("independent"); }
TEST(PathTracerFurnace, EmittingEnclosureWithTheLowDiscrepancySampler) { expect_enclosure_radiance("ldsampler"); }

// ---- direct light on a diffuse plane --------------------------------------------------
// The camera looks down at the plane y = 0 (albedo ρ) from the side; direct lighting only
// (max_depth 2). Each pixel's expected radiance is evaluated at the point its centre ray
// hits (box filter: the pixel average differs at second order in the pixel size).
constexpr float kRho = 0.5f;

std::string plane_scene(const std::string& lights, int res, const std::string& sampler = "stratified") {
  return scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"20\"/>"
                   "<rotate x=\"1\" angle=\"-90\"/></transform><bsdf type=\"diffuse\">"
                   "<rgb name=\"reflectance\" value=\"0.5\"/></bsdf></shape>\n" + lights,
                   "3, 3, 0.5", "0, 0, 0", res, res, 30.0, 2, "box", "0, 1, 0", sampler);
}

template <class Expected>
void expect_plane_radiance(const Scene& scene, const Image& img, Expected expected,
                           double rel_tol_pixel, double rel_tol_mean) {
  double sum_img = 0.0, sum_exp = 0.0;
  int count = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      // The box-filtered pixel: the mean of the expected radiance over an 8x8 sub-grid.
      double e = 0.0;
      for (int k = 0; k < 64; ++k) {
        const glm::vec2 f(float(x) + (float(k % 8) + 0.5f) / 8.0f, float(y) + (float(k / 8) + 0.5f) / 8.0f);
        const RayDifferential rd = scene.camera().generate_ray(f);
        ASSERT_LT(rd.ray.d.y, 0.0f) << "every pixel must see the plane";
        e += expected(rd.ray.o - rd.ray.d * (rd.ray.o.y / rd.ray.d.y)) / 64.0;
      }
      const double v = img.at(x, y, 0);
      if (e > 1e-3) {
        EXPECT_NEAR(v, e, rel_tol_pixel * e + 1e-4) << "pixel " << x << "," << y;
      }
      sum_img += v;
      sum_exp += e;
      ++count;
    }
  }
  ASSERT_EQ(count, img.width * img.height);
  EXPECT_NEAR(sum_img / sum_exp, 1.0, rel_tol_mean);
}

TEST(PathTracerDirect, PointLightOnDiffusePlane) {
  const glm::vec3 c(0.5f, 1.5f, -0.5f);
  const float I = 7.0f;
  const auto scene = load_scene_xml(plane_scene(
      "<emitter type=\"point\"><point name=\"position\" x=\"0.5\" y=\"1.5\" z=\"-0.5\"/>"
      "<rgb name=\"intensity\" value=\"7\"/></emitter>", 24));
  const Image img = render_image(*scene, 64);
  expect_plane_radiance(*scene, img, [&](glm::vec3 p) {
    const glm::vec3 d = c - p;
    const double r2 = glm::dot(d, d);
    return kRho / kPi * I * (d.y / std::sqrt(r2)) / r2;  // ρ/π · I cosθ / r²
  }, 0.01, 0.002);
}

TEST(PathTracerDirect, DirectionalLightOnDiffusePlane) {
  const glm::vec3 dir = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
  const auto scene = load_scene_xml(plane_scene(
      "<emitter type=\"directional\"><vector name=\"direction\" x=\"0.3\" y=\"-1\" z=\"0.2\"/>"
      "<rgb name=\"irradiance\" value=\"2\"/></emitter>", 16));
  const Image img = render_image(*scene, 4);
  expect_plane_radiance(*scene, img, [&](glm::vec3) { return kRho / kPi * 2.0 * -dir.y; },
                        1e-4, 1e-4);
}

TEST(PathTracerDirect, SpotLightOnDiffusePlane) {
  // A spot pointing straight down: a point light times Mitsuba 3's falloff, 1 inside
  // beam_width, linear in the angle down to 0 at cutoff_angle.
  const auto scene = load_scene_xml(plane_scene(
      "<emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"0, 2, 0\" "
      "target=\"0, 0, 0\" up=\"1, 0, 0\"/></transform><rgb name=\"intensity\" value=\"5\"/>"
      "<float name=\"cutoff_angle\" value=\"40\"/><float name=\"beam_width\" value=\"25\"/>"
      "</emitter>", 24));
  const Image img = render_image(*scene, 64);
  const glm::vec3 c(0.0f, 2.0f, 0.0f);
  int inside = 0, outside = 0;
  expect_plane_radiance(*scene, img, [&](glm::vec3 p) {
    const glm::vec3 d = c - p;
    const double r2 = glm::dot(d, d), cos_t = d.y / std::sqrt(r2);
    const double angle = std::acos(cos_t) * 180.0 / kPi;
    const double falloff = std::clamp((40.0 - angle) / (40.0 - 25.0), 0.0, 1.0);
    if (angle < 25.0) ++inside;
    if (angle > 40.0) ++outside;
    return kRho / kPi * 5.0 * falloff * cos_t / r2;
  }, 0.02, 0.004);
  EXPECT_GT(inside, 64 * 20) << "the beam must cover part of the image";
  EXPECT_GT(outside, 64 * 20) << "and leave part of it dark";
}

// A sphere light fully above the horizon: E = π L (R/d)² cosθ (exact), so the plane's
// radiance is ρ L R² cosθ / d². Cone sampling makes it nearly noise free.
// Placed outside the camera's view (40° off its axis, the half field of view is 15°).
void expect_sphere_light_on_plane(const std::string& sampler, SamplerType type) {
  const glm::vec3 c(0.3f, 1.2f, 2.5f);
  const float R = 0.25f, Le = 10.0f;
  const auto scene = load_scene_xml(plane_scene(
      "<shape type=\"sphere\"><point name=\"center\" x=\"0.3\" y=\"1.2\" z=\"2.5\"/>"
      "<float name=\"radius\" value=\"0.25\"/><emitter type=\"area\"><rgb name=\"radiance\" "
      "value=\"10\"/></emitter></shape>", 24, sampler));
  ASSERT_EQ(scene->desc().sensor.sampler, type);
  const Image img = render_image(*scene, 128);
  expect_plane_radiance(*scene, img, [&](glm::vec3 p) {
    const glm::vec3 d = c - p;
    const double r2 = glm::dot(d, d);
    return kRho * Le * R * R * (d.y / std::sqrt(r2)) / r2;
  }, 0.05, 0.004);
}

TEST(PathTracerDirect, SphereLightOnDiffusePlane) { expect_sphere_light_on_plane("stratified", SamplerType::Stratified); }

TEST(PathTracerDirect, SphereLightOnDiffusePlaneWithTheLowDiscrepancySampler) {
  expect_sphere_light_on_plane("ldsampler", SamplerType::LowDiscrepancy);
}

TEST(PathTracerDirect, SphereLightOnDiffusePlaneWithTheMultijitterSampler) {
  expect_sphere_light_on_plane("multijitter", SamplerType::Multijitter);
}

TEST(PathTracerDirect, SphereLightOnDiffusePlaneWithTheOrthogonalSampler) {
  expect_sphere_light_on_plane("orthogonal", SamplerType::Orthogonal);
}

TEST(PathTracerDirect, SphereLightOnDiffusePlaneWithTheZSobolSampler) {
  expect_sphere_light_on_plane("zsobol", SamplerType::ZSobol);
}

TEST(PathTracerDirect, SphereLightOnDiffusePlaneWithTheIndependentSampler) {
  expect_sphere_light_on_plane("independent", SamplerType::Independent);
}

// ---- MIS agreement ---------------------------------------------------------------------
// A small closed room: rough conductor floor, diffuse walls, a rectangle light. Light-only,
// BSDF-only and MIS estimate the same image; compare 4x4 block means over independent
// seeds (standard errors from the spread between seeds).
std::string mis_scene() {
  const std::string white = "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.7\"/></bsdf>";
  std::string body =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/>"
      "<translate y=\"-1\"/></transform><bsdf type=\"roughconductor\"><string name=\"material\" "
      "value=\"Cu\"/><float name=\"alpha\" value=\"0.25\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"90\"/>"
      "<translate y=\"1\"/></transform>" + white + "</shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><translate z=\"-1\"/></transform>" +
      white + "</shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate y=\"1\" angle=\"-90\"/>"
      "<translate x=\"1\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" "
      "value=\"0.2, 0.6, 0.2\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate y=\"1\" angle=\"90\"/>"
      "<translate x=\"-1\"/></transform>" + white + "</shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.4\"/>"
      "<rotate x=\"1\" angle=\"90\"/><translate y=\"0.98\"/></transform>" + white +
      "<emitter type=\"area\"><rgb name=\"radiance\" value=\"8\"/></emitter></shape>\n";
  return scene_xml(body, "0, 0, 3.5", "0, 0, 0", 16, 16, 40.0, 3, "gaussian");
}

TEST(PathTracerMis, LightOnlyBsdfOnlyAndMisAgree) {
  const auto scene = load_scene_xml(mis_scene());
  constexpr int kSeeds = 12, kSpp = 16, kBlocks = 4;
  using Stats = std::vector<MeanEstimator<>>;  // per block, the whole image last
  auto block_stats = [&](DirectMode mode) {
    Stats s(kBlocks * kBlocks + 1);
    for (int seed = 0; seed < kSeeds; ++seed) {
      const Image img = render_image(*scene, kSpp, uint64_t(100 + seed), mode);
      const int bw = img.width / kBlocks;
      for (int b = 0; b <= kBlocks * kBlocks; ++b) {
        double v = 0.0;
        for (int c = 0; c < 3; ++c)
          v += b < kBlocks * kBlocks
                   ? channel_mean(img, (b % kBlocks) * bw, (b / kBlocks) * bw,
                                  (b % kBlocks + 1) * bw, (b / kBlocks + 1) * bw, c)
                   : channel_mean(img, 0, 0, img.width, img.height, c);
        s[size_t(b)].add(v);
      }
    }
    return s;
  };
  const Stats mis = block_stats(DirectMode::Mis), light = block_stats(DirectMode::LightOnly),
              bsdf = block_stats(DirectMode::BsdfOnly);
  auto mean_se = [&](const Stats& s, int b, double* se) {
    const Estimate<> e = s[size_t(b)].estimate(StderrDivisor::NMinus1);
    *se = e.stderr_;
    return e.mean;
  };
  for (int b = 0; b <= kBlocks * kBlocks; ++b) {
    double se_m, se_l, se_b;
    const double m = mean_se(mis, b, &se_m), l = mean_se(light, b, &se_l), s = mean_se(bsdf, b, &se_b);
    ASSERT_GT(m, 0.0);
    // 4.5 standard errors: 34 comparisons, each a t statistic with ~11 degrees of freedom.
    EXPECT_LT(std::abs(m - l), 4.5 * std::hypot(se_m, se_l) + 1e-6) << "block " << b;
    EXPECT_LT(std::abs(m - s), 4.5 * std::hypot(se_m, se_b) + 1e-6) << "block " << b;
    // MIS is never (much) noisier than either technique alone here.
    EXPECT_LT(se_m, 1.2 * std::max(se_l, se_b)) << "block " << b;
  }
}

TEST(PathTracerMis, BalanceAndPowerHeuristicsAgree) {
  const auto scene = load_scene_xml(mis_scene());
  RenderOptions o;
  o.spp = 1024;
  o.seed = 7;
  const Image power = render(*scene, o).film.develop();
  o.heuristic = MisHeuristic::Balance;
  o.seed = 8;
  const Image balance = render(*scene, o).film.develop();
  // Pixel by pixel both estimate the same value with independent samples: the mean of the
  // differences is 0 within its standard error (the pixels' differences are independent).
  const int n = power.width * power.height;
  for (int c = 0; c < 3; ++c) {
    MeanEstimator<> diff;
    for (int i = 0; i < n; ++i)
      diff.add(double(power.pixels[3 * size_t(i) + size_t(c)]) - balance.pixels[3 * size_t(i) + size_t(c)]);
    const Estimate<> e = diff.estimate(StderrDivisor::NMinus1);
    const double mean = e.mean, se = e.stderr_;
    const double level = channel_mean(balance, 0, 0, 16, 16, c);
    EXPECT_LT(std::abs(mean), 4.0 * se) << "channel " << c << ": power − balance " << mean << " ± " << se
                                        << " (image mean " << level << ")";
    EXPECT_LT(se, 0.01 * level) << "too noisy to see a 4% difference";
  }
}

}  // namespace
}  // namespace glint::test
