// Renderer throughput against the raw Embree rate, one thread, measured in the same run.
//
// Scenes:
//   cornell — scenes/cornell-box.xml (36 triangles, diffuse, one area light), 128²
//   mesh1m  — the same room with the boxes replaced by a diffuse 1,000,000-triangle sphere
//             (a `sphere` shape tessellated with 500 bands), 128²
// Cases (counter Mrays_per_s = rays per second of CPU time, millions):
//   limit_primary — Accel::intersect of the camera's rays (pixel centres, 16² tiles): the
//                   most a renderer could reach for primary rays
//   render_primary — glint's renderer with max_depth = 1 (camera ray, hit geometry,
//                   material lookup, emission), 1 spp
//   limit_bounce  — Accel::intersect of cosine-distributed rays leaving the primary hits
//                   (the incoherent rays paths are made of)
//   render_path   — glint's renderer, full paths (NEE + MIS + RR), 1 spp, counting every
//                   ray traced (camera, continuation, shadow)
// Overhead = limit / render for the same scene (README table).
#include <glint/core/frame.h>
#include <glint/core/rng.h>
#include <glint/core/sampling.h>
#include <glint/render/scene.h>
#include <glint/transport/renderer.h>

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace glint;

constexpr int kRes = 128;

// The Cornell room (walls and light of scenes/cornell-box.xml) around a sphere standing
// on the floor; `sphere_subdivisions` makes it the 1M-triangle mesh.
std::string mesh1m_xml(int res) {
  auto rect = [](const std::string& transform, const std::string& bsdf) {
    return "<shape type=\"rectangle\"><transform name=\"to_world\">" + transform +
           "</transform><ref id=\"" + bsdf + "\"/></shape>\n";
  };
  return "<scene version=\"3.0.0\">\n"
         "<sensor type=\"perspective\"><float name=\"fov\" value=\"39.3077\"/>"
         "<transform name=\"to_world\"><lookat origin=\"0, 0, 3.9\" target=\"0, 0, 0\" up=\"0, 1, 0\"/>"
         "</transform><film type=\"hdrfilm\"><integer name=\"width\" value=\"" + std::to_string(res) +
         "\"/><integer name=\"height\" value=\"" + std::to_string(res) + "\"/></film></sensor>\n"
         "<bsdf type=\"diffuse\" id=\"white\"><rgb name=\"reflectance\" value=\"0.886, 0.699, 0.666\"/></bsdf>\n"
         "<bsdf type=\"diffuse\" id=\"red\"><rgb name=\"reflectance\" value=\"0.57, 0.043, 0.044\"/></bsdf>\n"
         "<bsdf type=\"diffuse\" id=\"green\"><rgb name=\"reflectance\" value=\"0.105, 0.378, 0.076\"/></bsdf>\n" +
         rect("<rotate x=\"1\" angle=\"-90\"/><translate y=\"-1\"/>", "white") +
         rect("<rotate x=\"1\" angle=\"90\"/><translate y=\"1\"/>", "white") +
         rect("<translate z=\"-1\"/>", "white") +
         rect("<rotate y=\"1\" angle=\"-90\"/><translate x=\"1\"/>", "green") +
         rect("<rotate y=\"1\" angle=\"90\"/><translate x=\"-1\"/>", "red") +
         "<shape type=\"rectangle\"><transform name=\"to_world\"><scale x=\"0.23\" y=\"0.19\" z=\"1\"/>"
         "<rotate x=\"1\" angle=\"90\"/><translate y=\"0.99\" z=\"0.01\"/></transform><ref id=\"white\"/>"
         "<emitter type=\"area\"><rgb name=\"radiance\" value=\"18.387, 13.9873, 6.75357\"/></emitter></shape>\n"
         "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"-0.45\" z=\"0\"/>"
         "<float name=\"radius\" value=\"0.55\"/><ref id=\"white\"/></shape>\n</scene>\n";
}

