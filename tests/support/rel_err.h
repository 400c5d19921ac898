// tests/support/rel_err.h — relative errors of a value against a reference.
#pragma once

#include <glint/core/math.h>

#include <algorithm>
#include <cmath>

namespace glint::test {

// |a − ref| / max(|ref|, floor): with floor = 0 a zero reference gives inf (or NaN), which
// fails any bound; a positive floor turns it into an absolute error below that scale.
inline double rel_err(double a, double ref, double floor = 0.0) {
  return std::abs(a - ref) / std::max(std::abs(ref), floor);
}

// |a − ref| / (|ref| + offset) for vectors (Euclidean norms); the offset keeps a near-zero
// reference from dividing by 0.
template <glm::length_t L, class T, glm::qualifier Q>
T rel_err(const glm::vec<L, T, Q>& a, const glm::vec<L, T, Q>& ref, T offset = T(0)) {
  return glm::length(a - ref) / (glm::length(ref) + offset);
}

}  // namespace glint::test
