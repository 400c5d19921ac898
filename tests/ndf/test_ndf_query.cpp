// NDF queries against their references (docs/method.md §5): flat map = analytic GGX, ∫ P̄ dh~ = 1,
// tree = no-tree traversal, the residual estimator is unbiased.
#include "../support/generated_map.h"
#include <glint/core/rng.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/slope.h>

#include "support/estimate.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace glint {
namespace {

NdfQuery make_query(glm::dvec2 uv, double sigma_texels, int size, glm::dvec2 alpha, NdfMode mode) {
  NdfQuery q;
  q.footprint = Footprint::isotropic_texels(uv, sigma_texels, size, size);
  q.alpha = alpha;
  q.mode = mode;
  return q;
}

using test::GeneratedMap;
using test::make_map;

// A random query: footprint anywhere (also across the wrap seam), anisotropic and rotated
// covariance, half vector near the map's slopes, linear half-vector variation, curvature.
NdfQuery random_query(Rng& rng, const NormalMap& map, glm::dvec2 alpha, NdfMode mode) {
  NdfQuery q;
  int w = map.width();
  double s1 = 1.0 + 12.0 * rng.next_double(), s2 = 1.0 + 6.0 * rng.next_double();
  double phi = 2.0 * kPi * rng.next_double();
  glm::dmat2 r(std::cos(phi), std::sin(phi), -std::sin(phi), std::cos(phi));
  glm::dmat2 d(s1 * s1, 0, 0, s2 * s2);
  q.footprint.centre = {rng.next_double(), rng.next_double()};
  q.footprint.covariance = (r * d * glm::transpose(r)) / double(w * w);
  glm::ivec2 tx(int(q.footprint.centre.x * w), int(q.footprint.centre.y * w));
  q.half_slope = glm::dvec2(map.slope(tx.x, tx.y)) +
                 glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5) * 0.1;
  q.dhalf_duv = glm::dmat2(rng.next_double() - 0.5, rng.next_double() - 0.5,
                           rng.next_double() - 0.5, rng.next_double() - 0.5) * (0.02 * w);
  q.dnormal_duv = glm::dmat2(rng.next_double() - 0.5, 0.0, 0.0, rng.next_double() - 0.5) * 2.0;
  q.alpha = alpha;
  q.mode = mode;
  return q;
}

TEST(NdfQuery, FlatMapIsAnalyticGgx) {
  NormalMap map(64, 64);
  SlopeTree tree(map);
  for (glm::dvec2 alpha : {glm::dvec2(0.01), glm::dvec2(0.1, 0.03), glm::dvec2(0.5)})
    for (NdfMode mode : {NdfMode::Rough, NdfMode::Conservative, NdfMode::BruteForce})
      for (glm::dvec2 h : {glm::dvec2(0.0), glm::dvec2(0.02, -0.01), glm::dvec2(0.3, 0.1)}) {
        NdfQuery q = make_query({0.3, 0.7}, 3.0, 64, alpha, mode);
        q.half_slope = h;
        NdfResult r = evaluate_ndf(tree, q);
        double expect = pdf_ggx_slope(h, alpha);
        // The conservative clamp drops a lobe beyond 31.6 α; Rough recovers it through the
        // residual, which on a flat map is exactly P(h~) whatever the draw.
        if (mode == NdfMode::Conservative && glm::length(h / alpha) > kClampRadius999) expect = 0.0;
        EXPECT_NEAR(r.value, expect, 1e-9 * expect) << to_string(mode) << " alpha " << alpha.x;
      }
}

TEST(NdfQuery, FlatMapSmoothIsDelta) {
  // α = 0 on a flat map: the half vector must vary over the footprint for Δ~ to have area;
  // then P̄(h~_c) = density of the linear map t -> h~(t) at 0 = W(t*)/Z · 1/|det A|.
  NormalMap map(128, 128);
  SlopeTree tree(map);
  NdfQuery q = make_query({0.5, 0.5}, 4.0, 128, glm::dvec2(0.0), NdfMode::Smooth);
  q.half_slope = {0.0, 0.0};
  q.dhalf_duv = glm::dmat2(0.3 * 128, 0.0, 0.0, 0.2 * 128);  // per texel: 0.3, 0.2
  NdfResult r = evaluate_ndf(tree, q);
  FootprintKernel k(q.footprint, 128, 128);
  // t* = centre; W there ≈ exp(0) at the containing cell's centre.
  TexelTriangle tri = FootprintKernel::triangle_at(k.centre());
  double expect = k.weight(tri) / k.normalization() / (0.3 * 0.2);
  EXPECT_NEAR(r.value, expect, 1e-9 * expect);
  EXPECT_EQ(r.stats.triangles_integrated, 1u);
}

