// The `waves` water surface: triangle counts, unit normals from the analytic gradient that
// agree with the faces, the RMS slope against the parameter, a surface independent of the
// resolution and fixed by the seed, a consistently wound sheet, bad parameters.
#include <glint/core/error.h>
#include <glint/render/shapes.h>

#include "support/mesh.h"
#include "support/render.h"
#include "support/scratch.h"

#include <gtest/gtest.h>

#include <cmath>

namespace glint {
namespace {

using test::check_shape;
using test::error_of;
using test::geometric_normal;

WavesDesc waves(int resolution, double slope = 0.1, int64_t seed = 1) {
  WavesDesc d;
  d.resolution = resolution;
  d.slope = slope;
  d.seed = seed;
  return d;
}

// RMS of |∇z| from the vertex normals n ∝ (-z_x, -z_y, 1), by the trapezoidal rule.
double rms_slope_of_normals(const TriangleMesh& m, int res) {
  double sum = 0.0, weight = 0.0;
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i) {
      const glm::vec3 n = m.normals[size_t(j) * res + i];
      const double w = (i == 0 || i == res - 1 ? 0.5 : 1.0) * (j == 0 || j == res - 1 ? 0.5 : 1.0);
      sum += w * (sqr(double(n.x) / n.z) + sqr(double(n.y) / n.z));
      weight += w;
    }
  return std::sqrt(sum / weight);
}

// RMS of the faces' slopes, weighted by their projected areas.
double rms_slope_of_faces(const TriangleMesh& m) {
  double sum = 0.0, weight = 0.0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::dvec3 n = geometric_normal(m, t);
    sum += n.z * (sqr(n.x / n.z) + sqr(n.y / n.z));
    weight += n.z;
  }
  return std::sqrt(sum / weight);
}

TEST(Waves, CountsAndDefaults) {
  const TriangleMesh m = make_waves();
  EXPECT_EQ(m.name, "waves");
  EXPECT_EQ(m.positions.size(), 246u * 246u);
  EXPECT_EQ(m.triangle_count(), 120050u);  // ≈ 120k, the paper's reduced pool
  EXPECT_EQ(make_waves(waves(5)).triangle_count(), 32u);
  EXPECT_EQ(make_waves(waves(2)).triangle_count(), 2u);
  check_shape(m, 0.99f);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i];
    EXPECT_LE(std::abs(p.x), 1.0f);
    EXPECT_LE(std::abs(p.y), 1.0f);
    EXPECT_NEAR(glm::length(m.uvs[i] - glm::vec2((p.x + 1) / 2, (p.y + 1) / 2)), 0.0f, 1e-6f);
    EXPECT_GT(m.normals[i].z, 0.0f);
  }
}

TEST(Waves, RmsSlopeIsTheParameter) {
  for (double slope : {0.02, 0.1, 0.3}) {
    for (int64_t seed : {1, 2, 7}) {
      const TriangleMesh m = make_waves(waves(246, slope, seed));
      EXPECT_NEAR(rms_slope_of_normals(m, 246), slope, 0.01 * slope) << slope << " seed " << seed;
      EXPECT_NEAR(rms_slope_of_faces(m), slope, 0.03 * slope) << slope << " seed " << seed;
    }
  }
  // slope 0: the flat square.
  const TriangleMesh flat = make_waves(waves(9, 0.0));
  for (size_t i = 0; i < flat.positions.size(); ++i) {
    EXPECT_EQ(flat.positions[i].z, 0.0f);
    EXPECT_EQ(flat.normals[i], glm::vec3(0, 0, 1));
  }
}

TEST(Waves, SurfaceIndependentOfResolutionAndFixedBySeed) {
  // Grid points shared by resolutions 3, 5 and 241: x, y in {-1, 0, 1}.
  const TriangleMesh a = make_waves(waves(3)), b = make_waves(waves(5)), c = make_waves(waves(241));
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const glm::vec3 pa = a.positions[size_t(j) * 3 + i];
      EXPECT_EQ(pa, b.positions[size_t(2 * j) * 5 + 2 * i]);
      EXPECT_EQ(pa, c.positions[size_t(120 * j) * 241 + 120 * i]);
      EXPECT_EQ(a.normals[size_t(j) * 3 + i], c.normals[size_t(120 * j) * 241 + 120 * i]);
    }
  const TriangleMesh again = make_waves(waves(5)), other = make_waves(waves(5, 0.1, 2));
  EXPECT_EQ(again.positions, b.positions);
  EXPECT_NE(other.positions, b.positions);
}

TEST(Waves, ConsistentlyWoundSheetAndToWorld) {
  const TriangleMesh m = make_waves(waves(65, 0.3));
  const test::EdgeCount e = test::count_edges(m);
  EXPECT_EQ(e.repeated, 0u);
  EXPECT_EQ(e.boundary, 4u * 64u);
  // A uniform scale keeps the slopes; flip_normals points everything down.
  glm::mat4 to_world(3.0f);
  to_world[3] = glm::vec4(1, 2, -1, 1);
  const TriangleMesh w = make_waves(waves(65), to_world);
  check_shape(w, 0.95f);
  EXPECT_NEAR(rms_slope_of_normals(w, 65), rms_slope_of_normals(make_waves(waves(65)), 65), 1e-5);
  const TriangleMesh f = make_waves(waves(65), glm::mat4(1), true);
  check_shape(f, 0.95f);
  for (const glm::vec3& n : f.normals) EXPECT_LT(n.z, 0.0f);
}

TEST(Waves, BadParameters) {
  auto with = [](auto set) {
    WavesDesc d = waves(4);
    set(d);
    return error_of([&] { make_waves(d); });
  };
  EXPECT_CONTAINS(with([](WavesDesc& d) { d.resolution = 1; }), "waves: resolution");
  EXPECT_CONTAINS(with([](WavesDesc& d) { d.resolution = 100000; }), "waves: resolution");
  EXPECT_CONTAINS(with([](WavesDesc& d) { d.count = 0; }), "waves: waves");
  EXPECT_CONTAINS(with([](WavesDesc& d) { d.wavelength = 0.0; }), "waves: wavelength");
  EXPECT_CONTAINS(with([](WavesDesc& d) { d.slope = -0.1; }), "waves: slope");
  EXPECT_CONTAINS(with([](WavesDesc& d) { d.seed = -1; }), "waves: seed");
  // In a scene: the shape's file and line.
  const std::string msg = error_of([] {
    test::load_scene_xml(test::wrap_scene("<shape type=\"waves\">\n<integer name=\"resolution\" value=\"9000\"/>\n"
                                          "</shape>\n"));
  });
  EXPECT_CONTAINS(msg, "test.xml:2: waves: resolution must be in [2, 8192], got 9000");
}

}  // namespace
}  // namespace glint
