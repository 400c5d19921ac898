// The sampler types (transport/sampler.h, transport/samplers/): uniform numbers,
// determinism, each type's stratification, and estimates of known integrals.
#include <glint/transport/sampler.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace glint {
namespace {

const SamplerType kAllTypes[] = {SamplerType::Independent, SamplerType::Stratified, SamplerType::Multijitter,
                                 SamplerType::Orthogonal,  SamplerType::LowDiscrepancy, SamplerType::ZSobol};

std::string name(SamplerType t) {
  switch (t) {
    case SamplerType::Independent: return "independent";
    case SamplerType::Stratified: return "stratified";
    case SamplerType::Multijitter: return "multijitter";
    case SamplerType::Orthogonal: return "orthogonal";
    case SamplerType::LowDiscrepancy: return "ldsampler";
    case SamplerType::ZSobol: return "zsobol";
  }
  return "?";
}

constexpr int kFilmWidth = 256;

// The calls of one camera sample: even calls are 2D, odd ones 1D (y = −1).
std::vector<glm::vec2> draws(const SamplerSettings& settings, uint64_t seed, uint64_t pixel, uint64_t s, int calls) {
  PathSampler p(seed, pixel, s, settings);
  std::vector<glm::vec2> out;
  for (int c = 0; c < calls; ++c) out.push_back(c % 2 == 0 ? p.next2d() : glm::vec2(p.next1d(), -1.0f));
  return out;
}

SamplerSettings settings_for(SamplerType type, int64_t count, bool jitter = true) {
  return SamplerSettings::make(type, count, jitter, kFilmWidth, kFilmWidth);
}

double chi2_bound(int cells) { return (cells - 1) + 5.0 * std::sqrt(2.0 * (cells - 1)); }  // ~5σ

TEST(HashedPermutation, IsABijectionAndUniformOverSeeds) {
  for (uint32_t n : {1u, 2u, 3u, 5u, 7u, 8u, 16u, 17u, 31u, 64u, 100u, 121u, 1000u, 4097u})
    for (uint64_t seed : {uint64_t(0), uint64_t(1), uint64_t(0xdeadbeef), uint64_t(1) << 40}) {
      std::vector<int> hit(n, 0);
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t v = hashed_permutation(i, n, seed);
        ASSERT_LT(v, n);
        ++hit[v];
      }
      EXPECT_EQ(*std::max_element(hit.begin(), hit.end()), 1) << "n " << n << ", seed " << seed;
    }
  // For one index, the value over seeds is uniform (so every sample's stratum is).
  for (uint32_t n : {5u, 16u, 49u})
    for (uint32_t index : {0u, n / 2, n - 1}) {
      constexpr int kSeeds = 20000;
      std::vector<int> count(n, 0);
      for (int s = 0; s < kSeeds; ++s) ++count[hashed_permutation(index, n, mix_bits(uint64_t(s)))];
      double chi2 = 0.0;
      const double expected = double(kSeeds) / n;
      for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
      EXPECT_LT(chi2, chi2_bound(int(n))) << "n " << n << ", index " << index;
    }
}

TEST(SamplerTypes, SampleCountsRoundAsMitsubaAndPbrt) {
  EXPECT_EQ(sampler_sample_count(SamplerType::Stratified, 10), 16);
  EXPECT_EQ(sampler_sample_count(SamplerType::Stratified, 64), 64);
  EXPECT_EQ(sampler_sample_count(SamplerType::Multijitter, 10), 12);
  EXPECT_EQ(sampler_sample_count(SamplerType::Multijitter, 64), 64);
  EXPECT_EQ(sampler_sample_count(SamplerType::Orthogonal, 64), 64);   // GF(8)
  EXPECT_EQ(sampler_sample_count(SamplerType::Orthogonal, 26), 49);   // 6 is no prime power here
  EXPECT_EQ(sampler_sample_count(SamplerType::Orthogonal, 10), 16);
  EXPECT_EQ(sampler_sample_count(SamplerType::Orthogonal, 1), 4);
  EXPECT_EQ(sampler_sample_count(SamplerType::ZSobol, 100), 64);
  EXPECT_EQ(sampler_sample_count(SamplerType::ZSobol, 64), 64);
  EXPECT_EQ(sampler_sample_count(SamplerType::Independent, 13), 13);
  EXPECT_EQ(sampler_sample_count(SamplerType::LowDiscrepancy, 13), 13);
}

