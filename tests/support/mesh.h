// tests/support/mesh.h — geometric measures and checks of triangle meshes for shape and
// mesh-IO tests.
#pragma once

#include <glint/scene_io/mesh.h>

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <optional>

namespace glint::test {

// (b − a) × (c − a) of triangle t: along the counter-clockwise normal, twice its area long.
inline glm::vec3 geometric_normal(const TriangleMesh& m, size_t t) {
  const glm::vec3 &a = m.positions[m.indices[3 * t]], &b = m.positions[m.indices[3 * t + 1]],
                  &c = m.positions[m.indices[3 * t + 2]];
  return glm::cross(b - a, c - a);
}

inline double total_area(const TriangleMesh& m) {
  double a = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) a += 0.5 * double(glm::length(geometric_normal(m, t)));
  return a;
}

inline glm::vec3 corner(const TriangleMesh& m, size_t t, int k) { return m.positions[m.indices[3 * t + k]]; }

// Unit normals; every corner's normal within acos(min_cos) of the counter-clockwise
// geometric normal; uvs in [0,1]; with a centre, normals and faces point away from it
// (sign = -1: towards it, for flip_normals).
inline void check_shape(const TriangleMesh& m, float min_cos, std::optional<glm::vec3> centre = std::nullopt,
                        float sign = 1.0f) {
  ASSERT_TRUE(m.has_normals());
  ASSERT_TRUE(m.has_uvs());
  ASSERT_EQ(m.normals.size(), m.positions.size());
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f) << "vertex " << i;
    EXPECT_GE(m.uvs[i].x, 0.0f);
    EXPECT_LE(m.uvs[i].x, 1.0f);
    EXPECT_GE(m.uvs[i].y, 0.0f);
    EXPECT_LE(m.uvs[i].y, 1.0f);
    if (centre) {
      EXPECT_GT(sign * glm::dot(m.normals[i], m.positions[i] - *centre), 0.0f) << "vertex " << i;
    }
  }
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 ng = geometric_normal(m, t);
    ASSERT_GT(glm::length(ng), 0.0f) << "degenerate triangle " << t;
    for (int k = 0; k < 3; ++k)
      EXPECT_GT(glm::dot(m.normals[m.indices[3 * t + k]], glm::normalize(ng)), min_cos) << "triangle " << t;
    if (centre) {
      EXPECT_GT(sign * glm::dot(ng, corner(m, t, 0) - *centre), 0.0f) << "triangle " << t;
    }
  }
}

// The edges of a mesh matched by their end positions (so duplicated seam vertices join).
// In a consistently wound surface no directed edge occurs twice (`repeated`), and an edge
// whose reverse is missing lies on the boundary.
struct EdgeCount {
  size_t repeated = 0;
  size_t boundary = 0;
};

inline EdgeCount count_edges(const TriangleMesh& m) {
  using Key = std::array<float, 6>;
  std::map<Key, int> directed;
  auto key = [&](uint32_t a, uint32_t b) {
    const glm::vec3 &p = m.positions[a], &q = m.positions[b];
    return Key{p.x, p.y, p.z, q.x, q.y, q.z};
  };
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) ++directed[key(m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3])];
  EdgeCount c;
  for (const auto& [k, n] : directed) {
    c.repeated += n > 1;
    c.boundary += directed.count(Key{k[3], k[4], k[5], k[0], k[1], k[2]}) == 0;
  }
  return c;
}

}  // namespace glint::test
