// The `lathe` surface of revolution: triangle counts, the spline through the profile's
// points, unit outward normals that agree with the faces, consistent winding (open ends as
// the only boundary, no degenerate triangles on the axis), area of a straight profile
// against the cylinder's, bad parameters.
#include <glint/core/error.h>
#include <glint/render/shapes.h>

#include "support/mesh.h"
#include "support/scratch.h"

#include <gtest/gtest.h>

#include <cmath>

namespace glint {
namespace {

using test::check_shape;
using test::error_of;
using test::geometric_normal;
using test::total_area;

LatheDesc lathe(std::vector<glm::dvec2> profile, int segments = 128, int subdivisions = 8) {
  LatheDesc d;
  d.profile = std::move(profile);
  d.segments = segments;
  d.subdivisions = subdivisions;
  return d;
}

const std::vector<glm::dvec2> kVase = {{0.3, 0.0}, {0.5, 0.4}, {0.2, 0.8}, {0.25, 1.0}};

TEST(Lathe, StraightProfileIsACylinder) {
  const TriangleMesh m = make_lathe(lathe({{1.0, 0.0}, {1.0, 2.0}}, 64, 4));
  EXPECT_EQ(m.name, "lathe");
  EXPECT_EQ(m.triangle_count(), size_t(2 * 64 * 4));
  check_shape(m, 0.998f);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(glm::vec2(m.positions[i])), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(m.normals[i] - glm::normalize(glm::vec3(m.positions[i].x, m.positions[i].y, 0))),
                0.0f, 1e-5f);
    EXPECT_NEAR(m.uvs[i].y, m.positions[i].z / 2, 1e-5f);  // v: arc length
  }
  const double exact = 2 * kPi * 2, rel = 1.0 - total_area(m) / exact, x = sqr(kPi / 64);
  EXPECT_GT(rel, 0.0);
  EXPECT_NEAR(rel, x / 6, 0.01 * x);
}

TEST(Lathe, VaseThroughItsPointsWithOutwardNormals) {
  const int segments = 96, subdivisions = 6;
  const TriangleMesh m = make_lathe(lathe(kVase, segments, subdivisions));
  const size_t rings = 3 * subdivisions + 1;
  EXPECT_EQ(m.positions.size(), rings * (segments + 1));
  EXPECT_EQ(m.triangle_count(), size_t(2 * segments) * (rings - 1));
  check_shape(m, 0.96f);  // 6 samples per segment: the neck bends fast
  // Ring k·subdivisions is the profile's point k.
  for (size_t k = 0; k < kVase.size(); ++k)
    for (int j = 0; j <= segments; ++j) {
      const glm::vec3 p = m.positions[k * subdivisions * (segments + 1) + j];
      EXPECT_NEAR(glm::length(glm::vec2(p)), kVase[k].x, 1e-5f);
      EXPECT_NEAR(p.z, kVase[k].y, 1e-6f);
    }
  // Written from the bottom up: normals and faces point away from the axis.
  for (size_t i = 0; i < m.positions.size(); ++i)
    EXPECT_GT(glm::dot(m.normals[i], glm::vec3(m.positions[i].x, m.positions[i].y, 0)), 0.0f) << i;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 p = test::corner(m, t, 0);
    EXPECT_GT(glm::dot(geometric_normal(m, t), glm::vec3(p.x, p.y, 0)), 0.0f) << t;
  }
  const test::EdgeCount e = test::count_edges(m);
  EXPECT_EQ(e.repeated, 0u);
  EXPECT_EQ(e.boundary, 2u * segments);  // open at the bottom and the top
}

TEST(Lathe, BaseOnTheAxisClosesTheBottom) {
  // From the axis outwards along the base, then up: the normals point down under the base.
  const int segments = 32, subdivisions = 4;
  const TriangleMesh m = make_lathe(lathe({{0.0, 0.0}, {0.4, 0.0}, {0.5, 0.6}}, segments, subdivisions));
  check_shape(m, 0.9f);  // no degenerate triangle at the axis
  const size_t rings = 2 * subdivisions + 1;
  EXPECT_EQ(m.triangle_count(), size_t(segments) * (2 * (rings - 1) - 1));
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (glm::length(glm::vec2(m.positions[i])) < 1e-6f) {
      EXPECT_NEAR(glm::length(m.normals[i] - glm::vec3(0, 0, -1)), 0.0f, 1e-5f);
    }
  const test::EdgeCount e = test::count_edges(m);
  EXPECT_EQ(e.repeated, 0u);
  EXPECT_EQ(e.boundary, size_t(segments));  // the rim only
  // flip_normals: towards the axis and up.
  const TriangleMesh f = make_lathe(lathe({{0.0, 0.0}, {0.4, 0.0}, {0.5, 0.6}}, segments, subdivisions),
                                    glm::mat4(1), true);
  check_shape(f, 0.9f);
}

TEST(Lathe, BadParameters) {
  EXPECT_CONTAINS(error_of([] { make_lathe(lathe({{0.3, 0.0}})); }), "at least 2 points");
  EXPECT_CONTAINS(error_of([] { make_lathe(lathe({{0.3, 0.0}, {-0.1, 1.0}})); }), "profile point 2");
  EXPECT_CONTAINS(error_of([] { make_lathe(lathe({{0.3, 0.0}, {0.3, 0.0}})); }), "coincide");
  EXPECT_CONTAINS(error_of([] { make_lathe(lathe(kVase, 2)); }), "lathe: segments");
  EXPECT_CONTAINS(error_of([] { make_lathe(lathe(kVase, 8, 0)); }), "lathe: subdivisions");
}

}  // namespace
}  // namespace glint
