// tests/fuzz/entry_points.cpp — the table of entry points (entry_points.h).
#include "entry_points.h"

namespace glint::fuzz {

const std::vector<EntryPoint>& entry_points() {
  static const std::vector<EntryPoint> table = {
      {"scene_parser", scene_parser}, {"mesh", mesh},
      {"normal_map", normal_map},     {"envmap", envmap},
      {"generator_spec", generator_spec}, {"exr_metadata", exr_metadata},
      {"ndf_query", ndf_query},
  };
  return table;
}

}  // namespace glint::fuzz
