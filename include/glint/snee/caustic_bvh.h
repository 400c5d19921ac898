// glint/snee/caustic_bvh.h — the weighted bounding-volume hierarchy of caustic boxes of
// specular next event estimation (paper §4.4–4.5): for one light, each caster triangle and
// lobe (reflection, refraction) has the axis-aligned box of the receiver points its light
// reaches and the expected irradiance it brings there; a receiver point p_v asks which boxes
// contain it, with stochastic pruning of the weak ones (Eq. 18).
//
// Stochastic pruning (Eq. 18): a node whose bounds contain p is explored with probability
// q = min(1, I_max / T), I_max the largest irradiance of the boxes below it and T the user's
// threshold (T = 0: every node, the plain range query). q is the node's MARGINAL
// probability: a child is explored, given its parent was, with probability q_child /
// q_parent (≤ 1, as I_max never grows downwards), drawn independently per node (one random
// number shared along a path would correlate the boxes' choices). A box is therefore
// reached with probability Q = Π (q_child / q_parent) = min(1, I / T), I its own
// irradiance, so a candidate's weighted contribution X / Q stays near T or below: the
// purpose Eq. 18 states. (Deciding each node with its own q unconditionally would make Q
// the product of the q along the path, which vanishes under a deep tree of boxes dimmer
// than T.) An estimator that divides what it takes from a box by Q stays unbiased
// (sum_candidates_estimate's test). Boxes must have irradiance > 0, so that every one is
// reached with Q > 0. Boxes marked not prunable are always explored (I_max = ∞ above them).
#pragma once

#include <glint/core/math.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace glint {

struct CausticBox {
  glm::vec3 lower{std::numeric_limits<float>::infinity()};
  glm::vec3 upper{-std::numeric_limits<float>::infinity()};
  float irradiance = 0.0f;  // expected irradiance the box's caustic brings (W/m²), > 0
  uint32_t triangle = 0;    // the caster triangle (the caller's index)
  bool refracted = false;   // the lobe: refraction, else reflection
  // false: never pruned (reached with Q = 1 whatever T). Caustic NEE keeps smooth casters'
  // boxes so: their irradiance is a mean over the box, while a receiver point inside it
  // gets light from that triangle rarely and then much more (a specular point or none), so
  // pruning them trades few candidates for rare huge weights.
  bool prunable = true;

  bool contains(glm::vec3 p) const {
    return p.x >= lower.x && p.y >= lower.y && p.z >= lower.z && p.x <= upper.x &&
           p.y <= upper.y && p.z <= upper.z;
  }
};

class CausticBvh {
 public:
  CausticBvh() = default;
  // Builds top down, splitting by the surface area heuristic over binned box centroids,
  // one box per leaf. Throws glint::Error for a box with irradiance ≤ 0 or not finite, or
  // with non-finite or inverted bounds.
  explicit CausticBvh(std::vector<CausticBox> boxes);

  // Calls on_candidate(box_index, Q) for every box that contains p and that the stochastic
  // pruning reaches, Q its reach probability (see the header comment). threshold: T ≥ 0.
  // uniform(): a uniform number in [0, 1), drawn once per node with q < 1.
  // Allocation-free; the traversal stack holds kMaxDepth entries. nodes_visited, when given,
  // is increased by the number of nodes whose bounds were tested.
  template <class Uniform, class OnCandidate>
  void query(glm::vec3 p, float threshold, Uniform&& uniform, OnCandidate&& on_candidate,
             uint64_t* nodes_visited = nullptr) const;

  // Calls f(box_index) for every box marked not prunable that contains p (the plain range
  // query of their subtree; allocation-free).
  template <class F>
  void for_each_unprunable(glm::vec3 p, F&& f) const;

  const std::vector<CausticBox>& boxes() const { return m_boxes; }
  size_t node_count() const { return m_nodes.size(); }
  size_t bytes() const { return m_nodes.size() * sizeof(Node) + m_boxes.size() * sizeof(CausticBox); }
  int depth() const { return m_depth; }
  static constexpr int kMaxDepth = 64;

 private:
  struct Node {
    glm::vec3 lower, upper;
    float irradiance_max;
    // Leaf: first = box index, count = 1 (its bounds are the box's). Inner: first = right
    // child (the left child is the next node), count = 0.
    uint32_t first, count;
    bool contains(glm::vec3 p) const {
      return p.x >= lower.x && p.y >= lower.y && p.z >= lower.z && p.x <= upper.x && p.y <= upper.y &&
             p.z <= upper.z;
    }
  };
  uint32_t build(uint32_t begin, uint32_t end, int depth);
  std::vector<CausticBox> m_boxes;
  std::vector<Node> m_nodes;
  int m_depth = 0;
  int64_t m_unprunable_root = -1;  // the subtree of the boxes never pruned (−1: none)
};

template <class F>
void CausticBvh::for_each_unprunable(glm::vec3 p, F&& f) const {
  if (m_unprunable_root < 0) return;
  uint32_t stack[kMaxDepth + 1];
  int top = 0;
  stack[top++] = uint32_t(m_unprunable_root);
  while (top > 0) {
    const uint32_t index = stack[--top];
    const Node& n = m_nodes[index];
    if (!n.contains(p)) continue;
    if (n.count > 0) {
      f(n.first);
      continue;
    }
    stack[top++] = n.first;
    stack[top++] = index + 1;
  }
}

template <class Uniform, class OnCandidate>
void CausticBvh::query(glm::vec3 p, float threshold, Uniform&& uniform, OnCandidate&& on_candidate,
                       uint64_t* nodes_visited) const {
  if (m_nodes.empty()) return;
  uint64_t visited = 0;
  struct Entry {
    uint32_t node;
    float reach;  // the probability that its parent was explored
  };
  Entry stack[kMaxDepth + 1];
  int top = 0;
  stack[top++] = {0, 1.0f};
  while (top > 0) {
    const Entry e = stack[--top];
    const Node& n = m_nodes[e.node];
    ++visited;
    if (!n.contains(p)) continue;
    // Eq. 18: the node's marginal exploration probability q = min(1, I_max / T), reached
    // from its parent's q with probability q / q_parent, decided for this node alone.
    float reach = e.reach;
    if (threshold > 0.0f && n.irradiance_max < threshold * reach) {
      const float q = n.irradiance_max / threshold;
      if (!(uniform() * reach < q)) continue;
      reach = q;
    }
    if (n.count > 0) {
      on_candidate(n.first, reach);
      continue;
    }
    stack[top++] = {n.first, reach};
    stack[top++] = {e.node + 1, reach};
  }
  if (nodes_visited) *nodes_visited += visited;
}

}  // namespace glint
