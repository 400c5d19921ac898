// Triangle ∩ unit disc (disc_coverage.h) against closed forms and Monte Carlo, and the NDF
// query over an area light's slope ellipse (NdfQuery::light_ellipse) against the fraction
// of footprint samples whose facet slope falls inside it, with and without the tree.
#include "../support/generated_map.h"
#include <glint/core/rng.h>
#include <glint/ndf/disc_coverage.h>
#include <glint/ndf/ndf_query.h>

#include "support/estimate.h"

#include <gtest/gtest.h>

namespace glint {
namespace {

TEST(DiscCoverage, ClosedFormCases) {
  // Inside: the triangle's own area.
  const double inside = 0.5 * std::abs((0.5 - 0.1) * (0.6 - 0.1) - (0.0 - 0.1) * (0.0 - 0.1));
  EXPECT_NEAR(triangle_unit_disc_area({0.1, 0.1}, {0.5, 0.0}, {0.0, 0.6}), inside, 1e-14);
  // The disc inside: π (either orientation).
  EXPECT_NEAR(triangle_unit_disc_area({-10, -10}, {10, -10}, {0, 10}), kPi, 1e-12);
  EXPECT_NEAR(triangle_unit_disc_area({0, 10}, {10, -10}, {-10, -10}), kPi, 1e-12);
  // An edge through the centre: half the disc.
  EXPECT_NEAR(triangle_unit_disc_area({-10, 0}, {10, 0}, {0, 10}), kPi / 2.0, 1e-12);
  // A right-angled corner at the centre, legs beyond the circle: a quarter.
  EXPECT_NEAR(triangle_unit_disc_area({0, 0}, {5, 0}, {0, 5}), kPi / 4.0, 1e-12);
  // Outside, and an edge crossing a chord only: the circular segment beyond x = 0.5.
  EXPECT_EQ(triangle_unit_disc_area({2, 2}, {3, 2}, {2, 3}), 0.0);
  const double segment = std::acos(0.5) - 0.5 * std::sqrt(0.75);
  EXPECT_NEAR(triangle_unit_disc_area({0.5, -10}, {0.5, 10}, {30, 0}), segment, 1e-12);
  // Degenerate: no area; the fraction of a point.
  EXPECT_EQ(triangle_unit_disc_area({0.2, 0.2}, {0.2, 0.2}, {0.2, 0.2}), 0.0);
  EXPECT_EQ(triangle_unit_disc_fraction({0.2, 0.2}, {0.2, 0.2}, {0.2, 0.2}), 1.0);
  EXPECT_EQ(triangle_unit_disc_fraction({2.0, 0.2}, {2.0, 0.2}, {2.0, 0.2}), 0.0);
}

const glm::dvec2 kSquare[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
const glm::dvec2 kSquareClockwise[4] = {{-1, -1}, {-1, 1}, {1, 1}, {1, -1}};

TEST(DiscCoverage, ConvexPolygonClosedFormCases) {
  for (const glm::dvec2* q : {kSquare, kSquareClockwise}) {
    EXPECT_NEAR(triangle_convex_polygon_area({0.1, 0.1}, {0.5, 0.0}, {0.0, 0.6}, q, 4),
                0.5 * std::abs(0.4 * 0.5 - (-0.1) * (-0.1)), 1e-14);
    EXPECT_NEAR(triangle_convex_polygon_area({-10, -10}, {10, -10}, {0, 10}, q, 4), 4.0, 1e-12);  // the square inside
    EXPECT_NEAR(triangle_convex_polygon_area({0, 0}, {5, 0}, {0, 5}, q, 4), 1.0, 1e-12);          // one quadrant
    EXPECT_NEAR(triangle_convex_polygon_area({-5, 0}, {5, 0}, {0, 5}, q, 4), 2.0, 1e-12);         // the upper half
    EXPECT_NEAR(triangle_convex_polygon_area({0, 0}, {1.5, 0}, {0, 1.5}, q, 4), 0.875, 1e-12);    // a corner cut off
    EXPECT_EQ(triangle_convex_polygon_area({2, 2}, {3, 2}, {2, 3}, q, 4), 0.0);
    EXPECT_EQ(triangle_star_polygon_fraction({0.9, 0.9}, {0.9, 0.9}, {0.9, 0.9}, q, 4), 1.0);
    EXPECT_EQ(triangle_star_polygon_fraction({1.1, 0.0}, {1.1, 0.0}, {1.1, 0.0}, q, 4), 0.0);
  }
  // A skewed quadrilateral: the triangle that is its half.
  const glm::dvec2 quad[4] = {{0, 0}, {2, 0}, {3, 1}, {0.5, 2}};
  EXPECT_NEAR(triangle_convex_polygon_area({0, 0}, {2, 0}, {3, 1}, quad, 4), 1.0, 1e-12);
  // A star (not convex) about 0: a square with one side's middle pushed in; a triangle
  // covering it all, and one over the dent only.
  const glm::dvec2 star[8] = {{-1, -1}, {0, -0.5}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}};
  EXPECT_NEAR(triangle_star_polygon_fraction({-10, -10}, {10, -10}, {0, 10}, star, 8) * 0.5 * 20 * 20, 4.0 - 0.5,
              1e-9);
  EXPECT_NEAR(triangle_star_polygon_fraction({-1, -1}, {1, -1}, {0, -0.5}, star, 8), 0.0, 1e-12);
}

TEST(DiscCoverage, MatchesMonteCarloOnRandomTriangles) {
  Rng rng(5);
  for (int k = 0; k < 200; ++k) {
    glm::dvec2 v[3];
    for (auto& p : v) p = {3.0 * rng.next_double() - 1.5, 3.0 * rng.next_double() - 1.5};
    const double area = 0.5 * std::abs((v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x));
    if (area < 1e-3) continue;
    test::MeanEstimator<> acc;
    for (int i = 0; i < 20000; ++i) {
      double a = rng.next_double(), b = rng.next_double();
      if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
      const glm::dvec2 p = v[0] + a * (v[1] - v[0]) + b * (v[2] - v[0]);
      acc.add(glm::dot(p, p) <= 1.0 ? 1.0 : 0.0);
    }
    const test::Estimate<> e = acc.estimate();
    const double fraction = triangle_unit_disc_fraction(v[0], v[1], v[2]);
    EXPECT_NEAR(fraction, e.mean, 5.0 * e.stderr_ + 1e-9) << "triangle " << k;
    EXPECT_NEAR(triangle_unit_disc_area(v[0], v[1], v[2]), fraction * area, 1e-12);
    test::MeanEstimator<> in_square;
    for (int i = 0; i < 20000; ++i) {
      double a = rng.next_double(), b = rng.next_double();
      if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
      const glm::dvec2 p = v[0] + a * (v[1] - v[0]) + b * (v[2] - v[0]);
      in_square.add(std::abs(p.x) <= 1.0 && std::abs(p.y) <= 1.0 ? 1.0 : 0.0);
    }
    const test::Estimate<> es = in_square.estimate();
    EXPECT_NEAR(triangle_star_polygon_fraction(v[0], v[1], v[2], kSquare, 4), es.mean, 5.0 * es.stderr_ + 1e-9)
        << "triangle " << k;
  }
}

TEST(NdfQuery, LightEllipseIsTheCoveredFractionOfTheFootprint) {
  const test::GeneratedMap g = test::make_map(NormalMapKind::Bumps, 256, 4);
  const NormalMap& map = *g.map;
  Rng rng(9);
  int covered_cases = 0;
  for (int k = 0; k < 24; ++k) {
    const bool square = k >= 12;  // a polygon (a parallelogram light's region): a quadrilateral
    NdfQuery q;
    if (square) q.light_polygon_count = 4;  // convex, so star-shaped about 0 (inside it)
    q.mode = NdfMode::Smooth;
    q.footprint = Footprint::isotropic_texels({rng.next_double(), rng.next_double()}, 2.0 + 10.0 * rng.next_double(),
                                              256, 256);
    const FootprintKernel kernel(q.footprint, 256, 256);
    const glm::dvec2 c = kernel.centre();
    const glm::dvec2 n_c = glm::dvec2(map.slope_at(int(c.x + 0.5) % 256, int(c.y + 0.5) % 256));
    q.half_slope = n_c + 0.05 * glm::dvec2(rng.next_double() - 0.5, rng.next_double() - 0.5);
    if (k % 2 == 1)  // h~ varying over the footprint, as the renderer's linearization makes it
      q.dhalf_duv = glm::dmat2(rng.next_double() - 0.5, rng.next_double() - 0.5, rng.next_double() - 0.5,
                               rng.next_double() - 0.5) * (0.01 * 256);
    // A rotated ellipse, semi-axes 0.02–0.12 in slope.
    const double phi = 2.0 * kPi * rng.next_double(), a = 0.02 + 0.1 * rng.next_double(),
                 b = 0.02 + 0.1 * rng.next_double();
    const glm::dmat2 rot(std::cos(phi), std::sin(phi), -std::sin(phi), std::cos(phi));
    const glm::dmat2 to_ellipse = rot * glm::dmat2(a, 0.0, 0.0, b);  // unit disc -> slope ellipse
    q.light_ellipse = glm::inverse(to_ellipse);
    // The quadrilateral: the ellipse's square's corners, one of them moved (no parallelogram).
    for (int c2 = 0; c2 < 4; ++c2) q.light_polygon[c2] = to_ellipse * kSquare[c2];
    q.light_polygon[2] *= 1.3;
    const NdfResult r = evaluate_ndf(*g.tree, kernel, q);
    NdfQuery brute = q;
    brute.no_tree = true;
    EXPECT_NEAR(evaluate_ndf(*g.tree, kernel, brute).value, r.value, 1e-12) << "case " << k;
    EXPECT_LE(r.value, 1.0 + 1e-12);
    // Monte Carlo over the footprint: t ~ W/Z, covered when h~(t) − n~(t) is in the ellipse.
    const glm::dmat2 A = texel_gradient(q, 256, 256);
    test::MeanEstimator<> acc;
    for (int i = 0; i < 40000; ++i) {
      const FootprintSample fs = kernel.sample({rng.next_double(), rng.next_double(), rng.next_double()});
      const glm::dvec2 s = q.half_slope + A * (fs.t - c) - test::map_slope(map, fs.triangle, fs.t);
      const glm::dvec2 u = q.light_ellipse * s;
      bool inside = glm::dot(u, u) <= 1.0;
      if (square) {
        inside = true;
        for (int c2 = 0; c2 < 4; ++c2) {
          const glm::dvec2 p0 = q.light_polygon[c2], d = q.light_polygon[(c2 + 1) % 4] - p0;
          inside = inside && d.x * (s.y - p0.y) - d.y * (s.x - p0.x) >= 0.0;
        }
      }
      acc.add(inside ? 1.0 : 0.0);
    }
    const test::Estimate<> e = acc.estimate();
    covered_cases += e.mean > 0.05;
    EXPECT_NEAR(r.value, e.mean, 5.0 * e.stderr_ + 2e-3) << "case " << k << ": query " << r.value << ", samples " << e.mean;
  }
  EXPECT_GE(covered_cases, 12) << "the cases must see the light";
}

}  // namespace
}  // namespace glint
