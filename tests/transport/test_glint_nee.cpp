// tests/transport/test_glint_nee.cpp — glint materials through the whole renderer: a flat map
// renders as the rough conductor (rough dielectric), and glint images converge to the plain
// normal-mapped baseline (`--glints off`) for rough and smooth microfacets, conductor and
// dielectric base (reflection and transmission to lights on both sides; docs/method.md §5).
#include "support/estimate.h"
#include "support/render.h"

#include <glint/transport/glint_nee.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace glint::test {
namespace {

constexpr int kRes = 32, kGrid = 8;

// The plate fills the view: a footprint straddling a geometric edge would integrate texels
// where the surface is not (the map wraps), which the plain baseline never sees. Tiling 4:
// ~6 texels per pixel (footprints narrower than a texel are refined: SubTexelFootprints…).
// The sphere light: radius 0.3 (0.1 rad), or smaller at the same power.
std::string plate_scene(const std::string& bsdf, const std::string& extra_emitters = "", double light_radius = 0.3) {
  const double radiance = 20.0 * (0.3 / light_radius) * (0.3 / light_radius);
  return scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                   "<rotate x=\"1\" angle=\"-90\"/></transform>" + bsdf + "</shape>\n"
                   "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"2.2\" z=\"-2\"/>"
                   "<float name=\"radius\" value=\"" + std::to_string(light_radius) +
                   "\"/><emitter type=\"area\"><rgb name=\"radiance\" value=\"" + std::to_string(radiance) +
                   "\"/></emitter></shape>\n" + extra_emitters,
                   "0, 3, 3", "0, 0, 0", kRes, kRes, 30.0, 2, "gaussian");
}

std::string glint_bsdf(const std::string& map, double alpha, double tiling = 4.0,
                       const std::string& extra = "") {
  return "<bsdf type=\"glint\"><string name=\"normalmap\" value=\"" + map + "\"/><float name=\"alpha\" value=\"" +
         std::to_string(alpha) + "\"/><float name=\"tiling\" value=\"" + std::to_string(tiling) +
         "\"/><string name=\"material\" value=\"Cu\"/>" + extra + "</bsdf>";
}

std::unique_ptr<Scene> load(const std::string& xml, bool glints) {
  SceneLoadOptions options;
  options.glints = glints;
  options.map_cache_dir = GLINT_TEST_TMP_DIR "/glint-maps";
  return load_scene_xml(xml, options, "glints.xml");
}

// Block means (kGrid × kGrid blocks, then the whole image last) of the red+green+blue sum,
// over independent seeds: mean and standard error per block.
struct BlockStats {
  std::vector<double> mean, se;
};

BlockStats block_stats(const Scene& scene, int seeds, int64_t spp, uint64_t seed0,
                       DirectMode mode = DirectMode::Mis) {
  const int n = kGrid * kGrid + 1, bw = kRes / kGrid;
  std::vector<MeanEstimator<>> acc(static_cast<size_t>(n));
  for (int k = 0; k < seeds; ++k) {
    const Image img = render_image(scene, spp, seed0 + uint64_t(k), mode);
    std::vector<double> v(n, 0.0);
    for (int y = 0; y < kRes; ++y)
      for (int x = 0; x < kRes; ++x) {
        const double c = double(img.at(x, y, 0)) + img.at(x, y, 1) + img.at(x, y, 2);
        v[(y / bw) * kGrid + x / bw] += c / (bw * bw);
        v[n - 1] += c / (kRes * kRes);
      }
    for (int b = 0; b < n; ++b) acc[size_t(b)].add(v[size_t(b)]);
  }
  BlockStats st{std::vector<double>(n), std::vector<double>(n)};
  for (int b = 0; b < n; ++b) {
    const Estimate<> e = acc[size_t(b)].estimate(StderrDivisor::NMinus1);
    st.mean[size_t(b)] = e.mean;
    st.se[size_t(b)] = e.stderr_;
  }
  return st;
}

