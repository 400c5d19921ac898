// tests/transport/test_renderer.cpp — tiles, passes, threads, crops, cancellation.
#include "support/render.h"
#include "support/scratch.h"

#include <glint/core/error.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <vector>

namespace glint::test {
namespace {

std::unique_ptr<Scene> cornell(int res) {
  return Scene::load(parse_scene_file(GLINT_SOURCE_DIR "/scenes/cornell-box.xml",
                                      {{"res", std::to_string(res)}, {"spp", "4"}}));
}

bool bit_identical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

TEST(Renderer, BitIdenticalForAnyThreadCountAndTileSize) {
  const auto scene = cornell(40);
  RenderOptions o;
  o.spp = 6;
  o.seed = 3;
  o.threads = 1;
  const Image one = render(*scene, o).film.develop();
  o.threads = 2;
  const Image two = render(*scene, o).film.develop();
  o.tile_size = 7;
  const Image tiles7 = render(*scene, o).film.develop();
  EXPECT_TRUE(bit_identical(one, two));
  EXPECT_TRUE(bit_identical(one, tiles7));
  o.seed = 4;
  EXPECT_FALSE(bit_identical(one, render(*scene, o).film.develop())) << "the seed must matter";
}

TEST(Renderer, CropIsTheSameWindowOfTheFullImage) {
  const auto scene = cornell(32);
  RenderOptions o;
  o.spp = 3;
  const Image full = render(*scene, o).film.develop();
  o.crop = {5, 9, 12, 7};
  const Image crop = render(*scene, o).film.develop();
  ASSERT_EQ(crop.width, 12);
  ASSERT_EQ(crop.height, 7);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 12; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(crop.at(x, y, c), full.at(x + 5, y + 9, c));
}

TEST(Renderer, PassLayoutDoesNotChangeTheImage) {
  // Sample streams belong to (pixel, sample index) and each pixel adds its samples in
  // order: 16 passes of 1 or one pass of 16 give the same bits.
  const auto scene = cornell(16);
  RenderOptions o;
  o.spp = 16;
  o.pass_spp = 1;
  const Image a = render(*scene, o).film.develop();
  o.pass_spp = 16;
  const Image b = render(*scene, o).film.develop();
  o.pass_spp = 5;
  const Image c = render(*scene, o).film.develop();
  EXPECT_TRUE(bit_identical(a, b));
  EXPECT_TRUE(bit_identical(a, c));
}

TEST(Renderer, ResumingAFilmGivesTheUninterruptedImage) {
  // A film stopped mid-pass (pixels at 3 or 6 samples) continued to 10 spp, and one
  // continued again from there, equal the film rendered straight to 10 spp, bit for bit.
  const auto scene = cornell(16);
  RenderOptions o;
  o.spp = 10;
  o.seed = 7;
  o.crop = {2, 3, 11, 9};
  const RenderResult straight = render(*scene, o);
  Film partial(2, 3, 11, 9);
  {
    RenderOptions p = o;
    p.spp = 3;
    partial = render(*scene, p).film;
    p.spp = 6;
    const Film six = render(*scene, p).film;
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 11; x += 2) partial.set(x, y, six.sum(x, y), six.count(x, y));
  }
  o.resume = &partial;
  const RenderResult resumed = render(*scene, o);
  EXPECT_EQ(resumed.stats.spp, 10);
  uint64_t before = 0;
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 11; ++x) before += partial.count(x, y);
  EXPECT_EQ(resumed.stats.samples, 11u * 9u * 10u - before) << "samples taken by this run";
  EXPECT_TRUE(bit_identical(straight.film.develop(), resumed.film.develop()));
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 11; ++x) ASSERT_EQ(resumed.film.count(x, y), 10u);
  o.resume = &resumed.film;  // already complete: nothing more is taken
  EXPECT_TRUE(bit_identical(straight.film.develop(), render(*scene, o).film.develop()));
  Film other(0, 0, 16, 16);
  o.resume = &other;
  EXPECT_THROW(render(*scene, o), Error);
}

TEST(Renderer, CheckpointsSeeWholePassesBetweenPasses) {
  const auto scene = cornell(16);
  RenderOptions o;
  o.spp = 8;
  o.pass_spp = 2;
  o.checkpoint_interval = 1e-9;  // after every pass but the last (passes kept that short)
  std::vector<int64_t> seen;
  o.checkpoint = [&](const Film& film, int64_t done) {
    seen.push_back(done);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) ASSERT_EQ(film.count(x, y), uint32_t(done));
  };
  const Image with = render(*scene, o).film.develop();
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), 2);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
  EXPECT_LT(seen.back(), 8);
  o.checkpoint = nullptr;
  EXPECT_TRUE(bit_identical(with, render(*scene, o).film.develop()));
}

TEST(Renderer, CancelStopsEarlyAndKeepsWhatWasRendered) {
  const auto scene = cornell(32);
  std::atomic<bool> cancel{false};
  RenderOptions o;
  o.spp = 1000;
  o.cancel = &cancel;
  o.progress = [&](double f) {
    if (f > 0.05) cancel.store(true);
  };
  const RenderResult r = render(*scene, o);
  EXPECT_TRUE(r.stats.interrupted);
  EXPECT_LT(r.stats.spp, 1000);
  const Image img = r.film.develop();
  double sum = 0.0;
  for (float v : img.pixels) {
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
}

TEST(Renderer, TimeBudgetGivesEveryPixelTheSameCount) {
  const auto scene = cornell(16);
  RenderOptions o;
  o.time_limit = 0.3;
  const RenderResult r = render(*scene, o);
  EXPECT_GE(r.stats.spp, 1);
  EXPECT_FALSE(r.stats.interrupted);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_EQ(r.film.count(x, y), uint32_t(r.stats.spp));
  o.spp = 2;  // spp caps a time budget
  EXPECT_EQ(render(*scene, o).stats.spp, 2);
}

TEST(Renderer, RejectsBadCropsAndOptions) {
  const auto scene = cornell(16);
  RenderOptions o;
  o.spp = 1;
  o.crop = {10, 10, 8, 8};
  EXPECT_CONTAINS(error_of([&] { render(*scene, o); }), "not inside the 16x16 film");
  o.crop = {};
  o.spp = -3;
  EXPECT_CONTAINS(error_of([&] { render(*scene, o); }), "spp must be > 0");
}

TEST(Renderer, CountsRaysAndSamples) {
  const auto scene = cornell(8);
  RenderOptions o;
  o.spp = 2;
  const RenderResult r = render(*scene, o);
  EXPECT_EQ(r.stats.samples, 8u * 8u * 2u);
  EXPECT_GE(r.stats.rays, r.stats.samples);
}

}  // namespace
}  // namespace glint::test
