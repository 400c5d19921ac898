// glint/render/glint_bsdf.h — the glint conductor or dielectric at one shading point: the
// BSDF filtered over the pixel footprint on a high-resolution normal map (docs/method.md §5, paper §5).
//
//   f(wo, wi) = F(wo·h) G2(wo, wi) P̄(h~) / (4 cos θo cos θi cos⁴θh)
//
// in the base shading frame (z = interpolated normal, x along dp/du), where P̄ is the
// footprint-filtered slope density of the map's microfacets (ndf_query.h) with GGX lobes of
// roughness α translated to each texel triangle's slopes (α = 0: the smooth Jacobian).
// G2 is the height-correlated Smith term of GGX(α) in the base frame (1 for α = 0): an
// approximation (the translated lobes' exact masking is not a Smith term) that makes a flat
// map equal the rough conductor exactly. F is the conductor's Fresnel term at wo·h.
//
// Dielectric base (GlintParams::dielectric_eta, the interior below the shading normal; wo
// and wi on either side): F is the dielectric Fresnel term at wo·h, and transmission adds
// Walter et al. 2007's Eq. 21 at the generalized half vector h ∝ wo + etap·wi (Eq. 16,
// oriented to the base normal's side; etap = η_i/η_o), with D(h) = P̄(h~)/cos⁴θh:
//   f_t = (1 − F) G2 |wi·h||wo·h| P̄ / (|cos θo cos θi| (wi·h + wo·h/etap)² cos⁴θh) / etap²
// (the 1/etap² is the radiance factor of bsdfs.h, so a flat map equals roughdielectric).
// Terms: dielectric_terms (slope_lobe.h). Sides and masking as RoughDielectric.
//
// Two evaluations differ by the far-field approximation (docs/method.md §5):
//  * eval_linearized (light sampling): h~ linearized over the footprint from where wo and
//    wi come from (Eq. 24), and the base normal's curvature (Eq. 23);
//  * eval / pdf at fixed h (BSDF sampling's marginal density: what sample() draws).
// MIS weights use the deterministic (clamped) part of P̄ only, so they never depend on the
// residual's random number; every estimate uses the full unbiased value.
#pragma once

#include <glint/core/frame.h>
#include <glint/ndf/footprint.h>
#include <glint/ndf/ndf_query.h>
#include <glint/render/bsdfs.h>
#include <glint/render/glint_map.h>
#include <glint/render/interaction.h>
#include <glint/render/light_extents.h>
#include <glint/render/pixel_sample.h>

#include <memory>
#include <optional>

