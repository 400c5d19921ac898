// The camera samples' random streams: independent between pixels and samples.
#include <glint/transport/sampler.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace glint {
namespace {

// Correlation over (pixel, sample) pairs of dimension `dim` of pixel p and pixel p + offset.
double stream_correlation(int dim, uint64_t offset) {
  double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
  int n = 0;
  for (uint64_t pixel = 1000; pixel < 1100; ++pixel)
    for (uint64_t s = 0; s < 1000; ++s) {
      PathSampler a(1, pixel, s, SamplerType::Independent, 1), b(1, pixel + offset, s, SamplerType::Independent, 1);
      double x = 0, y = 0;
      for (int d = 0; d <= dim; ++d) x = a.next1d(), y = b.next1d();
      sa += x, sb += y, sab += x * y, saa += x * x, sbb += y * y, ++n;
    }
  const double ma = sa / n, mb = sb / n;
  return (sab / n - ma * mb) / std::sqrt((saa / n - ma * ma) * (sbb / n - mb * mb));
}

// Neighbouring pixels (1 apart, and one row apart on a 256-wide film) must not share
// noise: with the state seeded from (seed, sample) alone, PCG32's streams differed only in
// the increment and dimensions 5 and 9 correlated at −0.06 for pixels 256 apart.
TEST(PathSampler, NeighbouringPixelsAreUncorrelated) {
  const double bound = 5.0 / std::sqrt(100.0 * 1000.0);  // 5 standard errors
  for (uint64_t offset : {uint64_t(1), uint64_t(256), uint64_t(1024)})
    for (int dim : {0, 1, 5, 9}) {
      const double c = stream_correlation(dim, offset);
      EXPECT_LT(std::abs(c), bound) << "pixels " << offset << " apart, dimension " << dim << ": " << c;
    }
}

// The first hit's lattice placement (PathSampler::lattice2d): uniform over pixels for any
// one sample index (so every estimate stays unbiased), and within a pixel its samples cover
// the unit square evenly — every one of 16 × 16 cells holds 1 ± 2 of 256 samples, where
// independent uniforms would leave ~95 cells empty.
TEST(PathSampler, LatticePlacementIsUniformAndEvenWithinAPixel) {
  constexpr int kBins = 8, kPixels = 64000;
  for (uint64_t s : {uint64_t(0), uint64_t(7), uint64_t(1000)}) {
    std::vector<int> count(kBins * kBins, 0);
    for (uint64_t pixel = 0; pixel < kPixels; ++pixel) {
      const glm::vec2 u = PathSampler(3, pixel, s, SamplerType::Independent, 1).lattice2d();
      ASSERT_TRUE(u.x >= 0.0f && u.x < 1.0f && u.y >= 0.0f && u.y < 1.0f);
      ++count[int(u.y * kBins) * kBins + int(u.x * kBins)];
    }
    const double expected = double(kPixels) / (kBins * kBins);
    double chi2 = 0.0;
    for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
    EXPECT_LT(chi2, 63.0 + 5.0 * std::sqrt(2.0 * 63.0)) << "sample " << s;  // 63 dof, ~5σ
  }
  for (uint64_t pixel : {uint64_t(5), uint64_t(65535)}) {
    std::vector<int> count(16 * 16, 0);
    for (uint64_t s = 0; s < 256; ++s) {
      const glm::vec2 u = PathSampler(3, pixel, s, SamplerType::Independent, 1).lattice2d();
      ++count[int(u.y * 16) * 16 + int(u.x * 16)];
    }
    EXPECT_LE(*std::max_element(count.begin(), count.end()), 3) << "pixel " << pixel;
  }
}

}  // namespace
}  // namespace glint
