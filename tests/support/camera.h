// tests/support/camera.h — camera transforms built in code.
#pragma once

#include <glint/core/math.h>

namespace glint::test {

// Mitsuba's Transform::look_at: columns left, up' (re-orthogonalized), dir, origin.
inline glm::mat4 lookat(glm::vec3 origin, glm::vec3 target, glm::vec3 up) {
  const glm::vec3 dir = glm::normalize(target - origin);
  const glm::vec3 left = glm::normalize(glm::cross(up, dir));
  const glm::vec3 new_up = glm::cross(dir, left);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(left, 0.0f);
  m[1] = glm::vec4(new_up, 0.0f);
  m[2] = glm::vec4(dir, 0.0f);
  m[3] = glm::vec4(origin, 1.0f);
  return m;
}

}  // namespace glint::test
