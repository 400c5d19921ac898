// Caustic NEE: the per-light precomputation and the per-receiver query, with stochastic
// pruning (paper Eq. 18) against the Walter et al. 2009 hierarchy and against no pruning,
// at equal samples (the same receiver points and light points).
//
// Scenes: scenes/pool.xml (waves of `water_res`² vertices, the sun) and scenes/vases.xml
// (smooth and rough metal vases and a napkin ring under a small light).
// Cases:
//   precompute/<scene>  — precompute_caustics on all threads (the render's set-up cost);
//                         counters: boxes, BVH MiB, precomputation Mrays/s, coverage (the
//                         share of test rays outside their box, %)
//   query/<scene>/<pruning> — caustic_radiance at receiver points (the first receiver each
//                         camera ray reaches through delta bounces), one thread; counters:
//                         BVH nodes tested (stochastic pruning), candidates,
//                         pieces (after subdivision) and samples per query
#include <glint/core/rng.h>
#include <glint/render/scene.h>
#include <glint/snee/caustic_precompute.h>
#include <glint/transport/caustic_nee.h>

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace glint;

struct CausticScene {
  std::unique_ptr<Scene> scene;
  CausticMap stochastic, walter;
  SneeSettings settings;
  std::vector<SurfaceInteraction> receivers;
};

// The first receiver along each camera ray of a coarse grid, following delta bounces.
std::vector<SurfaceInteraction> receiver_points(const Scene& scene, int grid) {
  std::vector<SurfaceInteraction> out;
  Rng rng(7);
  const SensorDesc& sensor = scene.desc().sensor;
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      RayDifferential rd = scene.camera().generate_ray(
          glm::vec2((float(i) + 0.5f) * float(sensor.width) / float(grid), (float(j) + 0.5f) * float(sensor.height) / float(grid)));
      for (int bounce = 0; bounce < 4; ++bounce) {
        SurfaceInteraction si;
        if (!scene.intersect(rd, &si)) break;
        const Material& m = scene.material_of(si.mesh_id);
        if (m.is_receiver()) {
          out.push_back(si);
          break;
        }
        const ShadingBsdf bsdf = m.at(si);
        if (!bsdf.is_delta()) break;
        const std::optional<BsdfSample> bs = bsdf.sample(si.wo, rng.next_float(), {rng.next_float(), rng.next_float()});
        if (!bs) break;
        RayDifferential next;
        next.ray.o = offset_ray_origin(si.p, si.ng, bs->wi);
        next.ray.d = bs->wi;
        rd = next;
      }
    }
  return out;
}

CausticScene& caustic_scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<CausticScene>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  auto cs = std::make_unique<CausticScene>();
  const std::map<std::string, std::string> defs{{"spp", "1"}};
  const SceneDesc desc = parse_scene_file(GLINT_SOURCE_DIR "/scenes/" + name + ".xml", defs);
  cs->scene = Scene::load(desc);
  cs->settings = desc.integrator.snee;
  cs->stochastic = precompute_caustics(*cs->scene, cs->settings);
  SneeSettings walter = cs->settings;
  walter.pruning = SneePruning::Walter;
  cs->walter = precompute_caustics(*cs->scene, walter);
  cs->receivers = receiver_points(*cs->scene, 64);
  return *cache.emplace(name, std::move(cs)).first->second;
}

void BM_Precompute(benchmark::State& state, const std::string& name) {
  CausticScene& cs = caustic_scene(name);
  CausticPrecomputeStats stats;
  for (auto _ : state) {
    const CausticMap map = precompute_caustics(*cs.scene, cs.settings);
    stats = map.stats();
  }
  state.counters["boxes"] = double(stats.boxes);
  state.counters["bvh_MiB"] = double(stats.bvh_bytes) / 1048576.0;
  state.counters["Mrays_per_s"] = double(stats.rays + stats.coverage_rays) / stats.seconds * 1e-6;
  state.counters["outside_pct"] = 100.0 * stats.outside_share;
}

// mode: 0 stochastic pruning, 1 Walter 2009, 2 no pruning (T = 0).
void BM_Query(benchmark::State& state, const std::string& name, int mode) {
  CausticScene& cs = caustic_scene(name);
  SneeSettings s = cs.settings;
  const CausticMap* map = &cs.stochastic;
  if (mode == 1) {
    s.pruning = SneePruning::Walter;
    map = &cs.walter;
  }
  // T is fixed at precomputation: a copy of the map's lights with T = 0 for "no pruning".
  CausticMap unpruned;
  if (mode == 2) {
    std::vector<CausticLight> lights = cs.stochastic.lights();
    for (CausticLight& l : lights) l.threshold = 0.0f;
    unpruned = CausticMap(cs.stochastic.casters(), std::move(lights), cs.scene->lights().size(),
                          cs.stochastic.stats());
    map = &unpruned;
  }
  CausticQueryStats stats;
  uint64_t rays = 0, k = 0;
  const size_t n = cs.receivers.size();
  if (n == 0) {
    state.SkipWithError("no receiver points");
    return;
  }
  for (auto _ : state) {
    const SurfaceInteraction& si = cs.receivers[k % n];
    PathSampler sampler(1, k % n, k / n, SamplerType::Independent, 1);
    const ShadingBsdf bsdf = cs.scene->material_of(si.mesh_id).at(si);
    benchmark::DoNotOptimize(caustic_radiance(*cs.scene, *map, s, si, bsdf, sampler, &rays, &stats));
    ++k;
  }
  const double q = double(std::max<uint64_t>(stats.queries, 1));
  state.counters["nodes"] = double(stats.nodes) / q;
  state.counters["candidates"] = double(stats.candidates) / q;
  state.counters["pieces"] = double(stats.pieces) / q;
  state.counters["samples"] = double(stats.samples) / q;
  state.SetItemsProcessed(int64_t(k));
}

void register_all() {
  for (const std::string name : {"pool", "vases"}) {
    benchmark::RegisterBenchmark(("precompute/" + name).c_str(), BM_Precompute, name)
        ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
    const char* modes[] = {"stochastic", "walter", "unpruned"};
    for (int m = 0; m < 3; ++m)
      benchmark::RegisterBenchmark(("query/" + name + "/" + modes[m]).c_str(), BM_Query, name, m)
          ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
