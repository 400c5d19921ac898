// src/render/caster_geometry.cpp — the base frame of a caster triangle and its vertex normals
// as slopes (conventions: caster_geometry.h).
#include <glint/render/caster_geometry.h>

#include <glint/ndf/slope.h>
#include <glint/render/ray_differentials.h>

#include <cmath>

namespace glint {

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

glm::vec2 clamped_slope(const Frame& frame, glm::vec3 n) {
  glm::vec3 l = frame.to_local(n);
  const float len = glm::length(l);
  if (!(len > 0.0f) || !std::isfinite(len)) return glm::vec2(0.0f);
  l /= len;
  if (!(l.z >= kMinVertexCos)) {
    const glm::vec2 t(l.x, l.y);
    const float tl = glm::length(t);
    if (!(tl > 0.0f)) return glm::vec2(0.0f);
    const glm::vec2 dir = t / tl * std::sqrt(1.0f - kMinVertexCos * kMinVertexCos);
    l = glm::vec3(dir, kMinVertexCos);
  }
  return normal_to_slope(l);
}

TriangleSlopeFrame triangle_slope_frame(const TriangleMesh& mesh, uint32_t prim) {
  TriangleSlopeFrame out;
  const uint32_t i[3] = {mesh.indices[3 * prim], mesh.indices[3 * prim + 1], mesh.indices[3 * prim + 2]};
  const glm::vec3 p0 = mesh.positions[i[0]], p1 = mesh.positions[i[1]], p2 = mesh.positions[i[2]];
  // The counter-clockwise normal as Scene::interaction computes si.ng.
  const glm::vec3 c = glm::cross(p1 - p0, p2 - p0);
  const float c_len = glm::length(c);
  if (!(c_len > 0.0f) || !std::isfinite(c_len)) return out;  // degenerate: +z, zero slopes
  glm::vec3 n = c / c_len;
  if (mesh.has_normals()) {
    const glm::vec3 sum = mesh.normals[i[0]] + mesh.normals[i[1]] + mesh.normals[i[2]];
    if (glm::dot(sum, n) < 0.0f) {
      n = -n;
      out.flipped = true;
    }
  }
  // Scene::interaction's uv convention: the mesh's uvs, else barycentric.
  glm::vec2 uv0(0.0f, 0.0f), uv1(1.0f, 0.0f), uv2(0.0f, 1.0f);
  if (mesh.has_uvs()) {
    uv0 = mesh.uvs[i[0]];
    uv1 = mesh.uvs[i[1]];
    uv2 = mesh.uvs[i[2]];
  }
  glm::vec3 dpdu, dpdv;
  triangle_dpduv(p0, p1, p2, uv0, uv1, uv2, &dpdu, &dpdv);
  out.frame = finite(dpdu) ? Frame::from_normal_tangent(n, dpdu) : Frame::from_normal(n);
  if (mesh.has_normals())
    for (int j = 0; j < 3; ++j) out.slope[j] = clamped_slope(out.frame, mesh.normals[i[j]]);
  return out;
}

}  // namespace glint
