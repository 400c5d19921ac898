// The smooth (α = 0) specular solve of a triangle (docs/method.md §4; paper §3.8, Eq. 15–16).
#include <glint/core/rng.h>
#include <glint/ndf/smooth_solve.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>

namespace glint {
namespace {

glm::dvec2 random_in(Rng& rng, double lo, double hi) {
  return glm::dvec2(lo + (hi - lo) * rng.next_double(), lo + (hi - lo) * rng.next_double());
}

glm::dvec2 interpolate(const glm::dvec2 v[3], glm::dvec2 b) {
  return v[0] + b.x * (v[1] - v[0]) + b.y * (v[2] - v[0]);
}

// Brute force: the best point of a fine barycentric grid over (and around) the triangle,
// refined by Newton's method with a finite-difference Jacobian.
glm::dvec2 brute_force_root(const glm::dvec2 d[3]) {
  auto F = [&](glm::dvec2 b) { return interpolate(d, b); };
  glm::dvec2 best(0.0);
  double best_norm = 1e300;
  const int n = 120;
  for (int i = -n / 2; i <= 3 * n / 2; ++i) {
    for (int j = -n / 2; j <= 3 * n / 2; ++j) {
      glm::dvec2 b(double(i) / n, double(j) / n);
      double v = glm::length(F(b));
      if (v < best_norm) {
        best_norm = v;
        best = b;
      }
    }
  }
  const double h = 1e-5;
  for (int it = 0; it < 8; ++it) {
    glm::dvec2 f = F(best);
    glm::dvec2 c0 = (F(best + glm::dvec2(h, 0)) - F(best - glm::dvec2(h, 0))) / (2 * h);
    glm::dvec2 c1 = (F(best + glm::dvec2(0, h)) - F(best - glm::dvec2(0, h))) / (2 * h);
    double det = cross2(c0, c1);
    glm::dvec2 step(cross2(f, c1) / det, cross2(c0, f) / det);
    best -= step;
  }
  return best;
}

TEST(SmoothSolve, AgreesWithBruteForceRootFinding) {
  Rng rng(21);
  int inside = 0, checked = 0;
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    glm::dvec2 d[3];
    for (auto& v : d) v = random_in(rng, -1.0, 1.0) * (i % 2 ? 1.0 : 1e-3);
    if (std::abs(cross2(d[1] - d[0], d[2] - d[0])) < 1e-3 * glm::dot(d[1] - d[0], d[1] - d[0])) continue;
    glm::dvec2 b = brute_force_root(d);
    double b0 = 1.0 - b.x - b.y;
    // Skip roots within 1e-7 of an edge, where the brute force cannot decide.
    if (std::min({std::abs(b.x), std::abs(b.y), std::abs(b0)}) < 1e-7) continue;
    bool expect_inside = b.x > 0 && b.y > 0 && b0 > 0;
    SmoothSolution sol;
    bool got = solve_smooth_triangle(d[0], d[1], d[2], &sol);
    EXPECT_EQ(got, expect_inside) << b.x << " " << b.y;
    ++checked;
    if (got) {
      ++inside;
      worst = std::max(worst, glm::length(sol.barycentric - b));
      EXPECT_NEAR(sol.slope_area, 0.5 * std::abs(cross2(d[1] - d[0], d[2] - d[0])), 1e-15);
    }
  }
  std::printf("[ solve    ] %d/%d roots inside, worst barycentric difference %.3g\n", inside, checked, worst);
  EXPECT_GT(inside, 30);
  EXPECT_LE(worst, 1e-9);
}

// |∂p/∂s~| = area(Δ) / area(Δ~): finite differences of the map from a slope offset s to the
// position p(s) where the interpolated d equals s.
TEST(SmoothSolve, JacobianMatchesFiniteDifferences) {
  Rng rng(4);
  double worst = 0.0;
  int tested = 0;
  while (tested < 200) {
    glm::dvec2 p[3], d[3];
    for (auto& v : p) v = random_in(rng, -2.0, 2.0);
    for (auto& v : d) v = random_in(rng, -1.0, 1.0);
    SmoothSolution sol;
    if (!solve_smooth_triangle(d[0], d[1], d[2], &sol)) continue;
    // The position whose interpolated d equals s (unconstrained: the map is affine).
    auto position = [&](glm::dvec2 s) {
      glm::dvec2 e1 = d[1] - d[0], e2 = d[2] - d[0], r = s - d[0];
      double det = cross2(e1, e2);
      return interpolate(p, glm::dvec2(cross2(r, e2) / det, cross2(e1, r) / det));
    };
    const double h = 1e-6;
    glm::dvec2 jx = (position(glm::dvec2(h, 0)) - position(glm::dvec2(-h, 0))) / (2 * h);
    glm::dvec2 jy = (position(glm::dvec2(0, h)) - position(glm::dvec2(0, -h))) / (2 * h);
    double fd = std::abs(cross2(jx, jy));
    double area_p = 0.5 * std::abs(cross2(p[1] - p[0], p[2] - p[0]));
    double jac = area_p / sol.slope_area;
    worst = std::max(worst, std::abs(fd - jac) / jac);
    // The solution itself maps to a zero of the interpolated d.
    EXPECT_NEAR(glm::length(interpolate(d, sol.barycentric)), 0.0, 1e-12);
    ++tested;
  }
  std::printf("[ solve    ] Jacobian vs finite differences: worst relative error %.3g\n", worst);
  EXPECT_LE(worst, 1e-6);
}

TEST(SmoothSolve, SingularSystemsReturnFalse) {
  const glm::dvec2 p(0.25, -0.5), v(0.375, 0.25);
  SmoothSolution sol;
  EXPECT_FALSE(solve_smooth_triangle(p, p, p, &sol));                       // all equal
  EXPECT_FALSE(solve_smooth_triangle(glm::dvec2(0.0), glm::dvec2(0.0), glm::dvec2(0.0), &sol));
  EXPECT_FALSE(solve_smooth_triangle(-v, -v, 3.0 * v, &sol));                // two equal
  EXPECT_FALSE(solve_smooth_triangle(-v, 2.0 * v, 0.5 * v, &sol));           // collinear through 0
  EXPECT_FALSE(solve_smooth_triangle(p - v, p + 2.0 * v, p + 0.5 * v, &sol));
  // Nearly singular: edges parallel to 1e-14 relative.
  EXPECT_FALSE(solve_smooth_triangle(glm::dvec2(-1, -1e-14), glm::dvec2(1, 0), glm::dvec2(0, 1e-14), &sol));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(solve_smooth_triangle(glm::dvec2(nan, 0), glm::dvec2(1, 0), glm::dvec2(0, 1), &sol));
  // A regular tiny triangle (scale 1e-9) is fine: the threshold is relative.
  EXPECT_TRUE(solve_smooth_triangle(glm::dvec2(-1e-9, -1e-9), glm::dvec2(2e-9, -1e-9), glm::dvec2(-1e-9, 2e-9), &sol));
}

// A grid of d values (a texel grid, two triangles per cell) contains the origin exactly
// once, however it sits on edges and vertices and whatever the vertex order.
int count_solutions(const std::vector<glm::dvec2>& d, int n, Rng& rng, int diagonal_mode) {
  int count = 0;
  auto at = [&](int i, int j) { return d[j * (n + 1) + i]; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      bool diag = diagonal_mode == 2 ? ((i + j) & 1) != 0 : diagonal_mode == 1;
      std::array<glm::dvec2, 3> tris[2];
      if (diag) {
        tris[0] = {at(i, j), at(i + 1, j), at(i + 1, j + 1)};
        tris[1] = {at(i, j), at(i + 1, j + 1), at(i, j + 1)};
      } else {
        tris[0] = {at(i, j), at(i + 1, j), at(i, j + 1)};
        tris[1] = {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      }
      for (auto& t : tris) {
        // Random rotation / reflection of the vertex order: the rule is geometric.
        int r = int(rng.next_u32() % 6);
        std::array<glm::dvec2, 3> q = t;
        if (r & 1) std::swap(q[1], q[2]);
        std::rotate(q.begin(), q.begin() + (r >> 1), q.end());
        SmoothSolution sol;
        if (solve_smooth_triangle(q[0], q[1], q[2], &sol)) ++count;
      }
    }
  }
  return count;
}

TEST(SmoothSolve, SharedEdgesCountedOnce) {
  Rng rng(8);
  const int n = 6;
  // Exact (dyadic) grids: the origin at a vertex, on horizontal, vertical and diagonal
  // edges, and inside; affine and mildly warped grids.
  const glm::dvec2 offsets[] = {{3.0, 2.0}, {2.5, 2.0}, {3.0, 2.5}, {2.5, 2.5}, {2.25, 2.75}, {2.5, 2.25}};
  for (int warp = 0; warp < 2; ++warp) {
    for (glm::dvec2 off : offsets) {
      for (int mode = 0; mode < 3; ++mode) {
        std::vector<glm::dvec2> d((n + 1) * (n + 1));
        for (int j = 0; j <= n; ++j) {
          for (int i = 0; i <= n; ++i) {
            glm::dvec2 g(i, j);
            if (warp && !(i == 3 && j == 2) && !(i == 2 && j == 2) && !(i == 3 && j == 3) && !(i == 2 && j == 3))
              g += 0.125 * glm::dvec2((i * j) % 3 - 1, (i + 2 * j) % 3 - 1);
            // A sheared, scaled map: dyadic, so shared edge points stay exact.
            glm::dvec2 m(0.75 * g.x + 0.25 * g.y, -0.5 * g.x + 1.25 * g.y);
            glm::dvec2 o(0.75 * off.x + 0.25 * off.y, -0.5 * off.x + 1.25 * off.y);
            d[j * (n + 1) + i] = m - o;
          }
        }
        EXPECT_EQ(count_solutions(d, n, rng, mode), 1) << "offset " << off.x << "," << off.y << " mode " << mode
                                                       << " warp " << warp;
      }
    }
  }
  // Inexact values: a random affine grid, the origin on a shared edge as computed in
  // floating point (or anywhere): still exactly one, since the edge test is evaluated
  // antisymmetrically and both neighbours see the same value.
  int failures = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    glm::dmat2 m(random_in(rng, -1.0, 1.0), random_in(rng, -1.0, 1.0));
    if (std::abs(glm::determinant(m)) < 0.05) continue;
    glm::dvec2 target;
    int i0 = 1 + int(rng.next_u32() % 4), j0 = 1 + int(rng.next_u32() % 4);
    double t = rng.next_double();
    switch (trial % 4) {
      case 0: target = glm::dvec2(i0, j0); break;                       // a vertex
      case 1: target = glm::dvec2(i0 + t, j0); break;                   // horizontal edge
      case 2: target = glm::dvec2(i0, j0 + t); break;                   // vertical edge
      default: target = glm::dvec2(i0 + t, j0 + t); break;              // diagonal edge
    }
    std::vector<glm::dvec2> d((n + 1) * (n + 1));
    const glm::dvec2 o = m * target;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) d[j * (n + 1) + i] = m * glm::dvec2(i, j) - o;
    if (count_solutions(d, n, rng, 1) != 1) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace glint
