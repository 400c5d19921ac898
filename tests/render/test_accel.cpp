// Accel (Embree 3 behind our interface): exact hits on simple shapes, segment limits,
// agreement with a brute-force double-precision intersector, ids, threads, bad rays.
#include <glint/core/error.h>
#include <glint/core/rng.h>
#include "render/accel.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace glint {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TriangleMesh make_mesh(std::vector<glm::vec3> positions, std::vector<uint32_t> indices,
                       std::string name = "test") {
  TriangleMesh mesh;
  mesh.name = std::move(name);
  mesh.positions = std::move(positions);
  mesh.indices = std::move(indices);
  return mesh;
}

// The unit cube [0,1]^3, 12 triangles, counter-clockwise seen from outside.
TriangleMesh unit_cube() {
  std::vector<glm::vec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(float(i & 1), float((i >> 1) & 1), float(i >> 2));
  // Faces as quads (a, b, c, d) counter-clockwise from outside, split along a–c.
  const uint32_t quads[6][4] = {{0, 2, 3, 1},   // z = 0, normal −z
                                {4, 5, 7, 6},   // z = 1, +z
                                {0, 1, 5, 4},   // y = 0, −y
                                {2, 6, 7, 3},   // y = 1, +y
                                {0, 4, 6, 2},   // x = 0, −x
                                {1, 3, 7, 5}};  // x = 1, +x
  std::vector<uint32_t> idx;
  for (auto& q : quads) idx.insert(idx.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  return make_mesh(p, idx, "cube");
}

// A reference hit in double precision: Möller & Trumbore 1997, "Fast, minimum storage
// ray-triangle intersection", with the two closest t kept to recognise near-ties.
struct RefHit {
  double t = std::numeric_limits<double>::infinity();
  double t_second = std::numeric_limits<double>::infinity();
  uint32_t prim = Hit::kInvalidId;
  double min_bary = 0.0;  // smallest barycentric of the closest hit: ~0 means near an edge
  double min_edge_any = 1.0;  // smallest |barycentric| margin over all tested triangles
};

RefHit brute_force(const TriangleMesh& mesh, const Ray& ray) {
  RefHit r;
  glm::dvec3 o(ray.o), d(ray.d);
  for (uint32_t i = 0; i < mesh.triangle_count(); ++i) {
    glm::dvec3 p0(mesh.positions[mesh.indices[3 * i]]);
    glm::dvec3 p1(mesh.positions[mesh.indices[3 * i + 1]]);
    glm::dvec3 p2(mesh.positions[mesh.indices[3 * i + 2]]);
    glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, pv = glm::cross(d, e2);
    double det = glm::dot(e1, pv);
    if (det == 0.0) continue;
    double inv = 1.0 / det;
    glm::dvec3 tv = o - p0;
    double u = glm::dot(tv, pv) * inv;
    glm::dvec3 qv = glm::cross(tv, e1);
    double v = glm::dot(d, qv) * inv;
    double t = glm::dot(e2, qv) * inv;
    double margin = std::min({u, v, 1.0 - u - v});
    if (t >= ray.tmin && t <= ray.tmax) r.min_edge_any = std::min(r.min_edge_any, std::abs(margin));
    if (margin < 0.0 || t < ray.tmin || t > ray.tmax) continue;
    if (t < r.t) {
      r.t_second = r.t;
      r.t = t, r.prim = i, r.min_bary = margin;
    } else if (t < r.t_second) {
      r.t_second = t;
    }
  }
  return r;
}

TEST(Accel, SingleTriangleExactHitAndMiss) {
  std::vector<TriangleMesh> meshes{make_mesh({{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}, {0, 1, 2})};
  Accel accel(meshes);
  EXPECT_EQ(accel.mesh_count(), 1u);
  EXPECT_EQ(accel.triangle_count(), 1u);

  Hit hit;
  ASSERT_TRUE(accel.intersect(Ray{{0.25f, 0.5f, 5.0f}, {0, 0, -1}}, &hit));
  EXPECT_FLOAT_EQ(hit.t, 3.0f);
  EXPECT_NEAR(hit.u, 0.25f, 1e-6f);
  EXPECT_NEAR(hit.v, 0.5f, 1e-6f);
  EXPECT_EQ(hit.prim_id, 0u);
  EXPECT_EQ(hit.mesh_id, 0u);
  // Unnormalized, counter-clockwise front: cross(p1 − p0, p2 − p0) = (0, 0, 1), |ng| = 2·area.
  EXPECT_NEAR(hit.ng.x, 0.0f, 1e-6f);
  EXPECT_NEAR(hit.ng.y, 0.0f, 1e-6f);
  EXPECT_NEAR(hit.ng.z, 1.0f, 1e-6f);

  // An unnormalized direction: t is in units of |d|.
  ASSERT_TRUE(accel.intersect(Ray{{0.25f, 0.5f, 5.0f}, {0, 0, -2}}, &hit));
  EXPECT_FLOAT_EQ(hit.t, 1.5f);
  // From behind: same ng (it follows the winding, not the ray).
  ASSERT_TRUE(accel.intersect(Ray{{0.5f, 0.25f, -1.0f}, {0, 0, 1}}, &hit));
  EXPECT_FLOAT_EQ(hit.t, 3.0f);
  EXPECT_NEAR(hit.u, 0.5f, 1e-6f);
  EXPECT_NEAR(hit.v, 0.25f, 1e-6f);
  EXPECT_GT(hit.ng.z, 0.0f);

  // Misses leave the hit untouched: outside the triangle (u + v > 1), pointing away.
  Hit untouched;
  untouched.t = 42.0f;
  EXPECT_FALSE(accel.intersect(Ray{{0.6f, 0.6f, 5.0f}, {0, 0, -1}}, &untouched));
  EXPECT_FALSE(accel.intersect(Ray{{0.25f, 0.5f, 5.0f}, {0, 0, 1}}, &untouched));
  EXPECT_FALSE(accel.intersect(Ray{{-0.1f, 0.5f, 5.0f}, {0, 0, -1}}, &untouched));
  EXPECT_EQ(untouched.t, 42.0f);
  EXPECT_EQ(untouched.prim_id, Hit::kInvalidId);
  EXPECT_TRUE(accel.occluded(Ray{{0.25f, 0.5f, 5.0f}, {0, 0, -1}}));
  EXPECT_FALSE(accel.occluded(Ray{{0.6f, 0.6f, 5.0f}, {0, 0, -1}}));

  // A slanted ray: t and barycentrics from the plane equation.
  glm::vec3 target(0.2f, 0.3f, 2.0f), o(1.0f, -2.0f, 4.0f);
  ASSERT_TRUE(accel.intersect(Ray{o, target - o}, &hit));
  EXPECT_NEAR(hit.t, 1.0f, 1e-6f);
  EXPECT_NEAR(hit.u, 0.2f, 1e-6f);
  EXPECT_NEAR(hit.v, 0.3f, 1e-6f);
}

TEST(Accel, SegmentLimits) {
  std::vector<TriangleMesh> meshes{make_mesh({{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}, {0, 1, 2})};
  Accel accel(meshes);
  const glm::vec3 o(0.25f, 0.5f, 5.0f), d(0, 0, -1);  // hit at t = 3
  Hit hit;
  EXPECT_FALSE(accel.intersect(Ray{o, d, 0.0f, 2.9f}, &hit));
  EXPECT_FALSE(accel.occluded(Ray{o, d, 0.0f, 2.9f}));
  EXPECT_TRUE(accel.intersect(Ray{o, d, 0.0f, 3.1f}, &hit));
  EXPECT_TRUE(accel.occluded(Ray{o, d, 0.0f, 3.1f}));
  EXPECT_FALSE(accel.intersect(Ray{o, d, 3.1f, kInf}, &hit));
  EXPECT_FALSE(accel.occluded(Ray{o, d, 3.1f, kInf}));
  EXPECT_TRUE(accel.intersect(Ray{o, d, 2.9f, kInf}, &hit));
  EXPECT_TRUE(accel.occluded(Ray{o, d, 2.9f, 3.1f}));
  // A negative tmin is taken as 0: the segment behind the origin is never searched.
  EXPECT_TRUE(accel.intersect(Ray{o, d, -10.0f, kInf}, &hit));
  EXPECT_FLOAT_EQ(hit.t, 3.0f);
  EXPECT_FALSE(accel.intersect(Ray{o, -d, -10.0f, kInf}, &hit));
  // Empty and inverted segments.
  EXPECT_FALSE(accel.intersect(Ray{o, d, 3.1f, 2.9f}, &hit));
  EXPECT_FALSE(accel.occluded(Ray{o, d, 3.1f, 2.9f}));
  EXPECT_FALSE(accel.intersect(Ray{o, d, -2.0f, -1.0f}, &hit));
}

TEST(Accel, UnitCubeFromEachAxis) {
  std::vector<TriangleMesh> meshes{unit_cube()};
  Accel accel(meshes);
  EXPECT_EQ(accel.triangle_count(), 12u);
  Accel::Bounds b = accel.bounds();
  EXPECT_EQ(b.lower, glm::vec3(0.0f));
  EXPECT_EQ(b.upper, glm::vec3(1.0f));

  // Points on each face, including the centre (on the diagonal shared by the face's two
  // triangles: the robust traversal must not let it slip through) and corners of it.
  const glm::vec2 face_points[] = {{0.5f, 0.5f}, {0.3f, 0.6f}, {0.8f, 0.1f}, {0.25f, 0.25f},
                                   {0.001f, 0.999f}};
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      glm::vec3 n(0.0f);
      n[axis] = sign;  // outward normal of the face we aim at
      for (glm::vec2 fp : face_points) {
        glm::vec3 target;
        target[axis] = sign > 0 ? 1.0f : 0.0f;
        target[(axis + 1) % 3] = fp.x;
        target[(axis + 2) % 3] = fp.y;
        const float dist = 2.5f;
        Ray ray{target + dist * n, -n};
        Hit hit;
        ASSERT_TRUE(accel.intersect(ray, &hit)) << "axis " << axis << " sign " << sign;
        EXPECT_NEAR(hit.t, dist, 1e-6f);
        glm::vec3 ng = glm::normalize(hit.ng);
        EXPECT_NEAR(glm::dot(ng, n), 1.0f, 1e-6f) << "axis " << axis << " sign " << sign;
        EXPECT_NEAR(glm::length(hit.ng), 1.0f, 1e-6f);  // 2 × area of a half face
        EXPECT_LT(glm::dot(hit.ng, ray.d), 0.0f);       // seen from outside: front face
        glm::vec3 p = ray.at(hit.t);
        EXPECT_NEAR(glm::length(p - target), 0.0f, 1e-6f);
        EXPECT_TRUE(accel.occluded(ray));
        // Past the front face (tmin beyond it) the ray hits the opposite face from inside.
        ASSERT_TRUE(accel.intersect(Ray{ray.o, ray.d, dist + 0.5f, kInf}, &hit));
        EXPECT_NEAR(hit.t, dist + 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(glm::normalize(hit.ng), n), -1.0f, 1e-6f);
        EXPECT_GT(glm::dot(hit.ng, ray.d), 0.0f);  // back face
      }
    }
  }
  // From the centre: every axis direction hits at 0.5.
  Hit hit;
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      glm::vec3 d(0.0f);
      d[axis] = sign;
      ASSERT_TRUE(accel.intersect(Ray{glm::vec3(0.5f), d}, &hit));
      EXPECT_FLOAT_EQ(hit.t, 0.5f);
    }
}

