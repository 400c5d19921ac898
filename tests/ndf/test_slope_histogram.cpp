// The slope histogram (slope_histogram.h): box masses against a brute-force count of the
// texels, within the one-bin slack the header states.
#include <glint/core/rng.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/slope_histogram.h>

#include "../support/generated_map.h"

#include <gtest/gtest.h>

namespace glint {
namespace {

// Fraction of the map's texels whose slope lies in [lo, hi].
double count_inside(const NormalMap& map, glm::dvec2 lo, glm::dvec2 hi) {
  int64_t n = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      const glm::dvec2 s(map.slope(x, y));
      n += s.x >= lo.x && s.x <= hi.x && s.y >= lo.y && s.y <= hi.y;
    }
  return double(n) / (double(map.width()) * double(map.height()));
}

TEST(SlopeHistogram, BoxMassesBracketTheTexelCounts) {
  const test::GeneratedMap g = test::make_map(NormalMapKind::Scratches, 128, 3);
  const SlopeHistogram h(*g.map, 64);
  EXPECT_NEAR(h.mass(h.range_lo(), h.range_hi()), 1.0, 1e-12);
  EXPECT_EQ(h.mass(h.range_hi() + 1.0, h.range_hi() + 2.0), 0.0);
  EXPECT_EQ(h.mass({0.1, 0.1}, {0.0, 0.2}), 0.0) << "an empty box";
  Rng rng(5);
  const glm::dvec2 span = h.range_hi() - h.range_lo(), bin = h.bin_size();
  for (int i = 0; i < 200; ++i) {
    const glm::dvec2 c = h.range_lo() + span * glm::dvec2(rng.next_double(), rng.next_double());
    const glm::dvec2 half = span * 0.1 * glm::dvec2(rng.next_double(), rng.next_double());
    const double m = h.mass(c - half, c + half);
    EXPECT_GE(m, count_inside(*g.map, c - half, c + half) - 1e-12);
    EXPECT_LE(m, count_inside(*g.map, c - half - bin, c + half + bin) + 1e-12);
  }
  // The scratch map's flat metal: most texels have slope 0, so a small box there holds them.
  const double flat = h.mass(glm::dvec2(-1e-4), glm::dvec2(1e-4));
  EXPECT_GE(flat, count_inside(*g.map, glm::dvec2(0.0), glm::dvec2(0.0)));
  EXPECT_GT(flat, 0.3);
}

TEST(SlopeHistogram, FlatMapHoldsEverythingInOneBin) {
  const NormalMap map(32, 32);
  const SlopeHistogram h(map);
  EXPECT_NEAR(h.mass(glm::dvec2(-1e-3), glm::dvec2(1e-3)), 1.0, 1e-12);
  EXPECT_EQ(h.mass(glm::dvec2(0.5), glm::dvec2(0.6)), 0.0);
}

}  // namespace
}  // namespace glint