// The first hit at the view's centre as the renderer makes it (the pixel-centre ray, a
// Gaussian filter's pixel sample): f(si, pixel, bsdf); false for a miss.
template <class F>
bool at_centre(const Scene& scene, F&& f) {
  PixelSample pixel;
  pixel.filter_sigma = 0.5f;
  pixel.filter_radius = 2.0f;
  pixel.centre = scene.camera().generate_ray(glm::vec2(0.5f * kRes));
  SurfaceInteraction si;
  if (!scene.intersect(pixel.centre, &si)) return false;
  const ShadingBsdf bsdf = scene.material_of(si.mesh_id).at(si, glm::vec2(0.5f), &pixel);
  return f(si, pixel, bsdf);
}

// Whether the first hit at the view's centre takes the filtered BSDF (GlintBsdf::choose).
bool centre_uses_glints(const Scene& scene) {
  return at_centre(scene, [](const SurfaceInteraction&, const PixelSample&, const ShadingBsdf& b) {
    return b.glint.has_value();
  });
}

// The whole image's mean within 3 standard errors; each of the 64
// blocks within 4.5 (64 comparisons of t statistics with 15 degrees of freedom: 4.5 keeps a
// false alarm below ~2% for the family, 3 would fail ~10% of correct runs).
void expect_agree(const BlockStats& a, const BlockStats& b, const std::string& what, int min_lit_blocks = 17) {
  const int n = static_cast<int>(a.mean.size());
  int nonzero = 0;
  // An absolute floor of 1% of the image mean per block: the footprint's truncation (3σ_fp)
  // reaches about a pixel beyond the jitter's (4σ = 2 px), so glints leak a trace of light
  // into blocks the baseline never lights (seen: 0.0013 where the image mean is 0.3).
  const double floor = 0.01 * b.mean[n - 1];
  for (int i = 0; i < n; ++i) {
    const double se = std::hypot(a.se[i], b.se[i]) + (i == n - 1 ? 0.0 : floor);
    const double z = std::abs(a.mean[i] - b.mean[i]) / (se + 1e-9);
    if (a.mean[i] > 1e-3) ++nonzero;
    if (i == n - 1) {
      EXPECT_LT(z, 3.0) << what << ": image mean " << a.mean[i] << " vs " << b.mean[i] << " ± " << se;
    } else {
      EXPECT_LT(z, 4.5) << what << ": block " << i << " " << a.mean[i] << " vs " << b.mean[i] << " ± " << se;
    }
  }
  EXPECT_GE(nonzero, min_lit_blocks) << what << ": the light must reach a good part of the image";
  std::printf("%s: image mean %.4f ± %.4f vs %.4f ± %.4f\n", what.c_str(), a.mean[n - 1], a.se[n - 1],
              b.mean[n - 1], b.se[n - 1]);
}

TEST(Glints, FlatMapRendersAsTheRoughConductor) {
  const auto glint = load(plate_scene(glint_bsdf("flat:64", 0.15)), true);
  const auto rough = load(plate_scene("<bsdf type=\"roughconductor\"><string name=\"material\" value=\"Cu\"/>"
                                      "<float name=\"alpha\" value=\"0.15\"/></bsdf>"), true);
  expect_agree(block_stats(*glint, 16, 8, 100), block_stats(*rough, 16, 8, 200), "flat glint vs roughconductor");
}

TEST(Glints, RoughGlintsConvergeToGlintsOff) {
  const std::string xml = plate_scene(glint_bsdf("bumps:128:seed=2", 0.03));
  expect_agree(block_stats(*load(xml, true), 16, 8, 300), block_stats(*load(xml, false), 16, 64, 400),
               "rough glints on vs off");
}

// An environment as well: MIS against infinite emitters weighs with the query-free stand-in
// density (GlintBsdf::pdf_mis_proxy), which must leave the image unbiased. The
// environment map (not constant) makes light sampling and BSDF sampling see different
// radiance, so a wrong weight would show.
TEST(Glints, RoughGlintsUnderAnEnvironmentConvergeToGlintsOff) {
  const std::string env = "<emitter type=\"envmap\"><string name=\"filename\" value=\"" GLINT_SOURCE_DIR
                          "/scenes/textures/sky.exr\"/><float name=\"scale\" value=\"2\"/></emitter>\n";
  // A small sphere light as well: glints are chosen for it (GlintBsdf::choose), and the
  // environment is then taken by MIS at the glint vertices.
  const std::string xml = plate_scene(glint_bsdf("bumps:128:seed=2:strength=0.3:feature=16", 0.02), env, 0.06);
  const auto on = load(xml, true);
  ASSERT_TRUE(centre_uses_glints(*on));
  expect_agree(block_stats(*on, 16, 8, 1300), block_stats(*load(xml, false), 16, 64, 1400),
               "rough glints under an environment, on vs off");
}

