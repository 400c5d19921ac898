// glint/snee/specular_triangle_subdivision.h — for_each_subtriangle (declared in
// snee/specular_triangle.h, which includes this file at its end): the adaptive midpoint
// subdivision of a caster triangle that keeps the far-field linearisation valid (paper §4.6).
#pragma once

#include <algorithm>
#include <utility>

namespace glint {

inline constexpr int kMaxSubdivisionDepth = 20;

// The split criterion of §4.6: p_v or (not at infinity) the light point is closer to the
// piece itself (its closest point) than N × piece.size().
bool caster_piece_is_near(const CasterTriangle& piece, glm::vec3 p_v, const LightEnd& light,
                          float N);

// The four pieces of tri cut at its edge midpoints: corners, slopes and barycentrics of the
// midpoints are the means of the edge's ends, so pieces sharing an edge share its corners
// bit for bit. Children 0–2 hold the corners 0–2 of tri, child 3 the midpoint triangle.
void split_caster_triangle(const CasterTriangle& tri, CasterTriangle child[4]);

// Whether a piece the subdivision would split can hold a smooth solution in one of its
// pieces: false when 0 lies farther from its slope triangle Δ~ than the linearisation's
// error over it can move the solutions (a margin of (0.1 + 2 size/distance) × Δ~'s longest
// edge: the exact map d~(p_s) departs from its secant by a fraction ~size/distance of its
// spread, the distance being the piece's to p_v or the light). for_each_subtriangle then
// drops the piece with its descendants, none of which would solve: a cull, not an estimate.
bool smooth_piece_may_solve(const CasterTriangle& piece, const CasterLobe& lobe, glm::vec3 p_v,
                            const LightEnd& light);

template <class F>
void for_each_subtriangle(const CasterTriangle& tri, glm::vec3 p_v, const LightEnd& light,
                          float N, int max_depth, F&& f) {
  for_each_subtriangle(tri, p_v, light, N, max_depth, std::forward<F>(f), [](const CasterTriangle&) { return true; });
}

// The same, dropping each piece that would be split and for which keep(piece) is false
// (smooth lobes: smooth_piece_may_solve).
template <class F, class Keep>
void for_each_subtriangle(const CasterTriangle& tri, glm::vec3 p_v, const LightEnd& light,
                          float N, int max_depth, F&& f, Keep&& keep) {
  max_depth = std::clamp(max_depth, 0, kMaxSubdivisionDepth);
  struct Item {
    CasterTriangle tri;
    int depth;
  };
  // Depth-first: a piece at depth k waits under at most 3 siblings per level above it, so
  // the stack never holds more than 3 max_depth + 1 pieces.
  Item stack[3 * kMaxSubdivisionDepth + 1];
  int top = 0;
  stack[top++] = Item{tri, 0};
  while (top > 0) {
    const Item item = stack[--top];
    if (item.depth < max_depth && caster_piece_is_near(item.tri, p_v, light, N)) {
      if (!keep(item.tri)) continue;
      CasterTriangle child[4];
      split_caster_triangle(item.tri, child);
      for (int k = 3; k >= 0; --k) stack[top++] = Item{child[k], item.depth + 1};
    } else {
      f(item.tri);
    }
  }
}

}  // namespace glint
