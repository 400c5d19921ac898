// tests/support/directions.h — unit directions from spherical coordinates (local frame,
// z up), for BSDF and microfacet tests.
#pragma once

#include <glint/core/math.h>

namespace glint::test {

inline glm::vec3 dir_from(double cos_theta, double phi) {
  const double s = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  return glm::vec3(glm::dvec3(s * std::cos(phi), s * std::sin(phi), cos_theta));
}

inline glm::vec3 dir_theta(double theta, double phi) { return dir_from(std::cos(theta), phi); }

// The azimuth of w in [0, 2π).
inline double phi_of(glm::vec3 w) {
  double phi = std::atan2(double(w.y), double(w.x));
  return phi < 0.0 ? phi + 2.0 * kPi : phi;
}

}  // namespace glint::test