// NdfResult::offset, where P̄ comes from: on a flat map in the smooth mode a single triangle
// contributes, the one holding t* where h~(t*) = 0 (5 texels left of the centre and 3
// below here); with roughness, the mean of the positions sample_ndf_position draws (they
// follow the same contributions, within the triangles instead of at their centroids).
TEST(NdfQuery, OffsetIsWhereTheContributionsLie) {
  NormalMap map(128, 128);
  SlopeTree tree(map);
  NdfQuery q = make_query({0.5, 0.5}, 4.0, 128, glm::dvec2(0.0), NdfMode::Smooth);
  q.dhalf_duv = glm::dmat2(0.3 * 128, 0.0, 0.0, 0.2 * 128);  // per texel: 0.3, 0.2
  q.half_slope = {0.3 * 5.0, -0.2 * 3.0};
  const NdfResult r = evaluate_ndf(tree, q);
  ASSERT_EQ(r.stats.triangles_integrated, 1u);
  EXPECT_LT(glm::length(r.offset - glm::dvec2(-5.0, 3.0)), 1.0) << r.offset.x << " " << r.offset.y;
  // Nothing found: 0.
  q.half_slope = {50.0, 0.0};
  EXPECT_EQ(evaluate_ndf(tree, q).offset, glm::dvec2(0.0));

  GeneratedMap g = make_map(NormalMapKind::Bumps, 128, 5);
  NdfQuery rough = make_query({0.41, 0.63}, 6.0, 128, glm::dvec2(0.08), NdfMode::Conservative);
  rough.half_slope = {0.05, -0.02};
  rough.dhalf_duv = glm::dmat2(0.004 * 128, 0.0, 0.0, 0.003 * 128);
  const FootprintKernel k(rough.footprint, 128, 128);
  const NdfResult rr = evaluate_ndf(*g.tree, k, rough);
  ASSERT_GT(rr.stats.triangles_integrated, 20u);
  Rng rng(3);
  glm::dvec2 mean(0.0);
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    NdfPositionSample ps;
    ASSERT_TRUE(sample_ndf_position(*g.tree, k, rough,
                                    {rng.next_double(), rng.next_double(), rng.next_double(), rng.next_double()}, &ps));
    // Unwrapped texel coordinates of the sample, relative to the kernel's centre.
    glm::dvec2 t(ps.uv.x * 128 - 0.5, ps.uv.y * 128 - 0.5);
    t += 128.0 * glm::round((k.centre() - t) / 128.0);
    mean += (t - k.centre()) / double(n);
  }
  EXPECT_LT(glm::length(mean - rr.offset), 0.3) << "sampled " << mean.x << " " << mean.y << ", offset "
                                                << rr.offset.x << " " << rr.offset.y;
  EXPECT_GT(glm::length(rr.offset), 1.0) << "the contributions must lie off the centre";
  std::printf("rough offset %.3f %.3f, sampled mean %.3f %.3f\n", rr.offset.x, rr.offset.y, mean.x, mean.y);
}

// ∫ P̄ dh~ = 1 with h~ constant over the footprint (docs/method.md §5).
TEST(NdfQuery, IntegratesToOneOverHalfVectorSlopes) {
  GeneratedMap g = make_map(NormalMapKind::Bumps, 128, 5);
  for (double alpha : {0.05, 0.0}) {
    // Rough: the unclamped reference; smooth: the tree query (equal to the no-tree loop,
    // TreeMatchesNoTree).
    NdfQuery q = make_query({0.41, 0.63}, 1.5, 128, glm::dvec2(alpha),
                            alpha > 0 ? NdfMode::BruteForce : NdfMode::Smooth);
    FootprintKernel k(q.footprint, 128, 128);
    // Window bounding every triangle's slopes plus the lobe's tail.
    double lim = 0.0;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) lim = std::max(lim, double(glm::length(g.map->slope(x, y))));
    lim += alpha > 0 ? 60.0 * alpha : 0.01;
    const int n = alpha > 0 ? 600 : 1200;
    const double dh = 2.0 * lim / n;
    double sum = 0.0;
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        q.half_slope = {-lim + (ix + 0.5) * dh, -lim + (iy + 0.5) * dh};
        sum += evaluate_ndf(*g.tree, k, q).value;
      }
    sum *= dh * dh;
    // Tail mass beyond the window (alpha > 0): about 1/(1 + (R/α)²) for radius R >= 60 α.
    EXPECT_NEAR(sum, 1.0, alpha > 0 ? 2e-3 : 1e-2) << "alpha " << alpha;
  }
}

