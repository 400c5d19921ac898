// bench_query_batch — the C++ loop the Python module's vectorized query is measured against
// (bench/python_query.py): one footprint, its kernel built once, evaluate_ndf for each of
// N half vectors into result arrays, on one thread.
//
// GLINT_BENCH_QUERY_INPUT: a raw float64 file of N×5 values (h~, residual uniforms), as
// written by python_query.py; without it, 10⁶ half vectors uniform in [−0.15, 0.15]².
// GLINT_BENCH_QUERY_MAP (default scratches:1024:seed=1), _SIGMA (texels, default 2),
// _ALPHA (default 0.005): the map, footprint and roughness.
#include <glint/core/rng.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/slope_tree.h>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace glint;

std::string env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

std::vector<double> inputs() {
  const std::string path = env("GLINT_BENCH_QUERY_INPUT", "");
  std::vector<double> v;
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    v.resize(size_t(in.tellg()) / sizeof(double));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
    return v;
  }
  Rng rng(1, 0);
  for (int i = 0; i < 1000000; ++i)
    for (int k = 0; k < 5; ++k) v.push_back(k < 2 ? 0.3 * rng.next_double() - 0.15 : rng.next_double());
  return v;
}

void BM_QueryBatchLoop(benchmark::State& state) {
  static const NormalMap map = generate_normal_map(parse_generator_spec(env("GLINT_BENCH_QUERY_MAP", "scratches:1024:seed=1")));
  static const SlopeTree tree(map);
  static const std::vector<double> in = inputs();
  const size_t n = in.size() / 5;
  NdfQuery q;
  q.footprint = Footprint::isotropic_texels({0.31, 0.62}, std::stod(env("GLINT_BENCH_QUERY_SIGMA", "2")),
                                            map.width(), map.height());
  q.alpha = glm::dvec2(std::stod(env("GLINT_BENCH_QUERY_ALPHA", "0.005")));
  std::vector<double> value(n), deterministic(n), residual(n);
  for (auto _ : state) {
    const FootprintKernel kernel(q.footprint, map.width(), map.height());
    for (size_t i = 0; i < n; ++i) {
      const double* p = &in[5 * i];
      q.half_slope = {p[0], p[1]};
      q.residual_u = {p[2], p[3], p[4]};
      const NdfResult r = evaluate_ndf(tree, kernel, q);
      value[i] = r.value;
      deterministic[i] = r.deterministic;
      residual[i] = r.residual;
    }
    benchmark::DoNotOptimize(value.data());
    benchmark::ClobberMemory();
  }
  state.counters["queries"] = double(n);
  state.counters["ns_per_query"] = benchmark::Counter(double(n) * double(state.iterations()),
                                                      benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}
BENCHMARK(BM_QueryBatchLoop)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
