// glint/snee/walter_bvh.h — the baseline pruning of caustic NEE: Walter et al. 2009
// ("Single scattering in refractive media with triangle mesh boundaries", SIGGRAPH 2009),
// extended to reflection and to rough casters: the baseline of the stochastically pruned
// caustic boxes (caustic_bvh.h; paper §4.2 on why it prunes reflection poorly).
//
// A BVH over the caster triangles: every node bounds its triangles' positions (an AABB) and
// their mean microfacet normals (a cone). The mean normals of a triangle are
// frame.to_world(slope_to_normal(n~(b))), n~(b) the barycentric interpolation of the vertex
// slopes (CasterTriangle): the gnomonic image of the slope triangle, a spherical triangle,
// inside any cap of half-angle < π/2 that holds its corners. For a receiver point p_v and a
// light end p_l a node is rejected when no point p of its box can hold a specular point:
//   * half-vector cone test (reflection, and refraction unless disabled): the directions
//     v(p) = unit(p_v − p), l(p) = unit(p_l − p) over the box lie in two cones, so the
//     generalized half vector h ∝ η_v v + η_l l (Walter et al. 2007 Eq. 16; η the index on
//     each end's side, η_v = η_l for reflection) lies in a cone too; the node survives when
//     that cone (or its opposite, for refraction) meets the node's normal cone;
//   * spindle test (refraction): one refraction deviates a ray by at most π/2 − θ_c
//     (θ_c = asin(1/max(η, 1/η)), the critical angle), so ∠(p_l, p, p_v) ≥ π/2 + θ_c: p lies
//     in the spindle over the segment p_l p_v (for a light at infinity in the direction d:
//     the cone of apex p_v, axis d, half-angle π/2 − θ_c). It holds for rough dielectrics too.
// At a leaf each triangle is tested alone (its own corners, normal cone and index), and
// against the lobe domains of caster_slope_triangle: reflection needs p_v and p_l above the
// base plane, refraction needs them on opposite sides. Every triangle that survives is
// reported, with reach probability 1 (no stochastic pruning).
//
// Rough casters: the lobe's microfacet normals have slopes n~(b) + s, s ~ GGX; the normal
// cone is widened to hold every |s| ≤ R = clamp_radius · α_max. No normal of a slope disk of
// radius R is farther than 2·atan(R/2) from its centre's (the gnomonic metric is largest at
// slope 0; atan(R) holds only around n~ = 0): that is the widening.
//   APPROXIMATION (a biased baseline for rough casters): the lobe's tail beyond the clamp
//   radius is dropped — with the default kClampRadius95, 5% of each lobe's mass (the disk of
//   radius R holds the anisotropic lobe's clamp ellipse). clamp_radius = ∞ keeps the whole
//   lobe (the cones then prune nothing of a rough caster). Smooth casters (α = 0) and the
//   spindle test lose nothing.
#pragma once

#include <glint/core/math.h>
#include <glint/ndf/slope.h>
#include <glint/snee/specular_triangle.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint {

// What the pruning needs of a caster triangle's material.
struct WalterLobeInfo {
  bool dielectric = false;  // a refraction lobe besides the reflection one
  float eta = 1.5f;         // dielectric: η_int / η_ext, the interior below frame.n
  float alpha_max = 0.0f;   // max(α_x, α_y) of the GGX lobe; 0: smooth
};

struct WalterBvhOptions {
  double clamp_radius = kClampRadius95;  // rough lobes: the slope radius kept, in units of α
  bool spindle_test = true;              // refraction: the deviation bound
  bool refraction_cone_test = true;      // refraction: the generalized half-vector cone
};

// Counters of one or more queries (added to, never reset by the query).
struct WalterQueryStats {
  uint64_t nodes = 0;      // nodes tested
  uint64_t triangles = 0;  // triangles tested at leaves
  uint64_t reflect = 0;    // candidates reported with refract = false
  uint64_t refract = 0;    // candidates reported with refract = true
};

// ---- the bounds (double precision; exposed for their tests) ----------------------------
// A cone of directions: every unit w with angle(w, axis) ≤ angle; angle ≥ π: every direction.
struct DirectionCone {
  glm::dvec3 axis{0.0, 0.0, 1.0};
  double angle = 0.0;
};

// The unit directions unit(p − x) over the convex hull of `corners` (the 8 corners of a box,
// or the 3 of a triangle); centre, radius: a ball holding them. Conservative: the cap of the
// corner directions when it is narrower than π/2 (a convex cap holds their spherical hull,
// the hull's projection), else asin(radius / |p − centre|), else every direction.
DirectionCone directions_towards(glm::dvec3 p, const glm::dvec3* corners, int count,
                                 glm::dvec3 centre, double radius);

// The unit directions unit(v + k l) over v ∈ V, l ∈ L, k ∈ [k_lo, k_hi] (k = η_l / η_v;
// reflection: k = 1, the half vector). v + k l stays in the ball of radius
// chord(V) + k_hi chord(L) + (k_hi − k_lo)/2 around a_V + k_mid a_L.
DirectionCone half_vector_cone(const DirectionCone& v, const DirectionCone& l, double k_lo,
                               double k_hi);

