// glint/transport/samplers/orthogonal.h — orthogonal-array Latin hypercube samples (Jarosz
// et al. 2019, "Orthogonal Array Sampling for Monte Carlo Rendering", EGSR), Mitsuba 3's
// `orthogonal`, strength 2: a pixel's N = q² samples are the rows of an orthogonal array
// OA(q², q + 1, q, 2) built by Bush's construction over the finite field GF(q) (q a prime or
// a power of two): row (d0, d1) has the columns d0, d1 and d0 + m·d1 for m = 1 … q − 1. Any
// two columns take each of the q² value pairs exactly once, so every pair of the first q + 1
// dimensions is stratified into q × q cells; inside its stratum a sample takes the sub-stratum
// a neighbouring column's value gives (the correlated multi-jittered offsets of Jarosz et
// al. §5), so each dimension alone has one sample in each of the N strata (Latin hypercube).
// Further dimensions start a new array over a differently permuted row order (padding).
#pragma once

#include <glint/transport/samplers/permutation.h>

#include <cstdint>

namespace glint {

// GF(q) for q prime (integers mod q) or q = 2^m (polynomials over GF(2) modulo an
// irreducible polynomial, `reduction`, whose bit m is set).
struct GaloisField {
  uint32_t order = 2;
  uint32_t reduction = 0;  // 0: q is prime

  // The irreducible polynomials of degree 1…10 (x^m + … + 1), for GF(2^m).
  static uint32_t binary_reduction(int m) {
    constexpr uint32_t kIrreducible[11] = {0, 0x3, 0x7, 0xb, 0x13, 0x25, 0x43, 0x83, 0x11d, 0x211, 0x409};
    return kIrreducible[m];
  }
  uint32_t add(uint32_t a, uint32_t b) const {
    if (reduction != 0) return a ^ b;
    const uint32_t s = a + b;
    return s >= order ? s - order : s;
  }
  uint32_t multiply(uint32_t a, uint32_t b) const {
    if (reduction == 0) return a * b % order;  // a, b < q ≤ 1024
    uint32_t product = 0;
    for (; b != 0; b >>= 1) {  // carry-less multiplication, reduced as it goes
      if (b & 1u) product ^= a;
      a <<= 1;
      if (a & order) a ^= reduction;
    }
    return product;
  }
};

// Column `column` (≤ q) of the array's row (d0, d1).
inline uint32_t orthogonal_array_entry(const GaloisField& field, uint32_t d0, uint32_t d1, uint32_t column) {
  if (column == 0) return d0;
  if (column == 1) return d1;
  return field.add(d0, field.multiply(column - 1, d1));
}

// The value of dimension `column` for the row (d0, d1) (d0·q + d1 < q²): the stratum of its
// value, the sub-stratum of the next column's value, both permuted per (pixel, dimension) by
// `seed`.
inline float orthogonal_1d(const GaloisField& field, uint32_t d0, uint32_t d1, uint32_t column, uint64_t seed, float jitter) {
  const uint32_t q = field.order;
  const uint32_t value = orthogonal_array_entry(field, d0, d1, column);
  const uint32_t partner = orthogonal_array_entry(field, d0, d1, column == q ? 0 : column + 1);
  const uint32_t stratum = hashed_permutation(value, q, seed);
  const uint32_t sub_stratum = hashed_permutation(partner, q, seed ^ 0x51633e2d7f4a7c15ULL);
  return stratum_point(double(stratum) * q + sub_stratum, jitter, double(q) * q);
}

}  // namespace glint