// Every number of every type is in [0, 1) and uniform over pixels for a fixed sample index
// (so each sample's estimate is unbiased): χ² over 16 × 16 cells (2D) or 64 bins (1D), at
// several calls, in the first run of sample_count samples and in the second.
TEST(SamplerTypes, EveryDimensionIsUniformOverPixels) {
  constexpr int kPixels = 25600;
  for (SamplerType type : kAllTypes) {
    const SamplerSettings settings = settings_for(type, 16);
    for (uint64_t s : {uint64_t(0), uint64_t(5), uint64_t(21)})
      for (int call : {0, 1, 2, 7, 12}) {
        const bool two_d = call % 2 == 0;
        std::vector<int> count(two_d ? 256 : 64, 0);
        for (uint64_t pixel = 0; pixel < kPixels; ++pixel) {
          const glm::vec2 u = draws(settings, 7, pixel, s, call + 1)[size_t(call)];
          ASSERT_TRUE(u.x >= 0.0f && u.x < 1.0f) << name(type);
          if (two_d) {
            ASSERT_TRUE(u.y >= 0.0f && u.y < 1.0f) << name(type);
            ++count[size_t(int(u.y * 16.0f) * 16 + int(u.x * 16.0f))];
          } else {
            ++count[size_t(u.x * 64.0f)];
          }
        }
        const double expected = double(kPixels) / double(count.size());
        double chi2 = 0.0;
        for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
        EXPECT_LT(chi2, chi2_bound(int(count.size()))) << name(type) << ", sample " << s << ", call " << call;
      }
  }
}

// The same (seed, pixel, sample) gives the same numbers; another pixel, seed or sample others.
TEST(SamplerTypes, AreDeterministicPerSeedPixelAndSample) {
  for (SamplerType type : kAllTypes) {
    const SamplerSettings settings = settings_for(type, 64);
    const auto a = draws(settings, 3, 1000, 9, 12);
    EXPECT_EQ(a, draws(settings, 3, 1000, 9, 12)) << name(type);
    EXPECT_NE(a, draws(settings, 3, 1001, 9, 12)) << name(type);
    EXPECT_NE(a, draws(settings, 4, 1000, 9, 12)) << name(type);
    EXPECT_NE(a, draws(settings, 3, 1000, 10, 12)) << name(type);
  }
}

// Cell index of u in an nx × ny grid.
int cell(glm::vec2 u, int nx, int ny) { return int(u.y * float(ny)) * nx + int(u.x * float(nx)); }

// stratified: in every run of n = k² samples each dimension puts one sample in each of its n
// strata (1D) or k × k cells (2D); without jitter every sample is at its stratum's centre.
TEST(StratifiedSampler, EveryDimensionCoversItsStrataOncePerRun) {
  for (int64_t requested : {int64_t(16), int64_t(10), int64_t(49)}) {
    const SamplerSettings settings = settings_for(SamplerType::Stratified, requested);
    const int n = int(settings.sample_count), k = int(std::lround(std::sqrt(double(n))));
    for (uint64_t pixel : {uint64_t(0), uint64_t(4321)})
      for (uint64_t run : {uint64_t(0), uint64_t(1), uint64_t(5)}) {
        std::vector<std::vector<glm::vec2>> samples;
        for (int s = 0; s < n; ++s) samples.push_back(draws(settings, 1, pixel, run * uint64_t(n) + uint64_t(s), 9));
        for (int call = 0; call < 9; ++call) {
          std::vector<int> count(size_t(n), 0);
          for (const auto& d : samples) ++count[size_t(call % 2 == 0 ? cell(d[size_t(call)], k, k) : int(d[size_t(call)].x * float(n)))];
          EXPECT_EQ(*std::min_element(count.begin(), count.end()), 1)
              << "n " << n << ", pixel " << pixel << ", run " << run << ", call " << call;
        }
      }
  }
  const SamplerSettings centred = settings_for(SamplerType::Stratified, 16, false);
  for (int s = 0; s < 16; ++s) {
    const auto d = draws(centred, 1, 77, uint64_t(s), 2);
    for (float v : {d[0].x * 4.0f, d[0].y * 4.0f, d[1].x * 16.0f}) EXPECT_FLOAT_EQ(v - std::floor(v), 0.5f);
  }
}