// Per pixel: the mean over `seeds` images (seeds seed0, seed0 + 1, ...) of the red channel
// and of its square.
void pixel_moments(const Scene& scene, int seeds, int64_t spp, uint64_t seed0, std::vector<double>* m1,
                   std::vector<double>* m2) {
  m1->assign(kRes * kRes, 0.0);
  m2->assign(kRes * kRes, 0.0);
  for (int k = 0; k < seeds; ++k) {
    const Image img = render_image(scene, spp, seed0 + uint64_t(k));
    for (int i = 0; i < kRes * kRes; ++i) {
      const double v = img.pixels[3 * size_t(i)];
      (*m1)[i] += v / seeds, (*m2)[i] += v * v / seeds;
    }
  }
}

// The pixel filter applied once, pixel by pixel (not only in block means): a small light
// mirrored by a flat rough map is a highlight a few pixels wide. Estimated at fixed h (MIS
// with BSDF sampling) the footprint would not spread it, and its edge pixels would come out
// too dark (glint_bsdf.h, light_alone). The pixels are small (7.5° over 32 pixels, 0.004
// rad, as 256² at 35°): the pixel footprint linearizes h~ over the whole pixel, whose
// dropped second-order term grows with the pixel's angle (docs/results.md, "Light sampling
// and MIS at glint vertices").
TEST(Glints, SmallHighlightMatchesTheRoughConductorPixelByPixel) {
  auto xml = [](const std::string& bsdf) {
    return scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                     "<rotate x=\"1\" angle=\"-90\"/></transform>" + bsdf + "</shape>\n"
                     "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"2.2\" z=\"-2.2\"/>"
                     "<float name=\"radius\" value=\"0.0025\"/><emitter type=\"area\"><rgb name=\"radiance\" "
                     "value=\"20000\"/></emitter></shape>\n",
                     "0, 3, 3", "0, 0, 0", kRes, kRes, 7.5, 2, "gaussian");
  };
  const auto rough = load(xml("<bsdf type=\"roughconductor\"><string name=\"material\" value=\"Cu\"/>"
                              "<float name=\"alpha\" value=\"0.0025\"/></bsdf>"), true);
  const int seeds = 16;
  std::vector<double> b1, b2;
  pixel_moments(*rough, seeds, 256, 2200, &b1, &b2);
  const double peak = *std::max_element(b1.begin(), b1.end());
  // Tiling 1: ~4 texels per pixel, the split (jitter + footprint σ/√2, weight w(x));
  // tiling 8: ~33, the pixel footprint (glint_bsdf.h).
  for (double tiling : {1.0, 8.0}) {
    const auto glint = load(xml(glint_bsdf("flat:1024", 0.0025, tiling)), true);
    std::vector<double> a1, a2;
    pixel_moments(*glint, seeds, 256, 2100, &a1, &a2);
    int bright = 0;
    double worst = 0.0;
    for (int i = 0; i < kRes * kRes; ++i) {
      if (b1[i] < 0.1 * peak) continue;
      ++bright;
      const double se = std::sqrt((std::max(0.0, a2[i] - a1[i] * a1[i]) + std::max(0.0, b2[i] - b1[i] * b1[i])) /
                                  (seeds - 1));
      worst = std::max(worst, std::abs(a1[i] / b1[i] - 1.0));
      EXPECT_LT(std::abs(a1[i] - b1[i]), 4.5 * se + 0.01 * b1[i])
          << "tiling " << tiling << ", pixel " << i % kRes << "," << i / kRes << ": glint " << a1[i] << " vs "
          << b1[i] << " ± " << se;
    }
    EXPECT_GE(bright, 4) << "the highlight must cover a few pixels";
    EXPECT_LE(bright, 64) << "and stay small";
    std::printf("small highlight, tiling %g: %d bright pixels, peak %.1f, worst relative difference %.4f\n",
                tiling, bright, peak, worst);
  }
}

