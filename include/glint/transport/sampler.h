// glint/transport/sampler.h — the random numbers of one camera sample. Every (seed, pixel,
// sample index) triple has its own PCG32 stream (or its own points of the pixel's stratified
// patterns or scrambled sequences), so a pixel's value does not depend on which thread
// renders it, in which order, or how the samples are split into passes. Each type's
// construction lives in transport/samplers/ (or owen_sobol.h); PathSampler dispatches on the
// type per call, without virtual calls or allocation.
#pragma once

#include <glint/core/math.h>
#include <glint/core/rng.h>
#include <glint/scene_io/scene_desc.h>
#include <glint/transport/owen_sobol.h>
#include <glint/transport/samplers/multijitter.h>
#include <glint/transport/samplers/orthogonal.h>
#include <glint/transport/samplers/stratified.h>
#include <glint/transport/samplers/zsobol.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace glint {

// What a render's samplers share: the type, its rounded sample count and the pattern's
// sizes derived from it, computed once per render.
struct SamplerSettings {
  SamplerType type = SamplerType::Independent;
  int64_t sample_count = 1;  // as the type rounds it (sampler_sample_count)
  bool jitter = true;        // stratified, multijitter, orthogonal: false = stratum centres
  uint32_t film_width = 0;   // zsobol: the pixel index's row length (0: 65536)
  // Stratified: k × k cells of n = k² samples; multijitter: nx × ny; orthogonal: q × q.
  uint32_t strata = 1, grid_x = 1, grid_y = 1;
  GaloisField field;                      // orthogonal
  int log2_spp = 0, base4_digits = 0;     // zsobol

  static SamplerSettings make(SamplerType type, int64_t sample_count, bool jitter = true,
                              int film_width = 0, int film_height = 0) {
    SamplerSettings s;
    s.type = type;
    const int64_t max_count = sampler_max_sample_count(type);  // the parser rejects more
    s.sample_count = sampler_sample_count(type, max_count > 0 ? std::min(sample_count, max_count) : sample_count);
    s.jitter = jitter;
    s.film_width = uint32_t(film_width > 0 ? film_width : 0);
    const auto n = uint32_t(s.sample_count);
    switch (type) {
      case SamplerType::Stratified:
      case SamplerType::Orthogonal: {
        uint32_t k = 1;
        while ((k + 1) * (k + 1) <= n) ++k;
        s.strata = n, s.grid_x = s.grid_y = k;
        if (type == SamplerType::Orthogonal) {
          s.field.order = k;
          int m = 0;
          while ((1u << m) < k) ++m;
          // A power of two above 2 is not prime: its field is GF(2^m).
          s.field.reduction = (k > 2 && (1u << m) == k) ? GaloisField::binary_reduction(m) : 0;
        }
        break;
      }
      case SamplerType::Multijitter: {
        uint32_t ny = 1;
        while ((ny + 1) * (ny + 1) <= n) ++ny;
        s.strata = n, s.grid_x = n / ny, s.grid_y = ny;
        break;
      }
      case SamplerType::ZSobol: {
        while ((int64_t(1) << (s.log2_spp + 1)) <= s.sample_count) ++s.log2_spp;
        const uint32_t size = film_width > 0 ? uint32_t(std::max(film_width, film_height)) : 65536u;
        int log2_size = 0;
        while ((1u << log2_size) < size) ++log2_size;
        s.base4_digits = log2_size + (s.log2_spp + 1) / 2;
        break;
      }
      case SamplerType::Independent:
      case SamplerType::LowDiscrepancy:
        break;
    }
    return s;
  }
  static SamplerSettings from_sensor(const SensorDesc& sensor) {
    return make(sensor.sampler, sensor.sample_count, sensor.jitter, sensor.width, sensor.height);
  }
};