// multijitter: each 2D dimension's n = nx × ny samples fill the nx × ny cells once and put one
// sample in each of n strata along x and along y (n-rooks); 1D dimensions are stratified.
TEST(MultijitterSampler, PairsAreNRooksAndCellStratified) {
  for (int64_t requested : {int64_t(12), int64_t(16), int64_t(30)}) {
    const SamplerSettings settings = settings_for(SamplerType::Multijitter, requested);
    const int n = int(settings.sample_count), nx = int(settings.grid_x), ny = int(settings.grid_y);
    ASSERT_EQ(nx * ny, n);
    for (uint64_t pixel : {uint64_t(2), uint64_t(9999)})
      for (uint64_t run : {uint64_t(0), uint64_t(3)}) {
        std::vector<std::vector<glm::vec2>> samples;
        for (int s = 0; s < n; ++s) samples.push_back(draws(settings, 5, pixel, run * uint64_t(n) + uint64_t(s), 7));
        for (int call = 0; call < 7; ++call) {
          std::vector<int> cells(size_t(n), 0), xs(size_t(n), 0), ys(size_t(n), 0);
          for (const auto& d : samples) {
            const glm::vec2 u = d[size_t(call)];
            ++xs[size_t(u.x * float(n))];
            if (call % 2 == 0) ++ys[size_t(u.y * float(n))], ++cells[size_t(cell(u, nx, ny))];
          }
          const std::string where = "n " + std::to_string(n) + ", pixel " + std::to_string(pixel) + ", call " + std::to_string(call);
          EXPECT_EQ(*std::min_element(xs.begin(), xs.end()), 1) << where;
          if (call % 2 == 0) {
            EXPECT_EQ(*std::min_element(ys.begin(), ys.end()), 1) << where;
            EXPECT_EQ(*std::min_element(cells.begin(), cells.end()), 1) << where;
          }
        }
      }
  }
}

// GF(q) for q = 2^m has no zero divisors (the reduction polynomials are irreducible), and the
// prime fields neither.
TEST(OrthogonalSampler, GaloisFieldsHaveNoZeroDivisors) {
  for (int m = 2; m <= 10; ++m) {
    const GaloisField f{1u << m, GaloisField::binary_reduction(m)};
    for (uint32_t a = 1; a < f.order; ++a)
      for (uint32_t b = 1; b < f.order; ++b) {
        const uint32_t p = f.multiply(a, b);
        ASSERT_TRUE(p != 0 && p < f.order) << "GF(2^" << m << "): " << a << " × " << b;
      }
    // Distributive over a few triples.
    for (uint32_t a = 1; a < f.order; a += 7)
      for (uint32_t b = 0; b < f.order; b += 5)
        ASSERT_EQ(f.multiply(a, f.add(b, 3)), f.add(f.multiply(a, b), f.multiply(a, 3)));
  }
}

