// glint's procedural water surface, a sum of sinusoids (shapes.h, make_waves).
#include <glint/render/shapes.h>

#include <glint/core/error.h>
#include <glint/core/rng.h>
#include <glint/scene_io/mesh_io.h>

#include <cmath>
#include <string>
#include <vector>

namespace glint {
namespace {

constexpr int kMaxResolution = 8192;  // 134M triangles
constexpr int kMaxWaves = 1024;

struct Wave {
  glm::dvec2 k;  // wave vector, |k| = 2π / wavelength
  double phase;
  double a;      // amplitude
};

double sinc(double x) { return std::abs(x) < 1e-8 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

// The mean over [-1,1]² of cos(q · x + c): cos(c) sinc(q_x) sinc(q_y), since the mean of
// exp(i q x) over [-1, 1] is sin(q) / q.
double mean_cos(glm::dvec2 q, double c) { return std::cos(c) * sinc(q.x) * sinc(q.y); }

// The mean over [-1,1]² of |∇z|² = Σ_ij a_i a_j (k_i · k_j) cos(A_i) cos(A_j), A_i = k_i · x + φ_i,
// with cos A cos B = (cos(A − B) + cos(A + B)) / 2.
double mean_squared_slope(const std::vector<Wave>& waves) {
  double sum = 0.0;
  for (const Wave& wi : waves)
    for (const Wave& wj : waves)
      sum += wi.a * wj.a * glm::dot(wi.k, wj.k) * 0.5 *
             (mean_cos(wi.k - wj.k, wi.phase - wj.phase) + mean_cos(wi.k + wj.k, wi.phase + wj.phase));
  return sum;
}

std::vector<Wave> draw_waves(const WavesDesc& d) {
  Rng rng(uint64_t(d.seed));
  std::vector<Wave> waves(size_t(d.count));
  for (int i = 0; i < d.count; ++i) {
    const double angle = 2.0 * kPi * rng.next_double();
    const double octaves = 2.0 * (i + rng.next_double()) / d.count - 1.0;  // in [-1, 1)
    const double k = 2.0 * kPi / (d.wavelength * std::exp2(octaves));
    waves[i].k = k * glm::dvec2(std::cos(angle), std::sin(angle));
    waves[i].phase = 2.0 * kPi * rng.next_double();
    waves[i].a = 1.0 / k;  // unit steepness before scaling
  }
  const double ms = mean_squared_slope(waves);
  if (!(ms > 0.0)) throw Error("waves: the waves cancel over the square (try another seed)");
  const double scale = d.slope / std::sqrt(ms);
  for (Wave& w : waves) w.a *= scale;
  return waves;
}

}  // namespace

TriangleMesh make_waves(const WavesDesc& d, const glm::mat4& to_world, bool flip_normals) {
  if (d.resolution < 2 || d.resolution > kMaxResolution)
    throw Error("waves: resolution must be in [2, " + std::to_string(kMaxResolution) + "], got " +
                std::to_string(d.resolution));
  if (d.count < 1 || d.count > kMaxWaves)
    throw Error("waves: waves must be in [1, " + std::to_string(kMaxWaves) + "], got " +
                std::to_string(d.count));
  if (!(d.wavelength > 0.0) || !std::isfinite(d.wavelength))
    throw Error("waves: wavelength must be positive and finite, got " + std::to_string(d.wavelength));
  if (!(d.slope >= 0.0) || !std::isfinite(d.slope))
    throw Error("waves: slope must be >= 0 and finite, got " + std::to_string(d.slope));
  if (d.seed < 0) throw Error("waves: seed must be >= 0, got " + std::to_string(d.seed));
  const std::vector<Wave> waves = draw_waves(d);

  const auto res = uint32_t(d.resolution);
  TriangleMesh mesh;
  mesh.name = "waves";
  const size_t nv = size_t(res) * res;
  mesh.positions.reserve(nv);
  mesh.normals.reserve(nv);
  mesh.uvs.reserve(nv);
  for (uint32_t j = 0; j < res; ++j) {
    for (uint32_t i = 0; i < res; ++i) {
      const glm::dvec2 x(-1.0 + 2.0 * i / (res - 1), -1.0 + 2.0 * j / (res - 1));
      double z = 0.0;
      glm::dvec2 grad(0.0);
      for (const Wave& w : waves) {
        const double arg = glm::dot(w.k, x) + w.phase;
        z += w.a * std::sin(arg);
        grad += w.a * std::cos(arg) * w.k;
      }
      mesh.positions.emplace_back(float(x.x), float(x.y), float(z));
      mesh.normals.push_back(glm::vec3(glm::normalize(glm::dvec3(-grad.x, -grad.y, 1.0))));
      mesh.uvs.emplace_back(float(0.5 * (x.x + 1.0)), float(0.5 * (x.y + 1.0)));
    }
  }
  // Quad (i, j): a = (i, j), b = (i+1, j), c = (i+1, j+1), d = (i, j+1), counter-clockwise
  // seen from +z.
  mesh.indices.reserve(size_t(6) * (res - 1) * (res - 1));
  for (uint32_t j = 0; j + 1 < res; ++j) {
    for (uint32_t i = 0; i + 1 < res; ++i) {
      const uint32_t a = j * res + i, b = a + 1, c = b + res, dd = a + res;
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, dd});
    }
  }
  transform_mesh(mesh, to_world, flip_normals);
  validate_mesh(mesh, mesh.name);
  return mesh;
}

}  // namespace glint