// The stream's state mixes all three numbers, not only (seed, sample index): PCG32 streams
// that start from the same state and differ only in the increment are correlated, which
// gives neighbouring pixels errors of the same sign.
//
// The stratifying types (stratified, multijitter, orthogonal, zsobol) stratify a pixel's runs
// of sample_count consecutive samples: sample s is sample s mod n of run ⌊s / n⌋, and every run
// draws its own permutations, so renders longer than sample_count (by --spp or --time) stay
// unbiased and each run stays stratified. Each number is uniform in [0, 1) on its own for
// every type (the permutations are uniformly random over pixels and seeds).
class PathSampler {
 public:
  PathSampler(uint64_t seed, uint64_t pixel_index, uint64_t sample_index, const SamplerSettings& settings)
      : m_rng(mix_bits(seed ^ mix_bits(sample_index ^ mix_bits(pixel_index))), pixel_index),
        m_sample_index(sample_index),
        m_type(settings.type),
        m_jitter(settings.jitter),
        m_index32(uint32_t(sample_index)),
        m_pixel_seed(mix_bits(seed * 0x9e3779b97f4a7c15ULL ^ mix_bits(pixel_index + 0x2545f4914f6cdd1dULL))) {
    const uint64_t shift_bits = mix_bits(mix_bits(seed + 0x632be59bd9b4e019ULL) ^ pixel_index);
    m_lattice_shift = unit_pair(shift_bits);
    m_light_shift = unit_pair(mix_bits(shift_bits ^ 0x5851f42d4c957f2dULL));
    switch (m_type) {
      case SamplerType::Stratified:
      case SamplerType::Multijitter:
      case SamplerType::Orthogonal: {
        m_strata = settings.strata, m_grid_x = settings.grid_x, m_grid_y = settings.grid_y;
        m_field = settings.field;
        const uint64_t run = sample_index / m_strata;
        m_index32 = uint32_t(sample_index % m_strata);
        m_run_seed = mix_bits(m_pixel_seed ^ mix_bits(run + 0x7f4a7c159e3779b9ULL));
        break;
      }
      case SamplerType::ZSobol: {
        // One sequence for the film: the run and the seed select its scrambling, not the pixel.
        const uint64_t spp = uint64_t(1) << settings.log2_spp;
        const uint32_t width = settings.film_width > 0 ? settings.film_width : 65536u;
        const auto x = uint32_t(pixel_index % width), y = uint32_t(pixel_index / width);
        m_morton_index = (morton_code(x, y) << settings.log2_spp) | (sample_index & (spp - 1));
        m_log2_spp = settings.log2_spp, m_base4_digits = settings.base4_digits;
        m_run_seed = mix_bits(mix_bits(seed + 0x3c6ef372fe94f82bULL) ^ mix_bits(sample_index >> settings.log2_spp));
        break;
      }
      case SamplerType::Independent:
      case SamplerType::LowDiscrepancy:
        break;
    }
  }
  PathSampler(uint64_t seed, uint64_t pixel_index, uint64_t sample_index, SamplerType type, int64_t sample_count)
      : PathSampler(seed, pixel_index, sample_index, SamplerSettings::make(type, sample_count)) {}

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
  // The next dimension (1D or a pair). `LowDiscrepancy`: the next dimension of the pixel's
  // Owen-scrambled Sobol sequence, its sample order shuffled per dimension (owen_sobol.h):
  // over a pixel's first 2^k samples every pair is a (0, 2)-net.
  float next1d() {
    switch (m_type) {
      case SamplerType::Independent:
        break;
      case SamplerType::LowDiscrepancy: {
        const uint32_t seed = next_dimension_seed();
        return fixed_point_to_unit(owen_scramble(sobol_dimension0(owen_scramble(m_index32, seed)), seed ^ 0x68bc21ebu));
      }
      case SamplerType::Stratified:
      case SamplerType::Multijitter:
        return stratified_1d(m_index32, m_strata, next_permutation_seed(), jitter());
      case SamplerType::Orthogonal:
        return next_orthogonal();
      case SamplerType::ZSobol: {
        const uint64_t key = next_permutation_seed();
        const uint64_t index = zsobol_index(m_morton_index, m_log2_spp, m_base4_digits, key);
        const uint32_t scramble = uint32_t(mix_bits(key ^ (index >> 32)));
        return fixed_point_to_unit(owen_scramble(sobol_dimension0(uint32_t(index)), scramble));
      }
    }
    return m_rng.next_float();
  }
  glm::vec2 next2d() {
    switch (m_type) {
      case SamplerType::Independent:
        break;
      case SamplerType::LowDiscrepancy: {
        const uint32_t seed = next_dimension_seed();
        const uint32_t i = owen_scramble(m_index32, seed);
        return {fixed_point_to_unit(owen_scramble(sobol_dimension0(i), seed ^ 0x68bc21ebu)),
                fixed_point_to_unit(owen_scramble(sobol_dimension1(i), seed ^ 0x02e5be93u))};
      }
      case SamplerType::Stratified: {
        const uint64_t seed = next_permutation_seed();
        return stratified_2d(m_index32, m_grid_x, seed, jitter2());
      }
      case SamplerType::Multijitter: {
        const uint64_t seed = next_permutation_seed();
        return multijitter_2d(m_index32, m_grid_x, m_grid_y, seed, jitter2());
      }
      case SamplerType::Orthogonal: {  // two dimensions of the array (Mitsuba 3 likewise)
        const float u = next_orthogonal();
        return {u, next_orthogonal()};
      }
      case SamplerType::ZSobol: {
        const uint64_t key = next_permutation_seed();
        const uint64_t index = zsobol_index(m_morton_index, m_log2_spp, m_base4_digits, key);
        const uint64_t scramble = mix_bits(key ^ (index >> 32));
        const auto i = uint32_t(index);
        return {fixed_point_to_unit(owen_scramble(sobol_dimension0(i), uint32_t(scramble))),
                fixed_point_to_unit(owen_scramble(sobol_dimension1(i), uint32_t(scramble >> 32)))};
      }
    }
    const float u = m_rng.next_float();
    return {u, m_rng.next_float()};
  }
  // The pixel-filter sample: the first 2D dimension.
  glm::vec2 pixel2d() { return next2d(); }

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
  // One seed per (seed, pixel, dimension), the same for all of the pixel's samples.
  uint32_t next_dimension_seed() { return uint32_t(mix_bits(m_pixel_seed + m_dimension++) >> 32); }
  // One permutation per (seed, pixel, run, dimension) (zsobol: per (seed, run, dimension)).
  uint64_t next_permutation_seed() { return mix_bits(m_run_seed + 0x9e3779b97f4a7c15ULL * ++m_dimension); }
  float jitter() { return m_jitter ? m_rng.next_float() : 0.5f; }
  glm::vec2 jitter2() {
    if (!m_jitter) return glm::vec2(0.5f);
    const float u = m_rng.next_float();
    return {u, m_rng.next_float()};
  }

