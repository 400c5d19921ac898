// src/snee/walter_bvh.cpp — the bounds and the build of the Walter et al. 2009 pruning
// hierarchy (walter_bvh.h).
#include <glint/snee/walter_bvh.h>

#include "snee/binned_sah.h"

#include <glint/core/error.h>

#include <algorithm>
#include <array>
#include <limits>
#include <string>

namespace glint {
namespace {

// Slack of every angle comparison (radians): the float storage of the nodes' axes and angles
// and the float inputs, far above double rounding.
constexpr double kAngleSlack = 1e-5;
constexpr DirectionCone kAllDirections{glm::dvec3(0.0, 0.0, 1.0), kPi};

// The angle between unit vectors, accurate near 0 and π (unlike acos of the dot product).
double angle_between(glm::dvec3 a, glm::dvec3 b) {
  return 2.0 * std::atan2(glm::length(a - b), glm::length(a + b));
}

// The largest distance |w − axis| over unit w in the cone.
double chord(const DirectionCone& c) { return c.angle >= kPi ? 2.0 : 2.0 * std::sin(0.5 * c.angle); }

glm::dvec3 unit(glm::vec3 v) { return glm::normalize(glm::dvec3(v)); }

void box_corners(glm::dvec3 lower, glm::dvec3 upper, glm::dvec3 corners[8]) {
  for (int k = 0; k < 8; ++k)
    corners[k] = glm::dvec3(k & 1 ? upper.x : lower.x, k & 2 ? upper.y : lower.y, k & 4 ? upper.z : lower.z);
}

// The directions from a box (or a triangle) to the light end.
DirectionCone light_directions(glm::dvec3 p_l, glm::dvec3 dir, bool at_infinity, const glm::dvec3* corners,
                               int count, glm::dvec3 centre, double radius) {
  if (at_infinity) return {dir, 0.0};
  return directions_towards(p_l, corners, count, centre, radius);
}

// What the lobe tests need of a node or a triangle.
struct Bounds {
  glm::dvec3 lower, upper;  // the positions' box
  DirectionCone v, l;       // directions from the positions to p_v, to the light end
  DirectionCone normals;    // the (widened) normal cone
};

bool reflection_may_hold(const Bounds& b) {
  return cones_overlap(half_vector_cone(b.v, b.l, 1.0, 1.0), b.normals);
}

// k intervals: the ratios η_l / η_v the refraction may have (up to two).
struct KRange {
  double lo, hi;
};

bool refraction_may_hold(const Bounds& b, const KRange* k, int k_count, double contrast, const glm::dvec3& p_v,
                         const glm::dvec3& p_l, bool at_infinity, const WalterBvhOptions& options) {
  if (options.spindle_test) {
    // ∠(p_l, p, p_v) ≥ β = π/2 + θ_c; the angle is at most angle(a_V, a_L) + θ_V + θ_L.
    const double beta = 0.5 * kPi + std::asin(std::min(1.0, 1.0 / contrast));
    if (b.v.angle + b.l.angle < kPi &&
        angle_between(b.v.axis, b.l.axis) + b.v.angle + b.l.angle + kAngleSlack < beta)
      return false;
    if (!at_infinity && !box_may_meet_spindle(b.lower, b.upper, p_l, p_v, beta)) return false;
  }
  if (!options.refraction_cone_test) return true;
  for (int i = 0; i < k_count; ++i) {
    // h ∝ ±(η_v v + η_l l): the sign depends on which side has the lower index.
    DirectionCone h = half_vector_cone(b.v, b.l, k[i].lo, k[i].hi);
    if (cones_overlap(h, b.normals)) return true;
    h.axis = -h.axis;
    if (cones_overlap(h, b.normals)) return true;
  }
  return false;
}

// The stored angle: rounded up, so the float holds at least the double.
float stored_angle(double angle) {
  return angle >= kPi ? float(kPi) + 1.0f : std::nextafter(float(angle + 1e-6), std::numeric_limits<float>::infinity());
}

constexpr int kSahDepth = 40;
constexpr int kBins = 12;

}  // namespace

DirectionCone directions_towards(glm::dvec3 p, const glm::dvec3* corners, int count, glm::dvec3 centre,
                                 double radius) {
  const glm::dvec3 w = p - centre;
  const double d = glm::length(w);
  if (!(d > 0.0)) return kAllDirections;
  const glm::dvec3 axis = w / d;
  double angle = kPi;
  double min_cos = 1.0;
  for (int k = 0; k < count; ++k) {
    const glm::dvec3 u = p - corners[k];
    const double len = glm::length(u);
    if (!(len > 1e-12 * d)) {
      min_cos = -1.0;  // p at a corner
      break;
    }
    min_cos = std::min(min_cos, glm::dot(u, axis) / len);
  }
  // min_cos > 0 also says that p is outside the hull (the corners lie in an open half space).
  if (min_cos > 1e-9) angle = std::acos(std::min(min_cos, 1.0));
  if (d > radius) angle = std::min(angle, std::asin(radius / d));
  return {axis, angle};
}

DirectionCone half_vector_cone(const DirectionCone& v, const DirectionCone& l, double k_lo, double k_hi) {
  const double k_mid = 0.5 * (k_lo + k_hi);
  const glm::dvec3 u0 = v.axis + k_mid * l.axis;
  const double e = chord(v) + k_hi * chord(l) + 0.5 * (k_hi - k_lo);
  const double len = glm::length(u0);
  if (!(len > e)) return kAllDirections;
  return {u0 / len, std::asin(e / len)};
}

bool cones_overlap(const DirectionCone& a, const DirectionCone& b) {
  const double reach = a.angle + b.angle + kAngleSlack;
  if (reach >= kPi) return true;
  return angle_between(a.axis, b.axis) <= reach;
}

bool box_may_meet_spindle(glm::dvec3 lower, glm::dvec3 upper, glm::dvec3 p_l, glm::dvec3 p_v, double beta) {
  const glm::dvec3 s = p_v - p_l;
  const double L = glm::length(s);
  const double sin_beta = std::sin(beta);
  if (!(L > 0.0) || !(sin_beta > 1e-6)) return true;  // no segment, or a spindle too thin to bound
  const glm::dvec3 a = s / L;
  const glm::dvec3 m = 0.5 * (p_l + p_v);
  const double R = L / (2.0 * sin_beta);
  const double c = std::sqrt(std::max(0.0, R * R - 0.25 * L * L));
  const glm::dvec3 w = 0.5 * (lower + upper) - m;
  const glm::dvec3 r = w - glm::dot(w, a) * a;
  const double r_len = glm::length(r);
  if (!(r_len > 1e-12 * (L + glm::length(w)))) return true;  // centre on the axis
  const glm::dvec3 q = m - (c / r_len) * r;                 // the circle point opposite the box
  const glm::dvec3 excess = glm::max(glm::max(lower - q, q - upper), glm::dvec3(0.0));
  const double R_slack = R * (1.0 + 1e-6);
  return glm::dot(excess, excess) <= R_slack * R_slack;
}

WalterBvh::WalterBvh(const std::vector<CasterTriangle>& triangles, const std::vector<WalterLobeInfo>& lobes,
                     const WalterBvhOptions& options)
    : m_options(options) {
  if (triangles.size() != lobes.size())
    throw Error("Walter BVH: " + std::to_string(triangles.size()) + " triangles but " +
                std::to_string(lobes.size()) + " lobe descriptions");
  if (triangles.size() >= (size_t(1) << 31)) throw Error("Walter BVH: too many triangles");
  if (!(options.clamp_radius >= 0.0)) throw Error("Walter BVH: clamp radius must be ≥ 0");
  m_prims.reserve(triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    const CasterTriangle& tri = triangles[i];
    const WalterLobeInfo& lobe = lobes[i];
    const std::string name = "Walter BVH: triangle " + std::to_string(i);
    if (lobe.dielectric && !(lobe.eta > 0.0f && std::isfinite(lobe.eta))) throw Error(name + ": η must be > 0");
    if (!(lobe.alpha_max >= 0.0f && std::isfinite(lobe.alpha_max))) throw Error(name + ": α_max must be ≥ 0");
    Prim pr{};
    pr.lower = glm::vec3(std::numeric_limits<float>::infinity());
    pr.upper = -pr.lower;
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(tri.p[j].x + tri.p[j].y + tri.p[j].z)) throw Error(name + ": corner not finite");
      pr.p[j] = tri.p[j];
      pr.lower = glm::min(pr.lower, tri.p[j]);
      pr.upper = glm::max(pr.upper, tri.p[j]);
    }
    // The normal cone: the corners' mean normals, around their mean or around frame.n
    // (always narrower than π/2, so the cap is convex and holds the spherical triangle).
    const glm::dvec3 s(tri.frame.s), t(tri.frame.t), n(tri.frame.n);
    glm::dvec3 m[3];
    for (int j = 0; j < 3; ++j) {
      const glm::dvec3 local = slope_to_normal(glm::dvec2(tri.slope[j]));
      m[j] = glm::normalize(s * local.x + t * local.y + n * local.z);
    }
    auto spread = [&](glm::dvec3 axis) {
      double a = 0.0;
      for (const glm::dvec3& mj : m) a = std::max(a, angle_between(axis, mj));
      return a;
    };
    const glm::dvec3 n_axis = unit(glm::vec3(glm::normalize(n)));
    const glm::dvec3 sum = m[0] + m[1] + m[2];
    glm::dvec3 axis = n_axis;
    if (glm::length(sum) > 1e-9) {
      const glm::dvec3 mean_axis = unit(glm::vec3(glm::normalize(sum)));
      if (spread(mean_axis) < spread(n_axis)) axis = mean_axis;
    }
    const double widen =
        lobe.alpha_max > 0.0f ? 2.0 * std::atan(0.5 * options.clamp_radius * double(lobe.alpha_max)) : 0.0;
    pr.cone_axis = glm::vec3(axis);
    pr.cone_angle = stored_angle(spread(axis) + widen);
    pr.eta = lobe.dielectric ? lobe.eta : 0.0f;
    pr.index = uint32_t(i);
    pr.n = glm::vec3(glm::normalize(n));
    if (!std::isfinite(pr.n.x + pr.n.y + pr.n.z)) throw Error(name + ": frame not finite");
    m_prims.push_back(pr);
  }
  if (m_prims.empty()) return;
  m_nodes.reserve(2 * m_prims.size());
  build(0, uint32_t(m_prims.size()), 1);
}

