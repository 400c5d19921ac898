// glint/transport/samplers/multijitter.h — correlated multi-jittered 2D points (Kensler 2013,
// "Correlated Multi-Jittered Sampling", Pixar Technical Memo 13-01), Mitsuba 3's
// `multijitter`: n = nx × ny samples in an nx × ny grid of cells, one per cell, and inside
// its cell each sample takes the sub-column (sub-row) a permutation of its row (column) index
// gives, the same permutation for every row (column): the "correlated" shuffle. Both
// projections then put one sample in each of n strata (n-rooks) and the cells are stratified.
#pragma once

#include <glint/core/math.h>
#include <glint/transport/samplers/permutation.h>

#include <cstdint>

namespace glint {

// Sample `index` (< nx·ny) of a 2D dimension whose permutations derive from `seed`.
inline glm::vec2 multijitter_2d(uint32_t index, uint32_t nx, uint32_t ny, uint64_t seed, glm::vec2 jitter) {
  const uint32_t cell = hashed_permutation(index, nx * ny, seed);
  const uint32_t column = cell % nx, row = cell / nx;
  const uint32_t sub_column = hashed_permutation(row, ny, seed ^ 0x68bc21ebf2a5c4d1ULL);
  const uint32_t sub_row = hashed_permutation(column, nx, seed ^ 0x02e5be93a1c7d953ULL);
  const double n = double(nx) * double(ny);
  return {stratum_point(double(column) * ny + sub_column, jitter.x, n),
          stratum_point(double(row) * nx + sub_row, jitter.y, n)};
}

}  // namespace glint
