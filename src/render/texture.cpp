// src/render/texture.cpp — Mitsuba 3's bitmap texture: sRGB decoding, grey expansion,
// bilinear/nearest filtering and repeat/mirror/clamp wrapping (conventions in texture.h).
#include <glint/core/error.h>
#include <glint/io/image.h>
#include <glint/render/texture.h>

#include <glint/core/srgb.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace glint {

namespace {

// Wraps an integer texel coordinate into [0, n) (Mitsuba 3's FilterBoundaryCondition:
// mirror repeats with period 2n, reflecting the second copy).
int wrap_coord(int64_t i, int n, int mode) {
  switch (mode) {
    case 1: {  // mirror
      const int64_t period = 2 * static_cast<int64_t>(n);
      const int64_t m = wrap_mod(i, period);
      return static_cast<int>(m < n ? m : period - 1 - m);
    }
    case 2:  // clamp
      return static_cast<int>(std::clamp<int64_t>(i, 0, n - 1));
    default:  // repeat
      return static_cast<int>(wrap_mod<int64_t>(i, n));
  }
}

// A continuous texel coordinate made safe for integer conversion (NaN → 0; huge values
// clamped: at |x| ≥ 2^30 float spacing exceeds a texel anyway).
float safe_coord(float x) {
  if (!(x == x)) return 0.0f;
  return std::clamp(x, -1073741824.0f, 1073741824.0f);
}

}  // namespace

BitmapTexture::BitmapTexture(const TextureRef& ref) {
  ImageFileInfo info;
  Image img = read_image(ref.filename, &info);  // throws naming the file
  if (img.width <= 0 || img.height <= 0 || img.channels <= 0)
    throw Error("texture '" + ref.filename + "': empty image");
  if (ref.filter_type == "nearest") m_nearest = true;
  else if (ref.filter_type == "bilinear") m_nearest = false;
  else throw Error("texture '" + ref.filename + "': unknown filter_type '" + ref.filter_type + "'");
  if (ref.wrap_mode == "repeat") m_wrap = 0;
  else if (ref.wrap_mode == "mirror") m_wrap = 1;
  else if (ref.wrap_mode == "clamp") m_wrap = 2;
  else throw Error("texture '" + ref.filename + "': unknown wrap_mode '" + ref.wrap_mode + "'");

  m_width = img.width;
  m_height = img.height;
  // One channel as grey: r, g, b of a colour image (of a grey one: its grey), a its alpha
  // (the last of 2 or 4 channels; never sRGB-decoded).
  int channel = -1;
  if (ref.channel == "a") {
    if (img.channels != 2 && img.channels != 4)
      throw Error("texture '" + ref.filename + "': channel 'a' asked, but the image has no alpha (" +
                  std::to_string(img.channels) + " channels)");
    channel = img.channels - 1;
  } else if (ref.channel == "r" || ref.channel == "g" || ref.channel == "b") {
    channel = img.channels >= 3 ? int(ref.channel == "g") + 2 * int(ref.channel == "b") : 0;
  } else if (!ref.channel.empty()) {
    throw Error("texture '" + ref.filename + "': unknown channel '" + ref.channel + "' (r, g, b or a)");
  }
  // Integer files are sRGB-encoded unless raw; float files are linear (texture.h).
  const bool decode = !ref.raw && !info.is_float && ref.channel != "a";
  const int colour_channels = img.channels >= 3 ? 3 : 1;  // 1–2 channels: grey (+ alpha)
  m_texels.resize(static_cast<size_t>(m_width) * static_cast<size_t>(m_height));
  glm::dvec3 sum(0.0);
  for (int y = 0; y < m_height; ++y) {
    for (int x = 0; x < m_width; ++x) {
      glm::vec3 c;
      for (int k = 0; k < 3; ++k) {
        const float v = img.at(x, y, channel >= 0 ? channel : colour_channels == 3 ? k : 0);
        if (!std::isfinite(v))
          throw Error("texture '" + ref.filename + "': non-finite value at texel (" +
                      std::to_string(x) + ", " + std::to_string(y) + ")");
        c[k] = decode ? static_cast<float>(srgb_to_linear(v)) : v;
      }
      m_texels[static_cast<size_t>(y) * static_cast<size_t>(m_width) + static_cast<size_t>(x)] = c;
      sum += glm::dvec3(c);
    }
  }
  m_mean = glm::vec3(sum / (static_cast<double>(m_width) * static_cast<double>(m_height)));
}

glm::vec3 BitmapTexture::texel(int x, int y) const {
  const int wx = wrap_coord(x, m_width, m_wrap);
  const int wy = wrap_coord(y, m_height, m_wrap);
  return m_texels[static_cast<size_t>(wy) * static_cast<size_t>(m_width) + static_cast<size_t>(wx)];
}

glm::vec3 BitmapTexture::eval(glm::vec2 uv) const {
  const float fw = static_cast<float>(m_width), fh = static_cast<float>(m_height);
  if (m_nearest) {
    const float x = std::floor(safe_coord(uv.x * fw));
    const float y = std::floor(safe_coord(uv.y * fh));
    return texel(static_cast<int>(x), static_cast<int>(y));
  }
  // Texel centres at (x + 0.5) / W: shift by half a texel, interpolate the 2×2 around.
  const float x = safe_coord(uv.x * fw - 0.5f), y = safe_coord(uv.y * fh - 0.5f);
  const float x0 = std::floor(x), y0 = std::floor(y);
  const float fx = x - x0, fy = y - y0;
  const int ix = static_cast<int>(x0), iy = static_cast<int>(y0);
  const glm::vec3 a = texel(ix, iy), b = texel(ix + 1, iy);
  const glm::vec3 c = texel(ix, iy + 1), d = texel(ix + 1, iy + 1);
  return (a * (1.0f - fx) + b * fx) * (1.0f - fy) + (c * (1.0f - fx) + d * fx) * fy;
}

glm::vec2 BitmapTexture::luminance_gradient(glm::vec2 uv) const {
  if (m_nearest) return glm::vec2(0.0f);
  const float fw = static_cast<float>(m_width), fh = static_cast<float>(m_height);
  const float x = safe_coord(uv.x * fw - 0.5f), y = safe_coord(uv.y * fh - 0.5f);
  const float x0 = std::floor(x), y0 = std::floor(y);
  const float fx = x - x0, fy = y - y0;
  const int ix = static_cast<int>(x0), iy = static_cast<int>(y0);
  const auto lum = [&](int tx, int ty) {
    const glm::vec3 c = texel(tx, ty);
    return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
  };
  const float a = lum(ix, iy), b = lum(ix + 1, iy), c = lum(ix, iy + 1), d = lum(ix + 1, iy + 1);
  // The derivatives of (a (1 − fx) + b fx)(1 − fy) + (c (1 − fx) + d fx) fy, times texels per uv.
  return glm::vec2(((b - a) * (1.0f - fy) + (d - c) * fy) * fw, ((c - a) * (1.0f - fx) + (d - b) * fx) * fh);
}

}  // namespace glint