struct Soup {
  std::vector<TriangleMesh> meshes;
  std::vector<Ray> rays;
};

// Small random triangles in [0,1]^3, rays from a sphere of radius 2 around it aimed at
// random points of the box (most hit) plus rays starting inside.
Soup random_soup(int triangles, int rays, uint64_t seed) {
  Rng rng(seed);
  auto u3 = [&] { return glm::vec3(rng.next_float(), rng.next_float(), rng.next_float()); };
  Soup soup;
  TriangleMesh mesh;
  mesh.name = "soup";
  for (int i = 0; i < triangles; ++i) {
    glm::vec3 c = u3();
    for (int k = 0; k < 3; ++k) {
      mesh.positions.push_back(c + 0.2f * (u3() - 0.5f));
      mesh.indices.push_back(uint32_t(mesh.positions.size() - 1));
    }
  }
  soup.meshes.push_back(std::move(mesh));
  for (int i = 0; i < rays; ++i) {
    glm::vec3 target = u3();
    glm::vec3 o;
    if (i % 4 == 3) {
      o = u3();
    } else {
      glm::vec3 w;
      do w = 2.0f * u3() - 1.0f; while (glm::dot(w, w) > 1.0f || glm::dot(w, w) < 1e-4f);
      o = glm::vec3(0.5f) + 2.0f * glm::normalize(w);
    }
    float len = 0.5f + 2.0f * rng.next_float();  // unnormalized directions
    Ray ray{o, len * glm::normalize(target - o)};
    if (i % 5 == 4) ray.tmax = 1.0f + rng.next_float();  // finite segments too
    if (i % 7 == 6) ray.tmin = 0.3f * rng.next_float();
    soup.rays.push_back(ray);
  }
  return soup;
}

