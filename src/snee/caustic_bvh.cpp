// src/snee/caustic_bvh.cpp — building the weighted BVH of caustic boxes (caustic_bvh.h).
#include <glint/snee/caustic_bvh.h>

#include "snee/binned_sah.h"

#include <glint/core/error.h>

#include <algorithm>
#include <array>
#include <string>

namespace glint {
namespace {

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
constexpr int kSahDepth = 31;
constexpr int kBins = 12;

}  // namespace

CausticBvh::CausticBvh(std::vector<CausticBox> boxes) : m_boxes(std::move(boxes)) {
  for (size_t i = 0; i < m_boxes.size(); ++i) check_box(m_boxes[i], i);
  if (m_boxes.size() >= (size_t(1) << 31)) throw Error("caustic BVH: too many boxes");
  if (m_boxes.empty()) return;
  m_nodes.reserve(2 * m_boxes.size() - 1);
  // The boxes that are never pruned in a subtree of their own: mixed with prunable ones they
  // would make every node above those unprunable (I_max = ∞), and the pruning would skip
  // nothing but leaves.
  const auto first_prunable = std::stable_partition(m_boxes.begin(), m_boxes.end(),
                                                    [](const CausticBox& b) { return !b.prunable; });
  const uint32_t split = uint32_t(first_prunable - m_boxes.begin());
  if (split == 0 || split == m_boxes.size()) {
    build(0, uint32_t(m_boxes.size()), 1);
    if (split > 0) m_unprunable_root = 0;
    return;
  }
  m_nodes.push_back({});
  m_unprunable_root = build(0, split, 2);
  const uint32_t right = build(split, uint32_t(m_boxes.size()), 2);
  const Node& l = m_nodes[1];
  const Node& r = m_nodes[right];
  m_nodes[0] = Node{glm::min(l.lower, r.lower), glm::max(l.upper, r.upper),
                    std::max(l.irradiance_max, r.irradiance_max), right, 0};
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
  uint32_t split = begin;
  if (extent[axis] > 0.0f && depth < kSahDepth)
    split = snee_detail::binned_sah_split<kBins>(m_boxes, begin, end, axis, c_lower, extent, centroid);
  if (split > begin && split < end) mid = split;
  else std::nth_element(m_boxes.begin() + begin, m_boxes.begin() + mid, m_boxes.begin() + end, by_axis);
  m_nodes[index].count = 0;
  build(begin, mid, depth + 1);
  m_nodes[index].first = build(mid, end, depth + 1);
  return index;
}

}  // namespace glint
