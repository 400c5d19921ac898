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

// The first hit's lattice placement and light point (PathSampler::lattice2d, light2d):
// uniform over pixels for any one sample index, each pair and the two jointly (4D; so every
// estimate stays unbiased), and within a pixel its samples cover the unit square evenly —
// every one of 16 × 16 cells holds 1 ± 2 of 256 samples, where independent uniforms would
// leave ~95 cells empty — and the 4D cube too (4⁴ cells of 256 samples: at most 4 in one,
// where two shifted copies of one 2D sequence put 13 into one and filled only 56).
struct FirstHitPoint {
  glm::vec2 lattice, light;
};
FirstHitPoint first_hit_point(uint64_t pixel, uint64_t s) {
  const PathSampler p(3, pixel, s, SamplerType::Independent, 1);
  return {p.lattice2d(), p.light2d()};
}
int cell4(const FirstHitPoint& q, int bins) {
  auto b = [&](float u) { return std::min(int(u * float(bins)), bins - 1); };
  return ((b(q.lattice.x) * bins + b(q.lattice.y)) * bins + b(q.light.x)) * bins + b(q.light.y);
}

TEST(PathSampler, FirstHitPointsAreUniformOverPixels) {
  constexpr int kPixels = 64000;
  for (uint64_t s : {uint64_t(0), uint64_t(7), uint64_t(1000)}) {
    std::vector<int> count(256, 0);
    for (uint64_t pixel = 0; pixel < kPixels; ++pixel) {
      const FirstHitPoint q = first_hit_point(pixel, s);
      for (float u : {q.lattice.x, q.lattice.y, q.light.x, q.light.y}) ASSERT_TRUE(u >= 0.0f && u < 1.0f);
      ++count[cell4(q, 4)];
    }
    const double expected = double(kPixels) / 256.0;
    double chi2 = 0.0;
    for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
    EXPECT_LT(chi2, 255.0 + 5.0 * std::sqrt(2.0 * 255.0)) << "sample " << s;  // 255 dof, ~5σ
  }
}

TEST(PathSampler, FirstHitPointsAreEvenWithinAPixel) {
  for (uint64_t pixel : {uint64_t(5), uint64_t(65535)}) {
    std::vector<int> lattice(256, 0), light(256, 0), joint(256, 0);
    for (uint64_t s = 0; s < 256; ++s) {
      const FirstHitPoint q = first_hit_point(pixel, s);
      ++lattice[int(q.lattice.y * 16) * 16 + int(q.lattice.x * 16)];
      ++light[int(q.light.y * 16) * 16 + int(q.light.x * 16)];
      ++joint[cell4(q, 4)];
    }
    EXPECT_LE(*std::max_element(lattice.begin(), lattice.end()), 3) << "pixel " << pixel;
    EXPECT_LE(*std::max_element(light.begin(), light.end()), 3) << "pixel " << pixel;
    EXPECT_LE(*std::max_element(joint.begin(), joint.end()), 4) << "pixel " << pixel;
  }
}

}  // namespace
}  // namespace glint
