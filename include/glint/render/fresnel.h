// glint/render/fresnel.h — Fresnel reflectance for dielectrics and conductors.
//
// Unpolarised light; cos_theta_i is measured against the normal of the side from which
// light arrives (see each function). Equations: Born & Wolf 1999, §1.5; the conductor form
// with complex η as in pbrt-v4 (FrComplex).
#pragma once

#include <glint/core/math.h>

#include <optional>
#include <string_view>

namespace glint {

// Dielectric reflectance for real relative IOR eta = η_below / η_above (η_int / η_ext).
// cos_theta_i > 0: light arrives from above; < 0: from below (eta is inverted). Returns 1
// under total internal reflection.
float fresnel_dielectric(float cos_theta_i, float eta);

// Diffuse Fresnel reflectance F_dr = 2 ∫0^1 F(μ, eta) μ dμ: the reflectance of the interface
// for light arriving from above, uniform in projected solid angle (eta = η_below / η_above;
// eta < 1 includes total internal reflection). Integrated numerically (composite Simpson
// on each side of the critical angle, error below 1e-6), where Mitsuba uses fits (Egan &
// Hilgeman 1973 for eta < 1, d'Eon & Irving 2011 for eta > 1; within 0.6% for
// 1/2 ≤ eta ≤ 2), so that a white plastic conserves energy exactly (plastic.h).
double fresnel_diffuse_reflectance(float eta);

// Conductor reflectance for complex IOR eta + i k (relative to the outside medium), one
// channel; cos_theta_i is clamped to [0, 1].
float fresnel_conductor(float cos_theta_i, float eta, float k);
glm::vec3 fresnel_conductor(float cos_theta_i, glm::vec3 eta, glm::vec3 k);

// A conductor's complex IOR as RGB.
struct ConductorIor {
  glm::vec3 eta;
  glm::vec3 k;
};

// Named conductors in Mitsuba's naming ("Au", "Ag", "Cu", "Al", "Cr", ..., and "none" for
// a perfect mirror: F = 1). Values: RGB averages of the measured spectral data Mitsuba
// ships (approximate; as tabulated by Mitsuba 0.5/3 documentation and common ports).
// nullopt for an unknown name.
std::optional<ConductorIor> conductor_ior(std::string_view name);

}  // namespace glint