TEST(Accel, RandomSoupAgreesWithBruteForceAndOccluded) {
  Soup soup = random_soup(400, 10000, 11);
  const TriangleMesh& mesh = soup.meshes[0];
  for (bool robust : {true, false}) {
    SCOPED_TRACE(robust ? "robust" : "fast");
    Accel accel(soup.meshes, AccelOptions{robust});
    int hits = 0, unexplained = 0, near_edge = 0;
    for (const Ray& ray : soup.rays) {
      Hit hit;
      const bool h = accel.intersect(ray, &hit);
      const RefHit ref = brute_force(mesh, ray);
      hits += h;
      // occluded must agree with intersect exactly, over the same segment.
      EXPECT_EQ(accel.occluded(ray), h);
      // A float intersector and a double one may disagree only at triangle edges (within
      // float rounding) or between two triangles at nearly the same t.
      const bool tie = ref.t_second <= ref.t * (1.0 + 1e-5);
      const bool edge = ref.min_edge_any < 1e-4;
      if (h != (ref.prim != Hit::kInvalidId)) {
        if (edge) { ++near_edge; continue; }
        ++unexplained;
        ADD_FAILURE() << "hit " << h << " vs reference " << ref.prim;
        continue;
      }
      if (!h) continue;
      // 1e-5 relative, plus float rounding of the origin (|o| ~ 1) for hits very close to it.
      const double tol = 1e-5 * ref.t + 2e-7 / glm::length(glm::dvec3(ray.d));
      if (std::abs(hit.t - ref.t) > tol || hit.prim_id != ref.prim) {
        if (tie || edge) { ++near_edge; continue; }
        ++unexplained;
        ADD_FAILURE() << "t " << hit.t << " vs " << ref.t << ", prim " << hit.prim_id << " vs "
                      << ref.prim;
        continue;
      }
      EXPECT_EQ(hit.mesh_id, 0u);
      // Shortening the segment just before the hit removes it; just after keeps it.
      if (!tie && ref.t > ray.tmin * 1.01) {
        EXPECT_FALSE(accel.occluded(Ray{ray.o, ray.d, ray.tmin, hit.t * (1.0f - 1e-4f)}));
        EXPECT_TRUE(accel.occluded(Ray{ray.o, ray.d, ray.tmin, hit.t * (1.0f + 1e-4f)}));
      }
    }
    RecordProperty(robust ? "near_edge_robust" : "near_edge_fast", near_edge);
    EXPECT_EQ(unexplained, 0);
    EXPECT_LE(near_edge, 5);  // edge/tie cases are rare (0 seen); many would mean a bug
    EXPECT_GT(hits, 5000);     // the rays mostly hit: the comparison is not vacuous
  }
}

