// Real-scene check: Mitsuba 0.6 scene files rendered unchanged by `glint render`, finite,
// and within noise of Mitsuba 0.6.0's own converged renders (tests/data/scenes/mitsuba06).
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/io/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace glint {
namespace {

const std::string kDir = GLINT_SOURCE_DIR "/tests/data/scenes/mitsuba06";

// glint's render of `scene` at `spp` against Mitsuba's `reference`: the image means within
// `mean_tol`, relMSE (mean of (a − r)² / (r² + 0.01), glint compare's) below `rel_tol`, and
// every 8 × 8-pixel block's mean within 4% (or 0.004) of the reference's — a material off by
// 10% on one object fails there, where the whole image's figures would hide it.
void expect_matches_mitsuba(const std::string& scene, const std::string& reference, int spp, double mean_tol,
                            double rel_tol, const std::string& extra = "") {
  const std::string dir = test::scratch_dir("mitsuba_scenes");
  const std::string exr = dir + "/glint.exr", log = dir + "/log.txt";
  ASSERT_EQ(test::run_cli("render '" + kDir + "/" + scene + "' -q --no-png --seed 1 --spp " + std::to_string(spp) +
                              extra + " -o '" + exr + "'",
                          log),
            0)
      << test::read_text(log);
  const Image a = read_image(exr), r = read_image(kDir + "/" + reference);
  ASSERT_EQ(a.width, r.width);
  ASSERT_EQ(a.height, r.height);
  double sum_a = 0.0, sum_r = 0.0, rel = 0.0;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double va = a.at(x, y, c), vr = r.at(x, y, c);
        ASSERT_TRUE(std::isfinite(va)) << x << "," << y;
        sum_a += va;
        sum_r += vr;
        rel += (va - vr) * (va - vr) / (vr * vr + 0.01);
      }
  rel /= 3.0 * double(r.width) * double(r.height);
  for (int by = 0; by + 8 <= r.height; by += 8)
    for (int bx = 0; bx + 8 <= r.width; bx += 8) {
      double ba = 0.0, br = 0.0;
      for (int y = by; y < by + 8; ++y)
        for (int x = bx; x < bx + 8; ++x)
          for (int c = 0; c < 3; ++c) ba += a.at(x, y, c), br += r.at(x, y, c);
      EXPECT_NEAR(ba / 192.0, br / 192.0, std::max(0.04 * br / 192.0, 0.004)) << scene << " block " << bx << "," << by;
    }
  EXPECT_NEAR(sum_a / sum_r, 1.0, mean_tol) << scene;
  EXPECT_LT(rel, rel_tol) << scene;
}

// Plastic, rough plastic, a mirror, glass and a thin pane on serialized meshes. Caustic NEE
// is off to keep the test short (it renders the same image at a higher cost per sample).
TEST(MitsubaScenes, PlasticsSceneMatchesMitsuba06) {
  expect_matches_mitsuba("plastics.xml", "plastics-mitsuba06-16384spp.exr", 256, 0.01, 4e-3, " --snee off");
}

// Checkerboard textures with Mitsuba 0.6's uscale, vscale, uoffset (its uv · scale + offset).
TEST(MitsubaScenes, CheckerboardSceneMatchesMitsuba06) {
  expect_matches_mitsuba("checkerboard.xml", "checkerboard-mitsuba06-4096spp.exr", 256, 0.01, 2e-3);
}

TEST(MitsubaScenes, SerializedSceneMatchesMitsuba06) {
  expect_matches_mitsuba("serialized.xml", "serialized-mitsuba06-4096spp.exr", 256, 0.01, 2e-3);
}

// Masks: a checkerboard cut-out between an area light and the floor, a pane of opacity 0.4.
// glint's light through the holes comes from light sampling too, Mitsuba's from BSDF
// sampling alone: the same image, with far less noise in glint's.
TEST(MitsubaScenes, MaskSceneMatchesMitsuba06) {
  expect_matches_mitsuba("mask.xml", "mask-mitsuba06-65536spp.exr", 256, 0.01, 2e-3);
}

// Bump maps through Mitsuba 0.6's scale textures and a gamma-1 bitmap, on diffuse and rough gold.
TEST(MitsubaScenes, BumpmapSceneMatchesMitsuba06) {
  expect_matches_mitsuba("bumpmap.xml", "bumpmap-mitsuba06-16384spp.exr", 256, 0.01, 2e-3);
}

// An OBJ's .mtl materials, read as Mitsuba 0.6 reads them by default.
TEST(MitsubaScenes, ObjMaterialsSceneMatchesMitsuba06) {
  expect_matches_mitsuba("obj-materials.xml", "obj-materials-mitsuba06-65536spp.exr", 256, 0.01, 3e-3);
}

// The same scenes written for Mitsuba 3 (twosided around mask; raw, to_uv and bumpmap's
// own scale for 0.6's gamma, uscale and scale textures) render to the same pixels.
TEST(MitsubaScenes, Mitsuba3TwinsRenderAsTheir06Files) {
  const std::string dir = test::scratch_dir("mitsuba_scenes");
  for (const std::string stem : {"mask", "bumpmap"}) {
    const std::string a = dir + "/" + stem + "-06.exr", b = dir + "/" + stem + "-3.exr", log = dir + "/log.txt";
    for (const auto& [file, out] : {std::pair{stem + ".xml", a}, std::pair{stem + "-mitsuba3.xml", b}})
      ASSERT_EQ(test::run_cli("render '" + kDir + "/" + file + "' -q --no-png --seed 3 --spp 16 -o '" + out + "'", log), 0)
          << test::read_text(log);
    const Image x = read_image(a), y = read_image(b);
    ASSERT_EQ(x.pixels.size(), y.pixels.size());
    EXPECT_TRUE(x.pixels == y.pixels) << stem;
  }
}

}  // namespace
}  // namespace glint
