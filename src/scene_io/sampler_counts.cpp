// sampler_counts.cpp — the sample counts the sampler types round to (scene_desc.h).
#include <glint/scene_io/scene_desc.h>

#include <cmath>

namespace glint {

namespace {

bool is_prime(int64_t x) {
  if (x < 2) return false;
  for (int64_t d = 2; d * d <= x; ++d)
    if (x % d == 0) return false;
  return true;
}

bool is_power_of_two(int64_t x) { return x > 0 && (x & (x - 1)) == 0; }

// ⌊√n⌋, exact for the integers involved.
int64_t integer_sqrt(int64_t n) {
  auto r = static_cast<int64_t>(std::sqrt(static_cast<double>(n)));
  while (r * r > n) --r;
  while ((r + 1) * (r + 1) <= n) ++r;
  return r;
}

}  // namespace

int64_t sampler_sample_count(SamplerType type, int64_t requested) {
  const int64_t n = requested < 1 ? 1 : requested;
  switch (type) {
    case SamplerType::Stratified: {  // Mitsuba 3: up to the next square
      int64_t k = integer_sqrt(n);
      if (k * k < n) ++k;
      return k * k;
    }
    case SamplerType::Multijitter: {  // Mitsuba 3: ny = ⌊√n⌋, nx = ⌈n / ny⌉
      const int64_t ny = integer_sqrt(n), nx = (n + ny - 1) / ny;
      return nx * ny;
    }
    case SamplerType::Orthogonal: {  // q² with q ≥ 2 a prime or a power of two
      int64_t q = 2;
      while (q * q < n || !(is_prime(q) || is_power_of_two(q))) ++q;
      return q * q;
    }
    case SamplerType::ZSobol: {  // pbrt-v4: 2^⌊log2 n⌋
      int64_t p = 1;
      while (p * 2 <= n) p *= 2;
      return p;
    }
    case SamplerType::Independent:
    case SamplerType::LowDiscrepancy:
      break;
  }
  return n;
}

int64_t sampler_max_sample_count(SamplerType type) {
  switch (type) {
    case SamplerType::Stratified:
    case SamplerType::Multijitter:
    case SamplerType::ZSobol:
      return int64_t(1) << 24;
    case SamplerType::Orthogonal:
      return int64_t(1) << 20;  // q ≤ 1024 (GF(2^m) up to m = 10)
    case SamplerType::Independent:
    case SamplerType::LowDiscrepancy:
      break;
  }
  return 0;
}

}  // namespace glint
