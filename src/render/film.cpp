// src/render/film.cpp — per-pixel sums to an RGB image.
#include <glint/render/film.h>

#include <glint/core/memory_limit.h>

#include <algorithm>
#include <string>

namespace glint {

PixelFilter PixelFilter::from_desc(const SensorDesc& s) {
  PixelFilter f;
  f.type = s.rfilter;
  f.stddev = static_cast<float>(s.rfilter_stddev);
  f.radius = static_cast<float>(s.rfilter_radius);
  return f;
}

double Film::peak_bytes(int width, int height) {
  // Per pixel: the sums and counts (28 bytes), the developed float image (12), the EXR and
  // PNG writers' buffers: measured 43 bytes at 4096² (docs/results.md "Memory"), with margin.
  constexpr double kPeakBytesPerPixel = 64.0;
  return double(width) * double(height) * kPeakBytesPerPixel;
}

namespace {
size_t checked_pixel_count(int width, int height) {
  ensure_memory_fits(Film::peak_bytes(width, height),
                     "a " + std::to_string(width) + "x" + std::to_string(height) + " film");
  return size_t(width) * size_t(height);
}
}  // namespace

Film::Film(int x0, int y0, int width, int height)
    : m_x0(x0), m_y0(y0), m_width(width), m_height(height),
      m_sum(checked_pixel_count(width, height), glm::dvec3(0.0)), m_count(m_sum.size(), 0) {}

uint32_t Film::min_count() const {
  return m_count.empty() ? 0 : *std::min_element(m_count.begin(), m_count.end());
}

Image Film::develop() const {
  Image img;
  img.width = m_width;
  img.height = m_height;
  img.channels = 3;
  img.pixels.resize(size_t(m_width) * m_height * 3, 0.0f);
  for (size_t i = 0; i < m_count.size(); ++i) {
    if (m_count[i] == 0) continue;
    const glm::dvec3 mean = m_sum[i] / double(m_count[i]);
    for (int c = 0; c < 3; ++c) img.pixels[3 * i + c] = static_cast<float>(mean[c]);
  }
  return img;
}

}  // namespace glint