// orthogonal: over a run of q² samples, the first q + 1 dimensions (1D calls; a 2D call takes
// two) are strength-2 stratified — every pair of them puts one sample in each of q × q cells
// — and each alone is a Latin hypercube (one sample in each of q² strata); further dimensions
// too, pairs within each block of q + 1.
TEST(OrthogonalSampler, EveryPairOfDimensionsIsStratifiedAndEachIsLatin) {
  for (int64_t requested : {int64_t(16), int64_t(25), int64_t(49), int64_t(64), int64_t(256)}) {
    const SamplerSettings settings = settings_for(SamplerType::Orthogonal, requested);
    ASSERT_EQ(settings.sample_count, requested);
    const int n = int(requested), q = int(settings.field.order), dims = 2 * (q + 1);
    for (uint64_t pixel : {uint64_t(1), uint64_t(54321)})
      for (uint64_t run : {uint64_t(0), uint64_t(2)}) {
        std::vector<std::vector<float>> v(static_cast<size_t>(dims));
        for (int s = 0; s < n; ++s) {
          PathSampler p(8, pixel, run * uint64_t(n) + uint64_t(s), settings);
          for (int d = 0; d < dims; ++d) v[size_t(d)].push_back(p.next1d());
        }
        for (int d = 0; d < dims; ++d) {
          std::vector<int> strata(size_t(n), 0);
          for (float u : v[size_t(d)]) ++strata[size_t(u * float(n))];
          EXPECT_EQ(*std::min_element(strata.begin(), strata.end()), 1) << "q " << q << ", dimension " << d;
          for (int e = d + 1; e < dims; ++e) {
            if (d / (q + 1) != e / (q + 1)) continue;
            std::vector<int> cells(size_t(n), 0);
            for (int s = 0; s < n; ++s)
              ++cells[size_t(int(v[size_t(e)][size_t(s)] * float(q)) * q + int(v[size_t(d)][size_t(s)] * float(q)))];
            EXPECT_EQ(*std::min_element(cells.begin(), cells.end()), 1)
                << "q " << q << ", pixel " << pixel << ", dimensions " << d << ", " << e;
          }
        }
      }
  }
}

// Point s of a pixel's first pair (pixel2d), zsobol with `count` samples per pixel.
glm::vec2 zsobol_pair(int64_t count, uint32_t x, uint32_t y, uint64_t s, int call = 0, uint64_t seed = 2) {
  const SamplerSettings settings = settings_for(SamplerType::ZSobol, count);
  return draws(settings, seed, uint64_t(y) * kFilmWidth + x, s, call + 1)[size_t(call)];
}

// True when every elementary interval of area 1/n (2^a × 2^b cells, 2^(a+b) = n) holds one point.
bool is_02_net(const std::vector<glm::vec2>& pts) {
  int k = 0;
  while ((size_t(1) << k) < pts.size()) ++k;
  for (int a = 0; a <= k; ++a) {
    std::vector<int> count(pts.size(), 0);
    for (glm::vec2 u : pts) ++count[size_t(cell(u, 1 << a, 1 << (k - a)))];
    if (*std::max_element(count.begin(), count.end()) != 1) return false;
  }
  return true;
}

// zsobol: a pixel's 2^k samples of every 2D dimension are a (0, 2)-net (also for odd k), 1D
// dimensions stratified into 2^k strata; pixels differ; and with one sample per pixel the
// pixels of each aligned 2 × 2 and 4 × 4 block are a (0, 2)-net together (Ahmed & Wonka
// 2020's screen-space distribution of the sequence).
TEST(ZSobolSampler, PixelsAreNetsAndBlocksOfPixelsToo) {
  for (int64_t count : {int64_t(16), int64_t(32), int64_t(64)})
    for (auto [x, y] : {std::pair{3u, 5u}, std::pair{200u, 17u}})
      for (int call : {0, 2, 6}) {
        std::vector<glm::vec2> pts, other;
        std::vector<int> strata(size_t(count), 0);
        for (uint64_t s = 0; s < uint64_t(count); ++s) {
          pts.push_back(zsobol_pair(count, x, y, s, call));
          other.push_back(zsobol_pair(count, x + 1, y, s, call));
          ++strata[size_t(zsobol_pair(count, x, y, s, call + 1).x * float(count))];
        }
        EXPECT_TRUE(is_02_net(pts)) << count << " spp, pixel " << x << "," << y << ", call " << call;
        EXPECT_EQ(*std::min_element(strata.begin(), strata.end()), 1) << count << " spp, call " << call + 1;
        std::sort(pts.begin(), pts.end(), [](glm::vec2 a, glm::vec2 b) { return a.x < b.x; });
        std::sort(other.begin(), other.end(), [](glm::vec2 a, glm::vec2 b) { return a.x < b.x; });
        EXPECT_NE(pts, other);
      }
  for (uint32_t block : {2u, 4u})
    for (auto [x0, y0] : {std::pair{0u, 0u}, std::pair{8u, 4u}, std::pair{100u, 60u}})
      for (int call : {0, 4}) {
        std::vector<glm::vec2> pts;
        for (uint32_t dy = 0; dy < block; ++dy)
          for (uint32_t dx = 0; dx < block; ++dx) pts.push_back(zsobol_pair(1, x0 + dx, y0 + dy, 0, call));
        EXPECT_TRUE(is_02_net(pts)) << block << "² block at " << x0 << "," << y0 << ", call " << call;
      }
}

