// glint/ndf/ndf_query.h — filtered NDF queries over a normal map (docs/method.md §5; paper §5).
//
// The filtered slope density over a Gaussian footprint W is
//   P̄(h~) = Σ_i (W_i / Z) · area_tex(Δ_i) · ⟨P⟩_{Δ~_i}
// where Δ~_i has vertices s_j = h~(t_j) − n~_s(t_j) − n~_j (Eq. 23–24: the half-vector
// slope and the base-surface curvature linearized over the footprint, n~_j the map's
// slopes). Units: a density over half-vector slopes (1/slope²); the BRDF is
// F G P̄ / (4 |v·n| |l·n| (h·n)^4). For a flat map and constant h~, P̄ = P(h~) exactly.
//
// Every function here is const, thread-safe and allocation-free.
#pragma once

#include <glint/ndf/footprint.h>
#include <glint/ndf/slope_tree.h>

#include <cstdint>
#include <string_view>

namespace glint {

enum class NdfMode {
  Rough,         // α > 0: 95% clamp (√19 α) + unbiased one-sample residual (paper §5.3)
  Conservative,  // α > 0: 99.9% clamp (√999 α), no residual: the paper's baseline
  Smooth,        // α = 0: Jacobian area(Δ)/area(Δ~) where the 2×2 solve lands (§5.4)
  BruteForce,    // every triangle of the footprint (no tree), no clamp: the
                 // reference; α = 0 solves every triangle
};
const char* to_string(NdfMode mode);  // "rough", "conservative", "smooth", "brute"
// The inverse of to_string: false (and *mode unchanged) for any other name.
bool parse_ndf_mode(std::string_view name, NdfMode* mode);

struct NdfQuery {
  Footprint footprint;
  glm::dvec2 half_slope{0.0};  // h~_c: half-vector slope at the footprint centre
  glm::dmat2 dhalf_duv{0.0};   // ∂h~/∂u, ∂h~/∂v (columns), Eq. 24
  glm::dmat2 dnormal_duv{0.0};  // base-surface curvature ∂n~_s/∂u, ∂n~_s/∂v (columns), Eq. 23
  glm::dvec2 alpha{0.0};       // GGX roughness (αx, αy); (0, 0) selects the smooth solve
  NdfMode mode = NdfMode::Rough;
  // Visit every triangle of the footprint without the tree, applying the same
  // per-triangle tests as `mode` (the reference the tree is tested against).
  bool no_tree = false;
  glm::dvec3 residual_u{0.5};  // uniforms for the residual estimator (Rough mode only)
  // Smooth mode over an area light instead of at one half vector: L maps the ellipse of
  // half-vector slopes the light subtends, centred on h~_c, to the unit disc (u = L (h~ − h~_c)).
  // The result is then the fraction of the footprint whose facets send the light towards
  // the viewer — Σ_i (W_i/Z) area_tex(Δ_i) |L Δ~_i ∩ disc| / |L Δ~_i| — dimensionless, in
  // [0, 1], in place of the density at one h~ (whose integral over the ellipse it is, exactly
  // where h~ is linear over the light). All zeros: the point query.
  glm::dmat2 light_ellipse{0.0};
  // Or a polygon star-shaped about 0 (a parallelogram light's region; light_polygon_count
  // ≥ 3 selects it): its vertices, in the slope triangles' coordinates s = h~ − n~ (so h~_c,
  // the slope towards the light's centre, minus the light's half-vector slopes), in place
  // of the ellipse.
  static constexpr int kMaxLightPolygon = 8;
  int light_polygon_count = 0;
  glm::dvec2 light_polygon[kMaxLightPolygon]{};
};

struct NdfStats {
  uint32_t nodes_visited = 0;         // tree nodes reached (not pruned by their parent)
  uint32_t triangles_tested = 0;      // texel triangles given the exact clamp/solve test
  uint32_t triangles_integrated = 0;  // texel triangles that contributed
};

struct NdfResult {
  double value = 0.0;          // P̄ estimate: deterministic + residual (unbiased)
  double deterministic = 0.0;  // clamped part: use it for MIS weights (docs/method.md §5)
  double residual = 0.0;       // one-sample estimate of what the clamp left out
  // Where the deterministic part lies: Σ c_i (centroid_i − centre) / Σ c_i over the
  // contributing triangles i (c_i their weighted contributions), in texels from the
  // kernel's centre; 0 when none contributed. (What a caller needs to evaluate the
  // integrand's slowly varying factors where P̄ comes from, not at the centre.)
  glm::dvec2 offset{0.0};
  NdfStats stats;
};

// The radius of the clamp test in unit-roughness slope space (slope.h), for queries with
// α > 0: √999 for Conservative, √19 otherwise (Rough; BruteForce never clamps).
double clamp_radius(NdfMode mode);
// ∂(h~ − n~_s)/∂t per texel of a width × height map: the query's per-uv derivatives, column
// u divided by the width and v by the height (Eq. 23–24).
glm::dmat2 texel_gradient(const NdfQuery& q, int width, int height);

// P̄ at the query's half vector. The kernel overload reuses a precomputed footprint
// (it must have been made from query.footprint and the tree's map size).
NdfResult evaluate_ndf(const SlopeTree& tree, const NdfQuery& query);
NdfResult evaluate_ndf(const SlopeTree& tree, const FootprintKernel& kernel, const NdfQuery& query);

// --- Sampling a highlight position (paper §3.6 applied to the texel triangles) ----------
struct NdfPositionSample {
  glm::dvec2 uv{0.0};     // sampled texture position (wrapped into [0,1)²)
  TexelTriangle triangle;  // the texel triangle it lies in (unwrapped)
  double pdf = 0.0;        // density of uv w.r.t. uv area (α > 0), or the probability of
                           // the triangle's single specular point (α = 0)
  bool discrete = false;   // true for α = 0: `pdf` is a probability
};

// Picks a texel triangle with probability ∝ its deterministic contribution and a point
// in it with slope density ∝ P (sample_ggx_triangle), mapped to texture space by the
// affine map of §5. Covers the deterministic part only (in Rough mode the tail is the
// residual's). u: four uniforms. Returns false when nothing contributes, and for a refined
// kernel (FootprintKernel::refinement() > 1, whose weights vary inside a triangle).
bool sample_ndf_position(const SlopeTree& tree, const FootprintKernel& kernel,
                         const NdfQuery& query, glm::dvec4 u, NdfPositionSample* out);
// The density sample_ndf_position has at texture position uv (same measure as its pdf).
double pdf_ndf_position(const SlopeTree& tree, const FootprintKernel& kernel,
                        const NdfQuery& query, glm::dvec2 uv);

// --- Sampling a microfacet slope from the footprint (docs/method.md §7) ----
// t ~ W (discrete footprint), then m~ = n~(t) + n~_s(t) + s with s ~ P (the translated
// lobe). For α = 0, s = 0. The marginal density of m~ (slope-area measure) is P̄ at
// fixed h~ = m~: pdf_microfacet_slope. u: five uniforms (3 for t, 2 for s). texel: if
// given, receives t (texel coordinates, unwrapped, as FootprintKernel::centre()).
glm::dvec2 sample_microfacet_slope(const SlopeTree& tree, const FootprintKernel& kernel,
                                   const NdfQuery& query, const double u[5],
                                   glm::dvec2* texel = nullptr);
// P̄(m~) with dhalf_duv = 0 (only the curvature and roughness of `query` are used; its
// mode picks exact/brute-force, clamped or residual evaluation).
NdfResult pdf_microfacet_slope(const SlopeTree& tree, const FootprintKernel& kernel,
                               const NdfQuery& query, glm::dvec2 slope);

}  // namespace glint