TEST(Accel, MultiMeshGeometryIds) {
  // Mesh k is a triangle at z = k, except mesh 2, which is empty: ids must stay the
  // vector's indices.
  std::vector<TriangleMesh> meshes;
  for (int k = 0; k < 5; ++k) {
    float z = float(k);
    if (k == 2)
      meshes.push_back(make_mesh({}, {}, "empty"));
    else
      meshes.push_back(make_mesh({{0, 0, z}, {1, 0, z}, {0, 1, z}, {5, 5, 5}}, {3, 3, 3, 0, 1, 2}));
  }
  Accel accel(meshes);
  EXPECT_EQ(accel.mesh_count(), 5u);
  EXPECT_EQ(accel.triangle_count(), 8u);
  for (int k : {0, 1, 3, 4}) {
    Hit hit;
    // Start just above triangle k, going down: the first hit is mesh k, triangle 1 (the
    // first is degenerate: all three indices the same).
    ASSERT_TRUE(accel.intersect(Ray{{0.2f, 0.2f, float(k) + 0.5f}, {0, 0, -1}}, &hit));
    EXPECT_EQ(hit.mesh_id, uint32_t(k));
    EXPECT_EQ(hit.prim_id, 1u);
    EXPECT_NEAR(hit.t, 0.5f, 1e-6f);
  }
  Hit hit;
  ASSERT_TRUE(accel.intersect(Ray{{0.2f, 0.2f, 2.5f}, {0, 0, -1}}, &hit));
  EXPECT_EQ(hit.mesh_id, 1u);  // the empty mesh 2 is skipped over
  EXPECT_NEAR(hit.t, 1.5f, 1e-6f);
}

