// tests/render/test_texture.cpp — BitmapTexture: texel centres, bilinear weights, wrap
// modes, sRGB decoding, grey expansion, errors; TextureCache sharing.
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include <glint/render/material.h>
#include <glint/render/texture.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "support/expect_vec.h"
#include "support/scratch.h"

namespace glint {
namespace {

// W×H image with texel (x, y) = (x, y, x + 10 y) scaled by 0.1 (all distinct).
Image ramp(int w, int h, int channels = 3) {
  Image img;
  img.width = w;
  img.height = h;
  img.channels = channels;
  img.pixels.assign(static_cast<size_t>(w * h * channels), 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c)
        img.at(x, y, c) = 0.1f * (c == 0 ? float(x) : c == 1 ? float(y) : float(x + 10 * y)) + 0.01f * float(c);
  return img;
}

glm::vec3 rgb_of(const Image& img, int x, int y) { return {img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)}; }

TextureRef ref_of(const std::string& path, const std::string& filter = "bilinear",
                  const std::string& wrap = "repeat", bool raw = false) {
  TextureRef r;
  r.filename = path;
  r.filter_type = filter;
  r.wrap_mode = wrap;
  r.raw = raw;
  return r;
}

using test::expect_vec;

float srgb_eotf(double c) {
  return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

TEST(Texture, TexelCentresAreExact) {
  const std::string dir = test::scratch_dir("texture");
  const Image img = ramp(4, 2);
  write_exr(dir + "/r.exr", img);
  for (const char* filter : {"bilinear", "nearest"}) {
    const BitmapTexture t(ref_of(dir + "/r.exr", filter));
    EXPECT_EQ(t.width(), 4);
    EXPECT_EQ(t.height(), 2);
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 4; ++x) {
        const glm::vec2 uv((float(x) + 0.5f) / 4.0f, (float(y) + 0.5f) / 2.0f);
        EXPECT_EQ(t.eval(uv), rgb_of(img, x, y)) << filter << " texel " << x << "," << y;
      }
  }
}

TEST(Texture, BilinearMidpointsAndNearestCells) {
  const std::string dir = test::scratch_dir("texture");
  const Image img = ramp(4, 2);
  write_exr(dir + "/r.exr", img);
  const BitmapTexture bl(ref_of(dir + "/r.exr"));
  // Between texels 1 and 2 of row 0 (u = 2/4), at the row's centre.
  expect_vec(bl.eval({0.5f, 0.25f}), 0.5f * (rgb_of(img, 1, 0) + rgb_of(img, 2, 0)));
  // The middle of four texels (1..2, 0..1).
  expect_vec(bl.eval({0.5f, 0.5f}), 0.25f * (rgb_of(img, 1, 0) + rgb_of(img, 2, 0) + rgb_of(img, 1, 1) +
                                             rgb_of(img, 2, 1)));
  // A quarter of the way from texel 0 to texel 1.
  expect_vec(bl.eval({(0.5f + 0.25f) / 4.0f, 0.25f}), 0.75f * rgb_of(img, 0, 0) + 0.25f * rgb_of(img, 1, 0));
  // Nearest: the whole cell [x/W, (x+1)/W) maps to texel x.
  const BitmapTexture nn(ref_of(dir + "/r.exr", "nearest"));
  EXPECT_EQ(nn.eval({0.26f, 0.9f}), rgb_of(img, 1, 1));
  EXPECT_EQ(nn.eval({0.0f, 0.0f}), rgb_of(img, 0, 0));
  EXPECT_EQ(nn.eval({0.499f, 0.49f}), rgb_of(img, 1, 0));
}

TEST(Texture, WrapModes) {
  const std::string dir = test::scratch_dir("texture");
  const Image img = ramp(4, 2);
  write_exr(dir + "/r.exr", img);
  const float v = 0.25f;  // row 0 centre
  auto at = [&](int x) { return rgb_of(img, x, 0); };
  {
    const BitmapTexture n(ref_of(dir + "/r.exr", "nearest", "repeat"));
    EXPECT_EQ(n.eval({-0.1f, v}), at(3));
    EXPECT_EQ(n.eval({-0.4f, v}), at(2));
    EXPECT_EQ(n.eval({1.1f, v}), at(0));
    EXPECT_EQ(n.eval({7.6f, v}), at(2));
    const BitmapTexture b(ref_of(dir + "/r.exr", "bilinear", "repeat"));
    expect_vec(b.eval({0.0f, v}), 0.5f * (at(3) + at(0)));  // across the seam
  }
  {
    const BitmapTexture n(ref_of(dir + "/r.exr", "nearest", "mirror"));
    EXPECT_EQ(n.eval({-0.1f, v}), at(0));
    EXPECT_EQ(n.eval({-0.4f, v}), at(1));
    EXPECT_EQ(n.eval({1.1f, v}), at(3));
    EXPECT_EQ(n.eval({1.4f, v}), at(2));
    EXPECT_EQ(n.eval({2.1f, v}), at(0));  // period 2
    const BitmapTexture b(ref_of(dir + "/r.exr", "bilinear", "mirror"));
    expect_vec(b.eval({0.0f, v}), at(0));
    expect_vec(b.eval({1.0f, v}), at(3));
  }
  {
    const BitmapTexture n(ref_of(dir + "/r.exr", "nearest", "clamp"));
    EXPECT_EQ(n.eval({-3.0f, v}), at(0));
    EXPECT_EQ(n.eval({5.0f, v}), at(3));
    EXPECT_EQ(n.eval({0.3f, -2.0f}), rgb_of(img, 1, 0));
    EXPECT_EQ(n.eval({0.3f, 2.0f}), rgb_of(img, 1, 1));
    const BitmapTexture b(ref_of(dir + "/r.exr", "bilinear", "clamp"));
    expect_vec(b.eval({0.0f, v}), at(0));
    expect_vec(b.eval({1.0f, v}), at(3));
  }
  // Non-finite and huge uv stay inside the image (no UB, a finite texel).
  const BitmapTexture b(ref_of(dir + "/r.exr"));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (glm::vec2 uv : {glm::vec2(nan, 0.3f), glm::vec2(1e30f, -1e30f), glm::vec2(std::numeric_limits<float>::infinity())}) {
    const glm::vec3 c = b.eval(uv);
    EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
  }
}

TEST(Texture, SrgbDecodingOf8BitPngUnlessRaw) {
  const std::string dir = test::scratch_dir("texture");
  Image img;
  img.width = 2;
  img.height = 1;
  img.channels = 3;
  img.pixels = {0.5f, 0.02f, 1.0f, 0.0f, 0.2f, 0.8f};
  write_png_raw(dir + "/c.png", img);
  const BitmapTexture srgb(ref_of(dir + "/c.png", "nearest"));
  const BitmapTexture raw(ref_of(dir + "/c.png", "nearest", "repeat", true));
  for (int x = 0; x < 2; ++x) {
    const glm::vec2 uv((float(x) + 0.5f) / 2.0f, 0.5f);
    for (int c = 0; c < 3; ++c) {
      const double stored = std::round(img.at(x, 0, c) * 255.0) / 255.0;  // 8-bit quantised
      EXPECT_NEAR(raw.eval(uv)[c], stored, 1e-6);
      EXPECT_NEAR(srgb.eval(uv)[c], srgb_eotf(stored), 1e-6);
    }
  }
  EXPECT_NEAR(srgb.eval({0.25f, 0.5f}).x, 0.2158605f, 1e-6f);  // 128/255 decoded
  // Float files are linear already: raw or not, the values are kept.
  write_exr(dir + "/c.exr", img);
  expect_vec(BitmapTexture(ref_of(dir + "/c.exr", "nearest")).eval({0.25f, 0.5f}), {0.5f, 0.02f, 1.0f});
}

TEST(Texture, GreyExpansionAndAlphaDropped) {
  const std::string dir = test::scratch_dir("texture");
  Image y = ramp(2, 2, 1);
  write_exr(dir + "/y.exr", y);
  Image ya = ramp(2, 2, 2);
  write_exr(dir + "/ya.exr", ya);
  Image rgba = ramp(2, 2, 4);
  write_exr(dir + "/rgba.exr", rgba);
  const BitmapTexture ty(ref_of(dir + "/y.exr", "nearest")), tya(ref_of(dir + "/ya.exr", "nearest")),
      trgba(ref_of(dir + "/rgba.exr", "nearest"));
  for (int py = 0; py < 2; ++py)
    for (int px = 0; px < 2; ++px) {
      const glm::vec2 uv((float(px) + 0.5f) / 2.0f, (float(py) + 0.5f) / 2.0f);
      EXPECT_EQ(ty.eval(uv), glm::vec3(y.at(px, py, 0)));
      EXPECT_EQ(tya.eval(uv), glm::vec3(ya.at(px, py, 0)));
      EXPECT_EQ(trgba.eval(uv), rgb_of(rgba, px, py));
    }
  // Grey 8-bit PNGs are sRGB-decoded too.
  Image g;
  g.width = g.height = 1;
  g.channels = 1;
  g.pixels = {0.6f};
  write_png_raw(dir + "/g.png", g);
  expect_vec(BitmapTexture(ref_of(dir + "/g.png")).eval({0.5f, 0.5f}), glm::vec3(srgb_eotf(153.0 / 255.0)));
}

float luminance(glm::vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// The bilinear interpolant is smooth inside each cell of four texel centres: there the
// gradient is its central difference (double-width steps stay inside the cell).
TEST(Texture, LuminanceGradientIsTheBilinearInterpolantsDerivative) {
  const std::string dir = test::scratch_dir("texture");
  write_exr(dir + "/r.exr", ramp(5, 4));
  for (const char* wrap : {"repeat", "mirror", "clamp"}) {
    const BitmapTexture tex(ref_of(dir + "/r.exr", "bilinear", wrap));
    for (int k = 0; k < 60; ++k) {
      // Cell (cx, cy) spans texel centres cx + 0.5 .. cx + 1.5 (in texels), some past the edges.
      const float cx = float(k % 7) - 1.0f, cy = float(k / 7 % 6) - 1.0f;
      const float fx = 0.2f + 0.6f * float((k * 37) % 11) / 10.0f, fy = 0.2f + 0.6f * float((k * 53) % 13) / 12.0f;
      const glm::vec2 uv((cx + 0.5f + fx) / 5.0f, (cy + 0.5f + fy) / 4.0f);
      const float h = 1e-3f;
      const glm::vec2 fd((luminance(tex.eval(uv + glm::vec2(h, 0))) - luminance(tex.eval(uv - glm::vec2(h, 0)))) / (2 * h),
                         (luminance(tex.eval(uv + glm::vec2(0, h))) - luminance(tex.eval(uv - glm::vec2(0, h)))) / (2 * h));
      expect_vec(tex.luminance_gradient(uv), fd, 2e-2f);
    }
  }
  EXPECT_EQ(BitmapTexture(ref_of(dir + "/r.exr", "nearest")).luminance_gradient({0.3f, 0.3f}), glm::vec2(0.0f));
  // Through to_uv, by the chain rule: the gradient of eval(uv) itself.
  ColorTexture c;
  c.bitmap = std::make_shared<const BitmapTexture>(ref_of(dir + "/r.exr"));
  c.has_to_uv = true;
  c.to_uv = glm::mat4(1.0f);
  c.to_uv[0][0] = 0.7f, c.to_uv[0][1] = 0.2f, c.to_uv[1][0] = -0.3f, c.to_uv[1][1] = 1.1f, c.to_uv[3][0] = 0.05f;
  const glm::vec2 uv(0.43f, 0.37f);
  const float h = 1e-3f;
  const glm::vec2 fd((luminance(c.eval(uv + glm::vec2(h, 0))) - luminance(c.eval(uv - glm::vec2(h, 0)))) / (2 * h),
                     (luminance(c.eval(uv + glm::vec2(0, h))) - luminance(c.eval(uv - glm::vec2(0, h)))) / (2 * h));
  expect_vec(c.luminance_gradient(uv), fd, 2e-2f);
  ColorTexture constant;
  EXPECT_EQ(constant.luminance_gradient(uv), glm::vec2(0.0f));
}

// `channel`: one channel of the file as grey; alpha never sRGB-decoded.
TEST(Texture, OneChannelAsGrey) {
  const std::string dir = test::scratch_dir("texture");
  Image rgba{1, 1, 4, {0.2f, 0.4f, 0.6f, 0.5f}};
  write_exr(dir + "/c.exr", rgba);
  for (const auto& [channel, value] : {std::pair<const char*, float>{"r", 0.2f}, {"g", 0.4f}, {"b", 0.6f}, {"a", 0.5f}}) {
    TextureRef r = ref_of(dir + "/c.exr");
    r.channel = channel;
    expect_vec(BitmapTexture(r).eval({0.5f, 0.5f}), glm::vec3(value), 1e-6f);
  }
  write_png_raw(dir + "/a.png", rgba);
  TextureRef a = ref_of(dir + "/a.png");
  a.channel = "a";
  EXPECT_NEAR(BitmapTexture(a).eval({0.5f, 0.5f}).x, 128.0f / 255.0f, 1e-6f);  // as stored
  Image rgb{1, 1, 3, {0.2f, 0.4f, 0.6f}};
  write_exr(dir + "/rgb.exr", rgb);
  TextureRef none = ref_of(dir + "/rgb.exr");
  none.channel = "a";
  EXPECT_CONTAINS(test::error_of([&] { BitmapTexture t(none); }), "channel 'a' asked, but the image has no alpha (3 channels)");
}

TEST(Texture, Mean) {
  const std::string dir = test::scratch_dir("texture");
  const Image img = ramp(4, 2);
  write_exr(dir + "/r.exr", img);
  glm::dvec3 sum(0.0);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) sum += glm::dvec3(rgb_of(img, x, y));
  expect_vec(BitmapTexture(ref_of(dir + "/r.exr")).mean(), glm::vec3(sum / 8.0));
}

TEST(Texture, ErrorsNameTheFile) {
  const std::string dir = test::scratch_dir("texture");
  const std::string missing = dir + "/missing.exr";
  EXPECT_CONTAINS(test::error_of([&] { BitmapTexture t(ref_of(missing)); }), missing);
  Image img = ramp(2, 2);
  img.at(1, 1, 2) = std::numeric_limits<float>::quiet_NaN();
  write_exr(dir + "/nan.exr", img);
  const std::string msg = test::error_of([&] { BitmapTexture t(ref_of(dir + "/nan.exr")); });
  EXPECT_CONTAINS(msg, dir + "/nan.exr");
  EXPECT_CONTAINS(msg, "(1, 1)");
  img.at(1, 1, 2) = std::numeric_limits<float>::infinity();
  write_exr(dir + "/inf.exr", img);
  EXPECT_CONTAINS(test::error_of([&] { BitmapTexture t(ref_of(dir + "/inf.exr")); }), dir + "/inf.exr");
}

TEST(Texture, CacheSharesSameFileAndOptions) {
  const std::string dir = test::scratch_dir("texture");
  write_exr(dir + "/r.exr", ramp(2, 2));
  TextureCache cache;
  auto a = cache.get(ref_of(dir + "/r.exr"));
  auto b = cache.get(ref_of(dir + "/r.exr"));
  auto c = cache.get(ref_of(dir + "/r.exr", "nearest"));
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  ColorTexture ct;
  ct.bitmap = a;
  EXPECT_EQ(ct.eval({0.25f, 0.25f}), a->eval({0.25f, 0.25f}));
}

}  // namespace
}  // namespace glint
