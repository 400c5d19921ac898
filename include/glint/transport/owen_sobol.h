// glint/transport/owen_sobol.h — Owen-scrambled Sobol points for the low-discrepancy sampler
// (PathSampler, SamplerType::LowDiscrepancy), after Burley 2020, "Practical Hash-based Owen
// Scrambling" (JCGT 9(4)): the first two Sobol dimensions, whose 2^k-point aligned blocks are
// (0, 2)-nets, scrambled by a hash that flips each bit depending only on the bits above it
// (a nested uniform scramble in distribution), and the sample order shuffled the same way per
// dimension pair ("padding", as Mitsuba's ldsampler and pbrt-v4's PaddedSobolSampler do), so
// that the pairs of one sample are not correlated with each other.
#pragma once

#include <cstdint>

namespace glint {

inline uint32_t reverse_bits32(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// A hash in which output bit j depends only on input bits 0…j (adding and multiplying by even
// constants never carry downwards): applied to bit-reversed values it flips each bit by the
// more significant ones, Owen's scramble. Laine & Karras 2011's form with Burley's constants.
inline uint32_t owen_hash_low_to_high(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// Owen's scramble of a 32-bit fixed-point value in [0, 1) (bit 31 is 1/2), or of a sample
// index read as one: a bijection that maps each aligned block of 2^k values onto an aligned
// block of 2^k values.
inline uint32_t owen_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits32(owen_hash_low_to_high(reverse_bits32(x), seed));
}

// Sobol's first dimension (van der Corput) and second (primitive polynomial x + 1: direction
// numbers v_1 = 1/2, v_k = v_{k−1} ⊕ v_{k−1}/2), as 32-bit fixed point.
inline uint32_t sobol_dimension0(uint32_t i) { return reverse_bits32(i); }
inline uint32_t sobol_dimension1(uint32_t i) {
  uint32_t x = 0, v = 0x80000000u;
  for (; i != 0; i >>= 1, v ^= v >> 1)
    if (i & 1u) x ^= v;
  return x;
}

// A 32-bit fixed-point value as a float in [0, 1) (its 24 leading bits).
inline float fixed_point_to_unit(uint32_t x) { return float(x >> 8) * 0x1.0p-24f; }

}  // namespace glint
