// Footprints narrower than a texel, refined into sub-cells (footprint.h, FootprintLattice::
// max_refinement): the kernel's sub-cell weights, normalization and sampling, and NDF queries
// against Monte Carlo over the continuous footprint — where the clamped kernel blurs the map.
#include "../support/generated_map.h"
#include "support/chi2.h"
#include "support/estimate.h"

#include <glint/core/rng.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/slope.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace glint {
namespace {

constexpr int kSize = 64;
constexpr FootprintLattice kRefined{0.0, glm::dvec2(0.5), FootprintKernel::kMaxRefinement};

// A rotated anisotropic footprint with standard deviations s1, s2 texels.
Footprint footprint(glm::dvec2 uv, double s1, double s2, double phi, double truncation = 3.0) {
  const glm::dmat2 r(std::cos(phi), std::sin(phi), -std::sin(phi), std::cos(phi));
  Footprint f;
  f.centre = uv;
  f.covariance = r * glm::dmat2(s1 * s1, 0, 0, s2 * s2) * glm::transpose(r) / double(kSize * kSize);
  f.truncation = truncation;
  return f;
}

// A point of the continuous truncated Gaussian footprint, texel coordinates.
glm::dvec2 continuous_sample(const FootprintKernel& k, Rng& rng) {
  const glm::dmat2 cov = k.covariance();
  // Cholesky factor of the covariance.
  const double l00 = std::sqrt(cov[0][0]), l10 = cov[0][1] / l00, l11 = std::sqrt(cov[1][1] - l10 * l10);
  for (;;) {
    const double r = std::sqrt(-2.0 * std::log(1.0 - rng.next_double())), phi = 2.0 * kPi * rng.next_double();
    const glm::dvec2 z(r * std::cos(phi), r * std::sin(phi));
    if (glm::dot(z, z) > k.truncation() * k.truncation()) continue;
    return k.centre() + glm::dvec2(l00 * z.x, l10 * z.x + l11 * z.y);
  }
}

TEST(FootprintRefinement, SplitsCellsOfFootprintsNarrowerThanATexel) {
  const glm::dvec2 uv(0.3, 0.6);
  struct Case {
    double sigma;
    int n;
    bool clamped;
  };
  for (const Case c : {Case{1.5, 1, false}, Case{0.9, 2, false}, Case{0.3, 4, false}, Case{0.13, 8, false},
                       Case{0.05, 8, true}}) {
    const FootprintKernel k(Footprint::isotropic_texels(uv, c.sigma, kSize, kSize), kSize, kSize, kRefined);
    EXPECT_EQ(k.refinement(), c.n) << c.sigma;
    EXPECT_EQ(k.was_clamped(), c.clamped) << c.sigma;
    if (!c.clamped) {
      EXPECT_NEAR(k.covariance()[0][0], c.sigma * c.sigma, 1e-12) << c.sigma;
    }
    EXPECT_NEAR(k.centre().x, uv.x * kSize - 0.5, 1e-12);
  }
  // Without refinement, the same narrow footprint is widened to a texel.
  const FootprintKernel clamped(Footprint::isotropic_texels(uv, 0.3, kSize, kSize), kSize, kSize);
  EXPECT_EQ(clamped.refinement(), 1);
  EXPECT_TRUE(clamped.was_clamped());
}

TEST(FootprintRefinement, NormalizationIsTheSubCellSumAndTheContinuousIntegral) {
  Rng rng(5);
  for (int it = 0; it < 40; ++it) {
    const double s1 = 0.15 + 0.8 * rng.next_double(), s2 = 0.15 + 3.0 * rng.next_double();
    const Footprint f = footprint({rng.next_double(), rng.next_double()}, s1, s2, 2.0 * kPi * rng.next_double(),
                                  3.0 + 2.0 * rng.next_double());
    const FootprintKernel k(f, kSize, kSize, kRefined);
    ASSERT_GT(k.refinement(), 1) << it;
    // Σ over sub-cells of W · area (1/n² each), and the triangles' mean weights times 1/2.
    const int n = k.refinement();
    double sub_sum = 0.0, triangle_sum = 0.0;
    double w[FootprintKernel::kMaxRefinement][FootprintKernel::kMaxRefinement];
    for (int64_t j = k.cell_lo().y - 1; j <= k.cell_hi().y + 1; ++j)
      for (int64_t i = k.cell_lo().x - 1; i <= k.cell_hi().x + 1; ++i) {
        k.sub_weights({i, j, 0}, w);
        for (int b = 0; b < n; ++b)
          for (int a = 0; a < n; ++a) sub_sum += w[b][a] / double(n * n);
        for (int t = 0; t < 2; ++t) triangle_sum += 0.5 * k.weight({i, j, t});
      }
    ASSERT_NEAR(k.normalization(), sub_sum, 1e-12 * sub_sum) << it;
    ASSERT_NEAR(k.normalization(), triangle_sum, 1e-12 * sub_sum) << it;
    // The midpoint rule on sub-cells no wider than σ is the truncated Gaussian's integral
    // 2π √det Σ (1 − e^(−T²/2)) up to the cut's discreteness.
    const glm::dmat2 cov = k.covariance();
    const double T = k.truncation();
    const double continuous = 2.0 * kPi * std::sqrt(glm::determinant(cov)) * (1.0 - std::exp(-0.5 * T * T));
    EXPECT_NEAR(k.normalization() / continuous, 1.0, 0.15 * std::exp(-0.5 * T * T) * T * T + 1e-6) << it;
  }
}

TEST(FootprintRefinement, SamplingFollowsTheSubCellWeights) {
  const FootprintKernel k(footprint({0.41, 0.37}, 0.35, 0.8, 0.6), kSize, kSize, kRefined);
  ASSERT_EQ(k.refinement(), 3);
  Rng rng(11);
  std::vector<glm::dvec2> xs;
  for (int i = 0; i < 200000; ++i) {
    const FootprintSample s = k.sample({rng.next_double(), rng.next_double(), rng.next_double()});
    const TexelTriangle at = FootprintKernel::triangle_at(s.t);
    ASSERT_TRUE(at.i == s.triangle.i && at.j == s.triangle.j && at.k == s.triangle.k);
    xs.push_back(s.t);
  }
  // The density: W of the sub-cell holding t over Z (texel area).
  const int n = k.refinement();
  auto pdf = [&](glm::dvec2 t) {
    const glm::dvec2 cell = glm::floor(t);
    double w[FootprintKernel::kMaxRefinement][FootprintKernel::kMaxRefinement];
    k.sub_weights({int64_t(cell.x), int64_t(cell.y), 0}, w);
    const glm::ivec2 sub = glm::clamp(glm::ivec2(glm::floor((t - cell) * double(n))), glm::ivec2(0), glm::ivec2(n - 1));
    return w[sub.y][sub.x] / k.normalization();
  };
  const glm::dvec2 c = k.centre();
  // Cells of 1/6 texel: two per sub-cell along each axis, aligned with them.
  const glm::dvec2 lo = glm::floor(c) - 3.0, hi = lo + 7.0;
  const test::Chi2Result r = test::chi2_test(xs, pdf, test::Chi2Domain{lo, hi, 42, 42});
  EXPECT_TRUE(r.passed) << r.report;
}

// P̄ of a narrow footprint against Monte Carlo over the continuous Gaussian: t ~ W, P_α(h~ −
// n~(t)) (rough), or the fraction of t whose slope lies in a light's ellipse (the whole light).
// The refined kernel matches within noise and its sub-cell discretization; the kernel
// clamped to a texel blurs the map and misses by several times more.
TEST(FootprintRefinement, NarrowFootprintQueriesMatchTheContinuousFootprint) {
  const test::GeneratedMap g = test::make_map(NormalMapKind::Bumps, kSize, 8);
  const NormalMap& map = *g.map;
  Rng rng(21);
  double refined_error = 0.0, clamped_error = 0.0;
  int cases = 0;
  for (int it = 0; it < 24; ++it) {
    const bool ellipse = it % 2 == 1;
    NdfQuery q;
    q.footprint = footprint({rng.next_double(), rng.next_double()}, 0.2 + 0.5 * rng.next_double(),
                            0.2 + 1.0 * rng.next_double(), 2.0 * kPi * rng.next_double());
    const FootprintKernel refined(q.footprint, kSize, kSize, kRefined);
    const FootprintKernel clamped(q.footprint, kSize, kSize);
    ASSERT_GT(refined.refinement(), 1);
    const glm::dvec2 c = refined.centre();
    const glm::dvec2 n_c = test::map_slope(map, FootprintKernel::triangle_at(c), c);
    if (ellipse) {
      q.mode = NdfMode::Smooth;
      const double a = 0.01 + 0.03 * rng.next_double(), b = 0.01 + 0.03 * rng.next_double();
      q.light_ellipse = glm::inverse(glm::dmat2(a, 0.0, 0.0, b));
      q.half_slope = n_c + 0.02 * glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5);
    } else {
      q.mode = NdfMode::BruteForce;
      q.alpha = glm::dvec2(0.01 + 0.03 * rng.next_double());
      q.half_slope = n_c + 0.02 * glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5);
    }
    const double value = evaluate_ndf(*g.tree, refined, q).value;
    NdfQuery no_tree = q;
    no_tree.no_tree = true;
    ASSERT_NEAR(evaluate_ndf(*g.tree, refined, no_tree).value, value, 1e-9 * value + 1e-300) << it;
    const double blurred = evaluate_ndf(*g.tree, clamped, q).value;
    test::MeanEstimator<> acc;
    for (int i = 0; i < 100000; ++i) {
      const glm::dvec2 t = continuous_sample(refined, rng);
      const glm::dvec2 s = q.half_slope - test::map_slope(map, FootprintKernel::triangle_at(t), t);
      if (ellipse) {
        const glm::dvec2 u = q.light_ellipse * s;
        acc.add(glm::dot(u, u) <= 1.0 ? 1.0 : 0.0);
      } else {
        acc.add(pdf_ggx_slope(s, q.alpha));
      }
    }
    const test::Estimate<> e = acc.estimate();
    if (!(e.mean > 0.0)) continue;
    ++cases;
    EXPECT_NEAR(value, e.mean, 5.0 * e.stderr_ + 0.03 * e.mean)
        << "case " << it << (ellipse ? " (ellipse)" : " (rough)") << ": refined " << value << ", clamped " << blurred;
    refined_error += std::abs(value - e.mean) / e.mean;
    clamped_error += std::abs(blurred - e.mean) / e.mean;
  }
  ASSERT_GE(cases, 16);
  EXPECT_LT(refined_error / cases, 0.02);
  EXPECT_GT(clamped_error, 4.0 * refined_error) << "the clamped kernel should blur these footprints";
}

