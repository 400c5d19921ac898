// glint/render/film.h — the image being rendered: per-pixel sample sums, and the pixel
// reconstruction filter as a sampling distribution.
//
// Filtering is done by filter importance sampling (pbrt-v4's FilterSampler, Ernst et al.
// 2006): each camera sample is jittered by an offset drawn from the filter itself and
// weighted 1, so a pixel's value is the plain mean of its samples. Every pixel is then an
// independent estimate of ∫ K(x) L(x) dx (Mitsuba's splatting converges to the same
// image), pixels never share samples — render threads need no locks, and the image is
// bit-identical for any thread count and tile order.
#pragma once

#include <glint/core/math.h>
#include <glint/io/image.h>
#include <glint/scene_io/scene_desc.h>

#include <cstdint>
#include <vector>

namespace glint {

// The pixel filter of an hdrfilm: box (uniform over the pixel), Mitsuba's gaussian (std σ
// pixels, truncated per axis at `radius`) or tent (max(0, 1 − |x|/radius) per axis).
struct PixelFilter {
  FilterType type = FilterType::Gaussian;
  float stddev = 0.5f;
  float radius = 2.0f;

  static PixelFilter from_desc(const SensorDesc& s);
  // An offset from the pixel centre (pixels) with density K(x)/∫K per unit area (pixel²),
  // from u ∈ [0,1)². The gaussian draws Box–Muller pairs, redrawing (from `redraw`, called
  // for fresh uniforms) the rare pair outside the truncation box.
  template <class Redraw>
  glm::vec2 sample(glm::vec2 u, Redraw&& redraw) const {
    if (type == FilterType::Box) return u - 0.5f;
    if (type == FilterType::Tent) return {radius * tent_inverse_cdf(u.x), radius * tent_inverse_cdf(u.y)};
    for (int tries = 0; tries < 64; ++tries) {
      const float r = stddev * std::sqrt(-2.0f * std::log(std::max(1.0f - u.x, 1e-30f)));
      const float phi = 2.0f * kPiF * u.y;
      const glm::vec2 x(r * std::cos(phi), r * std::sin(phi));
      if (std::abs(x.x) <= radius && std::abs(x.y) <= radius) return x;
      u = redraw();
    }
    return glm::vec2(0.0f);
  }

  // The σ of docs/method.md §8's filter split for glint footprints (glint_bsdf.h, PixelSample): the
  // gaussian's; 0 for the other filters, which have no exact split.
  float gaussian_sigma() const { return type == FilterType::Gaussian ? stddev : 0.0f; }

  // Inverse CDF of the unit tent 1 − |x| on [−1, 1].
  static float tent_inverse_cdf(float u) {
    return u < 0.5f ? std::sqrt(2.0f * u) - 1.0f : 1.0f - std::sqrt(std::max(0.0f, 2.0f - 2.0f * u));
  }
};

// A window of the film (the whole film or a --crop), accumulating per-pixel sums in double
// so millions of samples add up exactly enough.
class Film {
 public:
  // Throws glint::Error when peak_bytes(width, height) does not fit the memory limit.
  Film(int x0, int y0, int width, int height);
  // The memory a width × height film takes at its peak (rendered, developed and written).
  static double peak_bytes(int width, int height);
  int x0() const { return m_x0; }
  int y0() const { return m_y0; }
  int width() const { return m_width; }
  int height() const { return m_height; }

  // (x, y) are window coordinates (0 ≤ x < width). Not thread-safe per pixel: one thread
  // owns a pixel at a time (tiles).
  void add(int x, int y, glm::dvec3 sum, uint32_t count) {
    const size_t i = size_t(y) * m_width + x;
    m_sum[i] += sum;
    m_count[i] += count;
  }
  uint32_t count(int x, int y) const { return m_count[size_t(y) * m_width + x]; }
  // The pixel's radiance sum, and setting sum and count at once: the renderer adds each
  // sample to the stored sum in sample order, so a pixel's sum does not depend on how its
  // samples were split into passes (or runs: a resumed render continues the same sums).
  glm::dvec3 sum(int x, int y) const { return m_sum[size_t(y) * m_width + x]; }
  void set(int x, int y, glm::dvec3 sum, uint32_t count) {
    const size_t i = size_t(y) * m_width + x;
    m_sum[i] = sum;
    m_count[i] = count;
  }
  uint32_t min_count() const;
  // RGB mean per pixel (0 where no sample was taken).
  Image develop() const;

 private:
  int m_x0, m_y0, m_width, m_height;
  std::vector<glm::dvec3> m_sum;
  std::vector<uint32_t> m_count;
};

}  // namespace glint