namespace glint {

// What a `glint` scene BSDF holds (conductor or dielectric base).
struct GlintParams {
  std::shared_ptr<const GlintMap> map;
  double tiling = 1.0;            // map repetitions per unit uv
  glm::dvec2 alpha{0.0};          // microfacet roughness; (0, 0) = smooth
  NdfMode mode = NdfMode::Rough;  // Rough or Conservative (α > 0); α = 0 is always Smooth
  glm::vec3 eta{0.0f}, k{1.0f};   // conductor IOR
  // Dielectric base (int_ior/ext_ior): η_int/η_ext > 0, the interior below the shading
  // normal (bsdfs.h); eta and k are then unused. 0: the conductor base.
  float dielectric_eta = 0.0f;
  bool is_dielectric() const { return dielectric_eta > 0.0f; }
  double footprint_sigma = 0.3536;  // footprint std. dev. in pixels (docs/method.md §8: σ_filter/√2)
  // Large footprints are subsampled on a random lattice with at least this many lattice
  // steps per footprint standard deviation (footprint.h, FootprintLattice); 0 = never.
  double lattice_sigma = 1.0;
  // Footprints narrower than a texel are refined into at most this many sub-cells per texel
  // along each axis (footprint.h, FootprintLattice::max_refinement); 1 = widened to a texel.
  int max_refinement = FootprintKernel::kMaxRefinement;
  // A pixel footprint's query that the map's slope histogram predicts to find at least 16
  // of its lattice's cells takes a denser lattice, predicted to find this many
  // (GlintBsdf::pixel_query_kernel); 0 = never.
  double highlight_cells = 512.0;
  // The scene's lights, for GlintBsdf::choose (filled once the lights are built; null: never).
  std::shared_ptr<const LightExtents> lights;
};

// Half the range of the slopes of the texels under the footprint k (per axis), from the slope
// tree's bounds at the coarsest level where k spans at most 4 × 4 nodes: a conservative
// bound (the whole map's range for a footprint as large as the map).
glm::dvec2 footprint_slope_half_range(const SlopeTree& tree, const FootprintKernel& k);

// Where the directions at a glint point come from, for the linearized half vector: a point
// (the camera, the previous vertex, a point on a light) or a direction at infinity.
struct DirectionSource {
  glm::vec3 point{0.0f};
  bool at_infinity = true;
};

struct GlintEval {
  glm::vec3 f{0.0f};                // unbiased filtered BRDF (no cosine)
  glm::vec3 f_deterministic{0.0f};  // its clamped part
  float pdf_mis = 0.0f;             // eval() only: pdf_mis(wo, wi), from the same query
};

class GlintBsdf {
 public:
  // frame: the base shading frame at si (z = si.ns, s along si.dpdu). Keeps a pointer to
  // `params` (a material's, which outlives every hit): never pass a temporary.
  // lattice_u: two uniforms placing a large footprint's sub-lattice (one draw per hit, so
  // every evaluation, sample and density at this hit uses the same kernel).
  // pixel: the camera sample of a first hit (nullptr elsewhere). With a Gaussian pixel
  // filter it gives the hit a second footprint for eval_linearized, the pixel footprint:
  // centred where the pixel-centre ray meets the hit's tangent plane, with that ray's
  // differentials and the filter's whole σ. A linearized evaluation then filters the pixel
  // completely and no longer depends on where in the pixel the sample landed; docs/method.md §8's
  // split (jitter σ/√2, footprint σ/√2, weight w(x) = 2 exp(−|x|²/(2σ²))) is kept for what
  // is evaluated at fixed h (eval, sample, pdf_mis). For a point light, or a small light
  // taken by light sampling alone, this removes the jitter's variance and that of w(x)
  // itself (E[w²] = 4/3: a third of the estimate's square even where the image is smooth).
  // The pixel footprint is cut where the filter is (radius/σ standard deviations, 3 to 5),
  // not at the hit footprint's 3σ: a pixel beside a small highlight sees it through the
  // filter's tail, which a 3σ cut would darken (docs/results.md, "Light sampling and MIS at
  // glint vertices"). Its lattice has the hit footprint's density in texels (√2
  // lattice_sigma steps per σ), at every footprint size (a pixel of a few texels, whose
  // footprint is not subsampled, costs about 2× the split's query and has ~10× less
  // noise: docs/results.md, "Glints at every footprint"). Where a linearized query is
  // predicted to find many of its lattice's cells, it takes a denser lattice
  // (pixel_query_kernel).
  GlintBsdf(const GlintParams& params, const SurfaceInteraction& si, const Frame& frame,
            glm::dvec2 lattice_u = glm::dvec2(0.5), const PixelSample* pixel = nullptr);

