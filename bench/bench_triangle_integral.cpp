// Cost of the slope-space triangle integral, mean density, sampler and pdf (docs/method.md §2–4),
// per call, over 1024 random triangles per case (so branches are not trivially predicted).
//
// Cases, in unit-roughness units (α = (0.2, 0.1)):
//   small   — diameter ~1e-3, |centroid| < 3       (quadrature path)
//   medium  — diameter ~1,    |centroid| < 3       (Lambert)
//   large   — diameter ~100,  |centroid| < 3       (Lambert)
//   far     — diameter ~10,   |centroid| ~ 500     (Lambert)
//   far_small — diameter ~1,  |centroid| ~ 500     (quadrature)
//   sliver  — 20 long, 1e-9 wide, |centroid| < 3   (collapsed-segment path)
#include <glint/core/rng.h>
#include <glint/ndf/smooth_solve.h>
#include <glint/ndf/triangle_integral.h>
#include <glint/ndf/triangle_sampling.h>

#include <benchmark/benchmark.h>

#include <array>
#include <vector>

namespace {

using namespace glint;

const glm::dvec2 kAlpha(0.2, 0.1);
constexpr int kCount = 1024;

enum Case { kSmall, kMedium, kLarge, kFar, kFarSmall, kSliver };

const std::vector<std::array<glm::dvec2, 3>>& triangles(int c) {
  static std::vector<std::array<glm::dvec2, 3>> sets[6];
  auto& set = sets[c];
  if (!set.empty()) return set;
  Rng rng(uint64_t(c) + 1);
  auto dir = [&] {
    double phi = 2.0 * kPi * rng.next_double();
    return glm::dvec2(std::cos(phi), std::sin(phi));
  };
  for (int i = 0; i < kCount; ++i) {
    double size = 1.0, dist = 3.0 * rng.next_double();
    switch (c) {
      case kSmall: size = 1e-3; break;
      case kMedium: size = 1.0; break;
      case kLarge: size = 100.0; break;
      case kFar: size = 10.0, dist = 500.0; break;
      case kFarSmall: size = 1.0, dist = 500.0; break;
      default: break;
    }
    glm::dvec2 ctr = dist * dir();
    std::array<glm::dvec2, 3> t;
    if (c == kSliver) {
      glm::dvec2 d = dir(), n(-d.y, d.x);
      t = {ctr - 10.0 * d, ctr + 10.0 * d, ctr + 3.0 * d + 1e-9 * n};
    } else {
      for (auto& v : t) v = ctr + 0.5 * size * dir();
    }
    for (auto& v : t) v *= kAlpha;
    set.push_back(t);
  }
  return set;
}

void bm_integral(benchmark::State& state) {
  const auto& set = triangles(int(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    const auto& t = set[i++ & (kCount - 1)];
    benchmark::DoNotOptimize(ggx_triangle_integral(t[0], t[1], t[2], kAlpha));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void bm_mean_density(benchmark::State& state) {
  const auto& set = triangles(int(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    const auto& t = set[i++ & (kCount - 1)];
    benchmark::DoNotOptimize(ggx_triangle_mean_density(t[0], t[1], t[2], kAlpha));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void bm_integral_float(benchmark::State& state) {
  const auto& set = triangles(int(state.range(0)));
  std::vector<std::array<glm::vec2, 3>> fset;
  for (const auto& t : set) fset.push_back({glm::vec2(t[0]), glm::vec2(t[1]), glm::vec2(t[2])});
  const glm::vec2 alpha(kAlpha);
  size_t i = 0;
  for (auto _ : state) {
    const auto& t = fset[i++ & (kCount - 1)];
    benchmark::DoNotOptimize(ggx_triangle_integral(t[0], t[1], t[2], alpha));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void bm_sample(benchmark::State& state) {
  const auto& set = triangles(int(state.range(0)));
  Rng rng(5);
  size_t i = 0;
  TriangleSlopeSample out;
  for (auto _ : state) {
    const auto& t = set[i++ & (kCount - 1)];
    glm::dvec2 u(rng.next_double(), rng.next_double());
    benchmark::DoNotOptimize(sample_ggx_triangle(t[0], t[1], t[2], kAlpha, u, &out));
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void bm_pdf(benchmark::State& state) {
  const auto& set = triangles(int(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    const auto& t = set[i++ & (kCount - 1)];
    glm::dvec2 s = (t[0] + t[1] + 2.0 * t[2]) * 0.25;
    benchmark::DoNotOptimize(pdf_ggx_triangle(t[0], t[1], t[2], kAlpha, s));
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void bm_smooth_solve(benchmark::State& state) {
  const auto& set = triangles(kMedium);
  size_t i = 0;
  SmoothSolution sol;
  for (auto _ : state) {
    const auto& t = set[i++ & (kCount - 1)];
    benchmark::DoNotOptimize(solve_smooth_triangle(t[0], t[1], t[2], &sol));
    benchmark::DoNotOptimize(sol);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void cases(benchmark::internal::Benchmark* b) {
  b->ArgName("case");
  for (int c = kSmall; c <= kSliver; ++c) b->Arg(c);
}

}  // namespace

// case: 0 small, 1 medium, 2 large, 3 far, 4 far_small, 5 sliver.
BENCHMARK(bm_integral)->Apply(cases);
BENCHMARK(bm_mean_density)->Apply(cases);
BENCHMARK(bm_integral_float)->Arg(kMedium);
BENCHMARK(bm_sample)->Apply(cases);
BENCHMARK(bm_pdf)->Apply(cases);
BENCHMARK(bm_smooth_solve);

BENCHMARK_MAIN();
