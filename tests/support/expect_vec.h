// tests/support/expect_vec.h — component-wise closeness of vectors.
#pragma once

#include <glint/core/math.h>

#include <gtest/gtest.h>

namespace glint::test {

inline void expect_vec(glm::vec3 a, glm::vec3 b, float tol = 1e-6f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

inline void expect_vec(glm::vec2 a, glm::vec2 b, float tol = 1e-6f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

}  // namespace glint::test