  // f with h~ linearized over the footprint (light sampling) — the pixel footprint when
  // there is one, linearized about the pixel centre (linearization_point). wo, wi: unit,
  // world, at the hit. residual_u: the rough mode's residual uniforms.
  // Conductor base: the factors besides P̄ are taken where the query found P̄ (the mean
  // position of its contributions, NdfResult::offset) rather than at the centre, and f is
  // scaled by the light's cos θi / d² there over the same at the hit: the caller's light
  // estimate, which uses the hit's, then holds the pixel integral's value to first order
  // in how far the highlight lies from the centre (beside a small highlight: half a pixel
  // or more). So f depends on the hit for a finite light; f cos θi / d² at the hit does not.
  GlintEval eval_linearized(glm::vec3 wo, glm::vec3 wi, const DirectionSource& wo_source,
                            const DirectionSource& wi_source, glm::dvec3 residual_u) const;
  // A sphere light (centre, radius) or a parallelogram one (points c + u a + v b, u, v ∈
  // [−1, 1], emitting towards `normal`), whole: the share of the light's radiance the
  // footprint passes on towards wo — the fraction of the footprint whose facets send wo into
  // the light (NdfQuery::light_ellipse: the light's region of half-vector slopes, an ellipse
  // or a parallelogram), times BSDF sampling's weight G |wo·h| F / (|cos θo| cos θh) at the
  // half vector h towards the light's centre (dielectric: reflection F, refraction
  // (1 − F)/etap²). The light estimate L = Le · that (× linearized_weight(), × the
  // visibility of one point of the light) then has no light-sampling noise, and none of the
  // heavy tail point samples have where the smooth Jacobian is unbounded (at the map's
  // caustic folds). A rough map's lobe moves the region by one slope sample s ~ P (lobe_u):
  // unbiased, and nearly noiseless while the lobe is much narrower than the region.
  // Approximations, besides eval_linearized's linearized h~: the region's shape (fitted to
  // second order through the light's axis points, checked at its diagonals), the weight
  // taken at the centre, and a partly occluded light taken as wholly visible or not by one
  // point.
  // *_light_region: nullopt where this does not apply — a point inside, near or behind the
  // light, a light wider than kMaxWholeLightSin, no half vector, a region the fit does not
  // hold for, or a lobe not much narrower than the region (kWholeLightLobeRatio), where
  // point samples of the light do better. A function of the hit, wo's source and the light
  // only: the light-transport strategy asks it on both sides of MIS.
  struct WholeLight {
    NdfQuery query;  // smooth, with h~_c, ∂h~/∂u and the region
    glm::vec3 pass{0.0f};
  };
  std::optional<WholeLight> sphere_light_region(glm::vec3 wo, const DirectionSource& wo_source, glm::vec3 centre,
                                                float radius) const;
  std::optional<WholeLight> parallelogram_light_region(glm::vec3 wo, const DirectionSource& wo_source,
                                                       glm::vec3 centre, glm::vec3 a, glm::vec3 b,
                                                       glm::vec3 normal) const;
  GlintEval eval_whole_light(const WholeLight& whole, glm::dvec2 lobe_u) const;
  // The light's half-width over its distance (a sphere's sin θ; a parallelogram's longest
  // half-side) up to which it is taken whole.
  static constexpr double kMaxWholeLightSin = 0.2;
  // A rough lobe's max α times this must fit in the region's inner radius: at a ratio of
  // ~1.5 the moved region was noisier than point samples of the light (brushed copper,
  // 0.018 rad, α 0.005: noise 0.50 → 0.83), at ~5 it halved their noise (0.05 rad,
  // α 0.005: 1.30 → 0.65; docs/results.md, "Sphere lights taken whole").
  static constexpr double kWholeLightLobeRatio = 4.0;
  // f at fixed h (no linearization): consistent with sample() and pdf().
  GlintEval eval(glm::vec3 wo, glm::vec3 wi, glm::dvec3 residual_u) const;
  // Density of sample() in solid angle of wi, from the deterministic part of P̄ at fixed h
  // (P̄_det / (cos³θh · 4 |wo·h|), docs/method.md §5): for MIS weights. Dielectric base: P̄_det/cos³θh
  // times F/(4|wo·h|) (reflection) or (1 − F)|wi·h|/(wi·h + wo·h/etap)² (refraction).
  float pdf_mis(glm::vec3 wo, glm::vec3 wi) const;
  // The density MIS weights use against infinite emitters (environments), in place of
  // pdf_mis: the same formula with P̄_det replaced
  // by one GGX slope density of the footprint's slopes (proxy_lobe): centred on their mean,
  // α_proxy = √(α² + 2 var) per axis. MIS
  // stays unbiased with any density shared by both techniques' weights (Veach 1997 §9.2:
  // they only need to sum to one); this one costs no NDF query, where pdf_mis would cost
  // one for every BSDF-sampled ray that escapes. It gives BSDF sampling the broad
  // environment and light sampling the concentrated parts (a sun) it samples well.
  float pdf_mis_proxy(glm::vec3 wo, glm::vec3 wi) const;
  // t ~ W (the pixel footprint where samples_pixel()), then the GGX lobe translated to the
  // map's slope at t (and the curvature), then mirror reflection. The returned f·|cos θi|/pdf
  // is the exact weight F G |wo·m| / (cos θo cos θm) (P̄ cancels): pdf is 1 and has_density
  // false, since the MIS density costs a query (pdf_mis, asked only when the ray finds an
  // emitter).
  // u: 5 uniforms. wi in world space.
  // Dielectric base: wo on either side; the reflect/refract choice takes u_lobe
  // (probability F(wo·m)), the weight is G |wo·m| / (|cos θo| cos θm), × 1/etap² for
  // transmission (F or 1 − F cancels against the choice), is_transmission and eta set.
  std::optional<BsdfSample> sample(glm::vec3 wo, const double u[5], double u_lobe = 0.5) const;