// Some direction lies in both cones.
bool cones_overlap(const DirectionCone& a, const DirectionCone& b);

// Whether some point of the box [lower, upper] may see the segment p_l p_v under an angle
// ≥ beta (> π/2): the spindle is the intersection of the balls of radius |p_l p_v| / (2 sin β)
// centred on the circle of radius |p_l p_v| · |cot β| / 2 around the segment's midpoint in its
// bisector plane; the box is tested against the ball whose centre lies opposite the box's.
bool box_may_meet_spindle(glm::dvec3 lower, glm::dvec3 upper, glm::dvec3 p_l, glm::dvec3 p_v,
                          double beta);

// ---- the hierarchy -----------------------------------------------------------------------
class WalterBvh {
 public:
  WalterBvh() = default;
  // lobes[i] describes triangles[i]. Binned SAH over the triangles' box centroids, up to
  // kLeafSize triangles per leaf. Throws glint::Error for mismatched sizes, non-finite
  // corners, η ≤ 0 or α_max < 0.
  WalterBvh(const std::vector<CasterTriangle>& triangles, const std::vector<WalterLobeInfo>& lobes,
            const WalterBvhOptions& options = {});

  // Calls on_candidate(triangle_index, refract) for every triangle and lobe that may hold a
  // specular point between p_v and the light (see the header comment); refract only for
  // dielectrics. Each (triangle, lobe) at most once. Allocation-free (a fixed stack of
  // kMaxDepth + 1 entries); thread-safe. stats, when given, is added to.
  template <class F>
  void query(glm::vec3 p_v, const LightEnd& light, F&& on_candidate,
             WalterQueryStats* stats = nullptr) const;

  size_t size() const { return m_prims.size(); }
  size_t node_count() const { return m_nodes.size(); }
  size_t bytes() const { return m_nodes.size() * sizeof(Node) + m_prims.size() * sizeof(Prim); }
  int depth() const { return m_depth; }
  const WalterBvhOptions& options() const { return m_options; }

  static constexpr int kMaxDepth = 64;
  static constexpr uint32_t kLeafSize = 4;

 private:
  static constexpr uint32_t kReflect = 1, kRefract = 2;
  struct Node {
    glm::vec3 lower, upper;
    glm::vec3 cone_axis;  // the normal cone, widened for rough lobes
    float cone_angle;
    float eta_lo, eta_hi;  // the dielectrics' η range; 0, 0: no dielectric below
    // Leaf: first = first prim, count ≥ 1. Inner: first = right child (the left child is
    // the next node), count = 0.
    uint32_t first, count;
  };
  struct Prim {
    glm::vec3 p[3];
    glm::vec3 lower, upper;
    glm::vec3 cone_axis;
    float cone_angle;
    float eta;        // 0: a conductor
    uint32_t index;   // the caller's triangle index
    glm::vec3 n;      // the base normal frame.n
  };
  struct Ends {
    glm::dvec3 p_v, p_l, dir;  // dir: towards a light at infinity
    bool at_infinity;
  };
  static Ends make_ends(glm::vec3 p_v, const LightEnd& light);
  // The lobes (kReflect | kRefract, within mask) that may survive in the node / the prim.
  uint32_t node_lobes(const Node& node, const Ends& ends, uint32_t mask) const;
  uint32_t prim_lobes(const Prim& prim, const Ends& ends, uint32_t mask) const;
  uint32_t build(uint32_t begin, uint32_t end, int depth);

  WalterBvhOptions m_options;
  std::vector<Prim> m_prims;
  std::vector<Node> m_nodes;
  int m_depth = 0;
};

template <class F>
void WalterBvh::query(glm::vec3 p_v, const LightEnd& light, F&& on_candidate,
                      WalterQueryStats* stats) const {
  if (m_nodes.empty()) return;
  const Ends ends = make_ends(p_v, light);
  struct Entry {
    uint32_t node;
    uint32_t mask;  // the lobes still alive above it
  };
  Entry stack[kMaxDepth + 1];
  int top = 0;
  stack[top++] = {0, kReflect | kRefract};
  while (top > 0) {
    const Entry e = stack[--top];
    const Node& n = m_nodes[e.node];
    if (stats) ++stats->nodes;
    const uint32_t mask = node_lobes(n, ends, e.mask);
    if (mask == 0) continue;
    if (n.count > 0) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i) {
        if (stats) ++stats->triangles;
        const uint32_t lobes = prim_lobes(m_prims[i], ends, mask);
        if (lobes & kReflect) {
          if (stats) ++stats->reflect;
          on_candidate(m_prims[i].index, false);
        }
        if (lobes & kRefract) {
          if (stats) ++stats->refract;
          on_candidate(m_prims[i].index, true);
        }
      }
      continue;
    }
    stack[top++] = {n.first, mask};
    stack[top++] = {e.node + 1, mask};
  }
}

}  // namespace glint
