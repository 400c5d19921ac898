// Normal maps: decoding conventions, slopes, the real third-party maps, and every kind of
// bad input (with the file and texel named in the message).
#include <glint/core/error.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope.h>

#include "support/scratch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string scratch_dir() { return test::scratch_dir("normal_map"); }

using test::error_of;

// A float RGB image of the given normals (not normalized), width w.
Image normal_image(int w, int h, const std::vector<glm::vec3>& n) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = 3;
  for (const glm::vec3& v : n)
    for (int c = 0; c < 3; ++c) im.pixels.push_back(v[c]);
  return im;
}

std::vector<glm::vec3> up_normals(int w, int h) { return std::vector<glm::vec3>(size_t(w) * h, {0, 0, 1}); }

TEST(NormalMap, FlatMapAndWrapping) {
  NormalMap map(5, 3);
  EXPECT_EQ(map.texel_count(), 15u);
  map.set_slope(4, 2, {0.5f, -0.25f});
  EXPECT_EQ(map.slope(-1, -1), glm::vec2(0.5f, -0.25f));
  EXPECT_EQ(map.slope(9, 5), glm::vec2(0.5f, -0.25f));
  EXPECT_EQ(map.slope(0, 0), glm::vec2(0.0f));
  const glm::vec3 n = map.normal(4, 2);
  EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
  EXPECT_NEAR(n.x / n.z, -0.5f, 1e-6f);
  EXPECT_THROW(NormalMap(0, 4), Error);
}

TEST(NormalMap, FromNormalsGivesSlopes) {
  std::vector<glm::vec3> n = {{0.6f, 0.0f, 0.8f}, {0.0f, -3.0f, 4.0f}, {0, 0, 2}, {-1, 1, 1}};
  NormalMap map = NormalMap::from_normals(2, 2, n);
  EXPECT_NEAR(map.slope_at(0, 0).x, -0.75f, 1e-6f);
  EXPECT_NEAR(map.slope_at(1, 0).y, 0.75f, 1e-6f);
  EXPECT_EQ(map.slope_at(0, 1), glm::vec2(0.0f));
  EXPECT_NEAR(map.slope_at(1, 1).x, 1.0f, 1e-6f);
  EXPECT_NEAR(map.slope_at(1, 1).y, -1.0f, 1e-6f);
  EXPECT_THROW(NormalMap::from_normals(3, 2, n), Error);  // size mismatch
}

// 8-bit encoding (n + 1) / 2 through a PNG; green_down flips only the y slope.
TEST(NormalMap, EightBitPngAndGreenDown) {
  const std::string dir = scratch_dir();
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 0.2f, 0.9f));
  Image im;
  im.width = 2;
  im.height = 1;
  im.channels = 4;  // alpha ignored
  im.pixels.assign(8, 0.0f);  // alpha 0
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 3; ++c) im.at(x, 0, c) = 0.5f * (n[c] + 1);
  write_png_raw(dir + "/n.png", im);

  NormalMapLoadReport report;
  NormalMap up = NormalMap::load(dir + "/n.png", {}, &report);
  EXPECT_EQ(report.bits_per_channel, 8);
  EXPECT_FALSE(report.was_float);
  const glm::vec2 expected = normal_to_slope(n);
  EXPECT_NEAR(up.slope_at(0, 0).x, expected.x, 0.01f);  // 8-bit quantization
  EXPECT_NEAR(up.slope_at(0, 0).y, expected.y, 0.01f);

  NormalMapLoadOptions down;
  down.green_down = true;
  NormalMap flipped = NormalMap::load(dir + "/n.png", down);
  EXPECT_EQ(flipped.slope_at(1, 0).x, up.slope_at(1, 0).x);
  EXPECT_EQ(flipped.slope_at(1, 0).y, -up.slope_at(1, 0).y);
}

struct RealMap {
  const char* file;
  bool green_down;
  int bits;
};

class NormalMapRealFiles : public ::testing::TestWithParam<RealMap> {};

TEST_P(NormalMapRealFiles, LoadsWithFiniteSlopesAndUpwardMean) {
  const RealMap& m = GetParam();
  // Copies of ../shared/data's real maps (tests/data/normalmaps/README.md: sources, licences).
  const std::string path = std::string(GLINT_SOURCE_DIR) + "/tests/data/normalmaps/" + m.file;
  ASSERT_TRUE(fs::exists(path)) << path;
  NormalMapLoadOptions options;
  options.green_down = m.green_down;
  options.repair = true;  // real maps may hold a few degenerate texels
  NormalMapLoadReport report;
  NormalMap map = NormalMap::load(path, options, &report);
  EXPECT_EQ(report.bits_per_channel, m.bits);
  EXPECT_LT(double(report.repaired_texels), 1e-3 * double(map.texel_count()));
  glm::dvec3 mean(0.0);
  double max_slope = 0;
  for (size_t i = 0; i < map.texel_count(); ++i) {
    const glm::vec2 s(map.slopes_x()[i], map.slopes_y()[i]);
    ASSERT_TRUE(std::isfinite(s.x) && std::isfinite(s.y)) << "texel " << i;
    max_slope = std::max(max_slope, double(glm::length(s)));
    mean += glm::dvec3(slope_to_normal(s));
  }
  mean = glm::normalize(mean);
  EXPECT_GT(mean.z, 0.95) << "mean normal " << mean.x << " " << mean.y << " " << mean.z;
  EXPECT_LT(max_slope, 1000.0);

  // The opposite green convention flips every y slope and nothing else.
  options.green_down = !m.green_down;
  NormalMap other = NormalMap::load(path, options);
  for (size_t i = 0; i < map.texel_count(); i += 997) {
    EXPECT_EQ(other.slopes_x()[i], map.slopes_x()[i]);
    EXPECT_EQ(other.slopes_y()[i], -map.slopes_y()[i]);
  }
}