  // α = 0: the smooth Jacobian. Its fixed-h density is singular on flat facets (a flat map
  // is a mirror: P̄ at fixed h is a Dirac peak), so without the pixel footprint smooth glints
  // are not combined with BSDF sampling by MIS: light sampling (linearized h, where the
  // footprint's change of h~ spreads the peak) takes every finite emitter, BSDF sampling
  // every infinite one.
  bool is_smooth() const { return m_query.mode == NdfMode::Smooth; }
  // Light sampling and MIS. Whether light sampling takes a (non-delta) emitter alone, with
  // h~ linearized (eval_linearized), instead of MIS with BSDF sampling at fixed h (eval):
  // smooth glints' and rough conductors' finite emitters. At fixed h the footprint does not
  // spread a highlight over the pixel — of the pixel filter only the jitter's half would
  // apply (docs/method.md §8's split) — so a small light mirrored in a rough map would come
  // out too bright at its centre; light sampling alone with h~ linearized filters the whole
  // pixel (docs/results.md, "Light sampling and MIS at glint vertices"). Rough dielectrics
  // keep MIS for finite emitters: near the critical angle the linearized h~ of refraction
  // is ill-conditioned (∂h~ ∝ 1/|wo + η wi|) and light sampling alone throws fireflies.
  // Environments: MIS with proxy weights (pdf_mis_proxy), or for smooth glints BSDF
  // sampling alone (bsdf_alone). With the pixel footprint the two techniques estimate the
  // same pixel integral, and MIS for finite emitters would be unbiased: with the proxy's
  // weights it matched light sampling alone under a small light and halved its noise under
  // one much wider than the lobe, but still at 5× plain normal mapping's cost there, so such
  // lights are left to plain normal mapping instead (choose; docs/results.md, "Glints at
  // every footprint").
  bool light_alone(bool infinite_emitter) const {
    return !infinite_emitter && (is_smooth() || !is_dielectric());
  }
  bool bsdf_alone(bool infinite_emitter) const { return infinite_emitter && is_smooth(); }
  bool is_dielectric() const { return m_params->is_dielectric(); }

  // The weights of the estimates made with the hit's own footprint (eval, sample, pdf at
  // fixed h) and with eval_linearized: w(x) under a Gaussian pixel filter at a first hit,
  // else 1; eval_linearized's is 1 when it has the pixel footprint.
  float fixed_h_weight() const { return m_fixed_h_weight; }
  float linearized_weight() const { return m_pixel_kernel ? 1.0f : m_fixed_h_weight; }
  bool has_pixel_footprint() const { return m_pixel_kernel.has_value(); }
  // Whether the glint BSDF is worth its cost at a hit, from the footprint that would filter
  // the light (the pixel footprint where there is one) and the scene's lights alone — so at
  // a first hit the same for every sample of the pixel on one triangle (per_pixel), and the
  // two estimators estimate the same pixel integral. Plain normal mapping (the slope at the
  // hit: `--glints off`'s estimator) does as well at a fraction of the cost where
  //  * BelowATexel: that footprint is thinner than 1/FootprintKernel::kMaxRefinement texel
  //    and would be widened (FootprintKernel::was_clamped), blurring the map (thicker ones
  //    below a texel are refined: footprint.h);
  //  * LobeCoversSlopes: the 95% clamp radius 4.36 α reaches r on both axes, r half the
  //    range of the footprint's slopes from the slope tree's bounds: a query would integrate
  //    every triangle, and the filtered NDF is about as smooth as the lobe;
  //  * LightsTooWide: no light is a delta light and every area light is about as
  //    wide as the footprint's lobe or wider — the smallest bounding-sphere solid angle of
  //    the scene's area lights above a quarter of the lobe's reflected solid angle
  //    4π a_x a_y, a = √(α² + r²), seen from the pixel centre's point: BSDF sampling is then
  //    the better technique. Environment maps count as neither (LightExtents).
  //    docs/results.md, "Glints at every footprint" and "The equal-time grid".
  enum class Estimator { Filter, BelowATexel, LobeCoversSlopes, LightsTooWide };
  struct Choice {
    Estimator how = Estimator::Filter;
    bool per_pixel = false;
  };
  static Choice choose(const GlintParams& params, const SurfaceInteraction& si, const PixelSample* pixel);

