// glint/transport/samplers/permutation.h — a random permutation of [0, n) evaluated at one
// index, without a table: a seeded bijection of the smallest power-of-two range that holds
// n, walked along its cycle until it lands below n (Kensler 2013, "Correlated Multi-Jittered
// Sampling", Pixar Technical Memo 13-01, §3), then rotated by a seeded offset so that for a
// random seed every index is equally likely to land on every value.
#pragma once

#include <glint/core/rng.h>

#include <bit>
#include <cstdint>

namespace glint {

// The permuted position of `index` (< n) for the permutation `seed` selects; a bijection of
// [0, n) for every seed. n ≤ 2^31.
inline uint32_t hashed_permutation(uint32_t index, uint32_t n, uint64_t seed) {
  if (n <= 1) return 0;
  const int bits = std::bit_width(n - 1);  // of the power-of-two range
  const uint32_t mask = uint32_t((uint64_t(1) << bits) - 1);
  const uint64_t h0 = mix_bits(seed);
  const uint64_t h1 = (h0 ^ (h0 >> 31)) * 0xbf58476d1ce4e5b9ULL;  // more bits from h0, cheaply
  const auto add0 = uint32_t(h0), add1 = uint32_t(h0 >> 32), add2 = uint32_t(h1);
  const uint32_t mul0 = uint32_t(h1 >> 32) | 1u, mul1 = (uint32_t(h1 >> 32) * 0x2c1b3c6du) | 1u;
  const int shift_half = (bits + 1) / 2, shift_third = bits / 3 + 1;
  // Each step is a bijection of [0, 2^bits): xor or add a constant, multiply by an odd one,
  // xor with itself shifted down (which carries the upper bits into the lower ones).
  uint32_t i = index;
  do {
    i = ((i ^ add0) * mul0) & mask;
    i ^= i >> shift_half;
    i = ((i + add1) * mul1) & mask;
    i ^= i >> shift_third;
    i = ((i ^ add2) * 0x9e3779b9u) & mask;
    i ^= i >> shift_half;
  } while (i >= n);
  const uint32_t rotation = uint32_t((uint64_t(uint32_t(h1 ^ (h1 >> 29))) * n) >> 32);
  const uint32_t r = i + rotation;
  return r >= n ? r - n : r;
}

// (stratum + offset) / strata as a float in [0, 1), offset in [0, 1).
inline float stratum_point(double stratum, double offset, double strata) {
  const auto u = float((stratum + offset) / strata);
  return u < 0x1.fffffep-1f ? u : 0x1.fffffep-1f;
}

}  // namespace glint
