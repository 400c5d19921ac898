// Tessellated analytic shapes (Mitsuba 3 conventions; see shapes.h).
#include <glint/render/shapes.h>

#include <glint/core/error.h>
#include <glint/core/frame.h>
#include <glint/scene_io/mesh_io.h>

#include "render/revolve.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace glint {
namespace {

constexpr int kMaxSubdivisions = 4096;  // 2·4096² vertices: far past any useful sphere
constexpr int kMaxSegments = 1 << 20;

// Appends the face p = n + a·s + b·t, a, b in [-1, 1], with uv ((a+1)/2, (b+1)/2).
void add_face(TriangleMesh& mesh, glm::vec3 n, glm::vec3 s, glm::vec3 t) {
  const auto base = uint32_t(mesh.positions.size());
  const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const glm::vec2& c : corners) {
    mesh.positions.push_back(n + c.x * s + c.y * t);
    mesh.normals.push_back(n);
    mesh.uvs.push_back(0.5f * (c + 1.0f));
  }
  // Counter-clockwise seen from +n because s × t = n.
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
}

TriangleMesh finish(TriangleMesh mesh, const glm::mat4& to_world, bool flip_normals) {
  transform_mesh(mesh, to_world, flip_normals);
  validate_mesh(mesh, mesh.name);
  return mesh;
}

}  // namespace

TriangleMesh make_rectangle(const glm::mat4& to_world, bool flip_normals) {
  TriangleMesh mesh;
  mesh.name = "rectangle";
  add_face(mesh, {0, 0, 1}, {1, 0, 0}, {0, 1, 0});
  // add_face puts the face at z = 1 (offset n); the rectangle lies in z = 0.
  for (glm::vec3& p : mesh.positions) p.z = 0.0f;
  return finish(std::move(mesh), to_world, flip_normals);
}

TriangleMesh make_cube(const glm::mat4& to_world, bool flip_normals) {
  TriangleMesh mesh;
  mesh.name = "cube";
  const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  add_face(mesh, x, y, z);
  add_face(mesh, -x, z, y);
  add_face(mesh, y, z, x);
  add_face(mesh, -y, x, z);
  add_face(mesh, z, x, y);
  add_face(mesh, -z, y, x);
  return finish(std::move(mesh), to_world, flip_normals);
}

TriangleMesh make_sphere(const glm::vec3& centre, float radius, const glm::mat4& to_world,
                         int subdivisions, bool flip_normals) {
  if (!(radius > 0.0f) || !std::isfinite(radius))
    throw Error("sphere: radius must be positive and finite, got " + std::to_string(radius));
  if (subdivisions < 2 || subdivisions > kMaxSubdivisions)
    throw Error("sphere: subdivisions must be in [2, " + std::to_string(kMaxSubdivisions) +
                "], got " + std::to_string(subdivisions));
  const int stacks = subdivisions, slices = 2 * subdivisions;
  const auto row = uint32_t(slices + 1);  // vertices per θ row (seam duplicated)

  TriangleMesh mesh;
  mesh.name = "sphere";
  const size_t nv = size_t(stacks + 1) * row;
  mesh.positions.reserve(nv);
  mesh.normals.reserve(nv);
  mesh.uvs.reserve(nv);
  for (int i = 0; i <= stacks; ++i) {
    const bool pole = i == 0 || i == stacks;
    const double theta = kPi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      // A pole vertex serves the one triangle of band column j: its u is the column's middle.
      const double u = (pole && j < slices ? j + 0.5 : double(j)) / slices;
      const double phi = 2.0 * kPi * u;
      glm::vec3 d(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                  float(std::cos(theta)));
      if (pole) d = glm::vec3(0.0f, 0.0f, i == 0 ? 1.0f : -1.0f);
      mesh.positions.push_back(d);
      mesh.normals.push_back(d);
      mesh.uvs.emplace_back(float(u), float(double(i) / stacks));
    }
  }
  // Quad (i, j): a = (i, j), b = (i+1, j), c = (i+1, j+1), d = (i, j+1). θ grows towards -z
  // and φ counter-clockwise about +z, so dp/dθ × dp/dφ points outwards: (a, b, c) and
  // (a, c, d) are counter-clockwise seen from outside. At the poles one of them is degenerate.
  mesh.indices.reserve(size_t(6) * stacks * slices);
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = uint32_t(i) * row + uint32_t(j), b = a + row, c = b + 1, d = a + 1;
      if (i == 0) {
        mesh.indices.insert(mesh.indices.end(), {a, b, c});
      } else if (i == stacks - 1) {
        mesh.indices.insert(mesh.indices.end(), {a, b, d});
      } else {
        mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
      }
    }
  }
  glm::mat4 local(radius);  // translate(centre) · scale(radius)
  local[3] = glm::vec4(centre, 1.0f);
  return finish(std::move(mesh), to_world * local, flip_normals);
}

