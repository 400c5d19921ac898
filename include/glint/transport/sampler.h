// glint/transport/sampler.h — the random numbers of one camera sample. Every (seed, pixel,
// sample index) triple has its own PCG32 stream (or, for the low-discrepancy type, its own
// points of the pixel's scrambled sequences), so a pixel's value does not depend on which
// thread renders it, in which order, or how the samples are split into passes.
#pragma once

#include <glint/core/math.h>
#include <glint/core/rng.h>
#include <glint/scene_io/scene_desc.h>
#include <glint/transport/owen_sobol.h>

#include <cmath>
#include <cstdint>

namespace glint {

// The stream's state mixes all three numbers, not only (seed, sample index): PCG32 streams
// that start from the same state and differ only in the increment are correlated, which
// gives neighbouring pixels errors of the same sign.
class PathSampler {
 public:
  // `stratified`: the first 2D sample (the pixel filter offset) is jittered in one stratum
  // of a k × k grid, k = ⌊√sample_count⌋; the pixel's samples visit the strata in a
  // pixel-specific order (sample s of the pixel takes stratum perm(s mod k²)), so every run
  // of k² consecutive samples covers the grid once (renders longer than sample_count, by
  // --spp or --time, stay stratified) and any prefix is spread over the pixel too. The first
  // hit's lattice placement and light point are low-discrepancy whatever the type
  // (lattice2d, light2d); other dimensions are independent (Mitsuba's stratified sampler
  // stratifies all of them; its gain beyond the first bounce is small).
  PathSampler(uint64_t seed, uint64_t pixel_index, uint64_t sample_index, SamplerType type,
              int64_t sample_count)
      : m_rng(mix_bits(seed ^ mix_bits(sample_index ^ mix_bits(pixel_index))), pixel_index),
        m_sample_index(sample_index),
        m_low_discrepancy(type == SamplerType::LowDiscrepancy),
        m_index32(uint32_t(sample_index)),
        m_pixel_seed(m_low_discrepancy
                         ? mix_bits(seed * 0x9e3779b97f4a7c15ULL ^ mix_bits(pixel_index + 0x2545f4914f6cdd1dULL))
                         : 0) {
    const uint64_t shift_bits = mix_bits(mix_bits(seed + 0x632be59bd9b4e019ULL) ^ pixel_index);
    m_lattice_shift = unit_pair(shift_bits);
    m_light_shift = unit_pair(mix_bits(shift_bits ^ 0x5851f42d4c957f2dULL));
    if (type == SamplerType::Stratified && sample_count > 1) {
      const auto k = static_cast<uint64_t>(std::sqrt(static_cast<double>(sample_count)));
      const uint64_t n = k * k;
      if (k > 1) {
        // perm(s) = (a s + b) mod n with a coprime to n: a bijection of the strata.
        const uint64_t h = mix_bits(seed * 0x2545f4914f6cdd1dULL + pixel_index);
        uint64_t a = (h % n) | 1;
        while (gcd(a, n) != 1) a += 2;
        const uint64_t stratum = (a * (sample_index % n) + (h >> 32) % n) % n;
        m_stratum = {static_cast<float>(stratum % k), static_cast<float>(stratum / k)};
        m_inv_k = 1.0f / static_cast<float>(k);
        m_stratified = true;
      }
    }
  }

  // The sub-lattice placement of a large footprint at the first hit (footprint.h,
  // FootprintLattice) and the first hit's light point (StandardNee): the pixel's samples
  // take the points of a 4D rank-1 sequence (Roberts' R4: α_i = g^−i, g the root of
  // x⁵ = x + 1), dimensions 1–2 for the lattice and 3–4 for the light, each pair rotated by
  // a per-pixel random shift (Cranley–Patterson). Each sample's pairs are uniform, so every
  // estimate stays unbiased, and over a pixel's samples the lattice offsets cover the strides
  // evenly, and the light points the light, instead of repeating by chance: their sampling
  // noise cancels across the pixel. A small light's mirrored core is a few pixels wide and
  // its pixels change quickly with the light point. One 4D sequence, not two shifted copies
  // of R2 (the light pair a constant shift of the lattice pair), because the copies' points
  // are correlated and cancel less of the light's noise; docs/results.md, "First-hit
  // sampling" (R4 first-hit points).
  glm::vec2 lattice2d() const { return roberts_pair(m_lattice_shift, 0.8566748838545029, 0.733891856627126); }
  glm::vec2 light2d() const { return roberts_pair(m_light_shift, 0.6287067210378086, 0.53859725722361); }
  // `LowDiscrepancy`: each call takes the next dimension (a pair for next2d) of the pixel's
  // Owen-scrambled Sobol sequence, its sample order shuffled per dimension (owen_sobol.h):
  // over a pixel's first 2^k samples every pair is a (0, 2)-net; every number is uniform.
  float next1d() {
    if (!m_low_discrepancy) return m_rng.next_float();
    const uint32_t seed = next_dimension_seed();
    return fixed_point_to_unit(owen_scramble(sobol_dimension0(owen_scramble(m_index32, seed)), seed ^ 0x68bc21ebu));
  }
  glm::vec2 next2d() {
    if (!m_low_discrepancy) return {m_rng.next_float(), m_rng.next_float()};
    const uint32_t seed = next_dimension_seed();
    const uint32_t i = owen_scramble(m_index32, seed);
    return {fixed_point_to_unit(owen_scramble(sobol_dimension0(i), seed ^ 0x68bc21ebu)),
            fixed_point_to_unit(owen_scramble(sobol_dimension1(i), seed ^ 0x02e5be93u))};
  }
  // The pixel-filter sample (stratified when requested).
  glm::vec2 pixel2d() {
    const glm::vec2 u = next2d();
    if (!m_stratified) return u;
    return glm::min((m_stratum + u) * m_inv_k, glm::vec2(kOneMinusEpsilon));
  }

 private:
  // Two uniforms in [0, 1) from 64 random bits (and their remix), for the per-pixel shifts.
  static glm::dvec2 unit_pair(uint64_t bits) {
    return {double(bits >> 11) * 0x1.0p-53, double(mix_bits(bits) >> 11) * 0x1.0p-53};
  }
  // Two coordinates (steps a, b) of point m_sample_index of the Roberts sequence, shifted.
  glm::vec2 roberts_pair(glm::dvec2 shift, double a, double b) const {
    const double n = double(m_sample_index % (uint64_t(1) << 40));
    const double x = shift.x + a * n, y = shift.y + b * n;
    return glm::min(glm::vec2(float(x - std::floor(x)), float(y - std::floor(y))), glm::vec2(kOneMinusEpsilon));
  }
  static uint64_t gcd(uint64_t a, uint64_t b) {
    while (b != 0) {
      const uint64_t t = a % b;
      a = b;
      b = t;
    }
    return a;
  }
  // One seed per (seed, pixel, dimension), the same for all of the pixel's samples.
  uint32_t next_dimension_seed() { return uint32_t(mix_bits(m_pixel_seed + m_dimension++) >> 32); }
  Rng m_rng;
  uint64_t m_sample_index;
  bool m_low_discrepancy = false;
  uint32_t m_index32 = 0;       // the sample index modulo 2^32
  uint64_t m_pixel_seed = 0;
  uint64_t m_dimension = 0;
  glm::dvec2 m_lattice_shift{0.0}, m_light_shift{0.0};
  bool m_stratified = false;
  glm::vec2 m_stratum{0.0f};
  float m_inv_k = 1.0f;
};

}  // namespace glint
