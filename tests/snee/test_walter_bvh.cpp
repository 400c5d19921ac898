// tests/snee/test_walter_bvh.cpp — the Walter et al. 2009 pruning hierarchy: its bounds hold
// what they bound, every triangle with a specular point (reflection or Snell refraction,
// planted or found by Newton's method) is reported, and a flat mirror prunes most triangles.
#include <glint/core/error.h>
#include <glint/core/frame.h>
#include <glint/core/rng.h>
#include <glint/ndf/slope.h>
#include <glint/snee/walter_bvh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <utility>
#include <vector>

namespace glint {
namespace {

using Candidates = std::set<std::pair<uint32_t, bool>>;

// ---- meshes ------------------------------------------------------------------------------
// A caster triangle as render/caster_geometry.h builds one: frame.n the geometric normal on
// the vertex normals' side, frame.s along p1 − p0, the vertex normals as slopes.
CasterTriangle make_caster(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 n0, glm::vec3 n1, glm::vec3 n2) {
  CasterTriangle tri;
  tri.p[0] = p0;
  tri.p[1] = p1;
  tri.p[2] = p2;
  glm::vec3 g = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  if (glm::dot(g, n0 + n1 + n2) < 0.0f) g = -g;
  tri.frame = Frame::from_normal_tangent(g, p1 - p0);
  const glm::vec3 n[3] = {n0, n1, n2};
  for (int j = 0; j < 3; ++j) tri.slope[j] = normal_to_slope(tri.frame.to_local(glm::normalize(n[j])));
  return tri;
}

// A height field z = f(x, y) over [−1, 1]², k × k quads of two triangles, with its analytic
// normals. f returns (z, ∂z/∂x, ∂z/∂y).
using HeightField = std::function<glm::dvec3(double, double)>;
std::vector<CasterTriangle> height_field_mesh(int k, const HeightField& f) {
  auto vertex = [&](int i, int j, glm::vec3* p, glm::vec3* n) {
    const double x = -1.0 + 2.0 * i / k, y = -1.0 + 2.0 * j / k;
    const glm::dvec3 z = f(x, y);
    *p = glm::vec3(x, y, z.x);
    *n = glm::vec3(glm::normalize(glm::dvec3(-z.y, -z.z, 1.0)));
  };
  std::vector<CasterTriangle> tris;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      glm::vec3 p[4], n[4];
      vertex(i, j, &p[0], &n[0]);
      vertex(i + 1, j, &p[1], &n[1]);
      vertex(i + 1, j + 1, &p[2], &n[2]);
      vertex(i, j + 1, &p[3], &n[3]);
      tris.push_back(make_caster(p[0], p[1], p[2], n[0], n[1], n[2]));
      tris.push_back(make_caster(p[0], p[2], p[3], n[0], n[2], n[3]));
    }
  return tris;
}

std::vector<CasterTriangle> flat_mesh(int k) {
  return height_field_mesh(k, [](double, double) { return glm::dvec3(0.0); });
}
std::vector<CasterTriangle> wavy_mesh(int k) {
  return height_field_mesh(k, [](double x, double y) {
    const double a = 0.12, w = 3.0;
    return glm::dvec3(a * std::sin(w * x) * std::cos(w * y), a * w * std::cos(w * x) * std::cos(w * y),
                      -a * w * std::sin(w * x) * std::sin(w * y));
  });
}
// The cap of the unit sphere above z = 0.3 (up to 73° from the pole), outward normals.
std::vector<CasterTriangle> sphere_cap_mesh(int k) {
  std::vector<CasterTriangle> tris;
  auto vertex = [&](int i, int j) {
    const double theta = 1.27 * i / k, phi = 2.0 * kPi * j / (2 * k);
    return glm::vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < 2 * k; ++j) {
      const glm::vec3 a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      tris.push_back(make_caster(a, b, c, a, b, c));
      if (i > 0) tris.push_back(make_caster(a, c, d, a, c, d));
    }
  return tris;
}

// ---- the triangle's mean normals -----------------------------------------------------------
glm::dvec3 to_world(const Frame& f, glm::dvec3 v) {
  return glm::dvec3(f.s) * v.x + glm::dvec3(f.t) * v.y + glm::dvec3(f.n) * v.z;
}
glm::dvec3 to_local(const Frame& f, glm::dvec3 v) {
  return {glm::dot(v, glm::dvec3(f.s)), glm::dot(v, glm::dvec3(f.t)), glm::dot(v, glm::dvec3(f.n))};
}
glm::dvec2 slope_at(const CasterTriangle& tri, glm::dvec2 b) {
  return (1.0 - b.x - b.y) * glm::dvec2(tri.slope[0]) + b.x * glm::dvec2(tri.slope[1]) + b.y * glm::dvec2(tri.slope[2]);
}
glm::dvec3 point_at(const CasterTriangle& tri, glm::dvec2 b) {
  return (1.0 - b.x - b.y) * glm::dvec3(tri.p[0]) + b.x * glm::dvec3(tri.p[1]) + b.y * glm::dvec3(tri.p[2]);
}
glm::dvec3 normal_of_slope(const CasterTriangle& tri, glm::dvec2 slope) {
  return glm::normalize(to_world(tri.frame, slope_to_normal(slope)));
}

// A barycentric point of the triangle, kept 1% away from its edges.
glm::dvec2 random_bary(Rng& rng) {
  double b1 = rng.next_double(), b2 = rng.next_double();
  if (b1 + b2 > 1.0) b1 = 1.0 - b1, b2 = 1.0 - b2;
  const double shrink = 0.97;
  return shrink * glm::dvec2(b1, b2) + (1.0 - shrink) / 3.0;
}

glm::dvec3 random_unit(Rng& rng) {
  const double z = 2.0 * rng.next_double() - 1.0, phi = 2.0 * kPi * rng.next_double();
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A uniform direction of the cap of half-angle `angle` around the unit axis.
glm::dvec3 random_in_cone(Rng& rng, glm::dvec3 axis, double angle) {
  const glm::dvec3 helper = std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 s = glm::normalize(glm::cross(axis, helper)), t = glm::cross(axis, s);
  const double c = 1.0 - rng.next_double() * (1.0 - std::cos(angle));
  const double r = std::sqrt(std::max(0.0, 1.0 - c * c)), phi = 2.0 * kPi * rng.next_double();
  return glm::normalize(c * axis + r * std::cos(phi) * s + r * std::sin(phi) * t);
}

double angle_of(glm::dvec3 a, glm::dvec3 b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

Candidates query_all(const WalterBvh& bvh, glm::vec3 p_v, const LightEnd& light, WalterQueryStats* stats = nullptr) {
  Candidates out;
  bvh.query(p_v, light, [&](uint32_t i, bool refract) {
    EXPECT_TRUE(out.insert({i, refract}).second) << "triangle " << i << " reported twice";
  }, stats);
  return out;
}

LightEnd point_light(glm::dvec3 p) {
  LightEnd l;
  l.p = glm::vec3(p);
  return l;
}
LightEnd light_at_infinity(glm::dvec3 dir) {
  LightEnd l;
  l.dir = glm::vec3(glm::normalize(dir));
  l.at_infinity = true;
  return l;
}

std::vector<WalterLobeInfo> lobes_of(size_t n, WalterLobeInfo lobe) { return std::vector<WalterLobeInfo>(n, lobe); }

// ---- the bounds ----------------------------------------------------------------------------
TEST(WalterBounds, DirectionsTowardsABoxHoldEveryPointOfIt) {
  Rng rng(1);
  int narrow = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const glm::dvec3 c(rng.next_double(), rng.next_double(), rng.next_double());
    const glm::dvec3 h = 0.5 * glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double()) *
                         (trial % 2 ? 0.05 : 1.0);
    const glm::dvec3 lower = c - h, upper = c + h;
    glm::dvec3 corners[8];
    for (int k = 0; k < 8; ++k)
      corners[k] = glm::dvec3(k & 1 ? upper.x : lower.x, k & 2 ? upper.y : lower.y, k & 4 ? upper.z : lower.z);
    const glm::dvec3 p = c + 3.0 * (glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double()) - 0.5);
    const DirectionCone cone = directions_towards(p, corners, 8, c, glm::length(h));
    if (cone.angle < 0.5 * kPi) ++narrow;
    for (int s = 0; s < 50; ++s) {
      const glm::dvec3 x = lower + (upper - lower) * glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double());
      ASSERT_LE(angle_of(p - x, cone.axis), cone.angle + 1e-9) << "trial " << trial;
    }
  }
  EXPECT_GT(narrow, 1000);  // the bound is not trivial
}

