// glint/render/caster_geometry.h — the base frame of a caster triangle and its vertex
// normals as slopes in it: how a specular triangle mesh is shaded, in the path tracer and
// in caustic NEE alike (docs/method.md §11, "Casters").
//
// A caster (a smooth or rough conductor or dielectric on a triangle mesh) is shaded with the
// slope-translated GGX lobe of render/slope_lobe.h over the triangle's BASE frame:
//   * frame.n: the unit geometric normal, flipped to the side of the vertex normals (their
//     sum; the counter-clockwise normal without vertex normals, or when they sum to zero);
//   * frame.s: the triangle's dp/du (triangle_dpduv, constant over the triangle) made
//     orthogonal to frame.n — the axis of alpha_x (alpha_u in scene files);
//   * the mean microfacet slope at barycentrics (b1, b2) is the BARYCENTRIC INTERPOLATION OF
//     THE VERTEX NORMALS' SLOPES in that frame, n~(b) = b0 n~0 + b1 n~1 + b2 n~2, not the
//     normalised interpolated normal: slopes interpolate linearly, so the slope-space
//     triangle of caustic NEE (snee/specular_triangle.h) is exact in n~.
// A vertex normal at or below the base plane (n_j·frame.n ≤ kMinVertexCos) is clamped to
// kMinVertexCos before it becomes a slope (its slope would be unbounded).
#pragma once

#include <glint/core/frame.h>
#include <glint/core/math.h>
#include <glint/scene_io/mesh.h>

#include <cstdint>

namespace glint {

struct TriangleSlopeFrame {
  Frame frame;                         // the base frame (see above)
  glm::vec2 slope[3]{glm::vec2(0.0f), glm::vec2(0.0f), glm::vec2(0.0f)};  // n~_j in frame
  bool flipped = false;                // frame.n is minus the counter-clockwise normal

  // n~ at barycentrics (b1, b2).
  glm::vec2 slope_at(glm::vec2 b) const {
    return (1.0f - b.x - b.y) * slope[0] + b.x * slope[1] + b.y * slope[2];
  }
};

inline constexpr float kMinVertexCos = 0.05f;

// The slope of the normal n (world, any length) in `frame`, its cosine to frame.n clamped to
// ≥ kMinVertexCos with its tangential direction kept (a normal straight below, without one,
// gets slope 0; a zero or non-finite n too). |slope| ≤ √(1 − kMinVertexCos²)/kMinVertexCos.
glm::vec2 clamped_slope(const Frame& frame, glm::vec3 n);

// The base frame of triangle `prim` of `mesh` (its uvs or, without, the barycentric
// parametrisation (0,0), (1,0), (0,1) as Scene::interaction uses). A degenerate triangle
// gets frame.n = +z and zero slopes.
TriangleSlopeFrame triangle_slope_frame(const TriangleMesh& mesh, uint32_t prim);

}  // namespace glint
