// glint/render/ray.h — the ray segment the accelerator traces, and the hit record it fills.
#pragma once

#include <glint/core/math.h>

#include <cstdint>
#include <limits>

namespace glint {

// The segment o + t·d, t in [tmin, tmax]. d need not be unit length: t is measured in
// units of |d| (a shadow ray from p to q may use d = q − p, tmax = 1 − ε). Single
// precision because Embree is.
struct Ray {
  glm::vec3 o{0.0f};                                    // origin
  glm::vec3 d{0.0f, 0.0f, 1.0f};                        // direction, any non-zero length
  float tmin = 0.0f;                                    // start of the segment, ≥ 0
  float tmax = std::numeric_limits<float>::infinity();  // end of the segment, may be ∞

  glm::vec3 at(float t) const { return o + t * d; }
};

// The closest intersection of a Ray with an Accel's triangles.
struct Hit {
  static constexpr uint32_t kInvalidId = 0xffffffffu;

  float t = std::numeric_limits<float>::infinity();  // ray parameter: p = ray.o + t·ray.d
  uint32_t prim_id = kInvalidId;  // triangle index within its mesh (indices[3·prim_id + k])
  uint32_t mesh_id = kInvalidId;  // index of the mesh in the vector the Accel was built from
  float u = 0.0f;                 // barycentrics (Embree's): p = (1−u−v)·p0 + u·p1 + v·p2
  float v = 0.0f;
  // Geometric normal, NOT normalized: cross(p1 − p0, p2 − p0) as Embree computes it, so its
  // length is twice the triangle's area and it points out of the counter-clockwise (front)
  // side, whichever side the ray came from. Normalize before shading.
  glm::vec3 ng{0.0f};
};

}  // namespace glint
