// glint/render/interaction.h — the local geometry at a ray's hit, as materials consume it.
#pragma once

#include <glint/core/frame.h>
#include <glint/core/math.h>
#include <glint/render/ray_differentials.h>

#include <cstdint>

namespace glint {

struct SurfaceInteraction {
  glm::vec3 p{0.0f};        // world position
  glm::vec3 ng{0.0f, 0.0f, 1.0f};  // unit geometric normal of the front (counter-clockwise) side
  glm::vec3 ns{0.0f, 0.0f, 1.0f};  // unit interpolated shading normal (= ng without vertex normals)
  glm::vec3 dpdu{1.0f, 0.0f, 0.0f}, dpdv{0.0f, 1.0f, 0.0f};  // tangents w.r.t. uv (never zero)
  glm::vec3 dndu{0.0f}, dndv{0.0f};  // derivatives of ns w.r.t. uv (zero when flat)
  glm::vec2 uv{0.0f};       // texture coordinates (barycentric (u, v) when the mesh has none)
  glm::vec3 vertex_color{0.0f};  // the mesh's vertex colours interpolated (zero without them)
  glm::vec3 wo{0.0f};       // unit, towards the ray's origin
  float t = 0.0f;           // ray parameter of the hit
  uint32_t mesh_id = 0, prim_id = 0;
  // Caster meshes (Scene::caster_frame): the triangle's base frame and the mean microfacet
  // slope n~ at the hit in it, TriangleSlopeFrame::slope_at (render/caster_geometry.h).
  bool has_base = false;
  Frame base;
  glm::vec2 base_slope{0.0f};
  SurfaceDifferentials diff;  // screen-space derivatives (zero without ray differentials)
};

}  // namespace glint
