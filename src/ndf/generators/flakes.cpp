// Metallic flakes: a periodic Voronoi (Worley 1996) diagram, one jittered site per cell
// of a G×G grid (G = size / feature, rounded), each flake a constant random slope with
// independent N(0, strength²) components. Sites are hashed from the wrapped cell index,
// so the diagram tiles.
#include "generator_kinds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

namespace glint::gen {
namespace {

// Flake slopes are tabulated per cell up to this many cells (128 MB); beyond that they
// are drawn when a texel needs them. Both give the same values.
constexpr size_t kMaxTabulatedCells = size_t(1) << 24;

// Truncated at 4.5σ (1 flake in ~150000 is clamped) so slopes stay bounded.
glm::vec2 flake_slope(uint64_t key, uint64_t id, double strength) {
  Rng rng = feature_rng(key, id);
  const Normal2 g = gaussian_pair(rng);
  return {float(strength * std::clamp(g.a, -4.5, 4.5)), float(strength * std::clamp(g.b, -4.5, 4.5))};
}

}  // namespace

void generate_flakes(const GeneratorSpec& spec, NormalMap& map) {
  const int size = spec.size;
  const uint64_t site_key = family_key(spec.seed, 0xf1a4e5);
  const uint64_t slope_key = family_key(spec.seed, 0xf1a4e6);
  const int grid = std::max(1, int(std::lround(size / spec.feature)));
  const double cell = double(size) / grid;
  auto wrap = [grid](int i) { return NormalMap::wrap(i, grid); };
  const size_t cells = size_t(grid) * size_t(grid);
  std::vector<glm::vec2> table;
  if (cells <= kMaxTabulatedCells) {
    table.resize(cells);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, cells), [&](const auto& r) {
      for (size_t id = r.begin(); id < r.end(); ++id)
        table[id] = flake_slope(slope_key, id, spec.strength);
    });
  }

  tbb::parallel_for(tbb::blocked_range<int>(0, size), [&](const tbb::blocked_range<int>& rows) {
    // The 3×3 candidate sites of one grid cell, relative to the cell's corner (float
    // is ample there); the nearest is found without branches (its index is unpredictable).
    float site_x[9], site_y[9];
    uint64_t site_id[9];
    for (int y = rows.begin(); y < rows.end(); ++y) {
      float* sx = map.slopes_x() + size_t(y) * size;
      float* sy = map.slopes_y() + size_t(y) * size;
      const double py = y + 0.5;
      const int gj = std::min(int(py / cell), grid - 1);
      const auto ly = float(py - gj * cell);
      uint64_t last_id = ~0ULL;
      glm::vec2 last_slope{0.0f};
      for (int x = 0; x < size;) {
        const int gi = std::min(int((x + 0.5) / cell), grid - 1);
        int k = 0;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di, ++k) {
            const uint64_t id = uint64_t(wrap(gj + dj)) * uint64_t(grid) + uint64_t(wrap(gi + di));
            const uint64_t h = mix64(site_key ^ id);
            // The periodic copy of the site next to this cell.
            site_x[k] = float((di + double(uint32_t(h)) * 0x1p-32) * cell);
            site_y[k] = float((dj + double(uint32_t(h >> 32)) * 0x1p-32) * cell);
            site_id[k] = id;
          }
        // Texels whose centre lies in grid column gi.
        int x_end = gi == grid - 1 ? size : int(std::ceil((gi + 1) * cell - 0.5));
        x_end = std::clamp(x_end, x + 1, size);
        for (; x < x_end; ++x) {
          const auto lx = float(x + 0.5 - gi * cell);
          float best = sqr(site_x[0] - lx) + sqr(site_y[0] - ly);
          int best_k = 0;
          for (int c = 1; c < 9; ++c) {
            const float d2 = sqr(site_x[c] - lx) + sqr(site_y[c] - ly);
            best_k = d2 < best ? c : best_k;
            best = std::min(d2, best);
          }
          const uint64_t best_id = site_id[best_k];
          if (best_id != last_id) {  // neighbouring texels mostly share a flake
            last_slope = table.empty() ? flake_slope(slope_key, best_id, spec.strength)
                                       : table[best_id];
            last_id = best_id;
          }
          sx[x] = last_slope.x;
          sy[x] = last_slope.y;
        }
      }
    }
  });
}

}  // namespace glint::gen
