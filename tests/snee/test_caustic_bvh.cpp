// tests/snee/test_caustic_bvh.cpp — the weighted BVH of caustic boxes and its stochastic
// pruning (paper Eq. 18): the range query, the reach probabilities, the unbiased estimate.
#include <glint/core/error.h>
#include <glint/core/rng.h>
#include <glint/snee/caustic_bvh.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

namespace glint {
namespace {

// n boxes of random size (up to `size` across) in the unit cube, irradiance log-uniform
// over `decades` decades from 1.
std::vector<CausticBox> random_boxes(int n, float size, uint64_t seed, float decades = 2.0f) {
  Rng rng(seed);
  std::vector<CausticBox> boxes(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const glm::vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
    const glm::vec3 h = 0.5f * size * glm::vec3(rng.next_float(), rng.next_float(), rng.next_float());
    boxes[size_t(i)].lower = c - h;
    boxes[size_t(i)].upper = c + h;
    boxes[size_t(i)].irradiance = std::pow(10.0f, decades * rng.next_float());
    boxes[size_t(i)].triangle = uint32_t(i);
    boxes[size_t(i)].refracted = (i % 3) == 0;
  }
  return boxes;
}

TEST(CausticBvh, ZeroThresholdIsTheBruteForceRangeQuery) {
  const CausticBvh bvh(random_boxes(500, 0.3f, 1));
  EXPECT_EQ(bvh.node_count(), 2 * bvh.boxes().size() - 1);
  EXPECT_LE(bvh.depth(), CausticBvh::kMaxDepth);
  Rng rng(2);
  size_t total = 0;
  for (int k = 0; k < 1000; ++k) {
    const glm::vec3 p(rng.next_float(), rng.next_float(), rng.next_float());
    std::set<uint32_t> expected, got;
    for (size_t i = 0; i < bvh.boxes().size(); ++i)
      if (bvh.boxes()[i].contains(p)) expected.insert(uint32_t(i));
    bvh.query(p, 0.0f, [&] { return rng.next_float(); }, [&](uint32_t i, float reach) {
      EXPECT_EQ(reach, 1.0f);
      EXPECT_TRUE(got.insert(i).second) << "box " << i << " reported twice";
    });
    EXPECT_EQ(got, expected) << "at p = " << p.x << ", " << p.y << ", " << p.z;
    total += got.size();
  }
  EXPECT_GT(total, 1000u);  // the points do hit boxes
}

TEST(CausticBvh, BoxesAreReachedWithTheirOwnEq18Probability) {
  // Overlapping boxes around one point, a threshold above most irradiances: most nodes on
  // each path have q < 1. Every box must be reached with frequency Q = min(1, I / T) — the
  // conditional decisions q_child / q_parent along its path multiplied (binomial, 5
  // standard deviations), Q the same every time the box is reached.
  std::vector<CausticBox> boxes = random_boxes(64, 2.0f, 3);
  const glm::vec3 p(0.5f);
  const CausticBvh bvh(boxes);
  const float threshold = 30.0f;
  Rng rng(4);
  std::map<uint32_t, std::pair<int, float>> reached;  // box → (count, Q)
  const int n = 200000;
  for (int k = 0; k < n; ++k)
    bvh.query(p, threshold, [&] { return rng.next_float(); }, [&](uint32_t i, float reach) {
      auto [it, inserted] = reached.try_emplace(i, 0, reach);
      EXPECT_EQ(it->second.second, reach) << "box " << i << ": Q changed between queries";
      ++it->second.first;
    });
  int boxes_with_q_below_one = 0, containing = 0, checked = 0;
  for (size_t i = 0; i < bvh.boxes().size(); ++i) {
    if (!bvh.boxes()[i].contains(p)) {
      EXPECT_EQ(reached.count(uint32_t(i)), 0u);
      continue;
    }
    ++containing;
    const float expected_q = std::min(1.0f, bvh.boxes()[i].irradiance / threshold);
    if (reached.count(uint32_t(i)) == 0) {
      EXPECT_LT(double(n) * expected_q, 10.0) << "box " << i << " never reached";
      continue;
    }
    const auto [count, q] = reached[uint32_t(i)];
    EXPECT_NEAR(q, expected_q, 1e-6f * expected_q);
    if (q < 1.0f) ++boxes_with_q_below_one;
    const double mean = double(n) * q, sd = std::sqrt(double(n) * q * (1.0 - q));
    EXPECT_LE(std::abs(count - mean), 5.0 * sd + 1.0) << "box " << i << " Q " << q;
    if (mean >= 50.0) ++checked;
  }
  EXPECT_GT(containing, 20);
  EXPECT_GT(checked, 15);
  EXPECT_GT(boxes_with_q_below_one, 10);
}

// The estimate of Σ X_i over the boxes containing p: pick one reached candidate with
// probability ∝ c_i / Q_i (c_i an approximation of X_i), return X_i / (p_pick · Q_i).
double pruned_estimate(const CausticBvh& bvh, glm::vec3 p, float threshold, const std::vector<double>& x,
                       const std::vector<double>& c, Rng& rng) {
  std::vector<std::pair<uint32_t, float>> candidates;
  bvh.query(p, threshold, [&] { return rng.next_float(); },
            [&](uint32_t i, float reach) { candidates.push_back({i, reach}); });
  double total = 0.0;
  for (auto [i, q] : candidates) total += c[i] / q;
  if (candidates.empty()) return 0.0;
  double u = rng.next_double() * total;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const auto [i, q] = candidates[k];
    const double w = c[i] / q;
    if (u < w || k + 1 == candidates.size()) return x[i] / ((w / total) * q);
    u -= w;
  }
  return 0.0;
}

TEST(CausticBvh, PrunedEstimateIsUnbiased) {
  const CausticBvh bvh(random_boxes(200, 1.5f, 5));
  const glm::vec3 p(0.45f, 0.5f, 0.55f);
  Rng rng(6);
  std::vector<double> x(bvh.boxes().size()), c(bvh.boxes().size());
  double expected = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    x[i] = bvh.boxes()[i].irradiance * (0.5 + rng.next_double());  // what the box brings
    c[i] = bvh.boxes()[i].irradiance;                               // its estimate for picking
    if (bvh.boxes()[i].contains(p)) expected += x[i];
  }
  ASSERT_GT(expected, 0.0);
  // Thresholds up to the largest irradiance (100): beyond, pruning keeps almost nothing.
  for (float threshold : {0.0f, 2.0f, 20.0f, 100.0f}) {
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < n; ++k) {
      const double e = pruned_estimate(bvh, p, threshold, x, c, rng);
      sum += e;
      sum2 += e * e;
    }
    const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1));
    EXPECT_LE(std::abs(mean - expected), 4.0 * se + 1e-9 * expected)
        << "T = " << threshold << ": mean " << mean << " ± " << se << ", expected " << expected;
  }
}