// Nodes in depth-first order: an inner node's left child follows it.
uint32_t WalterBvh::build(uint32_t begin, uint32_t end, int depth) {
  m_depth = std::max(m_depth, depth);
  const uint32_t index = uint32_t(m_nodes.size());
  m_nodes.push_back({});
  const float inf = std::numeric_limits<float>::infinity();
  glm::vec3 lower(inf), upper(-inf), c_lower(inf), c_upper(-inf);
  glm::dvec3 axis_sum(0.0);
  float eta_lo = inf, eta_hi = 0.0f;
  auto centroid = [](const Prim& p) { return 0.5f * (p.lower + p.upper); };
  for (uint32_t i = begin; i < end; ++i) {
    const Prim& p = m_prims[i];
    lower = glm::min(lower, p.lower);
    upper = glm::max(upper, p.upper);
    c_lower = glm::min(c_lower, centroid(p));
    c_upper = glm::max(c_upper, centroid(p));
    axis_sum += unit(p.cone_axis);
    if (p.eta > 0.0f) {
      eta_lo = std::min(eta_lo, p.eta);
      eta_hi = std::max(eta_hi, p.eta);
    }
  }
  // The normal cone: around the mean axis, reaching every triangle's cone.
  Node node{};
  node.lower = lower;
  node.upper = upper;
  node.cone_axis = glm::vec3(0.0f, 0.0f, 1.0f);
  double angle = kPi;
  if (glm::length(axis_sum) > 1e-6 * double(end - begin)) {
    node.cone_axis = glm::vec3(glm::normalize(axis_sum));
    const glm::dvec3 axis = unit(node.cone_axis);
    angle = 0.0;
    for (uint32_t i = begin; i < end; ++i)
      angle = std::max(angle, angle_between(axis, unit(m_prims[i].cone_axis)) + double(m_prims[i].cone_angle));
  }
  node.cone_angle = stored_angle(angle);
  node.eta_lo = eta_hi > 0.0f ? eta_lo : 0.0f;
  node.eta_hi = eta_hi;
  node.first = begin;
  node.count = end - begin;
  m_nodes[index] = node;
  if (end - begin <= kLeafSize || depth >= kMaxDepth) return index;

  const glm::vec3 extent = c_upper - c_lower;
  const int axis_k = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  uint32_t mid = begin + (end - begin) / 2;
  auto by_axis = [&](const Prim& a, const Prim& b) { return centroid(a)[axis_k] < centroid(b)[axis_k]; };
  bool split = false;
  if (extent[axis_k] > 0.0f && depth < kSahDepth) {
    mid = snee_detail::binned_sah_split<kBins>(m_prims, begin, end, axis_k, c_lower, extent,
                                               [&](const Prim& p) { return centroid(p); });
    split = mid > begin && mid < end;
  }
  if (!split) {
    mid = begin + (end - begin) / 2;
    std::nth_element(m_prims.begin() + begin, m_prims.begin() + mid, m_prims.begin() + end, by_axis);
  }
  m_nodes[index].count = 0;
  build(begin, mid, depth + 1);
  const uint32_t right = build(mid, end, depth + 1);
  m_nodes[index].first = right;
  return index;
}