TEST(WalterBounds, HalfVectorConeHoldsEveryPair) {
  Rng rng(2);
  for (int trial = 0; trial < 2000; ++trial) {
    const DirectionCone v{random_unit(rng), 0.6 * rng.next_double()};
    const DirectionCone l{random_unit(rng), trial % 3 == 0 ? 0.0 : 0.6 * rng.next_double()};
    const bool refract = trial % 2;
    const double k_lo = refract ? 0.5 + rng.next_double() : 1.0;
    const double k_hi = refract ? k_lo + 0.3 * rng.next_double() : 1.0;
    const DirectionCone h = half_vector_cone(v, l, k_lo, k_hi);
    if (h.angle >= kPi) continue;
    for (int s = 0; s < 50; ++s) {
      const glm::dvec3 vs = random_in_cone(rng, v.axis, v.angle), ls = random_in_cone(rng, l.axis, l.angle);
      const double k = k_lo + (k_hi - k_lo) * rng.next_double();
      ASSERT_LE(angle_of(vs + k * ls, h.axis), h.angle + 1e-9) << "trial " << trial;
    }
  }
}

TEST(WalterBounds, SpindleTestKeepsEveryBoxWithAPointSeeingTheSegmentWideEnough) {
  Rng rng(3);
  int rejected = 0, tested = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const glm::dvec3 p_l = 2.0 * random_unit(rng), p_v = -2.0 * random_unit(rng);
    const double beta = 0.5 * kPi + std::asin(1.0 / (1.1 + rng.next_double()));
    const glm::dvec3 c = 3.0 * (glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double()) - 0.5);
    const glm::dvec3 h = 0.3 * glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double());
    const bool may = box_may_meet_spindle(c - h, c + h, p_l, p_v, beta);
    ++tested;
    if (!may) ++rejected;
    if (may) continue;
    for (int s = 0; s < 200; ++s) {
      const glm::dvec3 x = c - h + 2.0 * h * glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double());
      ASSERT_LT(angle_of(p_l - x, p_v - x), beta) << "trial " << trial;
    }
  }
  EXPECT_GT(rejected, tested / 4);
}