struct Scenes {
  std::unique_ptr<Scene> cornell, mesh1m;
  Scenes() {
    const std::map<std::string, std::string> defs{{"res", std::to_string(kRes)}, {"spp", "1"}};
    cornell = Scene::load(parse_scene_file(GLINT_SOURCE_DIR "/scenes/cornell-box.xml", defs));
    SceneLoadOptions opt;
    opt.sphere_subdivisions = 500;
    mesh1m = Scene::load(parse_scene_string(mesh1m_xml(kRes), GLINT_SOURCE_DIR "/bench"), opt);
  }
};

const Scene& scene_of(int index) {
  static Scenes scenes;
  return index == 0 ? *scenes.cornell : *scenes.mesh1m;
}

std::vector<Ray> camera_rays(const Scene& scene) {
  std::vector<Ray> rays;
  const int w = scene.camera().width(), h = scene.camera().height();
  for (int ty = 0; ty < h; ty += 16)
    for (int tx = 0; tx < w; tx += 16)
      for (int y = ty; y < std::min(ty + 16, h); ++y)
        for (int x = tx; x < std::min(tx + 16, w); ++x)
          rays.push_back(scene.camera().generate_ray({float(x) + 0.5f, float(y) + 0.5f}).ray);
  return rays;
}

std::vector<Ray> bounce_rays(const Scene& scene) {
  std::vector<Ray> out;
  Rng rng(7);
  for (const Ray& r : camera_rays(scene)) {
    Hit hit;
    if (!scene.intersect(r, &hit)) continue;
    RayDifferential rd;
    rd.ray = r;
    const SurfaceInteraction si = scene.interaction(rd, hit);
    const glm::vec3 n = glm::dot(si.ng, si.wo) < 0.0f ? -si.ng : si.ng;
    const glm::vec3 d = Frame::from_normal(n).to_world(
        sample_cosine_hemisphere({rng.next_float(), rng.next_float()}));
    Ray b;
    b.o = offset_ray_origin(si.p, si.ng, d);
    b.d = d;
    out.push_back(b);
  }
  return out;
}

void limit(benchmark::State& state, bool bounce) {
  const Scene& scene = scene_of(static_cast<int>(state.range(0)));
  const std::vector<Ray> rays = bounce ? bounce_rays(scene) : camera_rays(scene);
  uint64_t hits = 0;
  for (auto _ : state) {
    for (const Ray& r : rays) {
      Hit hit;
      hits += scene.intersect(r, &hit);
    }
  }
  benchmark::DoNotOptimize(hits);
  state.counters["Mrays_per_s"] = benchmark::Counter(
      double(rays.size()) * double(state.iterations()) * 1e-6, benchmark::Counter::kIsRate);
}

void render_case(benchmark::State& state, bool primary_only) {
  const Scene& scene = scene_of(static_cast<int>(state.range(0)));
  RenderOptions o;
  o.spp = 1;
  o.threads = 1;
  if (primary_only) o.max_depth = 1;
  uint64_t rays = 0;
  for (auto _ : state) {
    rays += render(scene, o).stats.rays;
    o.seed++;
  }
  state.counters["Mrays_per_s"] = benchmark::Counter(double(rays) * 1e-6, benchmark::Counter::kIsRate);
}

void BM_LimitPrimary(benchmark::State& s) { limit(s, false); }
void BM_RenderPrimary(benchmark::State& s) { render_case(s, true); }
void BM_LimitBounce(benchmark::State& s) { limit(s, true); }
void BM_RenderPath(benchmark::State& s) { render_case(s, false); }

void scene_args(benchmark::internal::Benchmark* b) {
  b->ArgName("scene")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_LimitPrimary)->Apply(scene_args);
BENCHMARK(BM_RenderPrimary)->Apply(scene_args);
BENCHMARK(BM_LimitBounce)->Apply(scene_args);
BENCHMARK(BM_RenderPath)->Apply(scene_args);

}  // namespace

BENCHMARK_MAIN();
