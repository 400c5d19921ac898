// The OpenEXR header walk that runs before OpenImageIO opens a file (src/io/exr_header.h):
// sizes of valid files, claims the file cannot hold refused by name, the data window
// checked against the memory limit before OpenEXR allocates for it.
#include <glint/core/error.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include "io/exr_header.h"

#include "support/files.h"
#include "support/scratch.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <string>

namespace glint {
namespace {

Image ramp(int w, int h, int channels) {
  Image im{w, h, channels, std::vector<float>(size_t(w) * h * channels)};
  for (size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = float(i % 97) / 97.0f;
  return im;
}

// The message read_image throws for `path` (a test failure if it throws none).
std::string error_of(const std::string& path) {
  return test::error_of([&] { read_image(path); });
}

TEST(ExrHeader, ValidFilesGiveTheirDataWindowAndChannels) {
  const std::string dir = test::scratch_dir("exr_header");
  write_exr(dir + "/float.exr", ramp(37, 21, 3));
  const auto f = check_exr_header(dir + "/float.exr");
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->width, 37);
  EXPECT_EQ(f->height, 21);
  EXPECT_EQ(f->channels, 3);
  EXPECT_EQ(f->bytes_per_pixel, 12);
  write_exr(dir + "/half.exr", ramp(5, 64, 4), {{"note", std::string(5000, 'x')}}, true);
  const auto h = check_exr_header(dir + "/half.exr");
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->width, 5);
  EXPECT_EQ(h->height, 64);
  EXPECT_EQ(h->channels, 4);
  EXPECT_EQ(h->bytes_per_pixel, 8);
  EXPECT_EQ(read_image(dir + "/half.exr").width, 5);

  write_png_raw(dir + "/not.png", ramp(4, 4, 3));
  EXPECT_FALSE(check_exr_header(dir + "/not.png").has_value());
  EXPECT_FALSE(check_exr_header(dir + "/missing.exr").has_value());
}

// The inputs on which OpenEXR 3.1 spent seconds and gigabytes inside OpenImageIO's open.
TEST(ExrHeader, AttributesClaimingMoreThanTheFileAreRefusedBeforeOpenExrReadsThem) {
  for (const char* kept : {"normal_map/exr-attribute-claims-1.7-gb.exr", "envmap/exr-string-attribute-past-the-end.exr"}) {
    const std::string path = std::string(GLINT_SOURCE_DIR) + "/tests/data/fuzz-regressions/" + kept;
    const auto start = std::chrono::steady_clock::now();
    const std::string message = error_of(path);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
    EXPECT_NE(message.find("cannot read '" + path + "': corrupt EXR header: attribute '"), std::string::npos) << message;
    EXPECT_NE(message.find(" bytes, the file has "), std::string::npos) << message;
  }

  // A forged header: one string attribute claiming 2 GiB.
  const std::string dir = test::scratch_dir("exr_header");
  std::string bytes("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
  bytes += std::string("comments\0string\0", 16) + std::string("\xff\xff\xff\x7f", 4) + "short";
  test::write_bytes(dir + "/forged.exr", bytes);
  EXPECT_NE(error_of(dir + "/forged.exr").find("attribute 'comments' claims 2147483647 bytes, the file has 5 after it"),
            std::string::npos)
      << error_of(dir + "/forged.exr");

  // A valid file cut inside its header.
  write_exr(dir + "/cut.exr", ramp(8, 8, 3));
  const std::string whole = test::read_bytes(dir + "/cut.exr");
  test::write_bytes(dir + "/cut.exr", whole.substr(0, 60));
  EXPECT_NE(error_of(dir + "/cut.exr").find("cannot read '" + dir + "/cut.exr': corrupt EXR header"), std::string::npos)
      << error_of(dir + "/cut.exr");
}

TEST(ExrHeader, AHugeDataWindowIsRefusedByTheMemoryLimitBeforeOpening) {
  const std::string dir = test::scratch_dir("exr_header");
  write_exr(dir + "/small.exr", ramp(8, 8, 3));
  std::string bytes = test::read_bytes(dir + "/small.exr");
  const std::string key("dataWindow\0box2i\0", 17);
  const size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  // xmax, ymax = 2^30 - 1: a 2^30 × 2^30 image in a 1 KB file.
  const int32_t max = (1 << 30) - 1;
  std::memcpy(&bytes[at + key.size() + 4 + 8], &max, 4);
  std::memcpy(&bytes[at + key.size() + 4 + 12], &max, 4);
  test::write_bytes(dir + "/huge.exr", bytes);
  const std::string message = error_of(dir + "/huge.exr");
  EXPECT_NE(message.find("cannot read '" + dir + "/huge.exr': a 1073741824x1073741824x3 image needs "),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("memory limit"), std::string::npos) << message;
}

}  // namespace
}  // namespace glint