// ---- reflection ----------------------------------------------------------------------------
struct Scene {
  const char* name;
  std::vector<CasterTriangle> tris;
};
std::vector<Scene> reflection_scenes() {
  return {{"flat", flat_mesh(16)}, {"wavy", wavy_mesh(20)}, {"sphere cap", sphere_cap_mesh(12)}};
}

// A random point of a random triangle, its base normal n and a microfacet normal m there:
// the mean one, or for rough lobes one inside the clamp disk around it.
struct PlantedNormal {
  uint32_t triangle = 0;
  glm::dvec3 p{0.0}, n{0.0}, m{0.0};
};
PlantedNormal plant_normal(const std::vector<CasterTriangle>& tris, float alpha, Rng& rng) {
  PlantedNormal out;
  out.triangle = rng.next_u32() % uint32_t(tris.size());
  const CasterTriangle& tri = tris[out.triangle];
  const glm::dvec2 b = random_bary(rng);
  out.p = point_at(tri, b);
  out.n = glm::dvec3(tri.frame.n);
  glm::dvec2 slope = slope_at(tri, b);
  if (alpha > 0.0f) {
    const double r = 0.999 * kClampRadius95 * alpha * std::sqrt(rng.next_double()), phi = 2.0 * kPi * rng.next_double();
    slope += r * glm::dvec2(std::cos(phi), std::sin(phi));
  }
  out.m = normal_of_slope(tri, slope);
  return out;
}

