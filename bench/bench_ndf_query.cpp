// NDF query throughput (docs/method.md §5): maps of 1k, 4k, 8k (generated scratches) × pixel
// footprints of about 16, 256, 4096 texels × α ∈ {0, 0.001, 0.01, 0.05} × mode; plus tree
// build time and memory.
//
// A "footprint of N texels" is a pixel covering N texels; its Gaussian has the standard
// deviation σ_fp = 0.5/√2 pixels (docs/method.md §5), i.e. σ = 0.354·√N texels. Half vectors are
// drawn over the map's slope range with a per-pixel variation of 5e-4, as for a camera
// pixel of ~1 mrad.
#include <glint/core/rng.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

namespace {

using namespace glint;

struct MapAndTree {
  std::unique_ptr<NormalMap> map;
  std::unique_ptr<SlopeTree> tree;
};

const MapAndTree& generated(NormalMapKind kind, int size) {
  static std::map<std::pair<int, int>, MapAndTree> cache;
  auto key = std::make_pair(int(kind), size);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  GeneratorSpec spec;
  spec.kind = kind;
  spec.size = size;
  spec.seed = 7;
  MapAndTree m;
  m.map = std::make_unique<NormalMap>(generate_normal_map(spec));
  m.tree = std::make_unique<SlopeTree>(*m.map);
  return cache.emplace(key, std::move(m)).first->second;
}

const MapAndTree& scratches(int size) { return generated(NormalMapKind::Scratches, size); }

std::vector<NdfQuery> make_queries(int size, int texels, double alpha, NdfMode mode) {
  Rng rng(uint64_t(size) * 31 + uint64_t(texels));
  std::vector<NdfQuery> qs(1024);
  double pixel_texels = std::sqrt(double(texels));
  double sigma = 0.5 / std::sqrt(2.0) * pixel_texels;
  for (NdfQuery& q : qs) {
    q.footprint = Footprint::isotropic_texels({rng.next_double(), rng.next_double()}, sigma, size, size);
    q.half_slope = {0.6 * (rng.next_double() - 0.5), 0.6 * (rng.next_double() - 0.5)};
    double dh = 5e-4 / pixel_texels * size;  // per uv unit
    q.dhalf_duv = glm::dmat2(dh, 0.3 * dh, -0.2 * dh, dh);
    q.alpha = glm::dvec2(alpha);
    q.mode = mode;
    q.residual_u = {rng.next_double(), rng.next_double(), rng.next_double()};
  }
  return qs;
}

void run_queries(benchmark::State& state, const MapAndTree& m, int size, int texels, double alpha,
                 NdfMode mode) {
  std::vector<NdfQuery> qs = make_queries(size, texels, alpha, mode);
  std::vector<FootprintKernel> kernels;
  kernels.reserve(qs.size());
  for (const NdfQuery& q : qs) kernels.emplace_back(q.footprint, size, size);
  size_t i = 0;
  double nodes = 0, tested = 0, integrated = 0, queries = 0;
  for (auto _ : state) {
    NdfResult r = evaluate_ndf(*m.tree, kernels[i], qs[i]);
    benchmark::DoNotOptimize(r.value);
    nodes += r.stats.nodes_visited;
    tested += r.stats.triangles_tested;
    integrated += r.stats.triangles_integrated;
    queries += 1;
    i = (i + 1) % qs.size();
  }
  state.counters["nodes"] = nodes / queries;
  state.counters["tris_tested"] = tested / queries;
  state.counters["tris_integrated"] = integrated / queries;
  state.SetLabel(std::string(to_string(mode)));
}

void BM_NdfQuery(benchmark::State& state) {
  const int size = int(state.range(0));
  run_queries(state, scratches(size), size, int(state.range(1)), double(state.range(2)) * 1e-3,
              NdfMode(state.range(3)));
}

// Every generated kind on a 4k map, 256-texel footprints: how the map's structure (sparse
// or dense, line-like or smooth slopes) decides the pruning.
void BM_NdfQueryKinds(benchmark::State& state) {
  const auto kind = NormalMapKind(state.range(0));
  const double alpha = double(state.range(1)) * 1e-3;
  run_queries(state, generated(kind, 4096), 4096, 256, alpha, alpha > 0 ? NdfMode::Rough : NdfMode::Smooth);
  state.SetLabel(std::string(to_string(kind)) + (alpha > 0 ? " rough" : " smooth"));
}

// The footprint kernel alone (its discrete normalization Z), which a renderer builds once
// per shading point and reuses across light samples.
void BM_FootprintKernel(benchmark::State& state) {
  const int texels = int(state.range(0));
  double sigma = 0.5 / std::sqrt(2.0) * std::sqrt(double(texels));
  Rng rng(3);
  for (auto _ : state) {
    FootprintKernel k(Footprint::isotropic_texels({rng.next_double(), rng.next_double()}, sigma, 8192, 8192),
                      8192, 8192);
    benchmark::DoNotOptimize(k.normalization());
  }
}

void BM_TreeBuild(benchmark::State& state) {
  const int size = int(state.range(0));
  const MapAndTree& m = scratches(size);
  size_t bytes = 0;
  for (auto _ : state) {
    SlopeTree tree(*m.map);
    bytes = tree.bytes();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["tree_MiB"] = double(bytes) / (1 << 20);
  state.counters["map_MiB"] = double(m.map->bytes()) / (1 << 20);
  state.counters["overhead_pct"] = 100.0 * double(bytes) / double(m.map->bytes());
}

void query_args(benchmark::internal::Benchmark* b) {
  for (int size : {1024, 4096, 8192})
    for (int texels : {16, 256, 4096})
      for (int alpha_milli : {0, 1, 10, 50}) {
        if (alpha_milli == 0) {
          b->Args({size, texels, 0, int(NdfMode::Smooth)});
          b->Args({size, texels, 0, int(NdfMode::BruteForce)});
          continue;
        }
        for (NdfMode mode : {NdfMode::Rough, NdfMode::Conservative, NdfMode::BruteForce})
          b->Args({size, texels, alpha_milli, int(mode)});
      }
}

}  // namespace

BENCHMARK(BM_NdfQuery)->Apply(query_args)->ArgNames({"map", "texels", "alpha_milli", "mode"})->MinTime(0.05);
BENCHMARK(BM_NdfQueryKinds)
    ->ArgsProduct({{int(NormalMapKind::Scratches), int(NormalMapKind::Brushed), int(NormalMapKind::Flakes),
                    int(NormalMapKind::Bumps), int(NormalMapKind::Waves)},
                   {0, 1, 10}})
    ->ArgNames({"kind", "alpha_milli"})
    ->MinTime(0.05);
BENCHMARK(BM_FootprintKernel)->Arg(16)->Arg(256)->Arg(4096)->ArgNames({"texels"});
BENCHMARK(BM_TreeBuild)->Arg(1024)->Arg(4096)->Arg(8192)->ArgNames({"map"})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
