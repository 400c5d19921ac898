// Bumps: smooth isotropic periodic noise, a few octaves of gradient noise whose lattices
// span the map an integer number of times (so it tiles). Slopes are the analytic
// gradient of the height, scaled to the requested RMS slope.
#include "generator_kinds.h"
#include "gradient_noise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

namespace glint::gen {

void generate_bumps(const GeneratorSpec& spec, NormalMap& map) {
  const int size = spec.size;
  const uint64_t key = family_key(spec.seed, 0xb0b5);
  // Octave o has 2^o times the base cells; height gain 0.3 per octave, so the slope
  // weights fall as 0.6^o and the map stays smooth. Octaves finer than 2 texels are
  // dropped (they would alias).
  const int base = std::max(1, int(std::lround(size / spec.feature)));
  std::vector<PeriodicGradientNoise> octaves;
  std::vector<double> amplitudes;
  for (int o = 0, cells = base; o < 4 && 2 * cells <= std::max(2, size); ++o, cells *= 2) {
    octaves.emplace_back(cells, cells, size, mix64(key + uint64_t(o)));
    amplitudes.push_back(std::pow(0.3, o));
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, size), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      float* sx = map.slopes_x() + size_t(y) * size;
      float* sy = map.slopes_y() + size_t(y) * size;
      for (size_t o = 0; o < octaves.size(); ++o)
        octaves[o].add_row_gradient(y, size, amplitudes[o], sx, sy);
    }
  });
  normalize_rms_slope(map, spec.strength);
}

}  // namespace glint::gen
