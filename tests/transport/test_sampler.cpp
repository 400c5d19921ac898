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

// ---- LowDiscrepancy (ldsampler / paddedsobol) ------------------------------------------------

// Dimension pair `pair` (the pair-th next2d call; pixel2d is one) of sample s of a pixel.
glm::vec2 ld_pair(uint64_t seed, uint64_t pixel, uint64_t s, int pair) {
  PathSampler q(seed, pixel, s, SamplerType::LowDiscrepancy, 64);
  glm::vec2 u(0.0f);
  for (int k = 0; k <= pair; ++k) u = k == 0 ? q.pixel2d() : q.next2d();
  return u;
}

// Over a pixel's first 2^k samples every dimension pair is a (0, 2)-net: each elementary
// interval of area 2^−k (2^a × 2^b cells, a + b = k) holds exactly one point; and each 1D
// dimension puts one point in each of 2^k strata.
TEST(PathSampler, LowDiscrepancyPairsAreNetsOverAPixel) {
  for (uint64_t pixel : {uint64_t(3), uint64_t(77777)})
    for (int pair : {0, 1, 5}) {
      constexpr int k = 6, n = 1 << k;
      std::vector<glm::vec2> pts;
      for (uint64_t s = 0; s < uint64_t(n); ++s) pts.push_back(ld_pair(9, pixel, s, pair));
      for (int a = 0; a <= k; ++a) {
        const int b = k - a;
        std::vector<int> count(size_t(n), 0);
        for (glm::vec2 u : pts) {
          ASSERT_TRUE(u.x >= 0.0f && u.x < 1.0f && u.y >= 0.0f && u.y < 1.0f);
          ++count[size_t(int(u.y * float(1 << b)) * (1 << a) + int(u.x * float(1 << a)))];
        }
        EXPECT_EQ(*std::max_element(count.begin(), count.end()), 1)
            << "pixel " << pixel << ", pair " << pair << ", cells " << (1 << a) << " × " << (1 << b);
      }
    }
  for (int dim : {0, 3}) {
    std::vector<int> count(64, 0);
    for (uint64_t s = 0; s < 64; ++s) {
      PathSampler q(9, 12, s, SamplerType::LowDiscrepancy, 64);
      float u = 0.0f;
      for (int d = 0; d <= dim; ++d) u = q.next1d();
      ++count[size_t(u * 64.0f)];
    }
    EXPECT_EQ(*std::max_element(count.begin(), count.end()), 1) << "1D dimension " << dim;
  }
}

// Across pixels the pairs are uniform (χ² over 16 × 16 cells) for several sample indices, the
// same triple gives the same numbers, and two pairs of one sample are uncorrelated (the
// padding).
TEST(PathSampler, LowDiscrepancyIsUniformDeterministicAndPadded) {
  constexpr int kPixels = 32000;
  for (uint64_t s : {uint64_t(0), uint64_t(5), uint64_t(300)})
    for (int pair : {0, 2}) {
      std::vector<int> count(256, 0);
      for (uint64_t pixel = 0; pixel < kPixels; ++pixel) {
        const glm::vec2 u = ld_pair(4, pixel, s, pair);
        ++count[size_t(int(u.y * 16.0f) * 16 + int(u.x * 16.0f))];
      }
      const double expected = double(kPixels) / 256.0;
      double chi2 = 0.0;
      for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
      EXPECT_LT(chi2, 255.0 + 5.0 * std::sqrt(2.0 * 255.0)) << "sample " << s << ", pair " << pair;
    }
  EXPECT_EQ(ld_pair(4, 10, 3, 2), ld_pair(4, 10, 3, 2));
  EXPECT_NE(ld_pair(4, 10, 3, 2), ld_pair(4, 11, 3, 2));
  EXPECT_NE(ld_pair(4, 10, 3, 2), ld_pair(5, 10, 3, 2));
  double sxy = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0;
  int n = 0;
  for (uint64_t pixel = 0; pixel < 200; ++pixel)
    for (uint64_t s = 0; s < 64; ++s) {
      const double x = ld_pair(4, pixel, s, 0).x, y = ld_pair(4, pixel, s, 1).x;
      sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y, ++n;
    }
  const double corr = (sxy / n - sx / n * sy / n) / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_LT(std::abs(corr), 0.03);
}

}  // namespace
}  // namespace glint
