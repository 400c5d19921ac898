// Subsampled footprints (footprint.h, FootprintLattice): the kernel over a random
// sub-lattice of cells, and NDF queries through it.
#include "../support/generated_map.h"
#include "../support/chi2.h"

#include <glint/core/rng.h>
#include <glint/ndf/footprint.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <vector>

namespace glint {
namespace {

double exponent(const FootprintKernel& k, const TexelTriangle& tri) {
  glm::dvec2 d = FootprintKernel::weight_point(tri) - k.centre();
  glm::dmat2 p = k.precision();
  return d.x * (p[0][0] * d.x + p[1][0] * d.y) + d.y * (p[0][1] * d.x + p[1][1] * d.y);
}

Footprint rotated(glm::dvec2 centre, double s1, double s2, double phi, int size) {
  glm::dmat2 r(std::cos(phi), std::sin(phi), -std::sin(phi), std::cos(phi));
  Footprint f;
  f.centre = centre;
  f.covariance = r * glm::dmat2(s1 * s1, 0, 0, s2 * s2) * glm::transpose(r) / double(size * size);
  return f;
}

// Every nonzero dual-lattice vector k = (m/s.x, n/s.y) has kᵀΣk ≥ c² (brute force).
bool dual_lattice_clear(const FootprintKernel& k, double c) {
  const glm::dmat2 cov = k.covariance();
  const glm::i64vec2 s = k.stride();
  for (int64_t m = -3 * s.x; m <= 3 * s.x; ++m)
    for (int64_t n = -3 * s.y; n <= 3 * s.y; ++n) {
      if (m == 0 && n == 0) continue;
      const glm::dvec2 v(double(m) / double(s.x), double(n) / double(s.y));
      if (glm::dot(v, cov * v) < c * c * (1.0 - 1e-12)) return false;
    }
  return true;
}

TEST(FootprintLattice, StridesKeepTheDualLatticeClearAndWeightsLieOnTheLattice) {
  Rng rng(7);
  int subsampled = 0;
  for (int it = 0; it < 60; ++it) {
    const double s1 = 2.0 + 60.0 * rng.next_double(), s2 = 2.0 + 30.0 * rng.next_double();
    const double c = it % 2 ? 1.0 : 0.5;
    const Footprint f = rotated({rng.next_double(), rng.next_double()}, s1, s2,
                                6.28 * rng.next_double(), 512);
    FootprintKernel k(f, 512, 512, FootprintLattice{c, {rng.next_double(), rng.next_double()}});
    const glm::i64vec2 st = k.stride();
    if (k.subsampled()) {
      ++subsampled;
      EXPECT_GE(st.x * st.y, 9) << "footprint " << it;
      EXPECT_TRUE(dual_lattice_clear(k, c)) << "footprint " << it << ": strides " << st.x << " " << st.y;
    }
    // Direct sum over every triangle of the cell range: the lattice ones only.
    double z = 0.0;
    size_t count = 0;
    for (int64_t j = k.cell_lo().y; j <= k.cell_hi().y; ++j)
      for (int64_t i = k.cell_lo().x; i <= k.cell_hi().x; ++i)
        for (int t = 0; t < 2; ++t) {
          const TexelTriangle tri{i, j, t};
          const bool inside = exponent(k, tri) <= k.truncation() * k.truncation();
          const bool lattice = k.on_lattice(i, j);
          ASSERT_EQ(k.contains(tri), inside && lattice);
          if (!lattice) { ASSERT_EQ(k.weight(tri), 0.0); }
          if (inside && lattice) {
            z += 0.5 * std::exp(-0.5 * exponent(k, tri));
            ++count;
          }
        }
    ASSERT_NEAR(k.normalization(), z, 1e-11 * z) << "footprint " << it;
    EXPECT_DOUBLE_EQ(k.cell_count(), 0.5 * double(count));
  }
  EXPECT_GT(subsampled, 40);
  // Isotropic footprints: ⌊σ/c⌋ on both axes.
  for (double sigma : {3.2, 7.5, 40.0}) {
    FootprintKernel k(rotated({0.5, 0.5}, sigma, sigma, 0.3, 1024), 1024, 1024, FootprintLattice{1.0, {0.5, 0.5}});
    EXPECT_EQ(k.stride(), glm::i64vec2(int64_t(std::floor(sigma)))) << sigma;
  }
}

// A grazing footprint along a diagonal (σ 400 × 1.5 texels): long strides along one axis
// only, the dual lattice kept clear.
TEST(FootprintLattice, GrazingFootprintsGetLongStrides) {
  const Footprint f = rotated({0.5, 0.5}, 400.0, 1.5, 0.785, 4096);
  const FootprintKernel k(f, 4096, 4096, FootprintLattice{1.0, {0.3, 0.6}});
  EXPECT_GE(k.stride().x * k.stride().y, 100) << k.stride().x << " " << k.stride().y;
  EXPECT_TRUE(dual_lattice_clear(k, 1.0));
  const FootprintKernel full(f, 4096, 4096);
  EXPECT_LT(k.cell_count(), 0.05 * full.cell_count());
}

TEST(FootprintLattice, NoSubsamplingIsTheFullKernel) {
  const Footprint f = rotated({0.3, 0.6}, 25.0, 9.0, 0.4, 1024);
  FootprintKernel full(f, 1024, 1024);
  FootprintKernel off(f, 1024, 1024, FootprintLattice{0.0, {0.7, 0.2}});
  EXPECT_FALSE(off.subsampled());
  EXPECT_EQ(off.normalization(), full.normalization());
  // A footprint smaller than one stride per σ keeps stride 1 too.
  FootprintKernel small(rotated({0.3, 0.6}, 1.5, 1.2, 0.4, 1024), 1024, 1024,
                        FootprintLattice{1.0, {0.7, 0.2}});
  EXPECT_FALSE(small.subsampled());
}

// Over all s² offsets, s² Z_lattice tracks the full Z (both truncated at 5σ): the
// approximation footprint.h documents.
TEST(FootprintLattice, LatticeNormalizationTracksTheFullOne) {
  double worst = 0.0, worst_mean = 0.0;
  struct Case { double s1, s2, phi; };
  std::vector<Case> cases;
  for (double sigma : {3.2, 7.5, 16.0, 40.0})
    for (double phi : {0.0, 0.5, 1.1}) cases.push_back({1.8 * sigma, sigma, phi});
  cases.push_back({300.0, 1.5, 0.785});  // grazing, diagonal
  cases.push_back({200.0, 2.0, 0.2});
  for (const Case& cs : cases) {
    Footprint f = rotated({0.41, 0.37}, cs.s1, cs.s2, cs.phi, 2048);
    Footprint f5 = f;
    f5.truncation = 5.0;  // what a subsampled kernel uses
    FootprintKernel full(f5, 2048, 2048);
    const glm::i64vec2 s = FootprintKernel(f, 2048, 2048, FootprintLattice{1.0, {0.0, 0.0}}).stride();
    ASSERT_GE(s.x * s.y, 9);
    const double n = double(s.x) * double(s.y);
    double mean = 0.0;
    for (int64_t oy = 0; oy < s.y; ++oy)
      for (int64_t ox = 0; ox < s.x; ++ox) {
        const glm::dvec2 u((double(ox) + 0.5) / double(s.x), (double(oy) + 0.5) / double(s.y));
        FootprintKernel k(f, 2048, 2048, FootprintLattice{1.0, u});
        const double r = n * k.normalization() / full.normalization();
        worst = std::max(worst, std::abs(r - 1.0));
        mean += r / n;
      }
    worst_mean = std::max(worst_mean, std::abs(mean - 1.0));
  }
  std::printf("lattice Z: worst |s.x s.y Z_o / Z - 1| = %.3g, worst |mean - 1| = %.3g\n", worst,
              worst_mean);
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(worst_mean, 1e-6);
}

// The sampler draws lattice triangles with probability W_i area_i / Z (discrete χ²).
TEST(FootprintLattice, SamplingMatchesTheWeights) {
  for (int variant = 0; variant < 2; ++variant) {
    // Variant 1: strides (9, 1) and more than the 256 cached lattice rows (the row-walking
    // path).
    const Footprint f = variant == 0 ? rotated({0.52, 0.48}, 9.0, 6.3, 0.3, 4096)
                                     : rotated({0.52, 0.48}, 60.0, 13.0, 0.0, 4096);
    FootprintKernel k(f, 4096, 4096, FootprintLattice{variant == 0 ? 1.5 : 6.6, {0.31, 0.77}});
    if (variant == 1) { ASSERT_EQ(k.stride(), glm::i64vec2(9, 1)); }
    ASSERT_TRUE(k.subsampled());
    if (variant == 1) { ASSERT_GT(2 * (k.cell_hi().y - k.cell_lo().y + 1) / k.stride().y, 256); }
    std::map<std::tuple<int64_t, int64_t, int>, int> counts;
    Rng rng(11, uint64_t(variant));
    const int n = 200000;
    for (int s = 0; s < n; ++s) {
      FootprintSample fs = k.sample({rng.next_double(), rng.next_double(), rng.next_double()});
      ASSERT_TRUE(k.on_lattice(fs.triangle.i, fs.triangle.j));
      ASSERT_EQ(FootprintKernel::triangle_at(fs.t).i, fs.triangle.i);
      ++counts[{fs.triangle.i, fs.triangle.j, fs.triangle.k}];
    }
    double stat = 0.0, pooled_expected = 0.0, pooled_observed = 0.0;
    int bins = 0;
    for (int64_t j = k.cell_lo().y; j <= k.cell_hi().y; ++j)
      for (int64_t i = k.cell_lo().x; i <= k.cell_hi().x; ++i)
        for (int t = 0; t < 2; ++t) {
          const TexelTriangle tri{i, j, t};
          const double expected = n * 0.5 * k.pdf(tri);
          auto it = counts.find({i, j, t});
          const double observed = it == counts.end() ? 0.0 : double(it->second);
          if (expected == 0.0) {
            ASSERT_EQ(observed, 0.0);
            continue;
          }
          if (expected < 5.0) {
            pooled_expected += expected;
            pooled_observed += observed;
            continue;
          }
          stat += sqr(observed - expected) / expected;
          ++bins;
        }
    if (pooled_expected > 0.0) {
      stat += sqr(pooled_observed - pooled_expected) / pooled_expected;
      ++bins;
    }
    const double p = test::chi2_survival(stat, bins - 1);
    EXPECT_GT(p, 0.005) << "variant " << variant << ": chi2 " << stat << " over " << bins << " bins";
  }
}

using test::GeneratedMap;
using test::make_map;

NdfQuery lattice_query(Rng& rng, const NormalMap& map, bool smooth) {
  NdfQuery q;
  const int w = map.width();
  q.footprint = rotated({rng.next_double(), rng.next_double()}, 4.0 + 14.0 * rng.next_double(),
                        3.0 + 6.0 * rng.next_double(), 6.28 * rng.next_double(), w);
  const glm::ivec2 tx(int(q.footprint.centre.x * w), int(q.footprint.centre.y * w));
  q.half_slope = glm::dvec2(map.slope(tx.x, tx.y)) +
                 glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5) * 0.05;
  q.dhalf_duv = glm::dmat2(rng.next_double() - 0.5, rng.next_double() - 0.5,
                           rng.next_double() - 0.5, rng.next_double() - 0.5) * (0.01 * w);
  q.alpha = smooth ? glm::dvec2(0.0) : glm::dvec2(0.01 + 0.03 * rng.next_double());
  q.mode = smooth ? NdfMode::Smooth : NdfMode::Conservative;
  return q;
}

// The traversal visits exactly the lattice's triangles: tree == no-tree loop.
TEST(FootprintLattice, TreeMatchesNoTreeOnALattice) {
  GeneratedMap g = make_map(NormalMapKind::Scratches, 256, 5);
  Rng rng(3);
  int nonzero = 0;
  for (int it = 0; it < 200; ++it) {
    NdfQuery q = lattice_query(rng, *g.map, it % 2 == 1);
    FootprintKernel k(q.footprint, 256, 256,
                      FootprintLattice{it % 3 == 0 ? 0.5 : 1.0, {rng.next_double(), rng.next_double()}});
    NdfResult tree = evaluate_ndf(*g.tree, k, q);
    q.no_tree = true;
    NdfResult no_tree = evaluate_ndf(*g.tree, k, q);
    ASSERT_NEAR(tree.value, no_tree.value, 1e-5 * no_tree.value + 1e-300) << "query " << it;
    EXPECT_EQ(tree.stats.triangles_integrated, no_tree.stats.triangles_integrated) << "query " << it;
    nonzero += no_tree.value > 0.0;
  }
  EXPECT_GT(nonzero, 50);
}

// Averaged over every lattice offset, the subsampled P̄ is the full footprint's P̄ (up to
// the normalization's tiny ratio bias).
TEST(FootprintLattice, AverageOverOffsetsIsTheFullQuery) {
  GeneratedMap g = make_map(NormalMapKind::Scratches, 256, 8);
  Rng rng(21);
  int compared = 0;
  for (int it = 0; it < 40; ++it) {
    NdfQuery q = lattice_query(rng, *g.map, it % 2 == 1);
    Footprint f5 = q.footprint;
    f5.truncation = 5.0;  // what a subsampled kernel uses
    const FootprintKernel full(f5, 256, 256);
    const double reference = evaluate_ndf(*g.tree, full, q).value;
    const FootprintKernel probe(q.footprint, 256, 256, FootprintLattice{1.0, {0.0, 0.0}});
    const glm::i64vec2 s = probe.stride();
    const double n = double(s.x) * double(s.y);
    double mean = 0.0;
    for (int64_t oy = 0; oy < s.y; ++oy)
      for (int64_t ox = 0; ox < s.x; ++ox) {
        const glm::dvec2 u((double(ox) + 0.5) / double(s.x), (double(oy) + 0.5) / double(s.y));
        const FootprintKernel k(q.footprint, 256, 256, FootprintLattice{1.0, u});
        mean += evaluate_ndf(*g.tree, k, q).value / n;
      }
    if (reference > 0.0) ++compared;
    EXPECT_NEAR(mean, reference, 2e-5 * reference + 1e-12) << "query " << it << ", strides " << s.x << " " << s.y;
  }
  EXPECT_GT(compared, 10);
}

// A whole 2048² map in one footprint costs a bounded number of triangles.
TEST(FootprintLattice, WholeMapFootprintIsBounded) {
  GeneratedMap g = make_map(NormalMapKind::Scratches, 2048, 2);
  NdfQuery q;
  q.footprint = rotated({0.5, 0.5}, 2048.0, 1500.0, 0.2, 2048);
  q.alpha = glm::dvec2(0.02);
  q.mode = NdfMode::Rough;
  const FootprintKernel k(q.footprint, 2048, 2048, FootprintLattice{1.0, {0.4, 0.6}});
  NdfResult r = evaluate_ndf(*g.tree, k, q);
  EXPECT_GT(r.value, 0.0);
  EXPECT_LT(r.stats.triangles_tested, 400u);
  EXPECT_LT(k.cell_count(), 200.0);
}

}  // namespace
}  // namespace glint