// Planted specular points: a point p of a random triangle, its mean normal m (rough: a
// microfacet normal inside the clamp disk), p_v above, the light along the mirror direction
// of v about m, near or at infinity. That triangle must be reported.
void expect_planted_reflections_reported(const std::vector<CasterTriangle>& tris, float alpha, const char* name,
                                         uint64_t seed) {
  const WalterBvh bvh(tris, lobes_of(tris.size(), {false, 1.5f, alpha}));
  Rng rng(seed);
  int planted = 0;
  while (planted < 400) {
    const PlantedNormal pn = plant_normal(tris, alpha, rng);
    const uint32_t i = pn.triangle;
    const glm::dvec3 p = pn.p, n = pn.n, m = pn.m;
    const glm::dvec3 v = random_unit(rng);
    if (glm::dot(v, n) < 0.05 || glm::dot(v, m) < 0.05) continue;
    const glm::dvec3 l = 2.0 * glm::dot(v, m) * m - v;
    if (glm::dot(l, n) < 0.05) continue;
    const glm::vec3 p_v(p + (0.3 + 3.0 * rng.next_double()) * v);
    const LightEnd light = planted % 2 ? light_at_infinity(l) : point_light(p + (0.3 + 3.0 * rng.next_double()) * l);
    const Candidates got = query_all(bvh, p_v, light);
    ASSERT_TRUE(got.count({i, false})) << name << ": planted triangle " << i << " not reported (plant " << planted
                                       << ", alpha " << alpha << ")";
    ++planted;
  }
}

TEST(WalterBvh, ReportsEveryPlantedSmoothReflection) {
  uint64_t seed = 10;
  for (const Scene& s : reflection_scenes()) expect_planted_reflections_reported(s.tris, 0.0f, s.name, ++seed);
}

TEST(WalterBvh, ReportsEveryPlantedRoughReflectionInsideTheClampRadius) {
  uint64_t seed = 20;
  for (const Scene& s : reflection_scenes())
    for (float alpha : {0.02f, 0.1f, 0.3f}) expect_planted_reflections_reported(s.tris, alpha, s.name, ++seed);
}

// Newton's method on d~(b) = h~(p(b)) − n~(b) in the triangle's base frame, from seven starts;
// true when it converges to a root inside the triangle. half(p) is the lobe's (generalized)
// half vector at p, of either sign (the slope of −h is the slope of h).
bool has_specular_point(const CasterTriangle& tri, const std::function<glm::dvec3(glm::dvec3)>& half) {
  auto d = [&](glm::dvec2 b) {
    const glm::dvec3 h = to_local(tri.frame, half(point_at(tri, b)));
    if (std::abs(h.z) < 1e-9) return glm::dvec2(1e9);
    return normal_to_slope(h) - slope_at(tri, b);
  };
  const glm::dvec2 starts[7] = {{1.0 / 3, 1.0 / 3}, {0.1, 0.1}, {0.8, 0.1}, {0.1, 0.8},
                                {0.45, 0.1}, {0.45, 0.45}, {0.1, 0.45}};
  for (glm::dvec2 b : starts) {
    for (int it = 0; it < 30; ++it) {
      const glm::dvec2 f = d(b);
      if (glm::length(f) < 1e-11) break;
      const double e = 1e-7;
      const glm::dvec2 c1 = (d(b + glm::dvec2(e, 0)) - f) / e, c2 = (d(b + glm::dvec2(0, e)) - f) / e;
      const double det = c1.x * c2.y - c1.y * c2.x;
      if (!(std::abs(det) > 1e-300)) break;
      b -= glm::dvec2(c2.y * f.x - c2.x * f.y, -c1.y * f.x + c1.x * f.y) / det;
      if (!(std::abs(b.x) < 10.0 && std::abs(b.y) < 10.0)) break;
    }
    if (glm::length(d(b)) < 1e-9 && b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0) return true;
  }
  return false;
}

