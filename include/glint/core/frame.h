// glint/core/frame.h — an orthonormal frame (s, t, n): local shading coordinates.
#pragma once

#include <glint/core/math.h>

namespace glint {

// Right-handed orthonormal basis with n = z. to_local/to_world convert directions.
struct Frame {
  glm::vec3 s{1.0f, 0.0f, 0.0f};
  glm::vec3 t{0.0f, 1.0f, 0.0f};
  glm::vec3 n{0.0f, 0.0f, 1.0f};

  glm::vec3 to_local(glm::vec3 v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
  glm::vec3 to_world(glm::vec3 v) const { return s * v.x + t * v.y + n * v.z; }

  // Any frame around the unit normal n (Duff et al. 2017, "Building an orthonormal basis,
  // revisited", JCGT 6(1), Listing 3: branchless, continuous except at n.z = 0 crossings).
  static Frame from_normal(glm::vec3 n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    Frame f;
    f.s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    f.t = {b, sign + n.y * n.y * a, -n.y};
    f.n = n;
    return f;
  }

  // The frame whose s axis is the tangent `dir` made orthogonal to the unit normal n
  // (Gram–Schmidt), t = n × s. Falls back to from_normal when dir is (nearly) parallel to n.
  static Frame from_normal_tangent(glm::vec3 n, glm::vec3 dir) {
    glm::vec3 s = dir - n * glm::dot(n, dir);
    const float len2 = glm::dot(s, s);
    if (!(len2 > 1e-12f * std::max(glm::dot(dir, dir), 1e-30f))) return from_normal(n);
    Frame f;
    f.s = s / std::sqrt(len2);
    f.n = n;
    f.t = glm::cross(n, f.s);
    return f;
  }
};

}  // namespace glint
