// Image merging: exact placement and spp weighting, the noise of merged Monte Carlo
// estimates, and the seed / film / hole / spp checks.
#include <glint/core/error.h>
#include <glint/core/rng.h>
#include "image/merge.h"

#include "support/scratch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

namespace glint {
namespace {

// An input covering `crop` of a film_w × film_h film, pixel (film x, y, c) = f(x, y, c).
MergeInput part(const std::string& name, int film_w, int film_h, PixelWindow crop, int spp, int seed,
                const std::function<float(int, int, int)>& f, int channels = 3) {
  MergeInput in;
  in.name = name;
  in.image.width = crop.w;
  in.image.height = crop.h;
  in.image.channels = channels;
  in.image.pixels.resize(size_t(crop.w) * crop.h * channels);
  for (int y = 0; y < crop.h; ++y)
    for (int x = 0; x < crop.w; ++x)
      for (int c = 0; c < channels; ++c) in.image.at(x, y, c) = f(crop.x + x, crop.y + y, c);
  in.metadata = {{"glint:film", std::to_string(film_w) + " " + std::to_string(film_h)},
                 {"glint:spp", std::to_string(spp)},
                 {"glint:seed", std::to_string(seed)}};
  if (crop != PixelWindow{0, 0, film_w, film_h}) in.metadata["glint:crop"] = to_string(crop);
  return in;
}

float ramp(int x, int y, int c) { return 0.1f * float(x) + 0.37f * float(y) + 1.3f * float(c) + 0.01f; }
float other(int x, int y, int c) { return std::sin(float(x * 7 + y * 3 + c)) + 2.0f; }

TEST(ImageMerge, DisjointCropsReproduceTheFullImageExactly) {
  const MergeInput full = part("full.exr", 5, 4, {0, 0, 5, 4}, 8, 1, ramp);
  // Disjoint windows may share a seed: they never render the same pixel.
  const MergeInput top = part("top.exr", 5, 4, {0, 0, 5, 2}, 8, 1, ramp);
  const MergeInput left = part("left.exr", 5, 4, {0, 2, 2, 2}, 8, 1, ramp);
  const MergeInput right = part("right.exr", 5, 4, {2, 2, 3, 2}, 8, 1, ramp);
  const MergeResult r = merge_images({right, top, left});
  EXPECT_EQ(r.window, (PixelWindow{0, 0, 5, 4}));
  EXPECT_EQ(r.image.width, 5);
  EXPECT_EQ(r.image.height, 4);
  EXPECT_EQ(r.image.pixels, full.image.pixels);
  EXPECT_EQ(r.metadata.at("glint:film"), "5 4");
  EXPECT_EQ(r.metadata.count("glint:crop"), 0u);
  EXPECT_EQ(r.metadata.at("glint:spp"), "8");
  EXPECT_EQ(r.metadata.at("glint:seed"), "merged");
  EXPECT_EQ(r.metadata.at("glint:merged_from"), "right.exr, top.exr, left.exr");
  EXPECT_EQ(r.metadata.count("glint:interrupted"), 0u);
}

TEST(ImageMerge, SameWindowIsTheSppWeightedMean) {
  const PixelWindow w{2, 2, 3, 2};
  const MergeInput a = part("a.exr", 8, 8, w, 1, 1, ramp), b = part("b.exr", 8, 8, w, 3, 2, other);
  const MergeResult r = merge_images({a, b});
  ASSERT_EQ(r.image.pixels.size(), a.image.pixels.size());
  for (size_t i = 0; i < r.image.pixels.size(); ++i)
    EXPECT_EQ(r.image.pixels[i],
              float((1.0 * double(a.image.pixels[i]) + 3.0 * double(b.image.pixels[i])) / 4.0)) << i;
  EXPECT_EQ(r.metadata.at("glint:crop"), "2 2 3 2");
  EXPECT_EQ(r.metadata.at("glint:spp"), "4");
  EXPECT_EQ(r.metadata.at("glint:merged_seeds"), "1 2");
}

TEST(ImageMerge, PartialOverlapIsWeightedPerPixel) {
  const MergeInput a = part("a.exr", 3, 1, {0, 0, 2, 1}, 1, 1, ramp, 1);
  const MergeInput b = part("b.exr", 3, 1, {1, 0, 2, 1}, 2, 2, other, 1);
  const MergeResult r = merge_images({a, b});
  ASSERT_EQ(r.image.width, 3);
  EXPECT_EQ(r.image.pixels[0], ramp(0, 0, 0));
  EXPECT_EQ(r.image.pixels[1], float((double(ramp(1, 0, 0)) + 2.0 * double(other(1, 0, 0))) / 3.0));
  EXPECT_EQ(r.image.pixels[2], other(2, 0, 0));
  EXPECT_EQ(r.min_spp, 1);
  EXPECT_EQ(r.max_spp, 3);
  EXPECT_EQ(r.metadata.at("glint:spp"), "1");
}

// A synthetic render: each pixel the mean of n samples mu + sigma·N(0,1) from seed's streams.
MergeInput noisy(const std::string& name, int size, int n, int seed, double mu, double sigma) {
  return part(name, size, size, {0, 0, size, size}, n, seed,
              [=](int x, int y, int) {
                Rng rng(uint64_t(seed) * 0x9e3779b97f4a7c15ULL + 17, uint64_t(y * size + x));
                double sum = 0;
                for (int i = 0; i < n; ++i) {  // Box-Muller
                  const double u1 = 1.0 - rng.next_double(), u2 = rng.next_double();
                  sum += mu + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
                }
                return float(sum / n);
              },
              1);
}

void mean_and_variance(const Image& im, double& mean, double& var) {
  double s = 0, s2 = 0;
  for (float v : im.pixels) s += v;
  mean = s / double(im.pixels.size());
  for (float v : im.pixels) s2 += (v - mean) * (v - mean);
  var = s2 / double(im.pixels.size() - 1);
}

TEST(ImageMerge, TwoHalfRendersHaveTheNoiseOfOneFullRender) {
  const int size = 64, n = 32;
  const double mu = 0.5, sigma = 1.0, P = double(size) * size;
  const MergeResult merged =
      merge_images({noisy("h1.exr", size, n / 2, 1, mu, sigma), noisy("h2.exr", size, n / 2, 2, mu, sigma)});
  const MergeInput full = noisy("full.exr", size, n, 3, mu, sigma);
  EXPECT_EQ(merged.metadata.at("glint:spp"), std::to_string(n));

  // Mean: standard error sigma / sqrt(n P); variance: (P-1) s² / (σ²/n) ~ χ²(P-1), whose
  // relative standard deviation is sqrt(2 / (P-1)). Five standard deviations of each.
  const double mean_tol = 5.0 * sigma / std::sqrt(n * P), var_tol = 5.0 * std::sqrt(2.0 / (P - 1));
  double m_merged, v_merged, m_full, v_full;
  mean_and_variance(merged.image, m_merged, v_merged);
  mean_and_variance(full.image, m_full, v_full);
  const double expected_var = sigma * sigma / n;
  EXPECT_NEAR(m_merged, mu, mean_tol);
  EXPECT_NEAR(m_full, mu, mean_tol);
  EXPECT_NEAR(v_merged / expected_var, 1.0, var_tol);
  EXPECT_NEAR(v_full / expected_var, 1.0, var_tol);
  // A half render alone has twice the variance: outside the band, so the test has power.
  double m_half, v_half;
  mean_and_variance(noisy("h1.exr", size, n / 2, 1, mu, sigma).image, m_half, v_half);
  EXPECT_GT(v_half / expected_var, 1.0 + 3.0 * var_tol);
}

TEST(ImageMerge, OverlappingInputsWithTheSameSeedAreAnError) {
  const MergeInput a = part("a.exr", 4, 4, {0, 0, 3, 3}, 4, 7, ramp);
  const MergeInput b = part("b.exr", 4, 4, {2, 2, 2, 2}, 4, 7, ramp);
  const std::string msg = test::error_of([&] { merge_images({a, b}); });
  EXPECT_CONTAINS(msg, "a.exr and b.exr");
  EXPECT_CONTAINS(msg, "seed 7");
  // A merge of merges is checked through glint:merged_seeds.
  MergeInput c = part("c.exr", 4, 4, {0, 0, 4, 4}, 4, 8, ramp), d = part("d.exr", 4, 4, {0, 0, 4, 4}, 4, 9, ramp);
  MergeInput m1{"m1.exr", {}, {}};
  const MergeResult r = merge_images({c, d});
  m1.image = r.image;
  m1.metadata = r.metadata;
  EXPECT_CONTAINS(test::error_of([&] { merge_images({m1, d}); }), "seed 9");
  EXPECT_NO_THROW(merge_images({m1, part("e.exr", 4, 4, {0, 0, 4, 4}, 4, 10, ramp)}));
}

TEST(ImageMerge, HolesAreAnErrorUnlessAllowed) {
  const MergeInput a = part("a.exr", 6, 2, {0, 0, 2, 2}, 2, 1, ramp);
  const MergeInput b = part("b.exr", 6, 2, {4, 0, 2, 2}, 2, 2, ramp);
  const std::string msg = test::error_of([&] { merge_images({a, b}); });
  EXPECT_CONTAINS(msg, "4 of 12 pixels");
  EXPECT_CONTAINS(msg, "2 0 2 2");  // the uncovered window
  MergeOptions o;
  o.allow_holes = true;
  const MergeResult r = merge_images({a, b}, o);
  EXPECT_EQ(r.holes, 4);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.image.at(2, 1, 0), 0.0f);
  EXPECT_EQ(r.image.at(5, 1, 2), ramp(5, 1, 2));
  EXPECT_EQ(r.metadata.at("glint:holes"), "4");
}

TEST(ImageMerge, FilmChannelAndSppMismatches) {
  const MergeInput a = part("a.exr", 4, 4, {0, 0, 4, 4}, 2, 1, ramp);
  std::string msg = test::error_of([&] { merge_images({a, part("b.exr", 4, 5, {0, 0, 4, 4}, 2, 2, ramp)}); });
  EXPECT_CONTAINS(msg, "a.exr has glint:film 4 4");
  EXPECT_CONTAINS(msg, "b.exr has 4 5");
  msg = test::error_of([&] { merge_images({a, part("c.exr", 4, 4, {0, 0, 4, 4}, 2, 2, ramp, 1)}); });
  EXPECT_CONTAINS(msg, "c.exr");
  MergeInput plain = part("plain.exr", 4, 4, {0, 0, 4, 4}, 2, 2, other);
  plain.metadata.erase("glint:spp");
  plain.metadata.erase("glint:seed");
  EXPECT_CONTAINS(test::error_of([&] { merge_images({a, plain}); }), "plain.exr: no glint:spp");
  MergeOptions eq;
  eq.equal_weights = true;
  const MergeResult r = merge_images({a, plain}, eq);
  EXPECT_EQ(r.image.pixels[5], float((double(a.image.pixels[5]) + double(plain.image.pixels[5])) / 2.0));
  EXPECT_EQ(r.metadata.count("glint:spp"), 0u);
  EXPECT_EQ(r.metadata.at("glint:merge_weights"), "equal");
  MergeInput bad = a;
  bad.metadata["glint:spp"] = "0";
  EXPECT_CONTAINS(test::error_of([&] { merge_images({bad}); }), "positive integer");
  EXPECT_CONTAINS(test::error_of([] { merge_images({}); }), "no input");
}

TEST(ImageMerge, InterruptedAndSceneArePassedOn) {
  MergeInput a = part("a.exr", 2, 2, {0, 0, 2, 2}, 2, 1, ramp), b = part("b.exr", 2, 2, {0, 0, 2, 2}, 5, 2, ramp);
  a.metadata["glint:interrupted"] = "true";
  a.metadata["glint:scene"] = b.metadata["glint:scene"] = "scenes/box.xml";
  EXPECT_CONTAINS(test::error_of([&] { merge_images({a, b}); }), "a.exr is an interrupted render");
  MergeOptions allow;
  allow.allow_interrupted = true;
  const MergeResult r = merge_images({a, b}, allow);
  EXPECT_EQ(r.metadata.at("glint:interrupted"), "true");
  EXPECT_EQ(r.metadata.at("glint:scene"), "scenes/box.xml");
  EXPECT_EQ(r.metadata.at("glint:spp"), "7");
  EXPECT_TRUE(r.warnings.empty());
  b.metadata["glint:defines"] = "roughness=0.2";
  const MergeResult w = merge_images({a, b}, allow);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_CONTAINS(w.warnings[0], "glint:defines");
  EXPECT_CONTAINS(w.warnings[0], "b.exr has 'roughness=0.2'");
}

}  // namespace
}  // namespace glint
