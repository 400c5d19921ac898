// AliasTable: χ² of the bins and of the remapped uniform, zero bins never drawn, all-zero
// input uniform, and a large table (the triangles of a tessellated light).
#include <glint/core/alias_table.h>
#include <glint/core/rng.h>

#include "support/chi2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace glint {
namespace {

// Points (bin + 0.5)/n, u_remapped: density pmf(bin)·n, uniform in the remapped coordinate.
test::Chi2Result chi2_of(const AliasTable& table, const std::vector<float>& weights, size_t count, uint64_t seed) {
  const size_t n = weights.size();
  double sum = 0.0;
  for (float w : weights) sum += w;
  Rng rng(seed, seed + 1);
  test::Chi2Domain dom{{0.0, 0.0}, {1.0, 1.0}, int(n), 10};
  return test::chi2_test(
      [&](size_t) {
        float pmf = -1.0f, ur = -1.0f;
        const size_t i = table.sample(rng.next_float(), &pmf, &ur);
        EXPECT_LT(i, n);
        EXPECT_GT(weights[i], 0.0f) << i;
        EXPECT_EQ(pmf, table.pmf(i));
        return glm::dvec2((double(i) + 0.5) / double(n), ur);
      },
      count, [&](glm::dvec2 p) { return weights[std::min(size_t(p.x * double(n)), n - 1)] / sum * double(n); }, dom);
}

TEST(AliasTable, Chi2OfBinsAndRemappedUniform) {
  const std::vector<float> weights = {1.0f, 0.0f, 3.0f, 0.0f, 0.0f, 2.0f, 0.5f, 0.0f, 7.0f, 0.01f};
  const AliasTable table(weights);
  ASSERT_EQ(table.size(), weights.size());
  double pmf_sum = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    EXPECT_NEAR(table.pmf(i), weights[i] / 13.51, 1e-6) << i;
    pmf_sum += table.pmf(i);
  }
  EXPECT_NEAR(pmf_sum, 1.0, 1e-6);
  EXPECT_EQ(table.pmf(weights.size()), 0.0f);
  const test::Chi2Result r = chi2_of(table, weights, 200000, 3);
  EXPECT_TRUE(r.passed) << r.report;
  // The ends of [0, 1): never a zero bin, the remapped uniform in [0, 1).
  for (float u : {0.0f, -0.0f, 1e-30f, 0.5f, 0.99999994f, 1.0f}) {
    float pmf = 0.0f, ur = -1.0f;
    const size_t i = table.sample(u, &pmf, &ur);
    EXPECT_GT(weights[i], 0.0f) << "u = " << u;
    EXPECT_GE(ur, 0.0f);
    EXPECT_LT(ur, 1.0f);
  }
}

TEST(AliasTable, LargeTableOfAreas) {
  // 16384 bins of very different sizes, a quarter of them empty (the triangles of a sphere,
  // its poles' degenerate ones, the half facing away).
  std::vector<float> weights(16384);
  Rng place(11);
  for (size_t i = 0; i < weights.size(); ++i)
    weights[i] = i % 4 == 3 ? 0.0f : std::pow(place.next_float(), 4.0f) + 1e-7f;
  const AliasTable table(weights);
  double pmf_sum = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) pmf_sum += table.pmf(i);
  EXPECT_NEAR(pmf_sum, 1.0, 1e-4);
  // χ² over 64 groups of 256 bins.
  std::vector<float> grouped(64, 0.0f);
  for (size_t i = 0; i < weights.size(); ++i) grouped[i / 256] += weights[i];
  Rng rng(12, 13);
  double sum = 0.0;
  for (float w : grouped) sum += w;
  test::Chi2Domain dom{{0.0, 0.0}, {1.0, 1.0}, 64, 4};
  const test::Chi2Result r = test::chi2_test(
      [&](size_t) {
        float ur = 0.0f;
        const size_t i = table.sample(rng.next_float(), nullptr, &ur);
        EXPECT_GT(weights[i], 0.0f);
        return glm::dvec2((double(i / 256) + 0.5) / 64.0, ur);
      },
      400000, [&](glm::dvec2 p) { return grouped[std::min(size_t(p.x * 64.0), size_t(63))] / sum * 64.0; }, dom);
  EXPECT_TRUE(r.passed) << r.report;
}

TEST(AliasTable, AllZeroIsUniformAndEmptyIsSafe) {
  const std::vector<float> zeros(5, 0.0f);
  const AliasTable table(zeros);
  for (size_t i = 0; i < zeros.size(); ++i) EXPECT_NEAR(table.pmf(i), 0.2f, 1e-7f);
  const std::vector<float> ones(5, 1.0f);
  const test::Chi2Result r = chi2_of(table, ones, 50000, 5);
  EXPECT_TRUE(r.passed) << r.report;
  const std::vector<float> bad = {std::nanf(""), -1.0f, 2.0f, std::numeric_limits<float>::infinity()};
  const AliasTable t_bad(bad);
  EXPECT_EQ(t_bad.pmf(2), 1.0f);
  for (float u : {0.0f, 0.3f, 0.6f, 0.99f}) EXPECT_EQ(t_bad.sample(u), 2u);
  const AliasTable empty;
  float pmf = 1.0f;
  EXPECT_EQ(empty.sample(0.5f, &pmf), 0u);
  EXPECT_EQ(pmf, 0.0f);
}

}  // namespace
}  // namespace glint
