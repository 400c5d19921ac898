// tests/render/test_caster_geometry.cpp — the base frame of a caster triangle: hand-computed
// frames and slopes (flat, tilted vertex normals, uvs, winding, clamping, degenerate
// triangles), and what Scene::interaction hands a caster's material.
#include <glint/ndf/slope.h>
#include <glint/render/caster_geometry.h>
#include <glint/render/scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/expect_vec.h"
#include "support/render.h"

namespace glint {
namespace {

using test::expect_vec;

const glm::vec3 kX(1.0f, 0.0f, 0.0f), kY(0.0f, 1.0f, 0.0f), kZ(0.0f, 0.0f, 1.0f);

// The triangle (0,0,0), (1,0,0), (0,1,0), counter-clockwise seen from +z; `normals` may be
// empty (flat shading).
TriangleMesh triangle(std::vector<glm::vec3> normals = {}, std::vector<uint32_t> indices = {0, 1, 2}) {
  TriangleMesh m;
  m.positions = {glm::vec3(0.0f), kX, kY};
  m.normals = std::move(normals);
  m.indices = std::move(indices);
  return m;
}

void expect_orthonormal(const Frame& f) {
  EXPECT_NEAR(glm::length(f.s), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(f.n), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(f.s, f.n), 0.0f, 1e-6f);
  expect_vec(glm::cross(f.n, f.s), f.t, 1e-6f);  // right-handed
}

bool finite(glm::vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

TEST(CasterGeometry, FlatTriangleHasZeroSlopes) {
  for (const auto& normals : {std::vector<glm::vec3>{}, std::vector<glm::vec3>{kZ, kZ, kZ}}) {
    const TriangleSlopeFrame f = triangle_slope_frame(triangle(normals), 0);
    expect_vec(f.frame.n, kZ);
    expect_vec(f.frame.s, kX);  // dp/du of the barycentric parametrisation: p1 − p0
    expect_vec(f.frame.t, kY);
    EXPECT_FALSE(f.flipped);
    for (const glm::vec2& s : f.slope) EXPECT_EQ(s, glm::vec2(0.0f));
    EXPECT_EQ(f.slope_at({0.3f, 0.2f}), glm::vec2(0.0f));
  }
}

TEST(CasterGeometry, TiltedVertexNormalGivesItsSlope) {
  // n0 leans towards +x: its slope is (−0.3, 0) (ndf/slope.h: n~ = (−n.x/n.z, −n.y/n.z)).
  const glm::vec3 n0 = glm::normalize(glm::vec3(0.3f, 0.0f, 1.0f));
  const glm::vec3 n2 = glm::normalize(glm::vec3(0.0f, -0.5f, 1.0f));
  const TriangleSlopeFrame f = triangle_slope_frame(triangle({n0, kZ, n2}), 0);
  expect_vec(f.frame.n, kZ);
  EXPECT_NEAR(f.slope[0].x, -0.3f, 1e-6f);
  EXPECT_NEAR(f.slope[0].y, 0.0f, 1e-6f);
  EXPECT_EQ(f.slope[1], glm::vec2(0.0f));
  EXPECT_NEAR(f.slope[2].x, 0.0f, 1e-6f);
  EXPECT_NEAR(f.slope[2].y, 0.5f, 1e-6f);
  // Linear in the barycentrics: at the vertices their slopes, at the centroid the mean.
  const glm::vec2 c = f.slope_at({1.0f / 3.0f, 1.0f / 3.0f});
  EXPECT_NEAR(c.x, -0.1f, 1e-6f);
  EXPECT_NEAR(c.y, 0.5f / 3.0f, 1e-6f);
  EXPECT_EQ(f.slope_at({0.0f, 0.0f}), f.slope[0]);
  // Back to the vertex normal.
  expect_vec(f.frame.to_world(slope_to_normal(f.slope[0])), n0, 1e-6f);
}

TEST(CasterGeometry, UvsSetTheTangent) {
  // p1 sits at uv (0, 1), p2 at (1, 0): dp/du = p2 − p0 = y, so s = y, t = n × s = −x.
  TriangleMesh m = triangle({glm::normalize(glm::vec3(0.3f, 0.0f, 1.0f)), kZ, kZ});
  m.uvs = {{0.0f, 0.0f}, {0.0f, 1.0f}, {1.0f, 0.0f}};
  const TriangleSlopeFrame f = triangle_slope_frame(m, 0);
  expect_orthonormal(f.frame);
  expect_vec(f.frame.s, kY);
  expect_vec(f.frame.t, -kX);
  EXPECT_NEAR(f.slope[0].x, 0.0f, 1e-6f);
  EXPECT_NEAR(f.slope[0].y, 0.3f, 1e-6f);  // n0 local = (0, −0.3, 1)/|·|
  // A skewed mapping: s is dp/du made orthogonal to n.
  m.uvs = {{0.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};  // dp/du = x − y, dp/dv = y
  const TriangleSlopeFrame g = triangle_slope_frame(m, 0);
  expect_vec(g.frame.s, glm::normalize(kX - kY), 1e-6f);
  expect_orthonormal(g.frame);
}

TEST(CasterGeometry, WindingAndTheSideOfTheVertexNormals) {
  const glm::vec3 n0 = glm::normalize(glm::vec3(0.3f, 0.0f, 1.0f));
  // Clockwise seen from +z, vertex normals up: the base normal follows the vertex normals.
  const TriangleSlopeFrame f = triangle_slope_frame(triangle({n0, kZ, kZ}, {0, 2, 1}), 0);
  EXPECT_TRUE(f.flipped);
  expect_vec(f.frame.n, kZ);
  expect_orthonormal(f.frame);
  // The same slopes as the counter-clockwise triangle (corner 0 is p0 in both; the
  // barycentric dp/du is now p2 − p0 = y, so the slope of n0 is in (y, −x) coordinates).
  EXPECT_NEAR(f.slope[0].x, 0.0f, 1e-6f);
  EXPECT_NEAR(f.slope[0].y, 0.3f, 1e-6f);
  EXPECT_EQ(f.slope[1], glm::vec2(0.0f));
  // Without vertex normals, or when they sum to zero: the counter-clockwise normal.
  const TriangleSlopeFrame flat = triangle_slope_frame(triangle({}, {0, 2, 1}), 0);
  EXPECT_FALSE(flat.flipped);
  expect_vec(flat.frame.n, -kZ);
  const float r = std::sqrt(3.0f) / 2.0f;
  const TriangleSlopeFrame zero = triangle_slope_frame(
      triangle({kX, glm::vec3(-0.5f, r, 0.0f), glm::vec3(-0.5f, -r, 0.0f)}, {0, 2, 1}), 0);
  EXPECT_FALSE(zero.flipped);
  expect_vec(zero.frame.n, -kZ);
  // Vertex normals pointing down on a counter-clockwise triangle: flipped to −z.
  const TriangleSlopeFrame down = triangle_slope_frame(triangle({-kZ, -kZ, -n0}), 0);
  EXPECT_TRUE(down.flipped);
  expect_vec(down.frame.n, -kZ);
  expect_orthonormal(down.frame);
  expect_vec(down.frame.to_world(slope_to_normal(down.slope[2])), -n0, 1e-6f);
}

TEST(CasterGeometry, NormalsAtOrBelowTheBasePlaneAreClamped) {
  const float k = kMinVertexCos, r = std::sqrt(1.0f - k * k) / k;  // the largest |slope|
  // Tangential normals (the triple that sums to zero): each at z = kMinVertexCos, its
  // direction kept.
  const float h = std::sqrt(3.0f) / 2.0f;
  const glm::vec3 ns[3] = {kX, glm::vec3(-0.5f, h, 0.0f), glm::vec3(-0.5f, -h, 0.0f)};
  const TriangleSlopeFrame f = triangle_slope_frame(triangle({ns[0], ns[1], ns[2]}), 0);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(glm::length(f.slope[j]), r, 1e-3f * r) << j;
    const glm::vec3 m = f.frame.to_world(slope_to_normal(f.slope[j]));
    EXPECT_NEAR(glm::dot(m, f.frame.n), k, 1e-6f) << j;
    EXPECT_NEAR(glm::dot(glm::normalize(glm::vec3(m.x, m.y, 0.0f)), ns[j]), 1.0f, 1e-6f) << j;
  }
  // Just below the threshold, and below the plane: clamped; just above: kept.
  const glm::vec3 low = glm::normalize(glm::vec3(1.0f, 0.0f, 0.5f * k));
  const glm::vec3 under = glm::normalize(glm::vec3(0.0f, 1.0f, -0.3f));
  const glm::vec3 above = glm::normalize(glm::vec3(1.0f, 0.0f, 2.0f * k));
  const TriangleSlopeFrame g = triangle_slope_frame(triangle({low, under, kZ}), 0);
  EXPECT_NEAR(g.slope[0].x, -r, 1e-3f * r);
  EXPECT_NEAR(g.slope[0].y, 0.0f, 1e-6f);
  EXPECT_NEAR(g.slope[1].x, 0.0f, 1e-6f);
  EXPECT_NEAR(g.slope[1].y, -r, 1e-3f * r);
  EXPECT_NEAR(clamped_slope(Frame{}, above).x, -above.x / above.z, 1e-4f);
  // Straight down has no tangential direction: slope 0. Zero and NaN normals too.
  EXPECT_EQ(clamped_slope(Frame{}, -kZ), glm::vec2(0.0f));
  EXPECT_EQ(clamped_slope(Frame{}, glm::vec3(0.0f)), glm::vec2(0.0f));
  EXPECT_EQ(clamped_slope(Frame{}, glm::vec3(std::numeric_limits<float>::quiet_NaN())), glm::vec2(0.0f));
}

TEST(CasterGeometry, DegenerateTrianglesGetTheDefaultFrame) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const glm::vec3 tilted = glm::normalize(glm::vec3(0.3f, 0.2f, 1.0f));
  TriangleMesh m;
  m.positions = {glm::vec3(0.0f), kX, 2.0f * kX,           // collinear
                 glm::vec3(1.0f), glm::vec3(1.0f), kY,     // two corners equal
                 glm::vec3(nan), kX, kY};                  // not finite
  m.normals.assign(m.positions.size(), tilted);
  m.indices = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  for (uint32_t t = 0; t < 3; ++t) {
    const TriangleSlopeFrame f = triangle_slope_frame(m, t);
    expect_vec(f.frame.n, kZ);
    expect_vec(f.frame.s, kX);
    EXPECT_FALSE(f.flipped);
    for (const glm::vec2& s : f.slope) EXPECT_EQ(s, glm::vec2(0.0f)) << t;
  }
  // Degenerate uvs only: the frame still spans the triangle's plane, slopes finite.
  TriangleMesh u = triangle({tilted, kZ, kZ});
  u.uvs.assign(3, glm::vec2(0.5f));
  const TriangleSlopeFrame f = triangle_slope_frame(u, 0);
  expect_vec(f.frame.n, kZ);
  expect_orthonormal(f.frame);
  for (const glm::vec2& s : f.slope) EXPECT_TRUE(finite(s));
  EXPECT_NEAR(glm::length(f.slope[0]), std::sqrt(0.13f), 1e-5f);  // |(0.3, 0.2)|, rotated
}

// A conductor sphere (a caster with vertex normals) beside a diffuse rectangle: the
// interaction of a caster hit carries the triangle's frame and the slope at the hit.
TEST(CasterGeometry, SceneInteractionCarriesTheBaseFrame) {
  const auto scene = test::load_scene_xml(test::scene_xml(
      "<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/><bsdf type=\"conductor\"/></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"5\"/><translate z=\"-2\"/>"
      "</transform><bsdf type=\"diffuse\"/></shape>\n",
      "0, 0, 5", "0, 0, 0", 8, 8, 40.0, -1));
  EXPECT_TRUE(scene->material_of(0).is_caster());
  EXPECT_FALSE(scene->material_of(1).is_caster());
  EXPECT_EQ(scene->caster_frame(1, 0), nullptr);
  int sphere_hits = 0, plane_hits = 0;
  for (float x = -1.5f; x <= 1.5f; x += 0.1f) {
    RayDifferential rd;
    rd.ray.o = glm::vec3(x, 0.37f * x + 0.05f, 5.0f);
    rd.ray.d = glm::vec3(0.0f, 0.0f, -1.0f);
    Hit hit;
    ASSERT_TRUE(scene->intersect(rd.ray, &hit));
    const SurfaceInteraction si = scene->interaction(rd, hit);
    if (hit.mesh_id == 1) {
      EXPECT_FALSE(si.has_base);
      ++plane_hits;
      continue;
    }
    ++sphere_hits;
    ASSERT_TRUE(si.has_base);
    const TriangleSlopeFrame* f = scene->caster_frame(0, hit.prim_id);
    ASSERT_NE(f, nullptr);
    const TriangleSlopeFrame ref = triangle_slope_frame(scene->meshes()[0], hit.prim_id);
    expect_vec(si.base.n, ref.frame.n, 0.0f);
    expect_vec(si.base.s, ref.frame.s, 0.0f);
    EXPECT_EQ(si.base_slope, ref.slope_at({hit.u, hit.v}));
    // The base normal is the geometric one (outwards here, as the vertex normals); the
    // facet normal of the slope is close to the interpolated shading normal.
    EXPECT_NEAR(std::abs(glm::dot(si.base.n, si.ng)), 1.0f, 1e-5f);
    EXPECT_GT(glm::dot(si.base.n, si.ns), 0.99f);
    EXPECT_GT(glm::dot(si.base.to_world(slope_to_normal(si.base_slope)), si.ns), 1.0f - 1e-5f);
  }
  EXPECT_GT(sphere_hits, 10);
  EXPECT_GT(plane_hits, 4);
}

}  // namespace
}  // namespace glint