  // BSDF sampling from the pixel footprint (a conductor with one; the dielectric keeps the
  // hit's footprint). The pixel integral that light sampling takes with h~ linearized is
  //   ∫ K(t) ∫ f(p(t); wo(t), wi) L cos dwi dt   (K: the pixel footprint, t texture space),
  // which sample() then draws directly: t ~ K (the pixel footprint's cells, as the
  // linearized query weighs them), the lobe at the map's slope at t, wo(t) from the camera
  // to the tangent plane's point p(t), and the ray leaves from p(t)
  // (BsdfSample::origin_offset). Its weight is the exact F G |wo·m|/(cos θo cos θm), with
  // no linearization and no w(x) (sample_weight() = 1): the sample does not depend on where
  // in the pixel the camera sample landed. Environments combine it by MIS with linearized
  // light sampling of the same pixel footprint (pdf_mis_proxy's weights); the path's
  // continuation is the pixel's too.
  bool samples_pixel() const { return m_pixel_kernel.has_value() && !is_dielectric(); }
  float sample_weight() const { return samples_pixel() ? 1.0f : m_fixed_h_weight; }

  const FootprintKernel& kernel() const { return m_kernel; }
  const NdfQuery& query() const { return m_query; }

 private:
  glm::vec3 fresnel_masking(glm::vec3 wo_l, glm::vec3 wi_l, float cos_oh) const;  // F G
  glm::vec3 prefactor(glm::vec3 wo_l, glm::vec3 wi_l, glm::vec3 h_l) const;  // F G / (4 cos cos cos⁴)
  struct LinearizationPoint;
  // eval_linearized's prefactor, and the light's solid angle and cosine, where the query
  // found P̄ (NdfResult::offset) instead of at the footprint's centre: see eval_linearized.
  glm::vec3 prefactor_where_found(const NdfResult& r, glm::vec3 wo, glm::vec3 wi,
                                  const DirectionSource& wo_source, const DirectionSource& wi_source,
                                  const LinearizationPoint& centre, glm::vec3 h_centre) const;
  // The dielectric base (glint_bsdf.cpp, "Dielectric base").
  // Where eval_linearized linearizes h~: the centre of its footprint — the hit, or with a
  // pixel footprint the pixel centre's point on the tangent plane, wo and wi re-aimed from
  // there at their sources (distance 0: a source at infinity).
  struct LinearizationPoint {
    glm::vec3 wo_l{0.0f}, wi_l{0.0f};  // local frame
    double dist_o = 0.0, dist_i = 0.0;
  };
  // shift_l: a further offset (local frame) from the footprint's centre.
  LinearizationPoint linearization_point(glm::vec3 wo, glm::vec3 wi, const DirectionSource& wo_source,
                                         const DirectionSource& wi_source,
                                         glm::dvec3 shift_l = glm::dvec3(0.0)) const;
  GlintEval eval_linearized_dielectric(const LinearizationPoint& lp, glm::dvec3 residual_u) const;
  // The half vector at a linearization point and the query with its slope h~_c and ∂h~/∂u
  // (Eq. 24): the conductor's (wo + wi)/|wo + wi|, the dielectric's generalized one.
  struct LinearizedHalf {
    NdfQuery query;
    DielectricHalf half;  // the conductor's: sign = etap = 1, reflect
  };
  std::optional<LinearizedHalf> linearized_half(const LinearizationPoint& lp) const;
  // The half vector of local wo, wi: the dielectric's generalized one (dielectric_half), or
  // the conductor's with both above the surface.
  std::optional<DielectricHalf> half_vector(glm::dvec3 o, glm::dvec3 i) const;
  // The region of the light c + x a + y b, (x, y) in the unit disc (square: the square
  // [−1, 1]², quad_light_region), the lobe's fit in it, and what a covered point passes on.
  std::optional<WholeLight> light_region(glm::vec3 wo, const DirectionSource& wo_source, glm::vec3 centre,
                                         glm::vec3 a, glm::vec3 b, bool square) const;
  template <class HalfSlope>
  std::optional<WholeLight> quad_light_region(const LinearizationPoint& lp, const LinearizedHalf& lh,
                                              HalfSlope&& half_slope, glm::dvec2 right, glm::dvec2 left,
                                              glm::dvec2 top, glm::dvec2 bottom, double size) const;
  bool lobe_fits(double inner_radius) const;
  glm::vec3 whole_light_pass(const LinearizationPoint& lp, const LinearizedHalf& lh) const;
  GlintEval eval_dielectric(glm::vec3 wo_l, glm::vec3 wi_l, glm::dvec3 residual_u) const;
  std::optional<BsdfSample> sample_dielectric(glm::vec3 wo_l, const double u[5], double u_lobe) const;
  std::optional<BsdfSample> sample_pixel(const double u[5]) const;  // see samples_pixel()
  // The conductor's mirror reflection of wo_l about the microfacet of slope m_slope, with
  // sample()'s weight.
  std::optional<BsdfSample> reflect_sample(glm::vec3 wo_l, glm::dvec2 m_slope) const;
  double masking(glm::vec3 wo_l, glm::vec3 wi_l) const;  // G2 of GGX(α) in the base frame; 1 if smooth
  // The dielectric base at (wo, wi), local: the generalized half vector and the terms
  // besides P̄ (slope_lobe.h); nullopt where there is none.
  struct DielectricAt {
    DielectricHalf half;
    DielectricTerms terms;
  };
  std::optional<DielectricAt> dielectric_at(glm::vec3 wo_l, glm::vec3 wi_l) const;

