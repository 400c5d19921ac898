// tests/support/generated_map.h — a generated normal map with its slope tree, for NDF tests.
#pragma once

#include <glint/ndf/footprint.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/slope_tree.h>

#include <memory>

namespace glint::test {

struct GeneratedMap {
  std::unique_ptr<NormalMap> map;
  std::unique_ptr<SlopeTree> tree;
};

inline GeneratedMap make_map(NormalMapKind kind, int size, uint64_t seed) {
  GeneratorSpec spec;
  spec.kind = kind;
  spec.size = size;
  spec.seed = seed;
  GeneratedMap g;
  g.map = std::make_unique<NormalMap>(generate_normal_map(spec));
  g.tree = std::make_unique<SlopeTree>(*g.map);
  return g;
}

// The slope of a map at texel position t inside texel triangle tri (linear on it: the map's
// slope field, as the NDF queries integrate it).
inline glm::dvec2 map_slope(const NormalMap& map, const TexelTriangle& tri, glm::dvec2 t) {
  const int w = map.width(), h = map.height();
  auto at = [&](int64_t x, int64_t y) {
    return glm::dvec2(map.slope_at(int(((x % w) + w) % w), int(((y % h) + h) % h)));
  };
  const double fx = t.x - double(tri.i), fy = t.y - double(tri.j);
  const glm::dvec2 s00 = at(tri.i, tri.j), s11 = at(tri.i + 1, tri.j + 1);
  if (tri.k == 0) return s00 + fx * (at(tri.i + 1, tri.j) - s00) + fy * (s11 - at(tri.i + 1, tri.j));
  return s00 + fy * (at(tri.i, tri.j + 1) - s00) + fx * (s11 - at(tri.i, tri.j + 1));
}

}  // namespace glint::test