WalterBvh::Ends WalterBvh::make_ends(glm::vec3 p_v, const LightEnd& light) {
  Ends e;
  e.p_v = glm::dvec3(p_v);
  e.p_l = glm::dvec3(light.p);
  e.dir = light.at_infinity ? glm::normalize(glm::dvec3(light.dir)) : glm::dvec3(0.0);
  e.at_infinity = light.at_infinity;
  return e;
}

uint32_t WalterBvh::node_lobes(const Node& node, const Ends& ends, uint32_t mask) const {
  if (!(node.eta_hi > 0.0f)) mask &= ~kRefract;
  if (mask == 0) return 0;
  Bounds b;
  b.lower = glm::dvec3(node.lower);
  b.upper = glm::dvec3(node.upper);
  glm::dvec3 corners[8];
  box_corners(b.lower, b.upper, corners);
  const glm::dvec3 centre = 0.5 * (b.lower + b.upper);
  const double radius = 0.5 * glm::length(b.upper - b.lower);
  b.v = directions_towards(ends.p_v, corners, 8, centre, radius);
  b.l = light_directions(ends.p_l, ends.dir, ends.at_infinity, corners, 8, centre, radius);
  b.normals = {unit(node.cone_axis), double(node.cone_angle)};
  uint32_t out = 0;
  if ((mask & kReflect) && reflection_may_hold(b)) out |= kReflect;
  if (mask & kRefract) {
    const double lo = node.eta_lo, hi = node.eta_hi;
    const KRange k[2] = {{lo, hi}, {1.0 / hi, 1.0 / lo}};
    const double contrast = std::max(hi, 1.0 / lo);
    if (refraction_may_hold(b, k, 2, contrast, ends.p_v, ends.p_l, ends.at_infinity, m_options)) out |= kRefract;
  }
  return out;
}

