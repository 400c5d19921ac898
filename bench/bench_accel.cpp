// Ray throughput of Accel (Embree 3 through our wrapper), one thread, and its build time.
//
// Scenes, built in code:
//   cornell — the Cornell box: 5 walls, a ceiling light and two rotated blocks, 36 triangles
//   sphere  — a unit UV sphere, 1000 × 500 segments, 998 000 triangles
// Rays (kRays per iteration, replayed):
//   coherent   — pinhole-camera primary rays, 256 × 256, in 16 × 16 tiles as the renderer
//                issues them
//   incoherent — random origins inside the scene, uniform random directions (bounce-like)
//   shadow     — occluded() on segments between two random points: inside the room, or in
//                the cube [−1.2, 1.2]^3 around the sphere (some inside it, some outside)
// Each case runs with AccelOptions::robust on (the default) and off (/robust:0).
// Counter Mrays_per_s: rays per second of CPU time of the calling thread, in millions.
// The wrapper is the only file that includes Embree, so there is no unwrapped baseline here;
// the wrapper adds a validity check and a struct copy per ray.
#include <glint/core/rng.h>
#include "render/accel.h"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace {

using namespace glint;

constexpr int kImage = 256;
constexpr int kTile = 16;
constexpr int kRays = kImage * kImage;

// Appends the quad a, b, c, d (counter-clockwise seen from the front) as two triangles.
void add_quad(TriangleMesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
  auto base = static_cast<uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), {a, b, c, d});
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// An upright block: centre of its base, half extents, rotation about y in radians.
void add_block(TriangleMesh& m, glm::vec3 base, glm::vec3 half, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  auto p = [&](float x, float y, float z) {
    glm::vec3 q(x * half.x, y * half.y, z * half.z);
    return base + glm::vec3(c * q.x + s * q.z, q.y + half.y, -s * q.x + c * q.z);
  };
  add_quad(m, p(-1, -1, -1), p(1, -1, -1), p(1, -1, 1), p(-1, -1, 1));  // bottom
  add_quad(m, p(-1, 1, -1), p(-1, 1, 1), p(1, 1, 1), p(1, 1, -1));      // top
  add_quad(m, p(-1, -1, -1), p(-1, 1, -1), p(1, 1, -1), p(1, -1, -1));  // z−
  add_quad(m, p(-1, -1, 1), p(1, -1, 1), p(1, 1, 1), p(-1, 1, 1));      // z+
  add_quad(m, p(-1, -1, -1), p(-1, -1, 1), p(-1, 1, 1), p(-1, 1, -1));  // x−
  add_quad(m, p(1, -1, -1), p(1, 1, -1), p(1, 1, 1), p(1, -1, 1));      // x+
}

// The room is [0,1]^3, open towards −z, y up; several meshes as a scene file would give.
std::vector<TriangleMesh> cornell_box() {
  std::vector<TriangleMesh> meshes(4);
  TriangleMesh& walls = meshes[0];
  walls.name = "walls";
  add_quad(walls, {0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0});  // floor
  add_quad(walls, {0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1});  // ceiling
  add_quad(walls, {0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1});  // back
  add_quad(walls, {0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1});  // left
  add_quad(walls, {1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0});  // right
  meshes[1].name = "light";
  add_quad(meshes[1], {0.38f, 0.999f, 0.42f}, {0.62f, 0.999f, 0.42f}, {0.62f, 0.999f, 0.62f},
           {0.38f, 0.999f, 0.62f});
  meshes[2].name = "short block";
  add_block(meshes[2], {0.68f, 0, 0.35f}, {0.15f, 0.15f, 0.15f}, -0.3f);
  meshes[3].name = "tall block";
  add_block(meshes[3], {0.33f, 0, 0.65f}, {0.15f, 0.3f, 0.15f}, 0.28f);
  return meshes;
}