class TreeMatchesNoTree : public ::testing::TestWithParam<NormalMapKind> {};

TEST_P(TreeMatchesNoTree, ConservativeAndSmooth) {
  GeneratedMap g = make_map(GetParam(), 256, 11);
  Rng rng(1234, uint64_t(GetParam()));
  int nonzero = 0;
  for (int it = 0; it < 300; ++it) {
    bool smooth = it % 2 == 1;
    glm::dvec2 alpha = smooth ? glm::dvec2(0.0) : glm::dvec2(0.01 + 0.1 * rng.next_double(), 0.02);
    NdfQuery q = random_query(rng, *g.map, alpha, smooth ? NdfMode::Smooth : NdfMode::Conservative);
    NdfResult tree = evaluate_ndf(*g.tree, q);
    q.no_tree = true;
    NdfResult no_tree = evaluate_ndf(*g.tree, q);
    ASSERT_NEAR(tree.value, no_tree.value, 1e-5 * no_tree.value + 1e-300) << "query " << it;
    EXPECT_EQ(tree.stats.triangles_integrated, no_tree.stats.triangles_integrated) << "query " << it;
    EXPECT_LE(tree.stats.triangles_tested, no_tree.stats.triangles_tested);
    nonzero += no_tree.value > 0.0;
  }
  EXPECT_GT(nonzero, 60);  // the comparison is not vacuous
}