uint32_t WalterBvh::prim_lobes(const Prim& prim, const Ends& ends, uint32_t mask) const {
  if (!(prim.eta > 0.0f)) mask &= ~kRefract;
  if (mask == 0) return 0;
  // The lobe domains (caster_slope_triangle): sides of the base plane, with a relative slack.
  const glm::dvec3 n(prim.n), p0(prim.p[0]);
  const double side_v = glm::dot(n, ends.p_v - p0);
  const double slack_v = 1e-6 * glm::length(ends.p_v - p0);
  const glm::dvec3 to_l = ends.at_infinity ? ends.dir : ends.p_l - p0;
  const double side_l = glm::dot(n, to_l);
  const double slack_l = 1e-6 * glm::length(to_l);
  const bool v_above = side_v > slack_v, v_below = side_v < -slack_v;
  const bool l_above = side_l > slack_l, l_below = side_l < -slack_l;
  if (v_below || l_below) mask &= ~kReflect;  // reflection needs both above
  if ((v_above && l_above) || (v_below && l_below)) mask &= ~kRefract;
  if (mask == 0) return 0;

  Bounds b;
  b.lower = glm::dvec3(prim.lower);
  b.upper = glm::dvec3(prim.upper);
  const glm::dvec3 corners[3] = {glm::dvec3(prim.p[0]), glm::dvec3(prim.p[1]), glm::dvec3(prim.p[2])};
  const glm::dvec3 centre = (corners[0] + corners[1] + corners[2]) / 3.0;
  double radius = 0.0;
  for (const glm::dvec3& c : corners) radius = std::max(radius, glm::length(c - centre));
  b.v = directions_towards(ends.p_v, corners, 3, centre, radius);
  b.l = light_directions(ends.p_l, ends.dir, ends.at_infinity, corners, 3, centre, radius);
  b.normals = {unit(prim.cone_axis), double(prim.cone_angle)};
  uint32_t out = 0;
  if ((mask & kReflect) && reflection_may_hold(b)) out |= kReflect;
  if (mask & kRefract) {
    // k = η_l / η_v: p_v outside (above) sees η_v = η_ext, the light η_int, and back.
    const double eta = prim.eta;
    KRange k[2];
    int count = 0;
    if (!v_below) k[count++] = {eta, eta};
    if (!v_above) k[count++] = {1.0 / eta, 1.0 / eta};
    const double contrast = std::max(eta, 1.0 / eta);
    if (refraction_may_hold(b, k, count, contrast, ends.p_v, ends.p_l, ends.at_infinity, m_options)) out |= kRefract;
  }
  return out;
}

}  // namespace glint