// The widening 2·atan(R/2): a tiny triangle whose mean normal has slope −(R/2) u, a microfacet
// of slope +(R/2) u at the clamp radius R: 2·atan(R/2) apart (atan(R) would reject it).
TEST(WalterBvh, WideningHoldsTheClampDiskAroundATiltedMeanNormal) {
  const float alpha = 0.25f;
  const double R = kClampRadius95 * alpha;
  Rng rng(25);
  int planted = 0;
  while (planted < 400) {
    const double phi = 2.0 * kPi * rng.next_double();
    const glm::dvec2 u(std::cos(phi), std::sin(phi));
    CasterTriangle tri;
    tri.p[0] = glm::vec3(0.0f);
    tri.p[1] = glm::vec3(1e-3f, 0.0f, 0.0f);
    tri.p[2] = glm::vec3(0.0f, 1e-3f, 0.0f);
    for (glm::vec2& s : tri.slope) s = glm::vec2(-0.5 * R * u);
    const glm::dvec3 m = normal_of_slope(tri, 0.5 * R * 0.999 * u);
    const glm::dvec3 v = random_unit(rng);
    if (v.z < 0.05 || glm::dot(v, m) < 0.05) continue;
    const glm::dvec3 l = 2.0 * glm::dot(v, m) * m - v;
    if (l.z < 0.05) continue;
    const WalterBvh bvh({tri}, {{false, 1.5f, alpha}});
    const Candidates got = query_all(bvh, glm::vec3(v), point_light(l));
    ASSERT_EQ(got.size(), 1u) << "plant " << planted;
    ++planted;
  }
}

// clamp_radius = ∞ keeps the whole rough lobe: every triangle with p_v and the light above it.
TEST(WalterBvh, InfiniteClampRadiusKeepsEveryRoughTriangleOnTheRightSide) {
  const std::vector<CasterTriangle> tris = wavy_mesh(8);
  WalterBvhOptions whole_lobe;
  whole_lobe.clamp_radius = std::numeric_limits<double>::infinity();
  const WalterBvh bvh(tris, lobes_of(tris.size(), {false, 1.5f, 0.01f}), whole_lobe);
  Rng rng(26);
  for (int q = 0; q < 20; ++q) {
    const glm::dvec3 p_v(rng.next_double() - 0.5, rng.next_double() - 0.5, 0.5 + rng.next_double());
    const glm::dvec3 p_l(rng.next_double() - 0.5, rng.next_double() - 0.5, 0.5 + rng.next_double());
    const Candidates got = query_all(bvh, glm::vec3(p_v), point_light(p_l));
    for (uint32_t i = 0; i < tris.size(); ++i) {
      const glm::dvec3 n(tris[i].frame.n), p0(tris[i].p[0]);
      if (glm::dot(n, p_v - p0) > 1e-3 && glm::dot(n, p_l - p0) > 1e-3) {
        EXPECT_TRUE(got.count({i, false})) << i;
      }
    }
  }
}

TEST(WalterBvh, ReportsEveryTriangleWhereNewtonFindsASmoothReflection) {
  uint64_t seed = 30;
  for (const Scene& s : reflection_scenes()) {
    const WalterBvh bvh(s.tris, lobes_of(s.tris.size(), {}));
    Rng rng(++seed);
    int roots = 0;
    for (int trial = 0; trial < 60; ++trial) {
      const glm::dvec3 p_v(3.0 * rng.next_double() - 1.5, 3.0 * rng.next_double() - 1.5, 1.2 + 1.5 * rng.next_double());
      const bool infinity = trial % 3 == 0;
      const glm::dvec3 p_l(3.0 * rng.next_double() - 1.5, 3.0 * rng.next_double() - 1.5, 1.2 + 1.5 * rng.next_double());
      const glm::dvec3 dir = glm::normalize(glm::dvec3(rng.next_double() - 0.5, rng.next_double() - 0.5, 1.0));
      const LightEnd light = infinity ? light_at_infinity(dir) : point_light(p_l);
      const Candidates got = query_all(bvh, glm::vec3(p_v), light);
      for (uint32_t i = 0; i < s.tris.size(); ++i) {
        const glm::dvec3 n(s.tris[i].frame.n), p0(s.tris[i].p[0]);
        if (glm::dot(n, p_v - p0) <= 0.0 || glm::dot(n, infinity ? dir : p_l - p0) <= 0.0) continue;
        const bool root = has_specular_point(s.tris[i], [&](glm::dvec3 p) {
          return glm::normalize(p_v - p) + (infinity ? dir : glm::normalize(p_l - p));
        });
        if (!root) continue;
        ++roots;
        EXPECT_TRUE(got.count({i, false})) << s.name << ": triangle " << i << " holds a specular point (trial " << trial << ")";
      }
    }
    EXPECT_GT(roots, 30) << s.name;  // the configurations do have specular points
  }
}

