// Image I/O: EXR and PNG round trips, metadata, atomic writes, reader errors.
#include <glint/core/error.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>

#include "support/scratch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string scratch_dir() { return test::scratch_dir("image"); }

size_t file_count(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

Image ramp(int w, int h, int channels) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = channels;
  im.pixels.resize(size_t(w) * h * channels);
  for (size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = float(i % 255) / 255.0f;
  return im;
}

// Expects fn() to throw glint::Error whose message contains every string in `parts`.
template <class F>
void expect_error(F fn, std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "no glint::Error thrown";
  } catch (const Error& e) {
    for (const std::string& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message '" << e.what() << "' lacks '" << p << "'";
  }
}

TEST(ImageIo, ExrFloatRoundTripWithMetadata) {
  const std::string dir = scratch_dir();
  Image im = ramp(7, 5, 3);
  im.at(1, 2, 0) = -3.5f;
  im.at(6, 4, 2) = 12345.678f;
  im.at(0, 0, 1) = 1e-20f;
  const std::string path = dir + "/a.exr";
  write_exr(path, im, {{"glint:spec", "scratches:7:seed=1"}, {"comment", "hello world"}});

  ImageFileInfo info;
  Image back = read_image(path, &info);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  ASSERT_EQ(back.channels, 3);
  EXPECT_EQ(back.pixels, im.pixels);  // 32-bit float: bit exact
  EXPECT_TRUE(info.is_float);
  EXPECT_EQ(info.bits_per_channel, 32);
  EXPECT_EQ(info.format, "openexr");
  EXPECT_EQ(info.metadata["glint:spec"], "scratches:7:seed=1");
  EXPECT_EQ(info.metadata["comment"], "hello world");
  EXPECT_EQ(info.metadata["compression"], "zip");
  EXPECT_EQ(file_count(dir), 1u);  // no temporary left behind
}

TEST(ImageIo, ExrHalfAndChannelCounts) {
  const std::string dir = scratch_dir();
  for (int channels = 1; channels <= 4; ++channels) {
    Image im = ramp(4, 3, channels);  // k/255 is not exact in half
    const std::string path = dir + "/c" + std::to_string(channels) + ".exr";
    write_exr(path, im, {}, /*half=*/true);
    ImageFileInfo info;
    Image back = read_image(path, &info);
    ASSERT_EQ(back.channels, channels);
    EXPECT_EQ(info.bits_per_channel, 16);
    for (size_t i = 0; i < im.pixels.size(); ++i)
      EXPECT_NEAR(back.pixels[i], im.pixels[i], 1e-3) << channels << " channels, value " << i;
  }
}

TEST(ImageIo, ExrRowsMatchesWholeImage) {
  const std::string dir = scratch_dir();
  const int w = 300, h = 123;  // strips of whole 16-line blocks plus a partial one
  Image im = ramp(w, h, 3);
  write_exr(dir + "/whole.exr", im);
  int calls = 0;
  write_exr_rows(
      dir + "/rows.exr", w, h, 3,
      [&](int y0, int y1, float* rows) {
        ++calls;
        std::copy(im.pixels.begin() + ptrdiff_t(y0) * w * 3,
                  im.pixels.begin() + ptrdiff_t(y1) * w * 3, rows);
      },
      {{"k", "v"}}, 16);
  EXPECT_EQ(calls, 8);  // 7 full strips and a partial one
  ImageFileInfo info;
  EXPECT_EQ(read_image(dir + "/rows.exr", &info).pixels, im.pixels);
  EXPECT_EQ(info.metadata["k"], "v");
  write_exr_rows(dir + "/auto.exr", w, h, 3, [&](int y0, int y1, float* rows) {
    std::copy(im.pixels.begin() + ptrdiff_t(y0) * w * 3, im.pixels.begin() + ptrdiff_t(y1) * w * 3,
              rows);
  });
  EXPECT_EQ(read_image(dir + "/auto.exr").pixels, im.pixels);
}

TEST(ImageIo, PngRawRoundTripIsExact) {
  const std::string dir = scratch_dir();
  for (int channels = 1; channels <= 4; ++channels) {
    Image im = ramp(9, 4, channels);
    const std::string path = dir + "/raw" + std::to_string(channels) + ".png";
    write_png_raw(path, im);
    ImageFileInfo info;
    Image back = read_image(path, &info);
    ASSERT_EQ(back.channels, channels);
    EXPECT_EQ(info.format, "png");
    EXPECT_EQ(info.bits_per_channel, 8);
    EXPECT_FALSE(info.is_float);
    for (size_t i = 0; i < im.pixels.size(); ++i) EXPECT_FLOAT_EQ(back.pixels[i], im.pixels[i]);
  }
}

TEST(ImageIo, PngPreviewAppliesExposureAndSrgb) {
  const std::string dir = scratch_dir();
  Image im;
  im.width = 6;
  im.height = 1;
  im.channels = 4;
  im.pixels.resize(24);
  // 0, 1, 0.5 (sRGB 0.7354 -> 188), 0.0031308 (linear segment: 0.04045 -> 10), over 1, NaN.
  const float v[6] = {0.0f, 1.0f, 0.5f, 0.0031308f, 7.0f, std::nanf("")};
  for (int x = 0; x < 6; ++x) {
    for (int c = 0; c < 3; ++c) im.at(x, 0, c) = v[x] * 0.5f;  // exposure +1 doubles
    im.at(x, 0, 3) = 0.0f;                                     // alpha: dropped
  }
  write_png_preview(dir + "/p.png", im, 1.0f);
  Image back = read_image(dir + "/p.png");
  ASSERT_EQ(back.channels, 3);
  const int expected[6] = {0, 255, 188, 10, 255, 0};
  for (int x = 0; x < 6; ++x)
    EXPECT_EQ(int(std::lround(back.at(x, 0, 1) * 255)), expected[x]) << "x = " << x;

  Image grey = ramp(3, 2, 1);
  write_png_preview(dir + "/g.png", grey);
  EXPECT_EQ(read_image(dir + "/g.png").channels, 1);
}

TEST(ImageIo, WritersCreateParentDirectoriesAndReplaceAtomically) {
  const std::string dir = scratch_dir();
  const std::string path = dir + "/a/b/c.exr";
  write_exr(path, ramp(2, 2, 3));
  write_exr(path, ramp(3, 3, 3));  // replaces
  EXPECT_EQ(read_image(path).width, 3);
  write_png_raw(dir + "/d/e.png", ramp(2, 2, 3));
  EXPECT_EQ(file_count(dir), 2u);
}

TEST(ImageIo, FailedWritesLeaveNoFile) {
  const std::string dir = scratch_dir();
  // A parent "directory" that is a regular file cannot be created.
  std::ofstream(dir + "/file") << "x";
  const std::string under_file = dir + "/file/sub/x.exr";
  expect_error([&] { write_exr(under_file, ramp(2, 2, 3)); }, {under_file, "cannot write"});
  expect_error([&] { write_png_raw(dir + "/file/x.png", ramp(2, 2, 3)); }, {"x.png"});
  expect_error([&] { write_png_preview(dir + "/file/y.png", ramp(2, 2, 3)); }, {"y.png"});
  expect_error([&] { write_exr("/proc/glint-test/x.exr", ramp(2, 2, 3)); }, {"/proc/glint-test/x.exr"});
  // A failure after the temporary file exists (the row producer throws mid-file).
  expect_error(
      [&] {
        write_exr_rows(
            dir + "/late.exr", 64, 64, 3,
            [](int y0, int, float* rows) {
              if (y0 >= 32) throw Error("producer failed");
              std::fill(rows, rows + 16 * 64 * 3, 0.5f);
            },
            {}, 16);
      },
      {"late.exr", "producer failed"});
  // OpenEXR rejects these attribute names.
  expect_error([&] { write_exr(dir + "/m.exr", ramp(2, 2, 3), {{"", "v"}}); }, {"m.exr"});
  expect_error([&] { write_exr(dir + "/n.exr", ramp(2, 2, 3), {{"channels", "v"}}); },
               {"n.exr", "channels"});
  // Inconsistent images.
  Image bad = ramp(2, 2, 3);
  bad.pixels.pop_back();
  expect_error([&] { write_exr(dir + "/o.exr", bad); }, {"o.exr", "pixel buffer"});
  expect_error([&] { write_png_raw(dir + "/q.png", Image{}); }, {"q.png", "empty"});
  expect_error([&] { write_exr(dir + "/r.exr", ramp(2, 2, 5)); }, {"r.exr", "5 channels"});
  EXPECT_EQ(file_count(dir), 1u);  // only "file"
}

TEST(ImageIo, ReaderErrorsNameTheFile) {
  const std::string dir = scratch_dir();
  const std::string missing = dir + "/missing.png";
  expect_error([&] { read_image(missing); }, {"cannot open", missing});

  const std::string garbage = dir + "/garbage.png";
  std::ofstream(garbage, std::ios::binary) << "this is not a PNG file at all, just text";
  expect_error([&] { read_image(garbage); }, {garbage});

  // A valid header with the pixel data cut off.
  const std::string truncated = dir + "/truncated.png";
  Image noise = ramp(64, 64, 3);
  for (size_t i = 0; i < noise.pixels.size(); ++i) noise.pixels[i] = float((i * 7919) % 256) / 255;
  write_png_raw(truncated, noise);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  expect_error([&] { read_image(truncated); }, {truncated});

  expect_error([&] { read_image(dir); }, {dir});
}

}  // namespace
}  // namespace glint