// A small light mirrored by the flat metal between scratches, with the pixel footprint
// (tiling 8: ~33 texels per pixel): the map's slope histogram predicts that the highlight's
// queries find many lattice cells, so they take a denser lattice (GlintParams::
// highlight_cells). Both lattices must give the same image (the density is chosen before
// the lattice's offset is drawn), and the denser one less noise in the highlight.
TEST(Glints, DenseHighlightLatticeKeepsTheMeanAndCutsTheNoise) {
  auto xml = [](const std::string& extra) {
    return scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                     "<rotate x=\"1\" angle=\"-90\"/></transform>" +
                         glint_bsdf("scratches:1024:seed=3", 0.0025, 8.0, extra) + "</shape>\n"
                     "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"2.2\" z=\"-2.2\"/>"
                     "<float name=\"radius\" value=\"0.0025\"/><emitter type=\"area\"><rgb name=\"radiance\" "
                     "value=\"20000\"/></emitter></shape>\n",
                     "0, 3, 3", "0, 0, 0", kRes, kRes, 7.5, 2, "gaussian");
  };
  const auto dense = load(xml(""), true);
  const auto sparse = load(xml("<float name=\"highlight_cells\" value=\"0\"/>"), true);
  const int seeds = 12;
  std::vector<double> d1, d2, s1, s2;
  pixel_moments(*dense, seeds, 32, 3100, &d1, &d2);
  pixel_moments(*sparse, seeds, 32, 3200, &s1, &s2);
  const double peak = *std::max_element(s1.begin(), s1.end());
  double var_dense = 0.0, var_sparse = 0.0;
  int bright = 0;
  for (int i = 0; i < kRes * kRes; ++i) {
    if (s1[i] < 0.1 * peak) continue;
    ++bright;
    const double vd = std::max(0.0, d2[i] - d1[i] * d1[i]), vs = std::max(0.0, s2[i] - s1[i] * s1[i]);
    var_dense += vd;
    var_sparse += vs;
    EXPECT_LT(std::abs(d1[i] - s1[i]), 4.5 * std::sqrt((vd + vs) / (seeds - 1)) + 1e-3 * s1[i])
        << "pixel " << i % kRes << "," << i / kRes << ": dense " << d1[i] << ", sparse " << s1[i];
  }
  EXPECT_GE(bright, 4);
  EXPECT_LT(var_dense, 0.75 * var_sparse) << "the denser lattice must cut the highlight's noise";
  std::printf("highlight: %d bright pixels, summed variance per image dense %.4g, sparse %.4g\n", bright,
              var_dense, var_sparse);
}

// The pixel footprint (glint_bsdf.h): a first hit's linearized evaluation filters the whole
// pixel about its centre, so the light's estimate must not depend on where in the pixel the
// camera sample landed — on a map with texel-scale content (a flat map cannot tell where a footprint
// sits). Tiling 24 at 32²: ~35 texels per pixel, the pixel footprint is in use.
TEST(Glints, PixelFootprintDoesNotDependOnTheJitter) {
  const auto scene = load(plate_scene(glint_bsdf("scratches:128:seed=4", 0.03, 24.0)), true);
  const glm::vec3 eye(0.0f, 3.0f, 3.0f);
  int nonzero = 0;
  for (glm::vec2 pixel_pos : {glm::vec2(16, 16), glm::vec2(9, 21), glm::vec2(23, 7)}) {
    PixelSample pixel;
    pixel.filter_sigma = 0.5f;
    pixel.filter_radius = 2.0f;
    pixel.centre = scene->camera().generate_ray(pixel_pos + 0.5f);
    // A point light where the centre's mirror direction points, 2.5 away.
    SurfaceInteraction sc;
    ASSERT_TRUE(scene->intersect(pixel.centre, &sc));
    const glm::vec3 light = sc.p + 2.5f * glm::reflect(-sc.wo, sc.ng);
    double first = -1.0;
    for (glm::vec2 offset : {glm::vec2(0.0f), glm::vec2(0.35f, -0.2f), glm::vec2(-0.45f, 0.4f), glm::vec2(0.6f, 0.5f)}) {
      pixel.offset = offset;
      SurfaceInteraction si;
      ASSERT_TRUE(scene->intersect(scene->camera().generate_ray(pixel_pos + 0.5f + offset), &si));
      const ShadingBsdf bsdf = scene->material_of(si.mesh_id).at(si, glm::vec2(0.3f, 0.7f), &pixel);
      ASSERT_TRUE(bsdf.glint && bsdf.glint->has_pixel_footprint());
      const glm::vec3 wi = glm::normalize(light - si.p);
      // What the point light's estimate holds: f cos θi / d² at the hit (the evaluation
      // corrects for where the hit is: GlintBsdf::prefactor_where_found).
      const double d2 = glm::dot(light - si.p, light - si.p);
      const double f = bsdf.glint->eval_linearized(si.wo, wi, {eye, false}, {light, false}, glm::dvec3(0.5)).f_deterministic.x *
                       std::abs(glm::dot(wi, si.ns)) / d2;
      if (first < 0.0) {
        first = f;
        nonzero += f > 0.0;
      } else {
        EXPECT_NEAR(f, first, 1e-3 * first) << "pixel " << pixel_pos.x << "," << pixel_pos.y << ", offset "
                                            << offset.x << "," << offset.y;
      }
    }
  }
  EXPECT_GE(nonzero, 2) << "the light must be seen";
}