TEST(WalterBvh, FlatMirrorPrunesMostTriangles) {
  const std::vector<CasterTriangle> tris = flat_mesh(64);  // 8192 triangles
  const WalterBvh bvh(tris, lobes_of(tris.size(), {}));
  EXPECT_LE(bvh.depth(), WalterBvh::kMaxDepth);
  Rng rng(40);
  WalterQueryStats stats;
  const int queries = 200;
  for (int q = 0; q < queries; ++q) {
    const glm::vec3 p_v(2.0f * rng.next_float() - 1.0f, 2.0f * rng.next_float() - 1.0f, 0.2f + rng.next_float());
    const glm::vec3 p_l(2.0f * rng.next_float() - 1.0f, 2.0f * rng.next_float() - 1.0f, 0.2f + rng.next_float());
    const Candidates got = query_all(bvh, p_v, point_light(p_l), &stats);
    // The mirror point p_l' reflected: the segment p_v p_l' crosses z = 0 at the specular point.
    const glm::vec3 p_m(p_l.x, p_l.y, -p_l.z);
    const glm::vec3 x = p_v + (p_m - p_v) * (p_v.z / (p_v.z - p_m.z));
    if (std::abs(x.x) < 0.99f && std::abs(x.y) < 0.99f) {
      EXPECT_FALSE(got.empty()) << "query " << q;
    }
  }
  EXPECT_EQ(stats.refract, 0u);
  const double per_query = double(stats.reflect) / queries;
  EXPECT_LT(per_query, 0.01 * double(tris.size())) << per_query << " candidates per query";
  EXPECT_LT(double(stats.nodes) / queries, 0.05 * double(bvh.node_count()));
}

// ---- refraction ----------------------------------------------------------------------------
// Planted Snell refractions: p_v on a random side, the ray p_v → p refracted through the mean
// normal m gives the direction towards the light (reversibility), which must leave on the
// other side of the base plane.
// grazing: only refractions within a few hundredths of a radian of the largest deviation
// π/2 − θ_c (grazing in the outer medium, or leaving it grazing), where the spindle is tight.
void expect_planted_refractions_reported(const std::vector<CasterTriangle>& tris, float eta, float alpha,
                                         const WalterBvhOptions& options, const char* name, uint64_t seed,
                                         bool grazing = false) {
  const WalterBvh bvh(tris, lobes_of(tris.size(), {true, eta, alpha}), options);
  Rng rng(seed);
  int planted = 0;
  const double min_cos = grazing ? 1e-4 : 0.05;  // of v and l to the base normal
  while (planted < 200) {
    const PlantedNormal pn = plant_normal(tris, alpha, rng);
    const uint32_t i = pn.triangle;
    const glm::dvec3 p = pn.p, n = pn.n, m = pn.m;
    const double side = rng.next_double() < 0.5 ? 1.0 : -1.0;  // p_v above (outside) or below
    const double eta_v = side > 0 ? 1.0 : eta, eta_l = side > 0 ? eta : 1.0;
    glm::dvec3 w = random_unit(rng);
    if (grazing) {
      // cos θ_v such that the ray is grazing on the side of the smaller index.
      const double cos_c = std::sqrt(std::max(0.0, 1.0 - sqr(std::min(eta_v, eta_l) / std::max(eta_v, eta_l))));
      const double eps = 1e-3 + 1e-2 * rng.next_double();
      const double cos_v = eta_v < eta_l ? eps : std::min(1.0, cos_c + eps);
      const glm::dvec3 u = glm::normalize(w - glm::dot(w, m) * m);
      w = side * cos_v * m + std::sqrt(1.0 - cos_v * cos_v) * u;
    }
    if (side * glm::dot(w, n) < min_cos || side * glm::dot(w, m) < min_cos) continue;
    const glm::dvec3 d = -w, nf = side * m;  // travel direction, the normal facing it
    const double cos_i = -glm::dot(d, nf), r = eta_v / eta_l;
    const double k = 1.0 - r * r * (1.0 - cos_i * cos_i);
    if (k <= 0.0) continue;  // total internal reflection
    const glm::dvec3 t = glm::normalize(r * d + (r * cos_i - std::sqrt(k)) * nf);
    if (side * glm::dot(t, n) > -min_cos) continue;
    const glm::vec3 p_v(p + (0.3 + 3.0 * rng.next_double()) * w);
    const LightEnd light = planted % 2 ? light_at_infinity(t) : point_light(p + (0.3 + 3.0 * rng.next_double()) * t);
    const Candidates got = query_all(bvh, p_v, light);
    ASSERT_TRUE(got.count({i, true})) << name << ": planted refraction at triangle " << i << " not reported (plant "
                                      << planted << ", eta " << eta << ", alpha " << alpha << ")";
    ++planted;
  }
}