std::vector<TriangleMesh> uv_sphere(int n_phi, int n_theta) {
  TriangleMesh m;
  m.name = "sphere";
  for (int j = 0; j <= n_theta; ++j) {
    const float theta = kPiF * float(j) / float(n_theta);
    for (int i = 0; i < n_phi; ++i) {
      const float phi = 2.0f * kPiF * float(i) / float(n_phi);
      m.positions.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta),
                               std::sin(theta) * std::sin(phi));
    }
  }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * n_phi + (i % n_phi)); };
  for (int j = 0; j < n_theta; ++j)
    for (int i = 0; i < n_phi; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (j > 0) m.indices.insert(m.indices.end(), {a, b, d});  // no slivers at the poles
      if (j < n_theta - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  return {std::move(m)};
}

enum SceneId { kCornell, kSphere };
enum RayKind { kCoherent, kIncoherent, kShadow };

const std::vector<TriangleMesh>& scene_meshes(int scene) {
  if (scene == kCornell) {
    static const std::vector<TriangleMesh> cornell = cornell_box();
    return cornell;
  }
  static const std::vector<TriangleMesh> sphere = uv_sphere(1000, 500);
  return sphere;
}

const Accel& scene_accel(int scene, bool robust) {
  static std::unique_ptr<Accel> cache[2][2];
  auto& a = cache[scene][robust];
  if (!a) a = std::make_unique<Accel>(scene_meshes(scene), AccelOptions{robust});
  return *a;
}

glm::vec3 uniform_sphere(Rng& rng) {
  const float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPiF * rng.next_float();
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

std::vector<Ray> make_rays(int scene, int kind) {
  Rng rng(uint64_t(17 + 3 * scene + kind));
  // A point inside the scene: the room, or the ball of radius 0.9 inside the sphere.
  auto inside = [&] {
    if (scene == kCornell) return glm::vec3(rng.next_float(), rng.next_float(), rng.next_float());
    glm::vec3 p;
    do p = 2.0f * glm::vec3(rng.next_float(), rng.next_float(), rng.next_float()) - 1.0f;
    while (glm::dot(p, p) > 1.0f);
    return 0.9f * p;
  };
  std::vector<Ray> rays;
  rays.reserve(kRays);
  if (kind == kCoherent) {
    // Pinhole camera looking along +z: into the open side of the room, or at the sphere
    // from 3 radii (it fills ~70% of the frame).
    const glm::vec3 eye = scene == kCornell ? glm::vec3(0.5f, 0.5f, -1.35f) : glm::vec3(0, 0, -3);
    const float tan_half = std::tan(0.5f * (scene == kCornell ? 40.0f : 45.0f) * kPiF / 180.0f);
    for (int ty = 0; ty < kImage; ty += kTile)
      for (int tx = 0; tx < kImage; tx += kTile)
        for (int y = ty; y < ty + kTile; ++y)
          for (int x = tx; x < tx + kTile; ++x) {
            const float sx = (2.0f * (float(x) + 0.5f) / kImage - 1.0f) * tan_half;
            const float sy = (1.0f - 2.0f * (float(y) + 0.5f) / kImage) * tan_half;
            rays.push_back(Ray{eye, glm::normalize(glm::vec3(sx, sy, 1.0f))});
          }
  } else if (kind == kIncoherent) {
    for (int i = 0; i < kRays; ++i) rays.push_back(Ray{inside(), uniform_sphere(rng)});
  } else {
    auto endpoint = [&] {
      if (scene == kCornell) return inside();
      return 2.4f * glm::vec3(rng.next_float(), rng.next_float(), rng.next_float()) - 1.2f;
    };
    for (int i = 0; i < kRays; ++i) {
      const glm::vec3 p = endpoint(), q = endpoint();
      rays.push_back(Ray{p, q - p, 1e-4f, 1.0f - 1e-4f});
    }
  }
  return rays;
}

void set_counters(benchmark::State& state, int64_t hits) {
  const double rays = double(state.iterations()) * kRays;
  state.counters["Mrays_per_s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsRate);
  state.counters["hit_fraction"] = double(hits) / rays;
}

// Args: scene, ray kind, robust.
void BM_Trace(benchmark::State& state) {
  const int scene = int(state.range(0)), kind = int(state.range(1));
  const Accel& accel = scene_accel(scene, state.range(2) != 0);
  const std::vector<Ray> rays = make_rays(scene, kind);
  int64_t hits = 0;
  for (auto _ : state) {
    if (kind == kShadow) {
      for (const Ray& ray : rays) hits += accel.occluded(ray);
    } else {
      Hit hit;
      for (const Ray& ray : rays) {
        hits += accel.intersect(ray, &hit);
        benchmark::DoNotOptimize(hit);
      }
    }
  }
  set_counters(state, hits);
}

void trace_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"scene", "rays", "robust"});
  for (int scene : {kCornell, kSphere})
    for (int kind : {kCoherent, kIncoherent, kShadow})
      for (int robust : {1, 0}) b->Args({scene, kind, robust});
}
BENCHMARK(BM_Trace)->Apply(trace_args)->Unit(benchmark::kMillisecond);

// Build of the 1M-triangle sphere (RTC_BUILD_QUALITY_HIGH), on all hardware threads as
// Embree's default device does: wall-clock time.
void BM_BuildSphere(benchmark::State& state) {
  const std::vector<TriangleMesh>& meshes = scene_meshes(kSphere);
  const AccelOptions options{state.range(0) != 0};
  for (auto _ : state) {
    Accel accel(meshes, options);
    benchmark::DoNotOptimize(accel);
  }
  state.counters["Mtris_per_s"] = benchmark::Counter(
      double(state.iterations()) * double(meshes[0].triangle_count()) * 1e-6,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BuildSphere)->ArgName("robust")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