TEST(Accel, ParallelQueriesMatchSerial) {
  Soup soup = random_soup(2000, 20000, 5);
  Accel accel(soup.meshes);
  const size_t n = soup.rays.size();
  std::vector<Hit> serial(n), parallel(n);
  std::vector<char> serial_hit(n), parallel_hit(n), serial_occ(n), parallel_occ(n);
  for (size_t i = 0; i < n; ++i) {
    serial_hit[i] = accel.intersect(soup.rays[i], &serial[i]);
    serial_occ[i] = accel.occluded(soup.rays[i]);
  }
  for (int repeat = 0; repeat < 4; ++repeat) {
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
      parallel_hit[i] = accel.intersect(soup.rays[i], &parallel[i]);
      parallel_occ[i] = accel.occluded(soup.rays[i]);
    });
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(serial_hit[i], parallel_hit[i]) << i;
      ASSERT_EQ(serial_occ[i], parallel_occ[i]) << i;
      if (!serial_hit[i]) continue;
      // Bitwise equal: the same ray through the same immutable BVH.
      ASSERT_EQ(serial[i].t, parallel[i].t) << i;
      ASSERT_EQ(serial[i].prim_id, parallel[i].prim_id) << i;
      ASSERT_EQ(serial[i].u, parallel[i].u) << i;
      ASSERT_EQ(serial[i].v, parallel[i].v) << i;
      ASSERT_EQ(serial[i].ng, parallel[i].ng) << i;
    }
  }
}

