// The normal map's slope histogram and its summed-area table (slope_histogram.h).
#include <glint/ndf/slope_histogram.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace glint {

SlopeHistogram::SlopeHistogram(const NormalMap& map, int bins) : m_bins(std::max(1, bins)) {
  const size_t n = size_t(map.width()) * size_t(map.height());
  const float* sx = map.slopes_x();
  const float* sy = map.slopes_y();
  glm::vec2 lo(sx[0], sy[0]), hi = lo;
  for (size_t i = 0; i < n; ++i) {
    lo = glm::min(lo, glm::vec2(sx[i], sy[i]));
    hi = glm::max(hi, glm::vec2(sx[i], sy[i]));
  }
  // A flat map (or axis) still gets a range: one bin then holds every texel.
  m_lo = glm::dvec2(lo) - 1e-6;
  m_hi = glm::dvec2(hi) + 1e-6;
  std::vector<uint32_t> count(size_t(m_bins) * size_t(m_bins), 0);
  for (size_t i = 0; i < n; ++i) ++count[size_t(bin(sx[i], 0)) + size_t(bin(sy[i], 1)) * size_t(m_bins)];
  m_sat.assign(size_t(m_bins + 1) * size_t(m_bins + 1), 0.0);
  const double inv_n = 1.0 / double(n);
  for (int y = 0; y < m_bins; ++y) {
    double row = 0.0;
    for (int x = 0; x < m_bins; ++x) {
      row += double(count[size_t(y) * size_t(m_bins) + size_t(x)]) * inv_n;
      m_sat[size_t(y + 1) * size_t(m_bins + 1) + size_t(x + 1)] = sat(x + 1, y) + row;
    }
  }
}

int SlopeHistogram::bin(double s, int axis) const {
  const double f = (s - m_lo[axis]) / (m_hi[axis] - m_lo[axis]) * double(m_bins);
  return std::clamp(int(std::floor(f)), 0, m_bins - 1);
}

double SlopeHistogram::mass(glm::dvec2 lo, glm::dvec2 hi) const {
  lo = glm::max(lo, m_lo);
  hi = glm::min(hi, m_hi);
  if (!(lo.x <= hi.x && lo.y <= hi.y)) return 0.0;
  const int x0 = bin(lo.x, 0), x1 = bin(hi.x, 0) + 1, y0 = bin(lo.y, 1), y1 = bin(hi.y, 1) + 1;
  return sat(x1, y1) - sat(x0, y1) - sat(x1, y0) + sat(x0, y0);
}

}  // namespace glint
