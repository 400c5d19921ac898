// glint/ndf/slope_tree.h — the quad-tree of slope bounds over a normal map's texel grid
// (docs/method.md §6; paper §5.3, after Yan et al. 2014).
//
// An implicit min/max pyramid: level L has ceil(W/2^L) × ceil(H/2^L) nodes, node (x, y)
// covering grid cells [x·2^L, (x+1)·2^L) × [y·2^L, (y+1)·2^L) clipped to the map, and
// storing the box that bounds the slopes of every texel that is a vertex of those cells
// (cell (i, j) has vertices (i..i+1, j..j+1), wrapping). Levels below kLeafLevel (blocks of
// 8×8 cells) are not stored: queries bound those cells on the fly, which keeps the tree
// about 4% of the slope map. Immutable after construction: queries are const and
// thread-safe.
#pragma once

#include <glint/ndf/normal_map.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace glint {

struct SlopeBox {
  float lo_x, lo_y, hi_x, hi_y;
};

class SlopeTree {
 public:
  static constexpr int kLeafLevel = 3;  // leaves are blocks of 2^3 × 2^3 cells

  // Builds the pyramid in parallel (oneTBB). Keeps a reference to `map`, which must
  // outlive the tree.
  explicit SlopeTree(const NormalMap& map);

  const NormalMap& map() const { return *m_map; }
  int top_level() const { return m_top_level; }
  int level_width(int level) const { return m_levels[level - kLeafLevel].width; }
  int level_height(int level) const { return m_levels[level - kLeafLevel].height; }
  const SlopeBox& node(int level, int x, int y) const {
    const Level& l = m_levels[level - kLeafLevel];
    return l.boxes[size_t(y) * size_t(l.width) + size_t(x)];
  }

  size_t bytes() const;          // memory of the pyramid
  double build_seconds() const { return m_build_seconds; }

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<SlopeBox> boxes;
  };
  const NormalMap* m_map;
  int m_top_level = kLeafLevel;
  std::vector<Level> m_levels;  // index 0 = kLeafLevel
  double m_build_seconds = 0.0;
};

}  // namespace glint