  const GlintParams* m_params;
  Frame m_frame;
  glm::vec3 m_p;
  glm::dvec3 m_dpdu_l, m_dpdv_l;  // dp per unit map uv, local frame
  NdfQuery m_query;               // footprint, curvature, α, mode; h~ filled per call
  FootprintKernel m_kernel;       // built from m_query.footprint (declared after it)
  // pdf_mis_proxy's lobe: the mean slope and roughness of the footprint that filters the
  // light (the pixel footprint where there is one) from a 4 × 4 grid of its points within
  // ±1.5σ — a function of the footprint alone, so every sample of a pixel shares it.
  // Computed on first use (only environments' MIS weights ask for it).
  mutable glm::dvec2 m_proxy_mean{0.0}, m_proxy_alpha{1e-3};
  mutable bool m_proxy_ready = false;
  void proxy_lobe() const;
  // The constructor's pixel footprint (m_pixel_kernel and what goes with it, m_fixed_h_weight).
  void set_up_pixel_footprint(const SurfaceInteraction& si, const Frame& frame, glm::dvec2 lattice_u,
                              const PixelSample* pixel);
  // The pixel footprint (see the constructor), its centre minus the hit's (map uv) and the
  // pixel centre's point minus the hit (local frame).
  std::optional<FootprintKernel> m_pixel_kernel;
  Footprint m_pixel_footprint;  // what m_pixel_kernel was built from, for denser lattices
  glm::dvec2 m_lattice_u{0.5};  // the hit's lattice uniforms
  // The pixel footprint's lattice steps per σ: the hit footprint's density in texels (its
  // σ is √2 times the hit footprint's).
  double pixel_lattice_sigma() const { return m_params->lattice_sigma * std::sqrt(2.0); }
  glm::dvec2 m_pixel_shift{0.0};
  glm::dvec3 m_pixel_offset_l{0.0};
  glm::dvec3 m_camera_l{0.0};  // the pixel-centre ray's origin minus the hit (local frame)
  float m_fixed_h_weight = 1.0f;
  // eval_linearized's query (h~ at its kernel's centre) with the base normal's slope there
  // subtracted.
  NdfQuery linearized_query(const NdfQuery& at_centre) const;
  // P̄ of the linearized query made from at_centre (h~ and its derivatives at the hit's or
  // the pixel footprint's centre), with the kernel pixel_query_kernel chooses.
  NdfResult linearized_ndf(const NdfQuery& at_centre) const;
  // The kernel of a linearized query q (linearized_query's): the hit's footprint, or the
  // pixel footprint, or, where the map's slope histogram predicts that q finds many of the
  // pixel footprint's lattice cells (GlintParams::highlight_cells), a denser lattice of the
  // same footprint built into *dense. A highlight of the
  // base surface (a small light mirrored by the flat metal between the scratches) spreads
  // over thousands of the footprint's texels, of which the lattice (1 cell in ~350) keeps a few
  // dozen, whose noise dominates such a highlight's error. The prediction uses g at the
  // centre, its spread over the footprint and the lobe's clamp radius against the whole
  // map's histogram — never the lattice's offset — so each lattice stays unbiased (the
  // density is chosen before its offset is drawn).
  const FootprintKernel& pixel_query_kernel(const NdfQuery& q, std::optional<FootprintKernel>* dense) const;
};

}  // namespace glint
