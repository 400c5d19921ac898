// glint/ndf/slope_histogram.h — how a normal map's texel slopes are spread over slope space:
// a 2D histogram with a summed-area table, so the fraction of texels whose slope lies in any
// box is four reads. The renderer uses it to predict, before a query, how many of a
// footprint's cells a half-vector slope will find (glint_bsdf.h, the pixel footprint's
// lattice density) — a prediction from the whole map, the same for every query, never
// from the lattice the query then draws.
#pragma once

#include <glint/core/math.h>
#include <glint/ndf/normal_map.h>

#include <vector>

namespace glint {

class SlopeHistogram {
 public:
  static constexpr int kDefaultBins = 256;  // per axis, over the map's slope range
  explicit SlopeHistogram(const NormalMap& map, int bins = kDefaultBins);

  // The fraction of texels (vertex slopes) in the bins the box [lo, hi] overlaps: at least
  // the fraction whose slope lies inside the box, at most that of the box grown by one
  // bin on every side. 0 for an empty box or one outside the map's range.
  double mass(glm::dvec2 lo, glm::dvec2 hi) const;
  glm::dvec2 range_lo() const { return m_lo; }
  glm::dvec2 range_hi() const { return m_hi; }
  glm::dvec2 bin_size() const { return (m_hi - m_lo) / double(m_bins); }

 private:
  // Inclusive bin index of slope s along an axis, clamped to [0, bins − 1].
  int bin(double s, int axis) const;
  double sat(int x, int y) const { return m_sat[size_t(y) * size_t(m_bins + 1) + size_t(x)]; }

  int m_bins;
  glm::dvec2 m_lo{0.0}, m_hi{0.0};
  // m_sat[(y) (bins+1) + x] = fraction of texels in bins [0, x) × [0, y).
  std::vector<double> m_sat;
};

}  // namespace glint