TEST(WalterBvh, ReportsEveryPlantedRefraction) {
  uint64_t seed = 50;
  WalterBvhOptions spindle_only, cone_only, both;
  spindle_only.refraction_cone_test = false;
  cone_only.spindle_test = false;
  for (const Scene& s : reflection_scenes())
    for (float eta : {1.33f, 2.4f, 1.0f / 1.5f})
      for (const WalterBvhOptions& o : {spindle_only, cone_only, both}) {
        expect_planted_refractions_reported(s.tris, eta, 0.0f, o, s.name, ++seed);
        expect_planted_refractions_reported(s.tris, eta, 0.2f, o, s.name, ++seed);
      }
}

TEST(WalterBvh, ReportsEveryPlantedRefractionOfNearlyTheLargestDeviation) {
  uint64_t seed = 150;
  WalterBvhOptions spindle_only;
  spindle_only.refraction_cone_test = false;
  for (const Scene& s : reflection_scenes())
    for (float eta : {1.5f, 1.0f / 1.33f}) {
      expect_planted_refractions_reported(s.tris, eta, 0.0f, spindle_only, s.name, ++seed, true);
      expect_planted_refractions_reported(s.tris, eta, 0.0f, {}, s.name, ++seed, true);
    }
}

TEST(WalterBvh, ReportsEveryTriangleWhereNewtonFindsASnellRefraction) {
  uint64_t seed = 60;
  const float eta = 1.5f;
  for (const Scene& s : {Scene{"flat", flat_mesh(16)}, Scene{"wavy", wavy_mesh(20)}}) {
    WalterBvhOptions spindle_only;
    spindle_only.refraction_cone_test = false;
    const WalterBvh bvh(s.tris, lobes_of(s.tris.size(), {true, eta, 0.0f}));
    const WalterBvh spindle_bvh(s.tris, lobes_of(s.tris.size(), {true, eta, 0.0f}), spindle_only);
    Rng rng(++seed);
    int roots = 0;
    for (int trial = 0; trial < 60; ++trial) {
      // p_v in the medium below the sheet, the light above (a pool), or the other way round.
      const double side = trial % 2 ? 1.0 : -1.0;
      const glm::dvec3 p_v(2.0 * rng.next_double() - 1.0, 2.0 * rng.next_double() - 1.0,
                           -side * (0.4 + 1.0 * rng.next_double()));
      const glm::dvec3 p_l(2.0 * rng.next_double() - 1.0, 2.0 * rng.next_double() - 1.0, side * (0.4 + 1.0 * rng.next_double()));
      const bool infinity = trial % 3 == 0;
      const glm::dvec3 dir = glm::normalize(glm::dvec3(0.6 * (rng.next_double() - 0.5), 0.6 * (rng.next_double() - 0.5), side));
      const LightEnd light = infinity ? light_at_infinity(dir) : point_light(p_l);
      const Candidates got = query_all(bvh, glm::vec3(p_v), light);
      const Candidates got_spindle = query_all(spindle_bvh, glm::vec3(p_v), light);
      for (uint32_t i = 0; i < s.tris.size(); ++i) {
        const CasterTriangle& tri = s.tris[i];
        const glm::dvec3 n(tri.frame.n), p0(tri.p[0]);
        const double sv = glm::dot(n, p_v - p0), sl = glm::dot(n, infinity ? dir : p_l - p0);
        if (sv * sl >= 0.0) continue;
        const double eta_v = sv > 0 ? 1.0 : eta, eta_l = sv > 0 ? eta : 1.0;
        auto to_light = [&](glm::dvec3 p) { return infinity ? dir : glm::normalize(p_l - p); };
        const bool root = has_specular_point(tri, [&](glm::dvec3 p) {
          return eta_v * glm::normalize(p_v - p) + eta_l * to_light(p);
        });
        if (!root) continue;
        ++roots;
        EXPECT_TRUE(got.count({i, true})) << s.name << ": triangle " << i << " refracts (trial " << trial << ")";
        EXPECT_TRUE(got_spindle.count({i, true})) << s.name << ": the spindle rejects triangle " << i;
      }
    }
    EXPECT_GT(roots, 30) << s.name;
  }
}

