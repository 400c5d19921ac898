// glint/ndf/slope.h — slope space and the anisotropic GGX slope distribution
// (docs/method.md §1; paper §3.3, Eq. 3–4).
//
// Local frame: z is the macro normal. A unit normal m with m.z > 0 has slope
//   m~ = (-m.x / m.z, -m.y / m.z),   m = normalize(-m~.x, -m~.y, 1).
// Straight lines in slope space are great circles (gnomonic projection).
#pragma once

#include <glint/core/math.h>

namespace glint {

// Mass of the centred GGX slope distribution inside the unit-roughness radius r is
// r²/(1+r²) (docs/method.md §1). These are the clamp radii, in units of alpha.
inline constexpr double kClampRadius95 = 4.358898943540674;    // sqrt(19):  95%
inline constexpr double kClampRadius999 = 31.606961258558215;  // sqrt(999): 99.9%

// Radius (in units of alpha) holding the fraction `mass` (0 < mass < 1) of the lobe.
inline double clamp_radius_for_mass(double mass) { return std::sqrt(mass / (1.0 - mass)); }

template <class T>
glm::vec<2, T> normal_to_slope(glm::vec<3, T> m) { return glm::vec<2, T>(-m.x / m.z, -m.y / m.z); }

template <class T>
glm::vec<3, T> slope_to_normal(glm::vec<2, T> s) {
  return glm::normalize(glm::vec<3, T>(-s.x, -s.y, T(1)));
}

// Anisotropic GGX as a normalized density over slopes, ∫ P ds = 1 over R² (docs/method.md §1):
//   P(s) = 1 / (π αx αy (1 + sx²/αx² + sy²/αy²)²)
// Measure: slope-space area. alpha must be > 0 in both axes.
template <class T>
T pdf_ggx_slope(glm::vec<2, T> s, glm::vec<2, T> alpha) {
  T ux = s.x / alpha.x, uy = s.y / alpha.y;
  T q = T(1) + ux * ux + uy * uy;
  return T(1) / (T(kPi) * alpha.x * alpha.y * q * q);
}

// The GGX NDF of a microfacet normal m in the local frame (m.z = cosθ > 0):
//   D(m) = P(m~) / cos⁴θ.  Measure: solid angle, normalized so ∫ D(m) cosθ dω = 1.
template <class T>
T ggx_ndf(glm::vec<3, T> m, glm::vec<2, T> alpha) {
  if (m.z <= T(0)) return T(0);
  T c2 = m.z * m.z;
  return pdf_ggx_slope(normal_to_slope(m), alpha) / (c2 * c2);
}

// Sample s ~ P (the whole centred lobe) from two uniforms in [0,1). Inverse CDF in polar
// form: the radial mass is r²/(1+r²) in unit-roughness units. Pdf: pdf_ggx_slope.
template <class T>
glm::vec<2, T> sample_ggx_slope(glm::vec<2, T> u, glm::vec<2, T> alpha) {
  T r = std::sqrt(u.x / std::max(T(1) - u.x, T(1e-30)));
  T phi = T(2 * kPi) * u.y;
  return glm::vec<2, T>(alpha.x * r * std::cos(phi), alpha.y * r * std::sin(phi));
}

}  // namespace glint
