// glint/snee/specular_triangle.h — one caster triangle between a receiver point p_v and a
// light: the slope-space triangle of its half vectors, the estimate of what it carries, and
// where in it to sample (paper §3.5–3.8 applied to §4; docs/method.md §11).
//
// Notation. p_s a point of the triangle Δ, v = unit(p_v − p_s), l = unit(p_l − p_s) (for a
// light at infinity l is its fixed direction), n = frame.n the base normal. The caster's BSDF
// is the slope-translated GGX lobe (render/caster_geometry.h, render/slope_lobe.h):
//     f_s(v, l) = K(v, l) · D_t(h),   D_t(h) = P(h~ − n~(p_s)) / cos⁴θ_h,
// h the (generalized, Walter et al. 2007 Eq. 16) half vector of the lobe, h~ its slope in the
// base frame, K the lobe's terms without D (dielectric_terms().value, or F G /(4|n·v||n·l|)
// for a conductor). The triangle's transport towards p_v (per unit light term, which the
// caller multiplies in: I/|p_s − p_l|² for a point light, the radiance over the light's
// solid-angle density for an area light, the irradiance for a directional one) is
//     X = ∫_Δ τ(p_s) dA(p_s),    τ = f_s(v, l) |n·v| |n·l| / |p_v − p_s|².
// Far-field linearisation (paper §3.8): d~(p_s) = h~(p_s) − n~(p_s) is taken as affine over
// Δ, interpolating its corner values d_j — the slope triangle Δ~ = (d0, d1, d2) — so that
//     X ≈ [τ / P](p_c) · area(Δ)/area(Δ~) · ∫_Δ~ P(s) ds      (rough; Eq. 13–14 closed form)
//     X ≈ [τ / P](p*) · area(Δ)/area(Δ~),  d~(p*) = 0           (smooth; P → δ)
// with p_c the centroid and [τ/P] = K |n·v||n·l| / (|p_v − p_s|² cos⁴θ_h).
//   APPROXIMATION (far field): the smooth value is the linearised Jacobian, a secant of the
//   ray map over the piece: its relative error is first order in the piece's size over its
//   distance to p_v and the light, ≈ c/N under for_each_subtriangle (c ≈ 0.06 for a flat
//   mirror, ≈ 0.8 for refraction at a water surface, RMS over receivers). The rough
//   estimate only steers sampling: rough samples are evaluated exactly by the caller, the
//   estimator stays unbiased.
#pragma once

#include <glint/core/frame.h>
#include <glint/core/math.h>

#include <cstdint>

namespace glint {

// A caster triangle or a piece of one (subdivision): corner positions, the corners' mean
// slopes n~_j in the parent triangle's base frame, and the corners' barycentrics (b1, b2) in
// the parent triangle.
struct CasterTriangle {
  glm::vec3 p[3]{};
  glm::vec2 slope[3]{};
  glm::vec2 bary[3]{glm::vec2(0.0f, 0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f)};
  Frame frame;  // the parent triangle's base frame (TriangleSlopeFrame::frame)