INSTANTIATE_TEST_SUITE_P(ThirdParty, NormalMapRealFiles,
                         ::testing::Values(RealMap{"copper_brushed_normal.png", false, 8},
                                           RealMap{"ground010_normal_16bit_crop512.png", true, 16},
                                           RealMap{"water_normals.jpg", false, 8}),
                         [](const auto& p) {
                           std::string s = p.param.file;
                           return s.substr(0, s.find('.'));
                         });

TEST(NormalMap, UnreadableFilesNameTheFile) {
  const std::string dir = scratch_dir();
  const std::string missing = dir + "/missing.png";
  EXPECT_CONTAINS(error_of([&] { NormalMap::load(missing); }), missing);
  const std::string corrupt = dir + "/corrupt.png";
  std::ofstream(corrupt, std::ios::binary) << "\x89PNG\r\n\x1a\n garbage garbage garbage";
  EXPECT_CONTAINS(error_of([&] { NormalMap::load(corrupt); }), corrupt);
}

TEST(NormalMap, TooFewChannels) {
  const std::string dir = scratch_dir();
  Image grey;
  grey.width = grey.height = 2;
  grey.channels = 1;
  grey.pixels.assign(4, 0.5f);
  write_png_raw(dir + "/grey.png", grey);
  std::string msg = error_of([&] { NormalMap::load(dir + "/grey.png"); });
  EXPECT_CONTAINS(msg, "grey.png");
  EXPECT_CONTAINS(msg, "found 1");

  Image two = grey;
  two.channels = 2;
  two.pixels.assign(8, 0.5f);
  write_exr(dir + "/two.exr", two);
  msg = error_of([&] { NormalMap::load(dir + "/two.exr"); });
  EXPECT_CONTAINS(msg, "two.exr");
  EXPECT_CONTAINS(msg, "found 2");
}

// Each defect, in a float EXR: the message names the file, the first texel and the count.
TEST(NormalMap, BadTexelsAreErrorsOrRepaired) {
  const std::string dir = scratch_dir();
  struct Case {
    const char* name;
    glm::vec3 bad;
    const char* words;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Case cases[] = {{"nan", {nan, 0, 1}, "non-finite"},
                        {"inf", {0, inf, 1}, "non-finite"},
                        {"zero", {0, 0, 0}, "zero-length"},
                        {"below", {0.3f, 0.1f, -0.5f}, "below the horizon"},
                        {"horizon", {1, 0, 0}, "below the horizon"}};
  for (const Case& c : cases) {
    std::vector<glm::vec3> n = up_normals(5, 4);
    n[size_t(1) * 5 + 3] = c.bad;  // first bad texel: (3, 1)
    n[size_t(3) * 5 + 0] = c.bad;
    n[size_t(3) * 5 + 4] = c.bad;
    const std::string path = dir + "/" + c.name + ".exr";
    write_exr(path, normal_image(5, 4, n));
    const std::string msg = error_of([&] { NormalMap::load(path); });
    EXPECT_CONTAINS(msg, path);
    EXPECT_CONTAINS(msg, "(3, 1)");
    EXPECT_CONTAINS(msg, c.words);
    EXPECT_CONTAINS(msg, "3 bad texel");

    NormalMapLoadOptions repair;
    repair.repair = true;
    NormalMapLoadReport report;
    NormalMap map = NormalMap::load(path, repair, &report);
    EXPECT_EQ(report.repaired_texels, 3u) << c.name;
    EXPECT_EQ(map.slope_at(3, 1), glm::vec2(0.0f));
    EXPECT_EQ(map.slope_at(4, 3), glm::vec2(0.0f));

    // Same rules for in-memory normals, named by the caller.
    const std::string mem = error_of([&] { NormalMap::from_normals(5, 4, n, "my normals"); });
    EXPECT_CONTAINS(mem, "my normals");
    EXPECT_CONTAINS(mem, "(3, 1)");
  }
}

TEST(NormalMap, MinZThreshold) {
  std::vector<glm::vec3> n = {{0.99f, 0.0f, 0.05f}};  // normalized z ≈ 0.0504
  EXPECT_NO_THROW(NormalMap::from_normals(1, 1, n));
  NormalMapLoadOptions strict;
  strict.min_z = 0.1;
  EXPECT_CONTAINS(error_of([&] { NormalMap::from_normals(1, 1, n, "steep", strict); }), "horizon");
  strict.min_z = 1.5;
  EXPECT_CONTAINS(error_of([&] { NormalMap::from_normals(1, 1, n, "steep", strict); }), "min_z");
}

// The 8-bit texel (128,128,128) decodes to (0.004,0.004,0.004): encoding noise, rejected
// as zero-length rather than read as a 55° normal.
TEST(NormalMap, EightBitMidGreyIsZeroLength) {
  const std::string dir = scratch_dir();
  Image im;
  im.width = 3;
  im.height = 2;
  im.channels = 3;
  im.pixels.assign(18, 128 / 255.0f);
  for (int i = 0; i < 6; ++i) im.pixels[size_t(i) * 3 + 2] = 1.0f;
  im.at(2, 1, 2) = 128 / 255.0f;
  write_png_raw(dir + "/grey.png", im);
  const std::string msg = error_of([&] { NormalMap::load(dir + "/grey.png"); });
  EXPECT_CONTAINS(msg, "grey.png");
  EXPECT_CONTAINS(msg, "(2, 1)");
  EXPECT_CONTAINS(msg, "zero-length");
}

}  // namespace
}  // namespace glint
