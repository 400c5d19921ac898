// Building the implicit min/max pyramid of slope bounds (docs/method.md §5).
#include <glint/ndf/slope_tree.h>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>

namespace glint {
namespace {

SlopeBox empty_box() { return {1e30f, 1e30f, -1e30f, -1e30f}; }

void extend(SlopeBox& b, float x, float y) {
  b.lo_x = std::min(b.lo_x, x);
  b.lo_y = std::min(b.lo_y, y);
  b.hi_x = std::max(b.hi_x, x);
  b.hi_y = std::max(b.hi_y, y);
}

void extend(SlopeBox& b, const SlopeBox& o) {
  b.lo_x = std::min(b.lo_x, o.lo_x);
  b.lo_y = std::min(b.lo_y, o.lo_y);
  b.hi_x = std::max(b.hi_x, o.hi_x);
  b.hi_y = std::max(b.hi_y, o.hi_y);
}

int ceil_div(int a, int b) { return (a + b - 1) / b; }

}  // namespace

SlopeTree::SlopeTree(const NormalMap& map) : m_map(&map) {
  auto start = std::chrono::steady_clock::now();
  const int w = map.width(), h = map.height();
  int top = kLeafLevel;
  while ((1 << top) < std::max(w, h)) ++top;
  m_top_level = top;
  m_levels.resize(size_t(top - kLeafLevel + 1));

  // Leaves: bound the texels (vertices) of each 8×8 block of cells, wrapping at the edges.
  const int leaf = 1 << kLeafLevel;
  Level& l0 = m_levels[0];
  l0.width = ceil_div(w, leaf);
  l0.height = ceil_div(h, leaf);
  l0.boxes.assign(size_t(l0.width) * l0.height, empty_box());
  const float* sx = map.slopes_x();
  const float* sy = map.slopes_y();
  tbb::parallel_for(tbb::blocked_range<int>(0, l0.height), [&](const tbb::blocked_range<int>& r) {
    for (int by = r.begin(); by < r.end(); ++by)
      for (int bx = 0; bx < l0.width; ++bx) {
        SlopeBox b = empty_box();
        int x0 = bx * leaf, x1 = std::min((bx + 1) * leaf, w);  // cells [x0, x1)
        int y0 = by * leaf, y1 = std::min((by + 1) * leaf, h);
        for (int y = y0; y <= y1; ++y) {
          size_t row = size_t(NormalMap::wrap(y, h)) * size_t(w);
          for (int x = x0; x <= x1; ++x) {
            size_t i = row + size_t(NormalMap::wrap(x, w));
            extend(b, sx[i], sy[i]);
          }
        }
        l0.boxes[size_t(by) * l0.width + bx] = b;
      }
  });

  // Upper levels: union of (up to) four children.
  for (size_t li = 1; li < m_levels.size(); ++li) {
    const Level& child = m_levels[li - 1];
    Level& l = m_levels[li];
    l.width = ceil_div(child.width, 2);
    l.height = ceil_div(child.height, 2);
    l.boxes.assign(size_t(l.width) * l.height, empty_box());
    tbb::parallel_for(tbb::blocked_range<int>(0, l.height), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y < r.end(); ++y)
        for (int x = 0; x < l.width; ++x) {
          SlopeBox b = empty_box();
          for (int cy = 2 * y; cy < std::min(2 * y + 2, child.height); ++cy)
            for (int cx = 2 * x; cx < std::min(2 * x + 2, child.width); ++cx)
              extend(b, child.boxes[size_t(cy) * child.width + cx]);
          l.boxes[size_t(y) * l.width + x] = b;
        }
    });
  }
  m_build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

size_t SlopeTree::bytes() const {
  size_t n = sizeof(*this);
  for (const Level& l : m_levels) n += l.boxes.capacity() * sizeof(SlopeBox);
  return n;
}

}  // namespace glint
