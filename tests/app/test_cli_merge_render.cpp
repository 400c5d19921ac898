// `glint merge` of real renders: a seed split of the Cornell box merges into an image with
// the statistics of one render of the summed spp (same mean, same error against a converged
// reference), and a crop split merges into exactly the full render with that seed.
#include "support/cli.h"
#include "support/estimate.h"
#include "support/scratch.h"

#include <glint/io/image.h>
#include "image/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace glint {
namespace {

using test::shell_quoted;

const std::string kCornell = GLINT_SOURCE_DIR "/scenes/cornell-box.xml";
constexpr int kRes = 32;


// Renders the 32×32 Cornell box into dir/name.exr (no PNG); `extra` adds flags.
void render(const std::string& dir, const std::string& name, int spp, int seed,
            const std::string& extra = "") {
  const std::string log = dir + "/" + name + ".log";
  ASSERT_EQ(test::run_cli("render " + shell_quoted(kCornell) + " -D res=" + std::to_string(kRes) + " --spp " +
                              std::to_string(spp) + " --seed " + std::to_string(seed) + " " + extra +
                              " --no-png -q -o " + shell_quoted(dir + "/" + name + ".exr"), log), 0)
      << test::read_text(log);
}

void merge(const std::string& dir, const std::string& out, const std::string& a, const std::string& b) {
  const std::string log = dir + "/" + out + ".log";
  ASSERT_EQ(test::run_cli("merge --no-png -o " + shell_quoted(dir + "/" + out + ".exr") + " " + shell_quoted(dir + "/" + a + ".exr") +
                              " " + shell_quoted(dir + "/" + b + ".exr"), log), 0)
      << test::read_text(log);
  EXPECT_CONTAINS(test::read_text(log), "merged 2 images");
}

// Standard error of the overall mean of `img` from its residual against `ref`, over 4×4
// pixel blocks: the Gaussian pixel filter spreads each sample over neighbouring pixels (and
// a sample feeds all three channels), so per-value residuals are correlated; block means of
// the residual are nearly independent, and their spread / √(blocks) is the standard error.
double standard_error_of_mean(const Image& img, const Image& ref) {
  constexpr int kBlock = 4;
  test::MeanEstimator<> blocks;
  for (int y = 0; y < img.height; y += kBlock) {
    for (int x = 0; x < img.width; x += kBlock) {
      const ImageStats st = compare_images(img, ref, PixelWindow{x, y, kBlock, kBlock});
      blocks.add(st.overall.mean - st.overall.mean_ref);
    }
  }
  return blocks.estimate(test::StderrDivisor::NMinus1).stderr_;
}

TEST(CliMergeRender, SeedSplitMatchesOneRenderOfTheSummedSpp) {
  const std::string dir = test::scratch_dir("cli_merge_render");
  ASSERT_NO_FATAL_FAILURE(render(dir, "a", 8, 1));
  ASSERT_NO_FATAL_FAILURE(render(dir, "b", 8, 2));
  ASSERT_NO_FATAL_FAILURE(render(dir, "full", 16, 3));
  ASSERT_NO_FATAL_FAILURE(render(dir, "ref", 512, 9));
  ASSERT_NO_FATAL_FAILURE(merge(dir, "m", "a", "b"));

  ImageFileInfo info;
  const Image m = read_image(dir + "/m.exr", &info);
  EXPECT_EQ(info.metadata["glint:spp"], "16");
  EXPECT_EQ(info.metadata["glint:seed"], "merged");
  EXPECT_EQ(info.metadata["glint:film"], "32 32");
  EXPECT_CONTAINS(info.metadata["glint:merged_seeds"], "1");
  EXPECT_CONTAINS(info.metadata["glint:merged_seeds"], "2");
  const Image a = read_image(dir + "/a.exr"), b = read_image(dir + "/b.exr");
  const Image full = read_image(dir + "/full.exr"), ref = read_image(dir + "/ref.exr");
  ASSERT_EQ(m.width, kRes);
  ASSERT_EQ(m.height, kRes);
  ASSERT_EQ(m.channels, full.channels);

  // The merge is the spp-weighted mean: here (a + b) / 2 per value, to float rounding.
  for (size_t i = 0; i < m.pixels.size(); ++i)
    ASSERT_NEAR(m.pixels[i], 0.5 * (double(a.pixels[i]) + double(b.pixels[i])),
                1e-6 * (std::abs(a.pixels[i]) + std::abs(b.pixels[i])) + 1e-30)
        << "value " << i;

  const ImageStats sm = compare_images(m, ref), sf = compare_images(full, ref);
  EXPECT_EQ(sm.overall.nonfinite, 0);
  EXPECT_EQ(sf.overall.nonfinite, 0);
  // Same mean within a few standard errors (both are unbiased 16-spp estimates).
  const double se = std::hypot(standard_error_of_mean(m, ref), standard_error_of_mean(full, ref));
  const double dmean = sm.overall.mean - sf.overall.mean;
  EXPECT_GT(se, 0.0);
  EXPECT_LT(std::abs(dmean), 4.0 * se) << "merged mean " << sm.overall.mean << ", full " << sf.overall.mean;
  // Both must be close to the reference too (the reference's own error is ≈ 1/√32 of theirs).
  EXPECT_LT(std::abs(sm.overall.mean - sm.overall.mean_ref), 4.0 * standard_error_of_mean(m, ref) * 1.1);

  // Same error against the reference, below the light (film rows 8–31). Over the whole film
  // the RMSE is dominated by the ≈ 20 pixels straddling the light's edge (radiance ≈ 17
  // against ≈ 0.1 elsewhere, weighted by the Gaussian filter over a few samples), far too
  // heavy-tailed for a ratio test. Below the light, independent 16-spp renders (full and
  // merged pairs) spread by a few % (≈ 768×3 values,
  // correlated within a pixel and over ≈ 4 pixels by the filter: a few hundred independent
  // squares, so a few % spread is what theory says too), ≈ 6% for a ratio of two. [0.8, 1.25]
  // is ≈ 4σ either side, while a merge that counted only one input, or weighted one twice,
  // would be off by √2 or more.
  const PixelWindow below_light{0, 8, kRes, kRes - 8};
  const double rm = compare_images(m, ref, below_light).overall.rmse;
  const double rf = compare_images(full, ref, below_light).overall.rmse;
  const double ratio = rm / rf;
  EXPECT_GT(ratio, 0.8);
  EXPECT_LT(ratio, 1.25);
  // And the 8-spp halves are worse than either 16-spp image by about √2.
  const double rmse_a = compare_images(a, ref, below_light).overall.rmse;
  const double rmse_b = compare_images(b, ref, below_light).overall.rmse;
  EXPECT_GT(rmse_a / rm, 1.2);
  EXPECT_GT(rmse_b / rm, 1.2);
  std::printf("[merge seeds] mean merged %.5f full %.5f ref %.5f (diff %.2g, se %.2g); rmse below "
              "the light: merged %.5f full %.5f (ratio %.4f), 8 spp %.5f %.5f; whole film: merged "
              "%.4f full %.4f\n",
              sm.overall.mean, sf.overall.mean, sf.overall.mean_ref, dmean, se, rm, rf, ratio, rmse_a,
              rmse_b, sm.overall.rmse, sf.overall.rmse);
}

TEST(CliMergeRender, CropSplitEqualsTheFullRenderBitForBit) {
  const std::string dir = test::scratch_dir("cli_merge_render");
  ASSERT_NO_FATAL_FAILURE(render(dir, "top", 16, 3, "--crop 0 0 32 16"));
  ASSERT_NO_FATAL_FAILURE(render(dir, "bottom", 16, 3, "--crop 0 16 32 16"));
  ASSERT_NO_FATAL_FAILURE(render(dir, "full", 16, 3));
  ASSERT_NO_FATAL_FAILURE(merge(dir, "m", "top", "bottom"));

  ImageFileInfo info;
  const Image m = read_image(dir + "/m.exr", &info);
  const Image full = read_image(dir + "/full.exr");
  EXPECT_EQ(info.metadata["glint:spp"], "16");
  EXPECT_EQ(info.metadata["glint:film"], "32 32");
  EXPECT_EQ(info.metadata.count("glint:crop"), 0u);  // the union is the whole film
  ASSERT_EQ(m.width, full.width);
  ASSERT_EQ(m.height, full.height);
  ASSERT_EQ(m.channels, full.channels);
  // The sample streams belong to (seed, pixel, sample index), so the crops render exactly
  // the samples of the full film, and the merge (weight 16 / 16) reproduces them exactly.
  size_t differing = 0, first = m.pixels.size();
  for (size_t i = 0; i < m.pixels.size(); ++i)
    if (m.pixels[i] != full.pixels[i]) {
      if (first == m.pixels.size()) first = i;
      ++differing;
    }
  EXPECT_EQ(differing, 0u) << "first differing value " << first << " (pixel "
                           << first / size_t(m.channels) % size_t(m.width) << ","
                           << first / size_t(m.channels) / size_t(m.width) << "): "
                           << (first < m.pixels.size() ? m.pixels[first] : 0.0f) << " vs "
                           << (first < m.pixels.size() ? full.pixels[first] : 0.0f);
  const ImageStats st = compare_images(m, full);
  EXPECT_EQ(st.overall.max_abs, 0.0);
}

}  // namespace
}  // namespace glint
