// Image comparison: the measures on tiny images against hand-computed values, NaN/Inf
// handling, windows, and the size / crop checks.
#include <glint/core/error.h>
#include <glint/io/image_compare.h>

#include "support/scratch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace glint
