// src/snee/caustic_bvh.cpp — building the weighted BVH of caustic boxes (caustic_bvh.h).
#include <glint/snee/caustic_bvh.h>

#include <glint/core/error.h>

#include <algorithm>
#include <array>
#include <string>

namespace glint {
namespace {

float half_area(glm::vec3 lower, glm::vec3 upper) {
  const glm::vec3 d = glm::max(upper - lower, glm::vec3(0.0f));
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

glm::vec3 centroid(const CausticBox& b) { return 0.5f * (b.lower + b.upper); }

void check_box(const CausticBox& b, size_t index) {
  const bool finite = std::isfinite(b.lower.x + b.lower.y + b.lower.z + b.upper.x + b.upper.y + b.upper.z);
  if (!finite || b.lower.x > b.upper.x || b.lower.y > b.upper.y || b.lower.z > b.upper.z)
    throw Error("caustic box " + std::to_string(index) + ": bounds not finite or inverted");
  if (!(b.irradiance > 0.0f) || !std::isfinite(b.irradiance))
    throw Error("caustic box " + std::to_string(index) + ": irradiance " + std::to_string(b.irradiance) +
                " (must be finite and > 0, so that the pruning reaches it)");
}

// Below this depth the split falls back to halving by count, so that the depth stays
// under CausticBvh::kMaxDepth whatever the boxes.
constexpr int kSahDepth = 40;
constexpr int kBins = 12;

}  // namespace

CausticBvh::CausticBvh(std::vector<CausticBox> boxes) : m_boxes(std::move(boxes)) {
  for (size_t i = 0; i < m_boxes.size(); ++i) check_box(m_boxes[i], i);
  if (m_boxes.size() >= (size_t(1) << 31)) throw Error("caustic BVH: too many boxes");
  if (m_boxes.empty()) return;
  m_nodes.reserve(2 * m_boxes.size() - 1);
  build(0, uint32_t(m_boxes.size()), 1);
}

// Nodes in depth-first order: an inner node's left child follows it.
uint32_t CausticBvh::build(uint32_t begin, uint32_t end, int depth) {
  m_depth = std::max(m_depth, depth);
  const uint32_t index = uint32_t(m_nodes.size());
  m_nodes.push_back({});
  glm::vec3 lower(std::numeric_limits<float>::infinity()), upper(-std::numeric_limits<float>::infinity());
  glm::vec3 c_lower = lower, c_upper = upper;
  float irradiance_max = 0.0f;
  for (uint32_t i = begin; i < end; ++i) {
    const CausticBox& b = m_boxes[i];
    lower = glm::min(lower, b.lower);
    upper = glm::max(upper, b.upper);
    c_lower = glm::min(c_lower, centroid(b));
    c_upper = glm::max(c_upper, centroid(b));
    irradiance_max = std::max(irradiance_max, b.prunable ? b.irradiance : std::numeric_limits<float>::infinity());
  }
  m_nodes[index] = Node{lower, upper, irradiance_max, begin, 1};
  if (end - begin == 1) return index;

  const glm::vec3 extent = c_upper - c_lower;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  uint32_t mid = begin + (end - begin) / 2;
  auto by_axis = [axis](const CausticBox& a, const CausticBox& b) { return centroid(a)[axis] < centroid(b)[axis]; };
  if (extent[axis] > 0.0f && depth < kSahDepth) {
    // Binned SAH over the centroids: cost of a split = A_left·N_left + A_right·N_right.
    struct Bin {
      glm::vec3 lower{std::numeric_limits<float>::infinity()}, upper{-std::numeric_limits<float>::infinity()};
      uint32_t count = 0;
    };
    std::array<Bin, kBins> bins;
    auto bin_of = [&](const CausticBox& b) {
      const float t = (centroid(b)[axis] - c_lower[axis]) / extent[axis];
      return std::min(kBins - 1, int(t * float(kBins)));
    };
    for (uint32_t i = begin; i < end; ++i) {
      Bin& bin = bins[size_t(bin_of(m_boxes[i]))];
      bin.lower = glm::min(bin.lower, m_boxes[i].lower);
      bin.upper = glm::max(bin.upper, m_boxes[i].upper);
      ++bin.count;
    }
    std::array<float, kBins> left_cost{};
    Bin acc;
    for (int k = 0; k < kBins - 1; ++k) {
      acc.lower = glm::min(acc.lower, bins[size_t(k)].lower);
      acc.upper = glm::max(acc.upper, bins[size_t(k)].upper);
      acc.count += bins[size_t(k)].count;
      left_cost[size_t(k)] = half_area(acc.lower, acc.upper) * float(acc.count);
    }
    acc = Bin{};
    float best = std::numeric_limits<float>::infinity();
    int best_split = -1;
    for (int k = kBins - 1; k > 0; --k) {
      acc.lower = glm::min(acc.lower, bins[size_t(k)].lower);
      acc.upper = glm::max(acc.upper, bins[size_t(k)].upper);
      acc.count += bins[size_t(k)].count;
      const uint32_t left_count = (end - begin) - acc.count;
      if (left_count == 0 || acc.count == 0) continue;
      const float cost = left_cost[size_t(k - 1)] + half_area(acc.lower, acc.upper) * float(acc.count);
      if (cost < best) {
        best = cost;
        best_split = k;
      }
    }
    if (best_split > 0) {
      const auto split = std::partition(m_boxes.begin() + begin, m_boxes.begin() + end,
                                        [&](const CausticBox& b) { return bin_of(b) < best_split; });
      mid = uint32_t(split - m_boxes.begin());
    } else {
      std::nth_element(m_boxes.begin() + begin, m_boxes.begin() + mid, m_boxes.begin() + end, by_axis);
    }
  } else {
    std::nth_element(m_boxes.begin() + begin, m_boxes.begin() + mid, m_boxes.begin() + end, by_axis);
  }
  m_nodes[index].count = 0;
  build(begin, mid, depth + 1);
  m_nodes[index].first = build(mid, end, depth + 1);
  return index;
}

}  // namespace glint
