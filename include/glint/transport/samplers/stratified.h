// glint/transport/samplers/stratified.h — Mitsuba 3's `stratified` sampler: every dimension
// of a pixel's n = k² samples is stratified on its own, a 1D dimension into n strata, a 2D
// one into k × k cells, each sample taking the stratum a pixel- and dimension-specific
// permutation assigns it, jittered inside it (or at its centre).
#pragma once

#include <glint/core/math.h>
#include <glint/transport/samplers/permutation.h>

#include <cstdint>

namespace glint {

// Sample `index` (< strata) of a 1D dimension whose permutation is `seed`.
inline float stratified_1d(uint32_t index, uint32_t strata, uint64_t seed, float jitter) {
  return stratum_point(hashed_permutation(index, strata, seed), jitter, strata);
}

// Sample `index` (< k²) of a 2D dimension over k × k cells.
inline glm::vec2 stratified_2d(uint32_t index, uint32_t k, uint64_t seed, glm::vec2 jitter) {
  const uint32_t cell = hashed_permutation(index, k * k, seed);
  return {stratum_point(cell % k, jitter.x, k), stratum_point(cell / k, jitter.y, k)};
}

}  // namespace glint