TEST(Accel, BadRaysMissWithoutCrashing) {
  std::vector<TriangleMesh> meshes{unit_cube()};
  Accel accel(meshes);
  const glm::vec3 o(0.5f, 0.5f, 3.0f), d(0, 0, -1);
  Hit hit;
  ASSERT_TRUE(accel.intersect(Ray{o, d}, &hit));  // the good ray hits
  const std::vector<Ray> bad = {
      {{kNaN, 0.5f, 3.0f}, d},
      {o, {0.0f, kNaN, -1.0f}},
      {{kInf, 0.5f, 3.0f}, d},
      {o, {0.0f, 0.0f, -kInf}},
      {o, {0.0f, 0.0f, 0.0f}},  // zero direction
      {o, d, kNaN, kInf},
      {o, d, 0.0f, kNaN},
      {o, d, kNaN, kNaN},
      {o, d, 5.0f, 1.0f},  // inverted
      {o, d, kInf, kInf},
  };
  for (const Ray& ray : bad) {
    Hit h;
    EXPECT_FALSE(accel.intersect(ray, &h));
    EXPECT_FALSE(accel.occluded(ray));
    EXPECT_EQ(h.prim_id, Hit::kInvalidId);
  }
  // Beyond Embree's range (|component| > 1.8e18) is invalid too, even if finite.
  EXPECT_FALSE(accel.intersect(Ray{o, {0.0f, 0.0f, -1e30f}}, &hit));
  EXPECT_FALSE(accel.occluded(Ray{{0.5f, 0.5f, 1e19f}, d}));
  // Tiny and large directions within range are valid rays.
  ASSERT_TRUE(accel.intersect(Ray{o, {0.0f, 0.0f, -1e-30f}}, &hit));
  EXPECT_NEAR(hit.t * 1e-30f, 2.0f, 1e-5f);
  ASSERT_TRUE(accel.intersect(Ray{o, {0.0f, 0.0f, -1e15f}}, &hit));
  EXPECT_NEAR(hit.t * 1e15f, 2.0f, 1e-5f);
  EXPECT_TRUE(accel.occluded(Ray{o, {0.0f, 0.0f, -1e15f}}));

  // Degenerate triangles (a point, a line, NaN vertices) are never hit and do not disturb
  // the build.
  std::vector<TriangleMesh> degenerate{make_mesh(
      {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {kNaN, 0, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}},
      {0, 0, 0, 0, 1, 2, 3, 4, 5, 4, 5, 6})};
  Accel accel2(degenerate);
  // Through the segment-shaped triangle at (1,1,1) and the point-shaped one at the origin.
  EXPECT_FALSE(accel2.intersect(Ray{{1.0f, 1.0f, -1.0f}, {0, 0, 1}, 0.0f, 3.0f}, &hit));
  EXPECT_FALSE(accel2.occluded(Ray{{1.0f, 1.0f, -1.0f}, {0, 0, 1}, 0.0f, 3.0f}));
  EXPECT_FALSE(accel2.intersect(Ray{{0.0f, 0.0f, -1.0f}, {0, 0, 1}, 0.0f, 1.5f}, &hit));
  EXPECT_FALSE(accel2.occluded(Ray{{0.0f, 0.0f, -1.0f}, {0, 0, 1}, 0.0f, 1.5f}));
  ASSERT_TRUE(accel2.intersect(Ray{{0.2f, 0.2f, 2.0f}, {0, 0, -1}}, &hit));  // the good one
  EXPECT_EQ(hit.prim_id, 3u);
}

TEST(Accel, EmptySceneAndMovedFrom) {
  Hit hit;
  const Ray ray{{0, 0, 0}, {0, 0, 1}};
  Accel none;
  EXPECT_FALSE(none.intersect(ray, &hit));
  EXPECT_FALSE(none.occluded(ray));
  EXPECT_TRUE(none.bounds().empty());

  std::vector<TriangleMesh> nothing;
  Accel empty(nothing);
  EXPECT_FALSE(empty.intersect(ray, &hit));
  EXPECT_FALSE(empty.occluded(ray));
  EXPECT_TRUE(empty.bounds().empty());

  std::vector<TriangleMesh> empties{make_mesh({}, {}), make_mesh({{0, 0, 0}}, {})};
  Accel empty2(empties);
  EXPECT_EQ(empty2.triangle_count(), 0u);
  EXPECT_FALSE(empty2.intersect(ray, &hit));

  std::vector<TriangleMesh> cube{unit_cube()};
  Accel a(cube);
  const Ray in{{0.5f, 0.5f, -1.0f}, {0, 0, 1}};
  Accel b(std::move(a));
  EXPECT_TRUE(b.intersect(in, &hit));
  EXPECT_FALSE(a.intersect(in, &hit));  // NOLINT(bugprone-use-after-move): defined as empty
  EXPECT_EQ(a.triangle_count(), 0u);
  a = std::move(b);
  EXPECT_TRUE(a.occluded(in));
  a = Accel(cube);  // move-assigning over a live scene releases the old one
  EXPECT_TRUE(a.occluded(in));
  static_assert(!std::is_copy_constructible_v<Accel>);
  static_assert(std::is_nothrow_move_constructible_v<Accel>);
}

TEST(Accel, MalformedMeshesThrow) {
  auto throws = [](std::vector<TriangleMesh> meshes, const std::string& fragment) {
    try {
      Accel accel(meshes);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  throws({make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1}, "short")}, "not a multiple of 3");
  throws({unit_cube(), make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 3}, "bad.obj")},
         "mesh 1 ('bad.obj'): triangle 0 uses vertex 3 but the mesh has 3 vertices");
}

}  // namespace
}  // namespace glint