TriangleMesh make_disk(const glm::mat4& to_world, int segments, bool flip_normals) {
  if (segments < 3 || segments > kMaxSegments)
    throw Error("disk: segments must be in [3, " + std::to_string(kMaxSegments) + "], got " +
                std::to_string(segments));
  TriangleMesh mesh;
  mesh.name = "disk";
  const auto n = uint32_t(segments);
  // Rim vertices 0..n (the seam twice), then one centre vertex per triangle.
  for (uint32_t j = 0; j <= n; ++j) {
    const double v = double(j) / n, phi = 2.0 * kPi * v;
    mesh.positions.emplace_back(float(std::cos(phi)), float(std::sin(phi)), 0.0f);
    mesh.uvs.emplace_back(1.0f, float(v));
  }
  for (uint32_t j = 0; j < n; ++j) {
    mesh.positions.emplace_back(0.0f);
    mesh.uvs.emplace_back(0.0f, float((j + 0.5) / n));
    mesh.indices.insert(mesh.indices.end(), {n + 1 + j, j, j + 1});
  }
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
  return finish(std::move(mesh), to_world, flip_normals);
}

TriangleMesh make_cylinder(glm::vec3 p0, glm::vec3 p1, float radius, const glm::mat4& to_world,
                           int segments, int rings, bool flip_normals) {
  if (!(radius > 0.0f) || !std::isfinite(radius))
    throw Error("cylinder: radius must be positive and finite, got " + std::to_string(radius));
  const float length = glm::length(p1 - p0);
  if (!(length > 0.0f) || !std::isfinite(length)) throw Error("cylinder: p0 and p1 must differ");
  if (segments < 3 || segments > kMaxSegments)
    throw Error("cylinder: segments must be in [3, " + std::to_string(kMaxSegments) + "], got " +
                std::to_string(segments));
  if (rings == 0)
    rings = int(std::clamp(std::ceil(segments * double(length) / (2.0 * kPi * radius)), 1.0, double(kMaxSegments)));
  if (rings < 1 || rings > kMaxSegments)
    throw Error("cylinder: rings must be in [1, " + std::to_string(kMaxSegments) + "], got " +
                std::to_string(rings));
  std::vector<ProfileSample> profile(size_t(rings) + 1);
  for (int i = 0; i <= rings; ++i) {
    const double z = double(i) / rings;
    profile[i] = {1.0, z, {1.0, 0.0}, z};
  }
  TriangleMesh mesh = revolve(profile, segments, "cylinder");
  const Frame f = Frame::from_normal((p1 - p0) / length);
  const glm::mat4 local(glm::vec4(radius * f.s, 0.0f), glm::vec4(radius * f.t, 0.0f),
                        glm::vec4(length * f.n, 0.0f), glm::vec4(p0, 1.0f));
  return finish(std::move(mesh), to_world * local, flip_normals);
}

}  // namespace glint
