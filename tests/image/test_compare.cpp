// Image comparison: the measures on tiny images against hand-computed values, NaN/Inf
// handling, windows, and the size / crop checks.
#include <glint/core/error.h>
#include "image/compare.h"

#include "support/scratch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace glint {
namespace {

Image make(int w, int h, int c, std::vector<float> px) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = c;
  im.pixels = std::move(px);
  return im;
}

TEST(ImageCompare, HandComputedSingleChannel) {
  const Image a = make(2, 1, 1, {1.0f, 3.0f}), r = make(2, 1, 1, {1.0f, 1.0f});
  const ImageStats s = compare_images(a, r);
  ASSERT_EQ(s.channel.size(), 1u);
  for (const ChannelStats& c : {s.channel[0], s.overall}) {
    EXPECT_DOUBLE_EQ(c.mean, 2.0);
    EXPECT_DOUBLE_EQ(c.mean_ref, 1.0);
    EXPECT_DOUBLE_EQ(c.rmse, std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(c.rel_mse, 2.0 / 1.01);
    EXPECT_DOUBLE_EQ(c.max_abs, 2.0);
    EXPECT_EQ(c.count, 2);
    EXPECT_EQ(c.nonfinite, 0);
  }
  // Identical images: all errors zero.
  const ImageStats z = compare_images(a, a);
  EXPECT_EQ(z.overall.rmse, 0.0);
  EXPECT_EQ(z.overall.rel_mse, 0.0);
  EXPECT_EQ(z.overall.max_abs, 0.0);
}

TEST(ImageCompare, PerChannelOverallAndNonFinite) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Image a = make(3, 1, 3, {1, 2, 3, 0, nan, 1, 2, 2, 2});
  const Image r = make(3, 1, 3, {1, 1, 1, 1, 1, 1, inf, 1, 1});
  const ImageStats s = compare_images(a, r);
  ASSERT_EQ(s.channel.size(), 3u);
  const ChannelStats &R = s.channel[0], &G = s.channel[1], &B = s.channel[2];
  // R: pairs (1,1), (0,1); the Inf reference pixel is left out.
  EXPECT_DOUBLE_EQ(R.mean, 0.5);
  EXPECT_DOUBLE_EQ(R.mean_ref, 1.0);
  EXPECT_DOUBLE_EQ(R.rmse, std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(R.rel_mse, 1.0 / 1.01 / 2.0);
  EXPECT_DOUBLE_EQ(R.max_abs, 1.0);
  EXPECT_EQ(R.count, 2);
  EXPECT_EQ(R.nonfinite, 0);
  EXPECT_EQ(R.nonfinite_ref, 1);
  // G: pairs (2,1), (2,1); the NaN is left out.
  EXPECT_DOUBLE_EQ(G.mean, 2.0);
  EXPECT_DOUBLE_EQ(G.rmse, 1.0);
  EXPECT_DOUBLE_EQ(G.rel_mse, 1.0 / 1.01);
  EXPECT_EQ(G.nonfinite, 1);
  EXPECT_EQ(G.nonfinite_ref, 0);
  // B: pairs (3,1), (1,1), (2,1).
  EXPECT_DOUBLE_EQ(B.mean, 2.0);
  EXPECT_DOUBLE_EQ(B.rmse, std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(B.rel_mse, 5.0 / 1.01 / 3.0);
  EXPECT_DOUBLE_EQ(B.max_abs, 2.0);
  // Overall: the 7 finite pairs together; NaN/Inf counted as pixels.
  EXPECT_EQ(s.overall.count, 7);
  EXPECT_DOUBLE_EQ(s.overall.mean, 11.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.overall.mean_ref, 1.0);
  EXPECT_DOUBLE_EQ(s.overall.rmse, std::sqrt(8.0 / 7.0));
  EXPECT_DOUBLE_EQ(s.overall.rel_mse, 8.0 / 1.01 / 7.0);
  EXPECT_DOUBLE_EQ(s.overall.max_abs, 2.0);
  EXPECT_EQ(s.overall.nonfinite, 1);
  EXPECT_EQ(s.overall.nonfinite_ref, 1);
}

TEST(ImageCompare, WindowRestrictsThePixels) {
  const Image a = make(2, 2, 1, {1, 2, 3, 4}), r = make(2, 2, 1, {0, 0, 0, 0});
  const ImageStats s = compare_images(a, r, PixelWindow{1, 0, 1, 2});  // pixels 2 and 4
  EXPECT_EQ(s.width, 1);
  EXPECT_EQ(s.height, 2);
  EXPECT_DOUBLE_EQ(s.overall.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.overall.max_abs, 4.0);
  EXPECT_CONTAINS(test::error_of([&] { compare_images(a, r, PixelWindow{1, 1, 2, 1}); }), "not inside");
}

TEST(ImageCompare, SizeAndChannelMismatchNameBothFiles) {
  CompareInput a{"a.exr", make(2, 1, 1, {0, 0}), {}}, b{"b.exr", make(1, 2, 1, {0, 0}), {}};
  std::string msg = test::error_of([&] { compare_inputs(a, b); });
  EXPECT_CONTAINS(msg, "a.exr (2x1");
  EXPECT_CONTAINS(msg, "b.exr (1x2");
  CompareInput c{"c.exr", make(1, 1, 2, {0, 0}), {}}, d{"d.exr", make(1, 1, 1, {0}), {}};
  msg = test::error_of([&] { compare_inputs(c, d); });
  EXPECT_CONTAINS(msg, "2 channels");
  EXPECT_CONTAINS(msg, "d.exr");
  EXPECT_CONTAINS(test::error_of([&] { compare_images(c.image, d.image); }), "differ");
}

TEST(ImageCompare, CropWindowsMustAgreeAndCropIsInFilmPixels) {
  const Image img = make(2, 1, 1, {5, 7}), ref = make(2, 1, 1, {5, 5});
  CompareInput a{"a.exr", img, {{"glint:film", "4 4"}, {"glint:crop", "2 3 2 1"}}};
  CompareInput b{"b.exr", ref, {{"glint:film", "4 4"}, {"glint:crop", "0 0 2 1"}}};
  const std::string msg = test::error_of([&] { compare_inputs(a, b); });
  EXPECT_CONTAINS(msg, "2 3 2 1");
  EXPECT_CONTAINS(msg, "0 0 2 1");
  // Same window: fine; --crop 3 3 1 1 (film) is image pixel (1, 0).
  b.metadata["glint:crop"] = "2 3 2 1";
  EXPECT_DOUBLE_EQ(compare_inputs(a, b).overall.max_abs, 2.0);
  const ImageStats s = compare_inputs(a, b, PixelWindow{3, 3, 1, 1});
  EXPECT_DOUBLE_EQ(s.overall.mean, 7.0);
  EXPECT_CONTAINS(test::error_of([&] { compare_inputs(a, b, PixelWindow{0, 0, 1, 1}); }), "--crop 0 0 1 1");
  // A reference without glint metadata takes the other image's window.
  CompareInput plain{"plain.exr", ref, {}};
  EXPECT_DOUBLE_EQ(compare_inputs(a, plain, PixelWindow{2, 3, 1, 1}).overall.max_abs, 0.0);
  // An image cut by another tool keeps glint:film but no crop: compared as it is.
  CompareInput cut{"cut.exr", ref, {{"glint:film", "4 4"}}};
  EXPECT_DOUBLE_EQ(compare_inputs(cut, plain).overall.max_abs, 0.0);
}

TEST(ImageCompare, FilmPlacementChecksTheMetadata) {
  const Image img = make(2, 1, 1, {0, 0});
  FilmPlacement p = film_placement(img, {}, "x.exr");
  EXPECT_EQ(p.film_w, 2);
  EXPECT_FALSE(p.has_crop);
  p = film_placement(img, {{"glint:film", "8 6"}, {"glint:crop", "6 5 2 1"}}, "x.exr");
  EXPECT_EQ(p.crop, (PixelWindow{6, 5, 2, 1}));
  EXPECT_CONTAINS(test::error_of([&] { film_placement(img, {{"glint:film", "8 6"}, {"glint:crop", "7 5 2 1"}}, "x.exr"); }),
                  "not a window");
  EXPECT_CONTAINS(test::error_of([&] { film_placement(img, {{"glint:film", "8 6"}, {"glint:crop", "0 0 3 1"}}, "x.exr"); }),
                  "the image is 2x1");
  EXPECT_CONTAINS(test::error_of([&] { film_placement(img, {{"glint:film", "8 6"}}, "x.exr"); }), "x.exr");
  EXPECT_CONTAINS(test::error_of([&] { film_placement(img, {{"glint:film", "8"}}, "x.exr"); }), "'W H'");
  EXPECT_CONTAINS(test::error_of([&] { film_placement(img, {{"glint:crop", "0 0 2 1"}}, "x.exr"); }), "no glint:film");
}

TEST(ImageCompare, HalvesReferenceHandComputed) {
  // Halves 1 and 3: reference 2, variance estimate (1 − 3)²/4 = 1; the test image's
  // squared error 9 → corrected sqrt(9 − 1); relative (9 − 1)/(4 + ε).
  const Image ha = make(2, 1, 1, {1.0f, 5.0f}), hb = make(2, 1, 1, {3.0f, 5.0f});
  const HalvesReference h = reference_from_halves(ha, hb, "a.exr", "b.exr");
  EXPECT_FLOAT_EQ(h.mean.at(0, 0, 0), 2.0f);
  EXPECT_FLOAT_EQ(h.variance.at(0, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(h.variance.at(1, 0, 0), 0.0f);
  const Image a = make(2, 1, 1, {5.0f, 5.0f});
  const ChannelStats s = compare_images(a, h.mean, std::nullopt, &h.variance).overall;
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(9.0 / 2.0));
  EXPECT_DOUBLE_EQ(s.rmse_corrected, std::sqrt(8.0 / 2.0));
  EXPECT_DOUBLE_EQ(s.rel_mse_corrected, 8.0 / 4.01 / 2.0);
  EXPECT_DOUBLE_EQ(s.ref_noise_rms, std::sqrt(0.5));
  // A test image closer than the reference's noise: clamped at 0, never negative.
  const ChannelStats z = compare_images(h.mean, h.mean, std::nullopt, &h.variance).overall;
  EXPECT_EQ(z.rmse_corrected, 0.0);
  EXPECT_EQ(z.rel_mse_corrected, 0.0);
  // Without halves the corrected measures are undefined.
  EXPECT_TRUE(std::isnan(compare_images(a, h.mean).overall.rmse_corrected));
  EXPECT_CONTAINS(test::error_of([&] { reference_from_halves(ha, make(1, 1, 1, {0.0f}), "a.exr", "b.exr"); }),
                  "a.exr");
}

TEST(ImageCompare, HalvesCorrectionRecoversTheErrorAgainstTheTruth) {
  // Truth 10 everywhere; reference halves with noise σ_r = 2 each (their mean: √2), a test
  // image with noise σ_t = 0.5. Against the noisy reference RMSE ≈ √(0.25 + 2); corrected ≈ 0.5.
  const int w = 256, h = 256;
  std::mt19937 rng(7);
  std::normal_distribution<float> ref_noise(0.0f, 2.0f), test_noise(0.0f, 0.5f);
  Image ha = make(w, h, 1, std::vector<float>(size_t(w) * h)), hb = ha, t = ha;
  for (size_t i = 0; i < ha.pixels.size(); ++i) {
    ha.pixels[i] = 10.0f + ref_noise(rng);
    hb.pixels[i] = 10.0f + ref_noise(rng);
    t.pixels[i] = 10.0f + test_noise(rng);
  }
  const HalvesReference ref = reference_from_halves(ha, hb, "a", "b");
  const ChannelStats s = compare_images(t, ref.mean, std::nullopt, &ref.variance).overall;
  EXPECT_NEAR(s.rmse, std::sqrt(2.25), 0.02);
  EXPECT_NEAR(s.ref_noise_rms, std::sqrt(2.0), 0.02);
  EXPECT_NEAR(s.rmse_corrected, 0.5, 0.05);
  std::printf("RMSE %.4f, corrected %.4f (truth 0.5), reference noise %.4f\n", s.rmse, s.rmse_corrected,
              s.ref_noise_rms);
}

}  // namespace
}  // namespace glint
