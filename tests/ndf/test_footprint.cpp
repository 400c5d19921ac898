// The discrete footprint kernel (docs/method.md §5).
#include <glint/core/rng.h>
#include <glint/ndf/footprint.h>

#include <gtest/gtest.h>

#include <map>

namespace glint {
namespace {

// Z by direct summation of exp over every triangle of the bounding cells.
double direct_normalization(const FootprintKernel& k, size_t* count) {
  double z = 0.0;
  *count = 0;
  for (int64_t j = k.cell_lo().y - 2; j <= k.cell_hi().y + 2; ++j)
    for (int64_t i = k.cell_lo().x - 2; i <= k.cell_hi().x + 2; ++i)
      for (int t = 0; t < 2; ++t) {
        TexelTriangle tri{i, j, t};
        glm::dvec2 d = FootprintKernel::weight_point(tri) - k.centre();
        glm::dmat2 p = k.precision();
        double q = d.x * (p[0][0] * d.x + p[1][0] * d.y) + d.y * (p[0][1] * d.x + p[1][1] * d.y);
        if (q > k.truncation() * k.truncation()) continue;
        z += 0.5 * std::exp(-0.5 * q);
        ++*count;
        // Everything with positive weight lies inside the advertised cell range.
        EXPECT_TRUE(i >= k.cell_lo().x && i <= k.cell_hi().x && j >= k.cell_lo().y && j <= k.cell_hi().y);
      }
  return z;
}

Footprint random_footprint(Rng& rng, int size) {
  double s1 = 0.3 + 30.0 * rng.next_double(), s2 = 0.3 + 10.0 * rng.next_double();
  double phi = 2.0 * kPi * rng.next_double();
  glm::dmat2 r(std::cos(phi), std::sin(phi), -std::sin(phi), std::cos(phi));
  Footprint f;
  f.centre = {2.0 * rng.next_double() - 0.5, 2.0 * rng.next_double() - 0.5};  // also off the map
  f.covariance = r * glm::dmat2(s1 * s1, 0, 0, s2 * s2) * glm::transpose(r) / double(size * size);
  f.truncation = 2.0 + 2.0 * rng.next_double();
  return f;
}

TEST(FootprintKernel, NormalizationMatchesDirectSum) {
  Rng rng(42);
  for (int it = 0; it < 200; ++it) {
    FootprintKernel k(random_footprint(rng, 512), 512, 512);
    size_t count = 0;
    double z = direct_normalization(k, &count);
    ASSERT_NEAR(k.normalization(), z, 1e-11 * z) << "footprint " << it;
    EXPECT_DOUBLE_EQ(k.cell_count(), 0.5 * double(count));
  }
}

TEST(FootprintKernel, NormalizationApproachesContinuousGaussian) {
  // For σ >= 4 texels the discrete sum is within 1e-3 of the truncated continuous integral
  // 2π √det Σ (1 − exp(−k²/2)).
  for (double sigma : {4.0, 8.0, 20.0}) {
    FootprintKernel k(Footprint::isotropic_texels({0.37, 0.61}, sigma, 1024, 1024), 1024, 1024);
    double cont = 2.0 * kPi * sigma * sigma * (1.0 - std::exp(-4.5));
    EXPECT_NEAR(k.normalization() / cont, 1.0, 1e-3) << sigma;
  }
}

TEST(FootprintKernel, ClampsToOneTexel) {
  FootprintKernel k(Footprint::isotropic_texels({0.5, 0.5}, 0.01, 256, 256), 256, 256);
  EXPECT_TRUE(k.was_clamped());
  EXPECT_NEAR(k.covariance()[0][0], 1.0, 1e-12);
  EXPECT_NEAR(k.covariance()[1][1], 1.0, 1e-12);
  EXPECT_NEAR(k.covariance()[0][1], 0.0, 1e-12);
  // A thin anisotropic footprint keeps its long axis and gets 1 texel across.
  Footprint f;
  f.centre = {0.5, 0.5};
  double c = std::cos(0.5), s = std::sin(0.5);
  glm::dvec2 axis(c, s);
  f.covariance = (100.0 * glm::outerProduct(axis, axis) + 1e-4 * glm::outerProduct(glm::dvec2(-s, c), glm::dvec2(-s, c))) / (256.0 * 256.0);
  FootprintKernel thin(f, 256, 256);
  EXPECT_TRUE(thin.was_clamped());
  glm::dmat2 cov = thin.covariance();
  EXPECT_NEAR(glm::dot(axis, cov * axis), 100.0, 1e-9);
  EXPECT_NEAR(glm::dot(glm::dvec2(-s, c), cov * glm::dvec2(-s, c)), 1.0, 1e-9);
  FootprintKernel wide(Footprint::isotropic_texels({0.5, 0.5}, 3.0, 256, 256), 256, 256);
  EXPECT_FALSE(wide.was_clamped());
}

TEST(FootprintKernel, FromDifferentials) {
  Footprint f = Footprint::from_differentials({0.2, 0.3}, {0.01, 0.0}, {0.0, 0.02}, 0.5);
  EXPECT_NEAR(f.covariance[0][0], 0.25 * 1e-4, 1e-15);
  EXPECT_NEAR(f.covariance[1][1], 0.25 * 4e-4, 1e-15);
  EXPECT_NEAR(f.covariance[0][1], 0.0, 1e-15);
}

TEST(FootprintKernel, TriangleAtAndCentroid) {
  Rng rng(5);
  for (int it = 0; it < 1000; ++it) {
    glm::dvec2 t(200.0 * rng.next_double() - 100.0, 200.0 * rng.next_double() - 100.0);
    TexelTriangle tri = FootprintKernel::triangle_at(t);
    glm::dvec2 l = t - glm::dvec2(double(tri.i), double(tri.j));
    ASSERT_TRUE(l.x >= 0 && l.x < 1 && l.y >= 0 && l.y < 1);
    EXPECT_EQ(tri.k, l.x >= l.y ? 0 : 1);
  }
  EXPECT_EQ(FootprintKernel::centroid({3, 4, 0}), glm::dvec2(3 + 2.0 / 3, 4 + 1.0 / 3));
  EXPECT_EQ(FootprintKernel::centroid({3, 4, 1}), glm::dvec2(3 + 1.0 / 3, 4 + 2.0 / 3));
}

}  // namespace
}  // namespace glint