// ---- estimates of known integrals -----------------------------------------------------------

struct Estimate {
  double mean, standard_error, rms_error;
};

// f over [0, 1)² from the pair at `call`, 256 samples per pixel, per-pixel estimates over
// kPixels pixels: their mean, its standard error, and their RMS error against `truth`.
template <class F>
Estimate estimate(SamplerType type, int call, F f, double truth) {
  constexpr int kPixels = 400, kSamples = 256;
  const SamplerSettings settings = settings_for(type, kSamples);
  double sum = 0.0, sum2 = 0.0, err2 = 0.0;
  for (uint64_t pixel = 0; pixel < kPixels; ++pixel) {
    double e = 0.0;
    for (uint64_t s = 0; s < kSamples; ++s) {
      PathSampler p(11, pixel * 37 + 5, s, settings);
      glm::vec2 u(0.0f);
      for (int c = 0; c <= call; ++c) u = c % 2 == 0 ? p.next2d() : glm::vec2(p.next1d(), 0.0f);
      e += f(double(u.x), double(u.y));
    }
    e /= kSamples;
    sum += e, sum2 += e * e, err2 += (e - truth) * (e - truth);
  }
  const double mean = sum / kPixels, var = std::max(sum2 / kPixels - mean * mean, 0.0);
  return {mean, std::sqrt(var / kPixels), std::sqrt(err2 / kPixels)};
}

// A smooth and a discontinuous integrand: the means agree with the integrals within the
// estimates' standard errors, and every stratifying type's error at 256 samples is below
// the independent sampler's.
TEST(SamplerTypes, EstimateKnownIntegralsBetterThanIndependent) {
  const double kPi = 3.14159265358979323846;
  auto smooth = [&](double x, double y) { return std::sin(kPi * x) * y * y + x * y; };
  const double smooth_truth = 2.0 / kPi / 3.0 + 0.25;
  auto disk = [](double x, double y) { return x * x + y * y < 0.8 ? 1.0 : 0.0; };
  const double disk_truth = kPi * 0.8 / 4.0;
  for (int call : {0, 2, 6}) {
    const Estimate smooth_ref = estimate(SamplerType::Independent, call, smooth, smooth_truth);
    const Estimate disk_ref = estimate(SamplerType::Independent, call, disk, disk_truth);
    for (SamplerType type : kAllTypes) {
      const Estimate a = estimate(type, call, smooth, smooth_truth), b = estimate(type, call, disk, disk_truth);
      EXPECT_LT(std::abs(a.mean - smooth_truth), 5.0 * a.standard_error + 1e-7) << name(type) << ", call " << call;
      EXPECT_LT(std::abs(b.mean - disk_truth), 5.0 * b.standard_error + 1e-7) << name(type) << ", call " << call;
      if (type == SamplerType::Independent) continue;
      EXPECT_LT(a.rms_error, 0.5 * smooth_ref.rms_error) << name(type) << ", call " << call << " (smooth)";
      EXPECT_LT(b.rms_error, 0.7 * disk_ref.rms_error) << name(type) << ", call " << call << " (disk)";
    }
  }
}

}  // namespace
}  // namespace glint