// The smooth (α = 0) density: ∫ P̄ over a box of half-vector slopes is the share of the
// continuous footprint whose slope lies in the box.
TEST(FootprintRefinement, NarrowSmoothQueriesMatchTheContinuousFootprint) {
  const test::GeneratedMap g = test::make_map(NormalMapKind::Bumps, kSize, 9);
  const NormalMap& map = *g.map;
  Rng rng(31);
  int cases = 0;
  for (int it = 0; it < 8; ++it) {
    NdfQuery q;
    q.mode = NdfMode::Smooth;
    q.footprint = footprint({rng.next_double(), rng.next_double()}, 0.25 + 0.4 * rng.next_double(),
                            0.25 + 0.6 * rng.next_double(), 2.0 * kPi * rng.next_double());
    const FootprintKernel k(q.footprint, kSize, kSize, kRefined);
    const glm::dvec2 c = k.centre();
    const glm::dvec2 box_lo = test::map_slope(map, FootprintKernel::triangle_at(c), c) - 0.015;
    const int m = 48;
    const double dh = 0.03 / m;
    double integral = 0.0;
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        q.half_slope = box_lo + dh * glm::dvec2(x + 0.5, y + 0.5);
        integral += evaluate_ndf(*g.tree, k, q).value * dh * dh;
      }
    test::MeanEstimator<> acc;
    for (int i = 0; i < 100000; ++i) {
      const glm::dvec2 t = continuous_sample(k, rng);
      const glm::dvec2 s = test::map_slope(map, FootprintKernel::triangle_at(t), t) - box_lo;
      acc.add(s.x >= 0.0 && s.y >= 0.0 && s.x < 0.03 && s.y < 0.03 ? 1.0 : 0.0);
    }
    const test::Estimate<> e = acc.estimate();
    if (e.mean < 0.02) continue;
    ++cases;
    // The midpoint sum over the box resolves the density to ~1/m of its features.
    EXPECT_NEAR(integral, e.mean, 5.0 * e.stderr_ + 0.04 * e.mean) << "case " << it;
  }
  EXPECT_GE(cases, 5);
}