TEST_P(TreeMatchesNoTree, RoughSameRandomNumbersSameResult) {
  GeneratedMap g = make_map(GetParam(), 256, 12);
  Rng rng(99, uint64_t(GetParam()));
  for (int it = 0; it < 100; ++it) {
    NdfQuery q = random_query(rng, *g.map, glm::dvec2(0.02, 0.05), NdfMode::Rough);
    q.residual_u = {rng.next_double(), rng.next_double(), rng.next_double()};
    NdfResult tree = evaluate_ndf(*g.tree, q);
    q.no_tree = true;
    NdfResult no_tree = evaluate_ndf(*g.tree, q);
    ASSERT_NEAR(tree.deterministic, no_tree.deterministic, 1e-9 * no_tree.deterministic + 1e-300);
    ASSERT_EQ(tree.residual, no_tree.residual);
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, TreeMatchesNoTree,
                         ::testing::Values(NormalMapKind::Scratches, NormalMapKind::Flakes,
                                           NormalMapKind::Bumps, NormalMapKind::Brushed,
                                           NormalMapKind::Waves),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

// The 95% clamp + residual is unbiased: its mean over many residual draws equals the
// brute-force sum within 3 standard errors (docs/method.md §6).
TEST(NdfQuery, RoughResidualIsUnbiased) {
  GeneratedMap g = make_map(NormalMapKind::Flakes, 256, 3);
  Rng rng(7);
  int checked = 0;
  double z_sum = 0.0;
  for (int it = 0; it < 40; ++it) {
    NdfQuery q = random_query(rng, *g.map, glm::dvec2(0.03), NdfMode::BruteForce);
    NdfResult ref = evaluate_ndf(*g.tree, q);
    q.mode = NdfMode::Rough;
    FootprintKernel k(q.footprint, 256, 256);
    const int n = 2500;
    test::MeanEstimator<> acc;
    double det = 0.0;
    for (int s = 0; s < n; ++s) {
      q.residual_u = {rng.next_double(), rng.next_double(), rng.next_double()};
      NdfResult r = evaluate_ndf(*g.tree, k, q);
      acc.add(r.value);
      det = r.deterministic;
    }
    const test::Estimate<> e = acc.estimate();
    double mean = e.mean, se = e.stderr_;
    if (ref.value - det > 1e-3 * ref.value) ++checked;  // the residual matters here
    // 40 tests: a Šidák-corrected two-sided threshold for a 1% family-wise error is 3.7 SE;
    // the pooled deviation below is held to 3 SE.
    double z = se > 0.0 ? (mean - ref.value) / se : 0.0;
    if (se == 0.0) {
      EXPECT_NEAR(mean, ref.value, 1e-9 * ref.value) << "query " << it;
    }
    EXPECT_LT(std::abs(z), 3.7) << "query " << it << " mean " << mean << " ref " << ref.value;
    z_sum += z;
  }
  EXPECT_LT(std::abs(z_sum / std::sqrt(40.0)), 3.0);
  EXPECT_GT(checked, 5);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// The pyramid stays within 10% of the slope map (docs/method.md §5), for power-of-two, odd and
// non-square sizes, and has a single root.
TEST(SlopeTree, MemoryWithinTenPercentOfTheSlopeMap) {
  for (glm::ivec2 size : {glm::ivec2(64), glm::ivec2(100), glm::ivec2(1000), glm::ivec2(2048), glm::ivec2(300, 100)}) {
    NormalMap map(size.x, size.y);
    SlopeTree tree(map);
    EXPECT_LE(double(tree.bytes()), 0.10 * double(map.bytes())) << size.x << "x" << size.y;
    EXPECT_EQ(tree.level_width(tree.top_level()), 1);
    EXPECT_EQ(tree.level_height(tree.top_level()), 1);
  }
}

// Node boxes bound every vertex slope of their cells (wrapping at the edges).
TEST(SlopeTree, NodesBoundTheirTexels) {
  GeneratorSpec spec;
  spec.kind = NormalMapKind::Flakes;
  spec.size = 100;  // not a multiple of the leaf size
  NormalMap map = generate_normal_map(spec);
  SlopeTree tree(map);
  for (int level = SlopeTree::kLeafLevel; level <= tree.top_level(); ++level)
    for (int ny = 0; ny < tree.level_height(level); ++ny)
      for (int nx = 0; nx < tree.level_width(level); ++nx) {
        const SlopeBox& b = tree.node(level, nx, ny);
        int x0 = nx << level, y0 = ny << level;
        int x1 = std::min((nx + 1) << level, 100), y1 = std::min((ny + 1) << level, 100);
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            glm::vec2 s = map.slope(x, y);
            ASSERT_TRUE(s.x >= b.lo_x && s.x <= b.hi_x && s.y >= b.lo_y && s.y <= b.hi_y)
                << "level " << level << " node " << nx << "," << ny << " texel " << x << "," << y;
          }
      }
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Non-square, non-power-of-two maps (partial leaf blocks at the edges, tiling across them).
TEST(NdfQuery, TreeMatchesNoTreeOnNonSquareMap) {
  GeneratorSpec spec;
  spec.kind = NormalMapKind::Flakes;
  spec.size = 256;
  spec.seed = 9;
  NormalMap src = generate_normal_map(spec);
  NormalMap map(203, 77);
  for (int y = 0; y < 77; ++y)
    for (int x = 0; x < 203; ++x) map.set_slope(x, y, src.slope(x, y));
  SlopeTree tree(map);
  Rng rng(31);
  int nonzero = 0;
  for (int it = 0; it < 200; ++it) {
    NdfQuery q;
    q.footprint.centre = {rng.next_double(), rng.next_double()};
    double s = 1.0 + 20.0 * rng.next_double();
    q.footprint.covariance = glm::dmat2(s * s / (203.0 * 203.0), 0.0, 0.0, s * s / (77.0 * 77.0));
    q.half_slope = glm::dvec2(map.slope(int(q.footprint.centre.x * 203), int(q.footprint.centre.y * 77)));
    q.dhalf_duv = glm::dmat2(3.0, 1.0, -1.0, 2.0);
    bool smooth = it % 2 == 0;
    q.alpha = smooth ? glm::dvec2(0.0) : glm::dvec2(0.05);
    q.mode = smooth ? NdfMode::Smooth : NdfMode::Conservative;
    NdfResult a = evaluate_ndf(tree, q);
    q.no_tree = true;
    NdfResult b = evaluate_ndf(tree, q);
    ASSERT_NEAR(a.value, b.value, 1e-5 * b.value + 1e-300) << "query " << it;
    nonzero += b.value > 0.0;
  }
  EXPECT_GT(nonzero, 50);
}

}  // namespace
}  // namespace glint
