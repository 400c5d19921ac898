// Brushed metal: gradient noise on a strongly anisotropic periodic lattice — cells of
// `feature` texels along x (the brushing direction) and 2 texels along y — plus a
// half-amplitude octave twice as fine along x. The y derivative dominates, so the slope
// distribution is a lobe stretched across the brushing direction, as on real brushed
// metal. Scaled to the requested RMS slope.
#include "generator_kinds.h"
#include "gradient_noise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace glint::gen {

void generate_brushed(const GeneratorSpec& spec, NormalMap& map) {
  const int size = spec.size;
  const uint64_t key = family_key(spec.seed, 0xb205);
  const int cx = std::max(1, int(std::lround(size / spec.feature)));
  const int cy = std::max(1, int(std::lround(size / 2.0)));
  const PeriodicGradientNoise coarse(cx, cy, size, mix64(key + 1));
  const PeriodicGradientNoise fine(2 * cx, cy, size, mix64(key + 2));
  tbb::parallel_for(tbb::blocked_range<int>(0, size), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      float* sx = map.slopes_x() + size_t(y) * size;
      float* sy = map.slopes_y() + size_t(y) * size;
      coarse.add_row_gradient(y, size, 1.0, sx, sy);
      fine.add_row_gradient(y, size, 0.5, sx, sy);
    }
  });
  normalize_rms_slope(map, spec.strength);
}

}  // namespace glint::gen