// The rough mode's clamp + residual stays unbiased with a refined kernel: the residual tests
// the piece holding its sample, as the deterministic sum tested the pieces.
TEST(FootprintRefinement, RoughResidualIsUnbiased) {
  const test::GeneratedMap g = test::make_map(NormalMapKind::Flakes, kSize, 3);
  Rng rng(17);
  int checked = 0;
  double z_sum = 0.0;
  const int queries = 16;
  for (int it = 0; it < queries; ++it) {
    NdfQuery q;
    q.footprint = footprint({rng.next_double(), rng.next_double()}, 0.2 + 0.6 * rng.next_double(),
                            0.3 + 0.6 * rng.next_double(), 2.0 * kPi * rng.next_double());
    const FootprintKernel k(q.footprint, kSize, kSize, kRefined);
    const glm::dvec2 c = k.centre();
    q.alpha = glm::dvec2(0.02);
    // Up to ~5 α from the centre's slope: the 95% clamp then leaves part or all of the
    // footprint to the residual.
    q.half_slope = test::map_slope(*g.map, FootprintKernel::triangle_at(c), c) +
                   0.2 * glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5);
    q.mode = NdfMode::BruteForce;
    const double ref = evaluate_ndf(*g.tree, k, q).value;
    q.mode = NdfMode::Rough;
    test::MeanEstimator<> acc;
    double det = 0.0;
    for (int s = 0; s < 4000; ++s) {
      q.residual_u = {rng.next_double(), rng.next_double(), rng.next_double()};
      const NdfResult r = evaluate_ndf(*g.tree, k, q);
      acc.add(r.value);
      det = r.deterministic;
    }
    const test::Estimate<> e = acc.estimate();
    if (ref - det > 1e-3 * ref) ++checked;
    const double z = e.stderr_ > 0.0 ? (e.mean - ref) / e.stderr_ : 0.0;
    if (e.stderr_ == 0.0) {
      EXPECT_NEAR(e.mean, ref, 1e-9 * ref) << it;
    }
    EXPECT_LT(std::abs(z), 3.5) << "query " << it << " mean " << e.mean << " ref " << ref;
    z_sum += z;
  }
  EXPECT_LT(std::abs(z_sum / std::sqrt(double(queries))), 3.0);
  EXPECT_GT(checked, 4);
}

}  // namespace
}  // namespace glint