  float area() const { return 0.5f * glm::length(glm::cross(p[1] - p[0], p[2] - p[0])); }
  // The longest edge: the triangle's size in the subdivision criterion.
  float size() const;
};

// What the estimate and the smooth solve need of a caster's BSDF (one lobe of it).
struct CasterLobe {
  glm::vec2 alpha{0.0f};       // GGX roughness along frame.s, frame.t; (0, 0): smooth
  bool dielectric = false;
  float eta = 1.5f;            // dielectric: η_int / η_ext, the interior below frame.n
  glm::vec3 eta_c{0.0f}, k_c{1.0f};  // conductor: complex IOR per RGB
  bool refract = false;        // the lobe: transmission (dielectrics only), else reflection
  bool is_smooth() const { return alpha.x <= 0.0f && alpha.y <= 0.0f; }
};

// The light end of a caster path: a point, or a direction at infinity.
struct LightEnd {
  glm::vec3 p{0.0f};        // the light point (not at infinity)
  glm::vec3 dir{0.0f};      // at infinity: unit direction towards the light
  bool at_infinity = false;
  glm::vec3 towards(glm::vec3 x) const { return at_infinity ? dir : glm::normalize(p - x); }
};

// Δ~: d_j = h~_j − n~_j at the three corners, h_j the lobe's half vector of (v_j, l_j).
// False when a corner has none: conductor reflection needs v_j and l_j above the base
// plane; a dielectric's reflection needs them on one side, its refraction on opposite sides
// (and no total internal reflection), as dielectric_half (render/slope_lobe.h) decides.
// d_j depends on corner j's position and slope only, so pieces or triangles sharing a
// corner (same frame) share its d_j bit for bit.
bool caster_slope_triangle(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                           const LightEnd& light, glm::dvec2 d[3]);

// [τ / P] at p_s (see above), luminance of K (conductor Fresnel per RGB), G = 1. 0 when the
// lobe has no half vector there.
double caster_transport_over_P(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_s,
                               glm::vec3 p_v, const LightEnd& light);

// ĉ, the estimate of X (luminance), ≥ 0; 0 when Δ~ does not exist or (smooth) has no solution.
// Rough: area(Δ)/area(Δ~) ∫_Δ~ P is taken as area(Δ) ⟨P⟩_Δ~ (ggx_triangle_mean_density), so
// a degenerate Δ~ still gets an estimate.
double estimate_caster_transport(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                                 const LightEnd& light);

// A cheap stand-in for estimate_caster_transport on a rough lobe, for choosing among many
// candidate triangles (the chosen one is then estimated exactly, piece by piece): the
// centroid's [τ/P] · area(Δ) times an approximation of P's mean over Δ~ without the closed
// form's arctangents — P at half Δ~'s reach nearer the peak than d~_c, capped by the peak of a
// lobe widened by that reach (d~_c the centroid's slope offset). APPROXIMATION: within
// 0.6–2.5× of the estimate in the tests; it only steers the choice, which stays unbiased.
// Falls back to estimate_caster_transport where a corner or the centroid has no half vector.
double rough_caster_proxy(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                          const LightEnd& light);

// A point of the triangle.
struct CasterPoint {
  glm::vec3 p{0.0f};
  glm::vec2 bary{0.0f};     // (b1, b2) in the PARENT triangle
  double pdf_area = 0.0;    // rough: the area density of sample_caster_point (per m²)
  glm::vec3 value{0.0f};    // smooth: X (RGB, τ with the lobe's Fresnel per channel)
};

// Rough lobes: s ∈ Δ~ drawn ∝ P (sample_ggx_triangle, ndf/triangle_sampling.h, uniform in
// Δ~ where it is tiny against the lobe), mapped to p_s by the inverse of the affine map;
// pdf_area = p(s) · area(Δ~) / area(Δ). Every point of Δ has pdf_area > 0. False for a
// degenerate Δ~ (the caller may then sample Δ uniformly: pdf_area = 1/area(Δ)).
bool sample_caster_point(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                         const LightEnd& light, glm::vec2 u, CasterPoint* out);
// The density sample_caster_point draws p_s (a point of Δ) with; 0 outside Δ.
double pdf_caster_point(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                        const LightEnd& light, glm::vec3 p_s);

// Smooth lobes: the specular point p* (solve_smooth_triangle on Δ~, ndf/smooth_solve.h) and
// its value X. False when there is none in Δ. Shared edges: Δ is closed except for the edges
// it does not own (the rasterizer rule of solve_smooth_triangle on Δ~), so a solution on an
// edge or corner shared by casters or pieces (same frame, bit-identical corners) is claimed
// by exactly one of them: the sum over a mesh counts it once. Where adjacent pieces of a
// subdivision differ in depth (a T-junction), their linearisations differ along the edge
// and a thin band of solutions (the far-field error) is claimed by both or by neither.
bool solve_caster_point(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                        const LightEnd& light, CasterPoint* out);

// The density conversion between the direction ω_v a path leaves the receiver point p_v with
// and its light end, along the exact specular path through the triangle's normal field
// (slopes interpolated linearly over the plane of tri, extended beyond its edges):
//     finite light end (light.p, its surface normal n_l):  |dA_l / dω_v|
//     light at infinity:                                   |dω_l / dω_v|
// at ω_v = unit(p_s − p_v), by central differences of the ray map ω_v ↦ light end (in
// double; relative error ~1e-8 away from folds). It is 0 at a caustic fold (where the path
// tracer's density of the light end diverges) and 0 when the path has no light end (total
// internal reflection, a ray parallel to a plane). Used by the MIS weight of smooth casters
// (snee/caustic_mis.h): a deterministic function of the path, the same for both techniques.
double caster_light_jacobian(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v, glm::vec3 p_s,
                             const LightEnd& light, glm::vec3 n_l);

// Subdivision (paper §4.6): calls f(piece) for the pieces of tri, splitting a piece into
// four (edge midpoints; slopes interpolated linearly) while p_v or the light point is closer
// to it than N × its size, down to max_depth levels. The pieces tile tri exactly.
// Allocation-free (an explicit stack of depth ≤ max_depth ≤ 20).
template <class F>
void for_each_subtriangle(const CasterTriangle& tri, glm::vec3 p_v, const LightEnd& light,
                          float N, int max_depth, F&& f);

}  // namespace glint

#include <glint/snee/specular_triangle_subdivision.h>
