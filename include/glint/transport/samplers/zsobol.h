// glint/transport/samplers/zsobol.h — pbrt-v4's ZSobolSampler after Ahmed & Wonka 2020,
// "Screen-Space Blue-Noise Diffusion of Monte Carlo Sampling Error via Hierarchical Ordering
// of Pixels" (SIGGRAPH Asia): one Owen-scrambled Sobol sequence for the whole film, its index
// the pixel's Morton code followed by the sample's bits. A random permutation of each base-4
// digit of that index, chosen by the digits above it and the dimension, reorders the pixels'
// blocks hierarchically, so neighbouring pixels take far-apart blocks of one (0, 2)-sequence
// and their errors are blue-noise distributed; each pixel still takes one aligned block of
// 2^k indices, whose first two Sobol dimensions are a (0, 2)-net.
#pragma once

#include <array>
#include <cstdint>

#include <glint/core/rng.h>

namespace glint {

// The bits of x and y interleaved (x in the even bits): the pixel's Morton (Z-order) code.
inline uint64_t morton_code(uint32_t x, uint32_t y) {
  auto spread = [](uint64_t v) {
    v &= 0xffffffffULL;
    v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
    v = (v | (v << 2)) & 0x3333333333333333ULL;
    v = (v | (v << 1)) & 0x5555555555555555ULL;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

// The 24 permutations of {0, 1, 2, 3}, in lexicographic order, each packed as four 2-bit
// entries (entry d at bits 2d).
inline constexpr std::array<uint8_t, 24> kFourPermutations = [] {
  std::array<uint8_t, 24> table{};
  int count = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c)
        for (int d = 0; d < 4; ++d)
          if (a != b && a != c && a != d && b != c && b != d && c != d)
            table[size_t(count++)] = uint8_t(a | (b << 2) | (c << 4) | (d << 6));
  return table;
}();

// The Sobol index of (pixel, sample) for one dimension: `morton_index` is the pixel's Morton
// code shifted up by log2_spp bits, or'ed with the sample index; `base4_digits` digits are
// permuted (log2(film size rounded up to 2^r) + ⌈log2_spp / 2⌉ of them); `dimension_key`
// selects the dimension's permutations. With an odd log2_spp the lowest digit is a single
// bit, flipped at random.
inline uint64_t zsobol_index(uint64_t morton_index, int log2_spp, int base4_digits, uint64_t dimension_key) {
  const bool odd = (log2_spp & 1) != 0;
  uint64_t index = 0;
  for (int digit = base4_digits - 1; digit >= (odd ? 1 : 0); --digit) {
    const int shift = 2 * digit - (odd ? 1 : 0);
    const auto value = uint32_t((morton_index >> shift) & 3u);
    const uint64_t above = morton_index >> (shift + 2);
    uint64_t h = (above ^ dimension_key) * 0xd6e8feb86659fd93ULL;  // a light hash: the key is random
    h = (h ^ (h >> 32)) * 0xd6e8feb86659fd93ULL;
    const auto choice = uint32_t(((h >> 32) * 24u) >> 32);
    index |= uint64_t((kFourPermutations[choice] >> (2 * value)) & 3u) << shift;
  }
  if (odd) index |= (morton_index & 1u) ^ (mix_bits((morton_index >> 1) ^ dimension_key) >> 63);
  return index;
}

}  // namespace glint
