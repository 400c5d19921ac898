// tests/support/flat_interface.h — exact irradiance from a point light of unit intensity
// through the flat interface z = 0 (one reflection or one refraction), the reference for
// caustic paths: the mirror by its image source, the refraction by Snell's law solved in the
// plane of incidence and the flux through the ray map (its Jacobian by central differences).
#pragma once

#include <glint/core/math.h>

namespace glint::test {

struct FlatInterfacePath {
  glm::dvec3 p_s{0.0};     // the specular point on z = 0
  double cos_light = 0.0;  // |cos| of the light's ray at p_s
  // Irradiance at the receiver on the plane normal to z (per unit intensity, without the
  // Fresnel factor), and on the plane normal to the arriving ray.
  double E_z = 0.0, E_perp = 0.0;
};

// Mirror: the light mirrored in z = 0 (p_l′); E_perp = 1/|p_v − p_l′|². p_l, p_v above.
FlatInterfacePath flat_mirror_path(glm::dvec3 p_l, glm::dvec3 p_v);

// Refraction between the side of p_l (index n_l) and the side of p_v (index n_v), on
// opposite sides of z = 0. False when Snell has no solution (total internal reflection).
bool flat_refraction_path(glm::dvec3 p_l, glm::dvec3 p_v, double n_l, double n_v,
                          FlatInterfacePath* out);

}  // namespace glint::test
