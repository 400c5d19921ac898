// glint/core/rng.h — PCG32 (O'Neill 2014): small, fast, with independent streams.
#pragma once

#include <cstdint>

namespace glint {

// SplitMix64 finaliser (Steele et al. 2014): decorrelates nearby integers.
inline uint64_t mix_bits(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed = 0x853c49e6748fea9bULL, uint64_t stream = 0xda3e39cb94b95bdbULL) {
    set_sequence(seed, stream);
  }
  void set_sequence(uint64_t seed, uint64_t stream) {
    m_state = 0u;
    m_inc = (stream << 1u) | 1u;
    next_u32();
    m_state += seed;
    next_u32();
  }
  uint32_t next_u32() {
    uint64_t old = m_state;
    m_state = old * 0x5851f42d4c957f2dULL + m_inc;
    auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }
  // Uniform in [0, 1).
  float next_float() { return static_cast<float>(next_u32() >> 8) * 0x1p-24f; }
  double next_double() {
    uint64_t hi = next_u32(), lo = next_u32();
    return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1p-53;
  }

 private:
  uint64_t m_state = 0, m_inc = 0;
};

}  // namespace glint
