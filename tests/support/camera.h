// tests/support/camera.h — camera transforms built in code.
#pragma once

#include <glint/core/math.h>

#include "scene_io/scene_parser_internal.h"

namespace glint::test {

// The scene parser's <lookat> (Mitsuba's Transform::look_at), in single precision; target
// and up must give a valid frame.
inline glm::mat4 lookat(glm::vec3 origin, glm::vec3 target, glm::vec3 up) {
  return glm::mat4(*scene_detail::lookat_matrix(glm::dvec3(origin), glm::dvec3(target), glm::dvec3(up)));
}

}  // namespace glint::test