// Pixels of ~35 texels (tiling 24): a first hit has the pixel footprint, and the conductor
// samples its BSDF from it (GlintBsdf::samples_pixel: t ~ the pixel footprint, wo(t) from
// the camera, the ray from the tangent plane's p(t)). BSDF sampling alone (the light is
// large enough for it) and the environment's MIS with linearized light sampling must both
// converge to glints off.
TEST(Glints, PixelFootprintSamplingConvergesToGlintsOff) {
  const std::string env = "<emitter type=\"envmap\"><string name=\"filename\" value=\"" GLINT_SOURCE_DIR
                          "/scenes/textures/sky.exr\"/><float name=\"scale\" value=\"2\"/></emitter>\n";
  const std::string bsdf = glint_bsdf("bumps:128:seed=2", 0.03, 24.0);
  const auto on = load(plate_scene(bsdf, env), true), off = load(plate_scene(bsdf, env), false);
  {
    PixelSample pixel;
    pixel.filter_sigma = 0.5f;
    pixel.filter_radius = 2.0f;
    pixel.centre = on->camera().generate_ray(glm::vec2(16.5f));
    SurfaceInteraction si;
    ASSERT_TRUE(on->intersect(pixel.centre, &si));
    const ShadingBsdf at_centre = on->material_of(si.mesh_id).at(si, glm::vec2(0.5f), &pixel);
    ASSERT_TRUE(at_centre.glint && at_centre.glint->samples_pixel()) << "the pixel footprint must be in use";
  }
  // BSDF sampling alone without the environment: its sun would make it heavy-tailed.
  const auto on_light = load(plate_scene(bsdf), true), off_light = load(plate_scene(bsdf), false);
  expect_agree(block_stats(*on_light, 32, 8, 1500, DirectMode::BsdfOnly), block_stats(*off_light, 16, 64, 1800),
               "BSDF sampling from the pixel footprint alone vs glints off");
  expect_agree(block_stats(*on, 16, 8, 1700), block_stats(*off, 16, 64, 1600),
               "the pixel footprint under an environment (MIS) vs glints off");
}

TEST(Glints, SmoothGlintsConvergeToGlintsOff) {
  // α = 0: the plain baseline is a mirror microfacet per point (only BSDF sampling finds the
  // light); the glint material evaluates the smooth Jacobian (§5.4) by light sampling.
  // Smooth glints take area lights by light sampling alone (no MIS: glint_bsdf.h), which is
  // noisy where flat facets mirror a large light: more samples than the rough case.
  const std::string xml = plate_scene(glint_bsdf("bumps:128:seed=2", 0.0));
  expect_agree(block_stats(*load(xml, true), 16, 48, 500), block_stats(*load(xml, false), 16, 64, 600),
               "smooth glints on vs off");
}

