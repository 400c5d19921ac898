// glint/ndf/generators.h — procedural tangent-space normal maps (seeded, deterministic for
// any thread count, any size up to 16384², built in parallel with oneTBB).
//
// Every map tiles seamlessly (periodic in x and y) and is produced as slopes (see
// normal_map.h). Kinds, parameters and defaults (normalmaps/README.md has more):
//   scratches  strength 0.3  groove slope: each scratch's V cross-section has slope
//                            ±strength × U[0.5, 1.5], tapering to 0 over its last 15%;
//              feature  2    groove width in texels, range [0.5, 64];
//              count  2·size segments (≈40% of texels non-zero at any size), up to
//                            64·size; lengths log-uniform in [1%, 25%] of the map; 60% of them
//                            within ~9° of one dominant direction, the rest at random.
//                            Overlapping grooves add (heights superpose, so slopes sum);
//                            |slope| is capped at 50 where extreme settings pile them up.
//                            Texels are box-filtered (exact coverage across the groove).
//   brushed    strength 0.08 RMS |slope|; feature 96 = correlation length along x (the
//                            brushing direction), ~2 texels along y; range [2, 16384].
//   flakes     strength 0.2  std. dev. of each slope component of a flake (normal,
//                            truncated at 4.5σ);
//              feature  8    Voronoi cell size in texels, range [1, 16384].
//   bumps      strength 0.15 RMS |slope|; feature 64 = period of the coarsest of 4
//                            octaves of gradient noise, range [2, 16384].
//   waves      strength 0.15 RMS |slope|; feature 128 = peak wavelength in texels, range
//                            [2, 16384]; 48 sinusoids with integer wave vectors (cycles per
//                            map) drawn from a Phillips-like spectrum, wind along +x.
//   flat       all slopes 0 (seed, strength, feature ignored).
// strength must be <= 10. Sizes outside 1..16384 are rejected with glint::Error.
#pragma once

#include <glint/ndf/normal_map.h>

#include <cstdint>
#include <string>

namespace glint {

enum class NormalMapKind {
  Scratches,  // random line segments with a V-shaped groove profile
  Brushed,    // anisotropic noise: long correlation along x, short along y
  Flakes,     // Voronoi cells, each with a random normal (metallic-flake paint)
  Bumps,      // smooth isotropic bumps (sum of a few octaves of smooth noise)
  Waves,      // ocean waves: a sum of directional sinusoids with a wave spectrum
  Flat,       // all normals up (tests, reference)
};

struct GeneratorSpec {
  NormalMapKind kind = NormalMapKind::Scratches;
  int size = 1024;         // width = height = size
  uint64_t seed = 1;
  // Kind-specific strength; <= 0 picks the kind's documented default. For scratches,
  // brushed, bumps, waves: the typical slope magnitude; for flakes: the spread of flake
  // slopes (std. dev.).
  double strength = 0.0;
  // Kind-specific feature size in texels (scratch width, flake cell size, bump/wave
  // length); <= 0 picks the default.
  double feature = 0.0;
  // Scratches: number of segments (<= 0: default density); ignored by other kinds.
  int count = 0;
};

// Parses "kind:size[:key=value...]" with keys seed, strength, feature, count, e.g.
// "scratches:8192:seed=3". Each key at most once; values >= 0 (0 = default). Throws
// glint::Error naming the spec and the bad part.
GeneratorSpec parse_generator_spec(const std::string& spec);
// The canonical spec string of a GeneratorSpec with its defaults resolved and the keys the
// kind ignores left out, e.g. "scratches:8192:seed=3:strength=0.3:feature=2:count=16384",
// "flat:64". Two specs give the same map iff they give the same string; parsing it back
// gives a spec with the same string. Also the base of the cache file name. Throws
// glint::Error for an invalid spec (size, strength, feature or count out of range).
std::string to_string(const GeneratorSpec& spec);
const char* to_string(NormalMapKind kind);
NormalMapKind parse_normal_map_kind(const std::string& name);  // throws glint::Error

NormalMap generate_normal_map(const GeneratorSpec& spec);

// Generates into `cache_dir` on first use and loads from there afterwards. The cache file
// holds the slope planes as they are in memory (a small header, then float32 x and y
// planes), named `<cache_dir>/<canonical spec, ':' -> '_', '=' -> '-'>.g<generator
// version>.slopes`, written atomically (concurrent callers are safe); loading it returns
// the generated map bit for bit. A missing, foreign, truncated or wrong-sized file is
// regenerated. (`glint normalmap` writes EXR normals for viewing; the cache is for speed:
// an 8k map loads in well under a second.) Throws glint::Error if the spec is invalid or
// the file cannot be written.
NormalMap cached_normal_map(const GeneratorSpec& spec, const std::string& cache_dir);

}  // namespace glint
