// tests/support/mesh.h — geometric measures of triangle meshes for shape and mesh-IO tests.
#pragma once

#include <glint/scene_io/mesh.h>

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

}  // namespace glint::test
