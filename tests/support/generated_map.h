// tests/support/generated_map.h — a generated normal map with its slope tree, for NDF tests.
#pragma once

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

}  // namespace glint::test