TEST(CausticBvh, DegenerateBoxesKeepTheDepthBounded) {
  // Identical boxes (no centroid extent): halving by count keeps the tree balanced.
  std::vector<CausticBox> boxes(10000);
  for (auto& b : boxes) {
    b.lower = glm::vec3(0.0f);
    b.upper = glm::vec3(1.0f);
    b.irradiance = 1.0f;
  }
  const CausticBvh bvh(boxes);
  EXPECT_LE(bvh.depth(), 16);
  int found = 0;
  Rng rng(7);
  bvh.query(glm::vec3(0.5f), 0.0f, [&] { return rng.next_float(); }, [&](uint32_t, float) { ++found; });
  EXPECT_EQ(found, 10000);
}

TEST(CausticBvh, BadBoxesAreRejected) {
  CausticBox b;
  b.lower = glm::vec3(0.0f);
  b.upper = glm::vec3(1.0f);
  b.irradiance = 0.0f;
  EXPECT_THROW(CausticBvh({b}), Error);  // never reachable by the pruning
  b.irradiance = std::nanf("");
  EXPECT_THROW(CausticBvh({b}), Error);
  b.irradiance = 1.0f;
  b.upper = glm::vec3(-1.0f);
  EXPECT_THROW(CausticBvh({b}), Error);
  b.upper = glm::vec3(std::numeric_limits<float>::infinity());
  EXPECT_THROW(CausticBvh({b}), Error);
  EXPECT_NO_THROW(CausticBvh(std::vector<CausticBox>{}));
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// A box marked not prunable is reached on every query with Q = 1, whatever T; its prunable
// neighbours keep their own probabilities.
TEST(CausticBvh, UnprunableBoxesAreAlwaysReached) {
  std::vector<CausticBox> boxes(8);
  for (size_t i = 0; i < boxes.size(); ++i) {
    boxes[i].lower = glm::vec3(-1.0f);
    boxes[i].upper = glm::vec3(1.0f + 0.1f * float(i));
    boxes[i].irradiance = 1e-3f;
    boxes[i].triangle = uint32_t(i);
    boxes[i].prunable = i != 3;
  }
  const CausticBvh bvh(boxes);
  Rng rng(9);
  int reached_unprunable = 0, reached_others = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k)
    bvh.query(glm::vec3(0.0f), 1.0f, [&] { return rng.next_float(); }, [&](uint32_t i, float reach) {
      if (bvh.boxes()[i].triangle == 3) {
        EXPECT_EQ(reach, 1.0f);
        ++reached_unprunable;
      } else {
        EXPECT_NEAR(reach, 1e-3f, 1e-9f);
        ++reached_others;
      }
    });
  EXPECT_EQ(reached_unprunable, n);
  EXPECT_LT(reached_others, 60);  // 7 boxes × 2000 × 1e-3 ≈ 14 expected
}

// Unprunable boxes interleaved in space with many dim prunable ones (a smooth caster's boxes
// over a rough caster's): the prunable ones are still pruned high in the tree, so a query
// with a large T tests few nodes beyond the unprunable boxes' own path, and every box keeps
// its probability.
TEST(CausticBvh, UnprunableBoxesDoNotKeepTheOthersFromBeingPruned) {
  std::vector<CausticBox> boxes;
  Rng place(3);
  for (uint32_t i = 0; i < 4096; ++i) {
    CausticBox b;
    const glm::vec3 c(place.next_float(), place.next_float(), place.next_float());
    b.lower = c - 0.6f;  // every box holds the centre of the unit cube
    b.upper = c + 0.6f;
    b.irradiance = 1e-4f;
    b.triangle = i;
    b.prunable = i % 64 != 0;  // 64 unprunable boxes among them
    boxes.push_back(b);
  }
  const CausticBvh bvh(boxes);
  Rng rng(5);
  uint64_t nodes = 0;
  int unprunable = 0, others = 0;
  const int n = 400;
  for (int k = 0; k < n; ++k)
    bvh.query(glm::vec3(0.5f), 1.0f, [&] { return rng.next_float(); }, [&](uint32_t i, float) {
      (bvh.boxes()[i].prunable ? others : unprunable)++;
    }, &nodes);
  EXPECT_EQ(unprunable, 64 * n);
  EXPECT_LT(others, 4032 * n * 1e-4 * 3 + 10);  // ≈ 0.4 per query expected
  // The unprunable boxes' subtree: 127 nodes; the prunable subtree is entered at its root.
  EXPECT_LT(double(nodes) / n, 140.0);
}

}  // namespace
}  // namespace glint