  // The next dimension d of the orthogonal array: column d mod (q + 1) of array ⌊d / (q + 1)⌋,
  // each array with its own random row order (the row this sample is).
  float next_orthogonal() {
    if (!m_have_orthogonal_row || m_orthogonal_column == m_field.order + 1) {
      if (m_have_orthogonal_row) ++m_orthogonal_block;
      const uint32_t row = hashed_permutation(m_index32, m_strata, mix_bits(m_run_seed ^ mix_bits(m_orthogonal_block + 0xda3e39cb94b95bdbULL)));
      m_orthogonal_d0 = row / m_field.order, m_orthogonal_d1 = row % m_field.order;
      m_orthogonal_column = 0;
      m_have_orthogonal_row = true;
    }
    const uint64_t seed = mix_bits(m_run_seed + 0x9e3779b97f4a7c15ULL * ++m_dimension);
    return orthogonal_1d(m_field, m_orthogonal_d0, m_orthogonal_d1, m_orthogonal_column++, seed, jitter());
  }

  Rng m_rng;
  uint64_t m_sample_index;
  SamplerType m_type = SamplerType::Independent;
  bool m_jitter = true;
  uint32_t m_index32 = 0;       // the sample index modulo 2^32 (stratifying types: within its run)
  uint64_t m_pixel_seed = 0;
  uint64_t m_dimension = 0;
  glm::dvec2 m_lattice_shift{0.0}, m_light_shift{0.0};
  // Stratified, multijitter, orthogonal.
  uint64_t m_run_seed = 0;
  uint32_t m_strata = 1, m_grid_x = 1, m_grid_y = 1;
  GaloisField m_field;
  uint32_t m_orthogonal_d0 = 0, m_orthogonal_d1 = 0, m_orthogonal_column = 0;  // the row, its next column
  uint64_t m_orthogonal_block = 0;
  bool m_have_orthogonal_row = false;
  // ZSobol.
  uint64_t m_morton_index = 0;
  int m_log2_spp = 0, m_base4_digits = 0;
};

}  // namespace glint