// Tiling 0.5: ~0.75 texel per pixel, footprints of σ ≈ 0.4 texel, refined into sub-cells
// (footprint.h) instead of being widened to a texel or left to plain normal mapping; under a
// 0.02 rad light, which the glints take (a wider one would leave the pixel to plain normal
// mapping: GlintBsdf::choose).
TEST(Glints, SubTexelFootprintsConvergeToGlintsOff) {
  for (double alpha : {0.02, 0.0}) {
    // Bumps steep enough that the lobe does not cover a footprint's slopes (choose).
    const std::string xml = plate_scene(glint_bsdf("bumps:128:seed=2:strength=0.3:feature=16", alpha, 0.5), "", 0.06);
    const auto on = load(xml, true);
    int refinement = 0;
    ASSERT_TRUE(at_centre(*on, [&](const SurfaceInteraction&, const PixelSample&, const ShadingBsdf& bsdf) {
      if (bsdf.glint && !bsdf.glint->kernel().was_clamped()) refinement = bsdf.glint->kernel().refinement();
      return bsdf.glint.has_value();
    })) << "the filtered BSDF must be chosen";
    EXPECT_GT(refinement, 1) << "the footprint must be refined, not widened";
    // α = 0: a mirror's few glints of the small light, which plain normal mapping finds by
    // BSDF sampling alone (many more samples).
    const bool smooth = alpha == 0.0;
    expect_agree(block_stats(*on, 16, 8, 2700), block_stats(*load(xml, false), 16, smooth ? 1024 : 64, 2800),
                 "sub-texel footprints, alpha " + std::to_string(alpha) + ", on vs off", smooth ? 4 : 17);
  }
}

// Whether the glint BSDF at the view's centre takes the scene's first light whole
// (GlintNee::whole_light), as the renderer's first hit there would.
bool centre_takes_light_whole(const Scene& scene) {
  return at_centre(scene, [&](const SurfaceInteraction& si, const PixelSample& pixel, const ShadingBsdf& bsdf) {
    return bsdf.glint &&
           GlintNee::whole_light(*bsdf.glint, si.wo, pixel.centre.ray.o, scene.lights()[0]).has_value();
  });
}

// A sphere light taken whole through a rough map (the ellipse moved by one lobe sample per
// query): α = 0.005 under the 0.1 rad light, where the lobe is many times narrower than
// the light's ellipse of half vectors; at α = 0.05 it is not, and point samples take it.
TEST(Glints, RoughGlintsUnderASphereLightTakenWholeConvergeToGlintsOff) {
  const std::string xml = plate_scene(glint_bsdf("bumps:128:seed=2", 0.005));
  const auto on = load(xml, true);
  EXPECT_TRUE(centre_takes_light_whole(*on));
  EXPECT_FALSE(centre_takes_light_whole(*load(plate_scene(glint_bsdf("bumps:128:seed=2", 0.05)), true)));
  expect_agree(block_stats(*on, 16, 8, 2100), block_stats(*load(xml, false), 16, 64, 2200),
               "rough glints, sphere light whole, on vs off");
}

// A rectangle light (0.5 × 0.5, where the sphere was, facing the plate's centre) taken whole,
// smooth and rough.
TEST(Glints, GlintsUnderARectangleLightTakenWholeConvergeToGlintsOff) {
  const std::string panel =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.25\"/><rotate x=\"1\" "
      "angle=\"47.7\"/><translate y=\"2.2\" z=\"-2\"/></transform><emitter type=\"area\"><rgb "
      "name=\"radiance\" value=\"30\"/></emitter></shape>\n";
  for (double alpha : {0.0, 0.005}) {
    const std::string xml = scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                                      "<rotate x=\"1\" angle=\"-90\"/></transform>" +
                                          glint_bsdf("bumps:128:seed=2", alpha) + "</shape>\n" + panel,
                                      "0, 3, 3", "0, 0, 0", kRes, kRes, 30.0, 2, "gaussian");
    const auto on = load(xml, true);
    EXPECT_TRUE(centre_takes_light_whole(*on)) << "alpha " << alpha;
    expect_agree(block_stats(*on, 16, 8, 2500), block_stats(*load(xml, false), 16, 64, 2600),
                 "glints under a rectangle light taken whole, alpha " + std::to_string(alpha) + ", on vs off");
  }
}

// Large footprints (tiling 12: ~50 texels per pixel, lattice stride ~17): the subsampled
// kernel (footprint.h, FootprintLattice) renders the same image as the full footprint.
TEST(Glints, SubsampledFootprintsRenderAsTheFullFootprint) {
  for (double alpha : {0.03, 0.0}) {
    const std::string map = "scratches:128:seed=4";
    const auto sub = load(plate_scene(glint_bsdf(map, alpha, 12.0)), true);
    const auto full = load(
        plate_scene(glint_bsdf(map, alpha, 12.0, "<float name=\"lattice_sigma\" value=\"0\"/>")), true);
    const std::string what = alpha > 0 ? "rough: subsampled vs full footprint"
                                       : "smooth: subsampled vs full footprint";
    expect_agree(block_stats(*sub, 16, alpha > 0 ? 8 : 32, 700), block_stats(*full, 16, 4, 800), what);
  }
}

