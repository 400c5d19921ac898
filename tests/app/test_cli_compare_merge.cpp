// `glint compare` and `glint merge`: output of good runs; every bad input one error line,
// exit 2 and no output file.
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/image/exr.h>
#include <glint/io/image.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <map>

namespace glint {
namespace {

using test::shell_quoted;

namespace fs = std::filesystem;

Image image(int w, int h, int c, float base) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = c;
  im.pixels.resize(size_t(w) * h * c);
  for (size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = base + 0.25f * float(i);
  return im;
}

// Quotes a path for the shell.

TEST(CliCompare, TwoImagesPrintsChannelTable) {
  const std::string dir = test::scratch_dir("cli_compare"), log = dir + "/log.txt";
  Image a = image(2, 1, 3, 1.0f), b = image(2, 1, 3, 1.0f);
  a.at(1, 0, 2) += 2.0f;  // one value off by 2: RMSE of B = sqrt(4/2), overall sqrt(4/6)
  write_exr(dir + "/a.exr", a);
  write_exr(dir + "/b.exr", b);
  ASSERT_EQ(test::run_cli("compare " + shell_quoted(dir + "/a.exr") + " " + shell_quoted(dir + "/b.exr"), log), 0)
      << test::read_text(log);
  const std::string out = test::read_text(log);
  EXPECT_CONTAINS(out, "relMSE = mean((A-B)^2 / (B^2 + 0.01))");
  EXPECT_CONTAINS(out, "mean A");
  EXPECT_CONTAINS(out, "NaN/Inf B");
  EXPECT_CONTAINS(out, "1.4142e+00");  // B channel RMSE
  EXPECT_CONTAINS(out, "8.1650e-01");  // overall RMSE
  EXPECT_CONTAINS(out, "overall");
  std::printf("%s", out.c_str());
}

TEST(CliCompare, JsonCropAndReferenceTable) {
  const std::string dir = test::scratch_dir("cli_compare"), log = dir + "/log.txt";
  const Image r = image(3, 2, 1, 0.0f);
  Image a = r, b = r;
  a.at(0, 0, 0) += 1.0f;
  b.at(2, 1, 0) = std::numeric_limits<float>::quiet_NaN();
  write_exr(dir + "/r.exr", r);
  write_exr(dir + "/a.exr", a);
  write_exr(dir + "/b.exr", b);
  ASSERT_EQ(test::run_cli("compare --json " + shell_quoted(dir + "/a.exr") + " " + shell_quoted(dir + "/r.exr"), log), 0);
  std::string out = test::read_text(log);
  EXPECT_EQ(out.front(), '{');
  EXPECT_CONTAINS(out, "\"rel_mse_epsilon\": 0.01");
  EXPECT_CONTAINS(out, "\"Y\": {\"mean\":");
  EXPECT_CONTAINS(out, "\"max_abs\": 1,");
  EXPECT_CONTAINS(out, "\"crop\": null");
  // --ref: one row per image, the NaN counted; --crop leaves a's differing pixel out.
  ASSERT_EQ(test::run_cli("compare --crop 1 0 2 2 --ref " + shell_quoted(dir + "/r.exr") + " " + shell_quoted(dir + "/a.exr") + " " +
                              shell_quoted(dir + "/b.exr"), log), 0) << test::read_text(log);
  out = test::read_text(log);
  EXPECT_CONTAINS(out, "window 1 0 2 2");
  const size_t ra = out.find(dir + "/a.exr"), rb = out.find(dir + "/b.exr");
  ASSERT_NE(ra, std::string::npos) << out;
  ASSERT_NE(rb, std::string::npos) << out;
  const std::string row_a = out.substr(ra, out.find('\n', ra) - ra);
  const std::string row_b = out.substr(rb, out.find('\n', rb) - rb);
  EXPECT_CONTAINS(row_a, "0.0000e+00  0.0000e+00  0.0000e+00");
  EXPECT_CONTAINS(row_b, "           1           0");  // NaN/Inf in b: 1 pixel, in the reference: 0
  std::printf("%s", out.c_str());
}

TEST(CliCompare, ReferenceHalvesGiveCorrectedMeasures) {
  const std::string dir = test::scratch_dir("cli_compare"), log = dir + "/log.txt";
  // Halves 1 and 3 (reference 2, its noise estimate 1 per value), a test image at 5:
  // RMSE 3, corrected sqrt(9 − 1).
  Image ha = image(2, 1, 1, 1.0f), hb = image(2, 1, 1, 3.0f), t = image(2, 1, 1, 5.0f);
  write_exr(dir + "/ha.exr", ha);
  write_exr(dir + "/hb.exr", hb);
  write_exr(dir + "/t.exr", t);
  const std::string args = "--ref-halves " + shell_quoted(dir + "/ha.exr") + " " + shell_quoted(dir + "/hb.exr") + " " + shell_quoted(dir + "/t.exr");
  ASSERT_EQ(test::run_cli("compare " + args, log), 0) << test::read_text(log);
  std::string out = test::read_text(log);
  EXPECT_CONTAINS(out, "RMSE corr.");
  EXPECT_CONTAINS(out, "own RMS noise, (A-B)^2/4 per value: 1.0000e+00");
  EXPECT_CONTAINS(out, "3.0000e+00");
  EXPECT_CONTAINS(out, "2.8284e+00");
  ASSERT_EQ(test::run_cli("compare --json " + args, log), 0) << test::read_text(log);
  out = test::read_text(log);
  EXPECT_CONTAINS(out, "\"rmse_corrected\": 2.82842712");
  EXPECT_CONTAINS(out, "\"ref_noise_rms\": 1,");
  std::printf("%s", out.c_str());
}

TEST(CliCompare, BadInputExits2) {
  const std::string dir = test::scratch_dir("cli_compare"), log = dir + "/log.txt";
  write_exr(dir + "/a.exr", image(4, 3, 3, 0.0f));
  write_exr(dir + "/b.exr", image(3, 4, 3, 0.0f));
  write_exr(dir + "/c1.exr", image(2, 2, 3, 0.0f), {{"glint:film", "8 8"}, {"glint:crop", "0 0 2 2"}});
  write_exr(dir + "/c2.exr", image(2, 2, 3, 0.0f), {{"glint:film", "8 8"}, {"glint:crop", "4 4 2 2"}});
  const std::string a = shell_quoted(dir + "/a.exr");
  const struct {
    std::string args, expect;
  } cases[] = {
      {a + " " + shell_quoted(dir + "/b.exr"), "a.exr (4x3 with 3 channels) with " + dir + "/b.exr (3x4"},
      {shell_quoted(dir + "/c1.exr") + " " + shell_quoted(dir + "/c2.exr"), "different windows"},
      {a, "give two images"},
      {"--crop 3 0 2 1 " + a + " " + a, "--crop 3 0 2 1"},
      {"--ref " + a + " --ref-halves " + a + " " + a + " " + a, "either --ref or --ref-halves"},
      {"--ref-halves " + a + " " + shell_quoted(dir + "/b.exr") + " " + a, "reference halves"},
      {"--ref-halves " + shell_quoted(dir + "/c1.exr") + " " + shell_quoted(dir + "/c2.exr") + " " + shell_quoted(dir + "/c1.exr"),
       "cover different windows"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(test::run_cli("compare " + c.args, log), 2) << c.args;
    const std::string out = test::read_text(log);
    EXPECT_CONTAINS(out, "glint: error: ");
    EXPECT_CONTAINS(out, c.expect);
  }
}

// A part of a 4×3 film rendered with `spp` samples and `seed`.
void write_part(const std::string& path, const Image& full, int x, int y, int w, int h, int spp, int seed,
                bool with_spp = true) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = full.channels;
  for (int j = y; j < y + h; ++j)
    for (int i = x; i < x + w; ++i)
      for (int c = 0; c < full.channels; ++c) im.pixels.push_back(full.at(i, j, c));
  std::map<std::string, std::string> meta = {{"glint:film", "4 3"}, {"glint:seed", std::to_string(seed)}};
  if (with_spp) meta["glint:spp"] = std::to_string(spp);
  if (w != 4 || h != 3)
    meta["glint:crop"] = std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(w) + " " +
                         std::to_string(h);
  write_exr(path, im, meta);
}

TEST(CliMerge, MergesCropsWithMetadataAndPreview) {
  const std::string dir = test::scratch_dir("cli_merge"), log = dir + "/log.txt";
  const Image full = image(4, 3, 3, 0.5f);
  write_part(dir + "/p1.exr", full, 0, 0, 4, 2, 16, 1);
  write_part(dir + "/p2.exr", full, 0, 2, 4, 1, 16, 2);
  std::filesystem::create_directories(dir + "/out");  // outputs go into existing directories
  ASSERT_EQ(test::run_cli("merge -o " + shell_quoted(dir + "/out/final.exr") + " " + shell_quoted(dir + "/p1.exr") + " " +
                              shell_quoted(dir + "/p2.exr"), log), 0) << test::read_text(log);
  EXPECT_CONTAINS(test::read_text(log), "merged 2 images");
  ImageFileInfo info;
  const Image out = read_image(dir + "/out/final.exr", &info);
  EXPECT_EQ(out.pixels, full.pixels);
  EXPECT_EQ(info.metadata["glint:spp"], "16");
  EXPECT_EQ(info.metadata["glint:seed"], "merged");
  EXPECT_EQ(info.metadata["glint:film"], "4 3");
  EXPECT_EQ(info.metadata.count("glint:crop"), 0u);
  EXPECT_CONTAINS(info.metadata["glint:merged_from"], "p2.exr");
  EXPECT_TRUE(fs::exists(dir + "/out/final.png"));
  // --no-png; --allow-holes warns.
  write_part(dir + "/c1.exr", full, 0, 0, 1, 1, 4, 1);
  write_part(dir + "/c2.exr", full, 3, 2, 1, 1, 4, 1);
  ASSERT_EQ(test::run_cli("merge --no-png --allow-holes -o " + shell_quoted(dir + "/holes.exr") + " " + shell_quoted(dir + "/c1.exr") +
                              " " + shell_quoted(dir + "/c2.exr"), log), 0) << test::read_text(log);
  EXPECT_CONTAINS(test::read_text(log), "glint: warning: 10 of 12 pixels");
  EXPECT_TRUE(fs::exists(dir + "/holes.exr"));
  EXPECT_FALSE(fs::exists(dir + "/holes.png"));
}

TEST(CliMerge, BadInputExits2WithoutOutput) {
  const std::string dir = test::scratch_dir("cli_merge"), log = dir + "/log.txt";
  const Image full = image(4, 3, 1, 0.0f);
  write_part(dir + "/a.exr", full, 0, 0, 4, 3, 4, 1);
  write_part(dir + "/a_same_seed.exr", full, 1, 1, 2, 2, 4, 1);
  write_part(dir + "/left.exr", full, 0, 0, 1, 3, 4, 2);
  write_part(dir + "/right.exr", full, 3, 0, 1, 3, 4, 3);
  write_part(dir + "/nospp.exr", full, 0, 0, 4, 3, 4, 4, false);
  write_exr(dir + "/other_film.exr", image(2, 2, 1, 0.0f), {{"glint:film", "5 3"}, {"glint:crop", "0 0 2 2"},
                                                             {"glint:spp", "4"}, {"glint:seed", "9"}});
  auto f = [&](const char* name) { return shell_quoted(dir + "/" + name) + " "; };
  const struct {
    std::string args, expect;
  } cases[] = {
      {f("a.exr") + f("a_same_seed.exr"), "a.exr and " + dir + "/a_same_seed.exr"},
      {f("left.exr") + f("right.exr"), "6 of 12 pixels"},
      {f("a.exr") + f("other_film.exr"), "different films"},
      {f("a.exr") + f("nospp.exr"), "no glint:spp"},
  };
  const std::string out = dir + "/out.exr";
  for (const auto& c : cases) {
    EXPECT_EQ(test::run_cli("merge -o " + shell_quoted(out) + " " + c.args, log), 2) << c.args;
    const std::string text = test::read_text(log);
    EXPECT_CONTAINS(text, "glint: error: ");
    EXPECT_CONTAINS(text, c.expect);
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(dir + "/out.png")) << c.args;
  }
  // --equal-weights accepts the file without glint:spp.
  EXPECT_EQ(test::run_cli("merge --equal-weights -o " + shell_quoted(out) + " " + f("a.exr") + f("nospp.exr"), log), 0)
      << test::read_text(log);
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace glint