TEST(WalterBvh, SpindlePrunesAFlatDielectric) {
  const std::vector<CasterTriangle> tris = flat_mesh(64);
  WalterBvhOptions spindle_only;
  spindle_only.refraction_cone_test = false;
  const WalterBvh spindle(tris, lobes_of(tris.size(), {true, 1.33f, 0.0f}), spindle_only);
  const WalterBvh both(tris, lobes_of(tris.size(), {true, 1.33f, 0.0f}));
  Rng rng(70);
  WalterQueryStats s_spindle, s_both;
  const int queries = 100;
  for (int q = 0; q < queries; ++q) {
    const glm::vec3 p_v(1.6f * rng.next_float() - 0.8f, 1.6f * rng.next_float() - 0.8f, -0.1f - 0.4f * rng.next_float());
    const glm::vec3 p_l(1.6f * rng.next_float() - 0.8f, 1.6f * rng.next_float() - 0.8f, 0.2f + rng.next_float());
    query_all(spindle, p_v, point_light(p_l), &s_spindle);
    query_all(both, p_v, point_light(p_l), &s_both);
  }
  EXPECT_EQ(s_both.reflect, 0u);  // p_v and the light on opposite sides: no reflection
  EXPECT_LT(double(s_spindle.refract) / queries, 0.5 * double(tris.size()));
  EXPECT_LT(double(s_both.refract) / queries, 0.02 * double(tris.size()));
  EXPECT_LE(s_both.refract, s_spindle.refract);
}

// ---- the interface -------------------------------------------------------------------------
TEST(WalterBvh, ConductorsHaveNoRefractionAndTheCountersCountCandidates) {
  std::vector<CasterTriangle> tris = wavy_mesh(10);
  std::vector<WalterLobeInfo> lobes(tris.size());
  for (size_t i = 0; i < lobes.size(); ++i) lobes[i] = {i % 2 == 0, 1.5f, i % 3 == 0 ? 0.2f : 0.0f};
  const WalterBvh bvh(tris, lobes);
  Rng rng(80);
  WalterQueryStats stats;
  size_t reported = 0;
  for (int q = 0; q < 100; ++q) {
    const glm::vec3 p_v(rng.next_float() - 0.5f, rng.next_float() - 0.5f, q % 2 ? 1.0f : -1.0f);
    const Candidates got = query_all(bvh, p_v, point_light(glm::dvec3(0.0, 0.0, 2.0)), &stats);
    for (const auto& c : got) EXPECT_TRUE(!c.second || lobes[c.first].dielectric) << "triangle " << c.first;
    reported += got.size();
  }
  EXPECT_EQ(stats.reflect + stats.refract, reported);
  EXPECT_GT(stats.nodes, 0u);
  EXPECT_GE(stats.triangles, stats.reflect);
}

TEST(WalterBvh, EmptyAndInvalidInput) {
  const WalterBvh empty(std::vector<CasterTriangle>{}, std::vector<WalterLobeInfo>{});
  int calls = 0;
  empty.query(glm::vec3(0.0f), point_light(glm::dvec3(1.0)), [&](uint32_t, bool) { ++calls; });
  EXPECT_EQ(calls, 0);
  const std::vector<CasterTriangle> tris = flat_mesh(2);
  EXPECT_THROW(WalterBvh(tris, lobes_of(tris.size() - 1, {})), Error);
  EXPECT_THROW(WalterBvh(tris, lobes_of(tris.size(), {true, -1.0f, 0.0f})), Error);
  EXPECT_THROW(WalterBvh(tris, lobes_of(tris.size(), {false, 1.5f, -0.1f})), Error);
}

}  // namespace
}  // namespace glint