// ---- Dielectric base -------------------------------------------------------------------------
// The plate as a single glass interface (interior below it) with one small light above it
// (reflection) and one below it (seen by transmission). `camera`: the sensor's origin; from
// below (0, −3, 3) the view centre is past the critical angle (total internal reflection) and
// transmission reaches the upper light only where the incidence is steeper.
std::string glass_scene(const std::string& bsdf, const std::string& camera = "0, 3, 3") {
  return scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                   "<rotate x=\"1\" angle=\"-90\"/></transform>" + bsdf + "</shape>\n"
                   "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"2.2\" z=\"-2\"/>"
                   "<float name=\"radius\" value=\"0.3\"/><emitter type=\"area\"><rgb name=\"radiance\" "
                   "value=\"20\"/></emitter></shape>\n"
                   "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"-2.2\" z=\"-1.2\"/>"
                   "<float name=\"radius\" value=\"0.3\"/><emitter type=\"area\"><rgb name=\"radiance\" "
                   "value=\"4\"/></emitter></shape>\n",
                   camera, "0, 0, 0", kRes, kRes, 30.0, 2, "gaussian");
}

std::string glint_glass(const std::string& map, double alpha) {
  return "<bsdf type=\"glint\"><string name=\"normalmap\" value=\"" + map + "\"/><float name=\"alpha\" value=\"" +
         std::to_string(alpha) + "\"/><float name=\"tiling\" value=\"4\"/><float name=\"int_ior\" "
         "value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/></bsdf>";
}

TEST(GlintDielectric, FlatMapRendersAsTheRoughDielectric) {
  const std::string rough = "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.15\"/><float "
                            "name=\"int_ior\" value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/></bsdf>";
  for (const std::string camera : {"0, 3, 3", "0, -3, 3"}) {
    const auto glint = load(glass_scene(glint_glass("flat:64", 0.15), camera), true);
    const auto ref = load(glass_scene(rough, camera), true);
    expect_agree(block_stats(*glint, 16, 8, 1700), block_stats(*ref, 16, 8, 1800),
                 "flat glint glass vs roughdielectric, camera " + camera);
  }
}

TEST(GlintDielectric, RoughGlintsConvergeToGlintsOff) {
  const std::string xml = glass_scene(glint_glass("bumps:128:seed=2", 0.03));
  expect_agree(block_stats(*load(xml, true), 16, 8, 900), block_stats(*load(xml, false), 16, 64, 1000),
               "rough glint glass on vs off");
}

TEST(GlintDielectric, RoughGlintsUnderSphereLightsTakenWholeConvergeToGlintsOff) {
  const std::string xml = glass_scene(glint_glass("bumps:128:seed=2", 0.005));
  EXPECT_TRUE(centre_takes_light_whole(*load(xml, true)));
  expect_agree(block_stats(*load(xml, true), 16, 8, 2300), block_stats(*load(xml, false), 16, 64, 2400),
               "rough glint glass, sphere lights whole, on vs off");
}

TEST(GlintDielectric, SmoothGlintsConvergeToGlintsOff) {
  // α = 0: light sampling only through the glint material (reflected and refracted, with the
  // linearized generalized half vector: each sphere light's whole cone where its slope image
  // is an ellipse, GlintBsdf::eval_sphere_light, elsewhere points of it); the baseline's
  // smooth interface finds the lights by BSDF sampling only. Where points are sampled the
  // glint estimate is heavy-tailed (the smooth Jacobian is singular where the slope-space
  // triangle folds, and refraction near the critical angle): at 160 spp per seed the
  // typical image mean sat below the converged one by several standard errors of a 16-seed
  // mean, hence 640 spp per seed.
  const std::string xml = glass_scene(glint_glass("bumps:128:seed=2", 0.0));
  expect_agree(block_stats(*load(xml, true), 16, 640, 1100), block_stats(*load(xml, false), 16, 64, 1200),
               "smooth glint glass on vs off");
}

}  // namespace
}  // namespace glint::test
