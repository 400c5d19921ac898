// src/ndf/generators/generator_kinds.h — private: the per-kind generators behind
// generate_normal_map() and the seeding/normalization helpers they share.
//
// Determinism for any thread count: every random quantity is a pure function of
// (seed, kind salt, feature index) — a hash or an Rng stream per feature — and every
// texel is written by exactly one task running a fixed loop, so neither the partition nor
// the scheduling changes a bit of the result.
#pragma once

#include <glint/core/rng.h>
#include <glint/ndf/generators.h>

#include <cstdint>

namespace glint::gen {

// SplitMix64 finalizer (Steele et al. 2014): a bijective 64-bit mixer.
inline uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The key of one random family ("salt") of one map.
inline uint64_t family_key(uint64_t seed, uint64_t salt) { return mix64(mix64(seed) ^ salt); }

// An independent stream for feature `index` of a family.
inline Rng feature_rng(uint64_t key, uint64_t index) {
  return Rng(mix64(key + index), mix64(key ^ (index * 0xd1b54a32d192ed03ULL)));
}

// Uniform in [0, 1) from the high 53 bits of a hash.
inline double hash_to_unit(uint64_t h) { return double(h >> 11) * 0x1p-53; }

// A standard normal pair (Box-Muller) from an Rng.
struct Normal2 {
  double a, b;
};
Normal2 gaussian_pair(Rng& rng);

// Scales all slopes so that sqrt(mean |slope|²) = target (no-op for an all-zero map).
// The sum is taken per row, then over rows in order: the same for any thread count.
void normalize_rms_slope(NormalMap& map, double target);

// Each fills a zero-initialized spec.size² map; `spec` has its defaults resolved.
void generate_scratches(const GeneratorSpec& spec, NormalMap& map);
void generate_brushed(const GeneratorSpec& spec, NormalMap& map);
void generate_flakes(const GeneratorSpec& spec, NormalMap& map);
void generate_bumps(const GeneratorSpec& spec, NormalMap& map);
void generate_waves(const GeneratorSpec& spec, NormalMap& map);

}  // namespace glint::gen
