// glint/render/ray_differentials.h — ray differentials (Igehy 1999, "Tracing Ray
// Differentials"), the differential geometry they give at a hit (pbrt-v4's
// SurfaceInteraction::ComputeDifferentials), their propagation through perfect specular
// reflection and refraction, and the uv footprint the glint materials consume (docs/method.md §5, §9).
#pragma once

#include <glint/core/math.h>
#include <glint/ndf/footprint.h>
#include <glint/render/ray.h>

namespace glint {

// A Ray plus two offset rays: the rays through the film position one pixel to the right
// (rx) and one pixel down (ry). Offset rays are full rays (origin, direction), not
// derivatives; their directions have the same normalization as `ray.d` (unit length for
// camera rays and for the propagated rays below).
struct RayDifferential {
  Ray ray;
  glm::vec3 rx_o{0.0f};                 // origin of the +1 pixel x ray
  glm::vec3 rx_d{0.0f, 0.0f, 1.0f};     // direction of the +1 pixel x ray
  glm::vec3 ry_o{0.0f};                 // origin of the +1 pixel y ray
  glm::vec3 ry_d{0.0f, 0.0f, 1.0f};     // direction of the +1 pixel y ray
  bool has_differentials = false;       // false: rx/ry are meaningless
};

// pbrt's ScaleDifferentials: offsets (o_x − o, d_x − d) multiplied by s (s < 1 narrows,
// s > 1 widens). No-op without differentials.
void scale_differentials(RayDifferential& rd, float s);

// Screen-space derivatives at a surface point, per one-pixel step.
struct SurfaceDifferentials {
  glm::vec3 dpdx{0.0f}, dpdy{0.0f};     // world-space change of the hit point
  glm::vec2 duvdx{0.0f}, duvdy{0.0f};   // change of the texture coordinates
};

// dp/du and dp/dv of the triangle (p0, p1, p2) with texture coordinates (uv0, uv1, uv2)
// (pbrt-v4 Triangle::InteractionFromIntersection). Degenerate uv mapping (zero or non-finite
// uv determinant): an arbitrary orthonormal tangent frame of the geometric normal, so
// dp/du, dp/dv stay finite and span the plane; the function then returns false.
bool triangle_dpduv(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 uv0, glm::vec2 uv1,
                    glm::vec2 uv2, glm::vec3* dpdu, glm::vec3* dpdv);

// dn/du and dn/dv of the unit shading normal n(b) = normalize(b0 n0 + b1 n1 + b2 n2),
// b = (1 − u − v, u, v) in Embree's barycentrics (Hit::u, Hit::v), as functions of the
// texture coordinates. Unlike pbrt-v4 (which differentiates the unnormalized interpolated
// normal) this is the derivative of the normalized normal, so it is perpendicular to n.
// Degenerate uv mapping or zero interpolated normal: zeros, returns false.
bool triangle_dnduv(glm::vec3 n0, glm::vec3 n1, glm::vec3 n2, glm::vec2 uv0, glm::vec2 uv1,
                    glm::vec2 uv2, glm::vec2 bary_uv, glm::vec3* dndu, glm::vec3* dndv);

// Differential geometry at the hit point p with normal n (geometric or shading; any length,
// either side) of a surface with tangents dpdu, dpdv: the offset rays are intersected with
// the tangent plane at p (Igehy 1999 §3), giving dpdx, dpdy; du/dx... solve the 2×2 normal
// equations of dpdx ≈ dpdu·du/dx + dpdv·dv/dx in the least-squares sense (pbrt-v4), zero
// when singular, clamped to ±1e8. Without differentials, or when an offset ray is parallel to
// the plane, everything is zero (the footprint then falls back to its 1-texel clamp).
// Where the ray o + t d meets that tangent plane: *dp its offset from p, *duv the uv offset
// (the same least squares). False when the ray is parallel to the plane or dp not finite.
bool tangent_plane_offset(glm::vec3 o, glm::vec3 d, glm::vec3 p, glm::vec3 n, glm::vec3 dpdu,
                          glm::vec3 dpdv, glm::vec3* dp, glm::vec2* duv);
SurfaceDifferentials compute_surface_differentials(const RayDifferential& rd, glm::vec3 p,
                                                   glm::vec3 n, glm::vec3 dpdu,
                                                   glm::vec3 dpdv);

// The Gaussian uv footprint at a hit: centre uv, covariance σ² J Jᵀ with σ = sigma_px a
// standard deviation in pixels (docs/method.md §8: σ/√2 of the pixel filter's σ).
Footprint footprint_from_differentials(glm::vec2 uv, const SurfaceDifferentials& sd,
                                       double sigma_px, double truncation = 3.0);

// The shading normal's screen-space derivatives from its uv derivatives (chain rule).
struct NormalDifferentials {
  glm::vec3 dndx{0.0f}, dndy{0.0f};
};
NormalDifferentials normal_differentials(const SurfaceDifferentials& sd, glm::vec3 dndu,
                                         glm::vec3 dndv);

// The differentials of the perfect mirror reflection of `incident` at p (Igehy 1999 §3.2,
// pbrt-v4 SurfaceInteraction::SpawnRay): n is the unit shading normal (either side), dn its
// screen-space derivatives, wi = reflect(−incident.d) the new unit direction, spawned at
// `new_ray` (origin, tmin chosen by the caller). Offset origins p + dpdx, p + dpdy;
// offset directions wi + dwi/dx (first order). The incident direction must be unit length.
// If `incident` has no differentials, neither has the result.
RayDifferential reflect_differentials(const RayDifferential& incident, const Ray& new_ray,
                                      glm::vec3 p, glm::vec3 n, const SurfaceDifferentials& sd,
                                      const NormalDifferentials& dn);

// The same for perfect refraction with relative index eta = η_t/η_i (the side `new_ray.d`
// enters over the side the incident ray comes from), Snell's law as in pbrt-v4 Refract:
// wt = −wo/η + (cosθ_i/η − cosθ_t) n, wo = −incident.d, n oriented towards wo. Derivation:
// dwt = −dwo/η + μ dn + dμ n with μ = cosθ_i/η − cosθ_t,
// dμ = (1/η − cosθ_i/(η² cosθ_t)) d(cosθ_i), d(cosθ_i) = dwo·n + wo·dn.
// Total internal reflection (no refracted direction): result has no differentials.
RayDifferential refract_differentials(const RayDifferential& incident, const Ray& new_ray,
                                      glm::vec3 p, glm::vec3 n, float eta,
                                      const SurfaceDifferentials& sd,
                                      const NormalDifferentials& dn);

// After a rough or diffuse bounce the specular formulas do not apply. Conservative widening
// with a fixed spread angle (in the spirit of Christensen et al. 2003 and pbrt-v3's ray
// cones): offset origins p + dpdx, p + dpdy keep the footprint's current size, and the
// offset directions deviate from `new_ray.d` by the angle `spread` (radians), each tilted
// away from the main ray along its own offset (dpdx, dpdy made perpendicular to the ray;
// any two orthogonal directions when they vanish), so each axis of the footprint grows by
// about spread·distance per pixel and never shrinks. spread ≈ 0.05–0.2 rad is a sensible range; larger is blurrier
// (glints average out), never brighter on average.
RayDifferential widen_differentials(const Ray& new_ray, glm::vec3 p,
                                    const SurfaceDifferentials& sd, float spread);

}  // namespace glint
