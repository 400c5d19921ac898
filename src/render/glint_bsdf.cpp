// src/render/glint_bsdf.cpp — the filtered glint BRDF at a shading point (docs/method.md §5).
#include <glint/render/glint_bsdf.h>

#include <glint/ndf/slope.h>
#include <glint/render/fresnel.h>
#include <glint/render/microfacet.h>

#include <algorithm>

namespace glint {

namespace {

Footprint make_footprint(const GlintParams& p, const SurfaceInteraction& si) {
  glm::dvec2 uv = glm::dvec2(si.uv) * p.tiling;
  uv -= glm::floor(uv);  // the map tiles: keep the centre in [0, 1)²
  return Footprint::from_differentials(uv, glm::dvec2(si.diff.duvdx) * p.tiling,
                                       glm::dvec2(si.diff.duvdy) * p.tiling, p.footprint_sigma);
}

// The pixel footprint of a first hit (see GlintBsdf's constructor): centred where the
// pixel-centre ray meets the hit's tangent plane (the hit's differentials are computed the
// same way, scene.cpp), with that ray's differentials and the filter's whole σ; none without
// a Gaussian filter or where the ray is parallel to the plane.
struct PixelFootprintGeometry {
  Footprint footprint;
  glm::dvec2 shift{0.0};  // its centre minus the hit's, map uv
  glm::vec3 dp{0.0f};     // the pixel centre's point minus the hit
};
std::optional<PixelFootprintGeometry> pixel_footprint_geometry(const GlintParams& params, const SurfaceInteraction& si,
                                                               const PixelSample* pixel) {
  if (!pixel || !(pixel->filter_sigma > 0.0f)) return std::nullopt;
  const RayDifferential& c = pixel->centre;
  glm::vec3 dp;
  glm::vec2 duv;
  if (!c.has_differentials || !tangent_plane_offset(c.ray.o, c.ray.d, si.p, si.ng, si.dpdu, si.dpdv, &dp, &duv))
    return std::nullopt;
  const SurfaceDifferentials sd = compute_surface_differentials(c, si.p + dp, si.ng, si.dpdu, si.dpdv);
  if (sd.duvdx == glm::vec2(0.0f) && sd.duvdy == glm::vec2(0.0f)) return std::nullopt;
  PixelFootprintGeometry g;
  g.shift = glm::dvec2(duv) * params.tiling;
  g.dp = dp;
  // Wrapped on its own (not the hit's wrapped uv plus the shift): every sample of the pixel
  // then names the same cells, and so the same lattice for the same uniforms.
  glm::dvec2 centre = glm::dvec2(si.uv) * params.tiling + g.shift;
  centre -= glm::floor(centre);
  const float s = pixel->filter_sigma;
  g.footprint = Footprint::from_differentials(centre, glm::dvec2(sd.duvdx) * params.tiling,
                                              glm::dvec2(sd.duvdy) * params.tiling, double(s),
                                              std::clamp(double(pixel->filter_radius / s), 3.0, 5.0));
  return g;
}

// The query fields fixed at a shading point: footprint, roughness, mode, curvature.
NdfQuery base_query(const GlintParams& p, const SurfaceInteraction& si, const Frame& frame) {
  NdfQuery q;
  q.footprint = make_footprint(p, si);
  q.alpha = p.alpha;
  q.mode = p.alpha.x > 0.0 || p.alpha.y > 0.0 ? p.mode : NdfMode::Smooth;
  // Eq. 23: the base normal's slope over the footprint, n~_s(t) ≈ (−dn_l.x, −dn_l.y) per
  // unit map uv (first order in the local frame at the centre).
  const double inv_tiling = 1.0 / p.tiling;
  const glm::dvec3 dndu = glm::dvec3(frame.to_local(si.dndu)) * inv_tiling;
  const glm::dvec3 dndv = glm::dvec3(frame.to_local(si.dndv)) * inv_tiling;
  q.dnormal_duv = glm::dmat2(-dndu.x, -dndu.y, -dndv.x, -dndv.y);
  return q;
}

// Solid-angle density of wi from a slope density P̄ at h (docs/method.md §5): slope area → solid
// angle of h, d(slope area) = dω_h / cos³θh; reflection: 1/(4|wo·h|).
float reflection_density(double slope_density, glm::vec3 wo_l, glm::vec3 h_l) {
  return static_cast<float>(slope_density /
                            (double(h_l.z) * h_l.z * h_l.z * 4.0 * std::abs(glm::dot(wo_l, h_l))));
}

// d(slope)/dh for slope(h) = (−hx/hz, −hy/hz).
glm::dvec2 slope_derivative(glm::dvec3 h, glm::dvec3 dh) {
  const double iz = 1.0 / h.z;
  return {-dh.x * iz + h.x * dh.z * iz * iz, -dh.y * iz + h.y * dh.z * iz * iz};
}

// d(unit direction from p towards `source`)/dp applied to dp: −(I − w wᵀ) dp / distance.
glm::dvec3 direction_change(glm::dvec3 w, double distance, glm::dvec3 dp) {
  return -(dp - w * glm::dot(w, dp)) / distance;
}

// GlintBsdf::choose: plain normal mapping where the narrowest light's solid angle exceeds this
// fraction of the lobe's 4π a_x a_y. The lobe is widened by the tree's bounds of the
// footprint's slopes, which overestimate their spread about twice per axis; a quarter of it
// put the cells of the brushed copper map on the right side (docs/results.md, "Glints at
// every footprint"): a 0.2 rad light at α = 0.02 and α = 0.1 plain, a 0.05 rad light at
// α = 0.02 and a 0.018 rad one at α = 0.005 … 0.1 with glints.
constexpr double kPlainLightToLobe = 0.25;

// The pixel footprint's denser lattices (pixel_query_kernel): a query predicted to find at
// least kDenseMinCells of its lattice's cells gets a lattice with GlintParams::
// highlight_cells of them predicted, of at most kDenseMaxCells cells in all.
constexpr double kDenseMinCells = 16.0;
constexpr double kDenseMaxCells = 16384.0;

}  // namespace

GlintBsdf::GlintBsdf(const GlintParams& params, const SurfaceInteraction& si, const Frame& frame,
                     glm::dvec2 lattice_u, const PixelSample* pixel)
    : m_params(&params), m_frame(frame), m_p(si.p),
      m_dpdu_l(glm::dvec3(frame.to_local(si.dpdu)) / params.tiling),
      m_dpdv_l(glm::dvec3(frame.to_local(si.dpdv)) / params.tiling),
      m_query(base_query(params, si, frame)),
      m_kernel(m_query.footprint, params.map->map().width(), params.map->map().height(),
               FootprintLattice{params.lattice_sigma, lattice_u, params.max_refinement}) {
  set_up_pixel_footprint(si, frame, lattice_u, pixel);
}

void GlintBsdf::proxy_lobe() const {
  const FootprintKernel& k = m_pixel_kernel ? *m_pixel_kernel : m_kernel;
  const glm::dmat2 c = k.covariance();
  // Cholesky factor of the texel-space covariance: points centre + L z.
  const double l00 = std::sqrt(c[0][0]), l10 = c[0][1] / l00, l11 = std::sqrt(std::max(c[1][1] - l10 * l10, 0.0));
  glm::dvec2 sum(0.0), sum2(0.0);
  constexpr int kGrid = 4;
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i) {
      const double zx = 1.5 * ((i + 0.5) / kGrid * 2.0 - 1.0), zy = 1.5 * ((j + 0.5) / kGrid * 2.0 - 1.0);
      const glm::dvec2 s = m_params->map->slope_at(k.centre() + glm::dvec2(l00 * zx, l10 * zx + l11 * zy));
      sum += s;
      sum2 += s * s;
    }
  constexpr double n = kGrid * kGrid;
  m_proxy_mean = sum / n;
  const glm::dvec2 var = glm::max(sum2 / n - m_proxy_mean * m_proxy_mean, glm::dvec2(0.0));
  // A flat smooth footprint: still a density.
  m_proxy_alpha = glm::max(glm::sqrt(m_params->alpha * m_params->alpha + 2.0 * var), glm::dvec2(1e-3));
  m_proxy_ready = true;
}

glm::dvec2 footprint_slope_half_range(const SlopeTree& tree, const FootprintKernel& k) {
  // The coarsest level at which the footprint's cells span at most 4 nodes per axis.
  const glm::i64vec2 lo = k.cell_lo(), hi = k.cell_hi();
  int level = SlopeTree::kLeafLevel;
  while (level < tree.top_level() && std::max(hi.x - lo.x, hi.y - lo.y) + 1 > (int64_t(4) << level)) ++level;
  const int64_t w = tree.level_width(level), h = tree.level_height(level);
  auto wrap = [](int64_t i, int64_t n) { return ((i % n) + n) % n; };
  SlopeBox box{std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
               -std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  const int64_t x0 = lo.x >> level, x1 = hi.x >> level, y0 = lo.y >> level, y1 = hi.y >> level;
  for (int64_t y = y0; y <= y1 && y - y0 < h; ++y)
    for (int64_t x = x0; x <= x1 && x - x0 < w; ++x) {
      const SlopeBox& b = tree.node(level, int(wrap(x, w)), int(wrap(y, h)));
      box = {std::min(box.lo_x, b.lo_x), std::min(box.lo_y, b.lo_y), std::max(box.hi_x, b.hi_x),
             std::max(box.hi_y, b.hi_y)};
    }
  return 0.5 * glm::dvec2(double(box.hi_x) - box.lo_x, double(box.hi_y) - box.lo_y);
}

GlintBsdf::Choice GlintBsdf::choose(const GlintParams& params, const SurfaceInteraction& si,
                                    const PixelSample* pixel) {
  const std::optional<PixelFootprintGeometry> g = pixel_footprint_geometry(params, si, pixel);
  Choice c;
  c.per_pixel = g.has_value();
  // The footprint that filters the light, unsubsampled (its cells' range and its clamp).
  const FootprintKernel k(g ? g->footprint : make_footprint(params, si), params.map->map().width(),
                          params.map->map().height(), FootprintLattice{0.0, glm::dvec2(0.5), params.max_refinement});
  if (k.was_clamped()) {
    c.how = Estimator::BelowATexel;
    return c;
  }
  const LightExtents* lights = params.lights.get();
  if (!lights) return c;
  // The lobe's widest extent: α widened by the half range of the footprint's slopes (the
  // tree's bounds: conservative, so a footprint with a few steep texels keeps the glints).
  const glm::dvec2 r = footprint_slope_half_range(params.map->tree(), k);
  // The 95% clamp radius covers the footprint's slopes: a query integrates every triangle,
  // and the filtered NDF is about as smooth as the lobe, which plain normal mapping samples
  // with little noise.
  if (kClampRadius95 * params.alpha.x >= r.x && kClampRadius95 * params.alpha.y >= r.y) {
    c.how = Estimator::LobeCoversSlopes;
    return c;
  }
  if (lights->has_delta) return c;
  const glm::dvec2 a = glm::sqrt(params.alpha * params.alpha + r * r);
  if (lights->min_solid_angle(si.p + (g ? g->dp : glm::vec3(0.0f))) > kPlainLightToLobe * 4.0 * kPi * a.x * a.y)
    c.how = Estimator::LightsTooWide;
  return c;
}

void GlintBsdf::set_up_pixel_footprint(const SurfaceInteraction& si, const Frame& frame, glm::dvec2 lattice_u,
                                       const PixelSample* pixel) {
  if (!pixel || !(pixel->filter_sigma > 0.0f)) return;
  // docs/method.md §8: w(x) = K_{σ/√2}(x) / K_σ(x) for what the hit's own footprint filters.
  const float s = pixel->filter_sigma;
  m_fixed_h_weight = 2.0f * std::exp(-glm::dot(pixel->offset, pixel->offset) / (2.0f * s * s));
  const std::optional<PixelFootprintGeometry> g = pixel_footprint_geometry(*m_params, si, pixel);
  if (!g) return;
  m_pixel_kernel.emplace(g->footprint, m_params->map->map().width(), m_params->map->map().height(),
                         FootprintLattice{pixel_lattice_sigma(), lattice_u, m_params->max_refinement});
  m_pixel_footprint = g->footprint;
  m_lattice_u = lattice_u;
  m_pixel_shift = g->shift;
  m_pixel_offset_l = glm::dvec3(frame.to_local(g->dp));
  m_camera_l = glm::dvec3(frame.to_local(pixel->centre.ray.o - si.p));
}

NdfQuery GlintBsdf::linearized_query(const NdfQuery& at_centre) const {
  if (!m_pixel_kernel) return at_centre;
  // g(t) = h~(t) − n~_s(t) (Eq. 23–24), with h~ taken at the pixel centre and the base
  // normal's slope n~_s, linear and 0 at the hit, equal to its derivative times the shift.
  NdfQuery q = at_centre;
  q.half_slope -= q.dnormal_duv * m_pixel_shift;
  return q;
}

NdfResult GlintBsdf::linearized_ndf(const NdfQuery& at_centre) const {
  const NdfQuery q = linearized_query(at_centre);
  std::optional<FootprintKernel> dense;
  return evaluate_ndf(m_params->map->tree(), pixel_query_kernel(q, &dense), q);
}

const FootprintKernel& GlintBsdf::pixel_query_kernel(const NdfQuery& q,
                                                      std::optional<FootprintKernel>* dense) const {
  if (!m_pixel_kernel) return m_kernel;
  const FootprintKernel& k = *m_pixel_kernel;
  if (!(m_params->highlight_cells > 0.0)) return k;
  const NormalMap& map = m_params->map->map();
  // g(t) = h~ − n~_s over the footprint: its spread, the standard deviation per axis under
  // the Gaussian kernel, widens the lobe's clamp box by 2σ.
  const glm::dmat2 a = texel_gradient(q, map.width(), map.height());
  const glm::dmat2 var = a * k.covariance() * glm::transpose(a);
  const glm::dvec2 half = clamp_radius(q.mode) * q.alpha + 2.0 * glm::sqrt(glm::dvec2(var[0][0], var[1][1]));
  const double fraction = m_params->map->histogram().mass(q.half_slope - half, q.half_slope + half);
  // Cells of the lattice inside the truncation ellipse, and how many g is predicted to find.
  const double stride_cells = double(k.stride().x * k.stride().y);
  const double cells = kPi * sqr(k.truncation()) * std::sqrt(glm::determinant(k.covariance())) / stride_cells;
  const double found = cells * fraction;
  if (!(found >= kDenseMinCells)) return k;
  const double denser = std::min(m_params->highlight_cells / found, kDenseMaxCells / cells);
  if (!(denser >= 2.0)) return k;
  // Strides scale as 1/c per axis: c √denser divides the cells per lattice point by denser.
  dense->emplace(m_pixel_footprint, map.width(), map.height(),
                 FootprintLattice{pixel_lattice_sigma() * std::sqrt(denser), m_lattice_u, m_params->max_refinement});
  return **dense;
}

GlintBsdf::LinearizationPoint GlintBsdf::linearization_point(glm::vec3 wo, glm::vec3 wi,
                                                             const DirectionSource& wo_source,
                                                             const DirectionSource& wi_source,
                                                             glm::dvec3 shift_l) const {
  LinearizationPoint lp;
  const glm::dvec3 offset = m_pixel_offset_l + shift_l;  // m_pixel_offset_l: 0 without a pixel footprint
  auto aim = [&](glm::vec3 w, const DirectionSource& src, double* distance) {
    if (src.at_infinity) return m_frame.to_local(w);
    const glm::dvec3 d = glm::dvec3(m_frame.to_local(src.point - m_p)) - offset;
    *distance = glm::length(d);
    return *distance > 0.0 ? glm::vec3(d / *distance) : m_frame.to_local(w);
  };
  lp.wo_l = aim(wo, wo_source, &lp.dist_o);
  lp.wi_l = aim(wi, wi_source, &lp.dist_i);
  return lp;
}

glm::vec3 GlintBsdf::fresnel_masking(glm::vec3 wo_l, glm::vec3 wi_l, float cos_oh) const {
  return fresnel_conductor(cos_oh, m_params->eta, m_params->k) * static_cast<float>(masking(wo_l, wi_l));
}

glm::vec3 GlintBsdf::prefactor_where_found(const NdfResult& r, glm::vec3 wo, glm::vec3 wi,
                                           const DirectionSource& wo_source,
                                           const DirectionSource& wi_source,
                                           const LinearizationPoint& centre, glm::vec3 h_centre) const {
  const NormalMap& map = m_params->map->map();
  const glm::dvec2 duv = r.offset / glm::dvec2(map.width(), map.height());
  const glm::dvec3 dp = m_dpdu_l * duv.x + m_dpdv_l * duv.y;
  const LinearizationPoint at = linearization_point(wo, wi, wo_source, wi_source, dp);
  const glm::vec3 sum = at.wo_l + at.wi_l;
  const glm::vec3 wi_hit = m_frame.to_local(wi);
  if (!(at.wo_l.z > 0.0f && at.wi_l.z > 0.0f && sum.z > 0.0f && wi_hit.z > 0.0f))
    return prefactor(centre.wo_l, centre.wi_l, h_centre);
  float ratio = at.wi_l.z / wi_hit.z;
  if (!wi_source.at_infinity && at.dist_i > 0.0) {
    const glm::dvec3 to_light = glm::dvec3(wi_source.point - m_p);
    ratio *= static_cast<float>(glm::dot(to_light, to_light) / (at.dist_i * at.dist_i));
  }
  return prefactor(at.wo_l, at.wi_l, glm::normalize(sum)) * ratio;
}

glm::vec3 GlintBsdf::prefactor(glm::vec3 wo_l, glm::vec3 wi_l, glm::vec3 h_l) const {
  const float c2 = h_l.z * h_l.z;
  return fresnel_masking(wo_l, wi_l, glm::dot(wo_l, h_l)) / (4.0f * wo_l.z * wi_l.z * c2 * c2);
}

std::optional<DielectricHalf> GlintBsdf::half_vector(glm::dvec3 o, glm::dvec3 i) const {
  if (m_params->is_dielectric()) return dielectric_half(o, i, m_params->dielectric_eta);
  // The conductor's (wo + wi)/|wo + wi|, both above the surface (sign = etap = 1, reflect).
  if (o.z <= 0.0 || i.z <= 0.0) return std::nullopt;
  DielectricHalf hv;
  hv.len = glm::length(o + i);
  if (!(hv.len > 1e-12)) return std::nullopt;
  hv.h = (o + i) / hv.len;
  if (hv.h.z <= 0.0) return std::nullopt;
  return hv;
}

std::optional<GlintBsdf::LinearizedHalf> GlintBsdf::linearized_half(const LinearizationPoint& lp) const {
  const glm::dvec3 o(lp.wo_l), i(lp.wi_l);
  const std::optional<DielectricHalf> hv = half_vector(o, i);
  if (!hv) return std::nullopt;
  LinearizedHalf lh;
  lh.half = *hv;
  lh.query = m_query;
  // h = sign (wo + etap wi)/|wo + etap wi| (the conductor: sign = etap = 1), so Eq. 24 reads
  // ∂h = sign (I − h hᵀ)(∂wo + etap ∂wi)/|wo + etap wi|, with ∂w/∂p from each source point.
  const glm::dvec3 h = hv->h;
  auto dhalf = [&](glm::dvec3 dp) {
    glm::dvec3 dsum(0.0);
    if (lp.dist_o > 0.0) dsum += direction_change(o, lp.dist_o, dp);
    if (lp.dist_i > 0.0) dsum += double(hv->etap) * direction_change(i, lp.dist_i, dp);
    const glm::dvec3 dh = hv->sign * (dsum - h * glm::dot(h, dsum)) / hv->len;
    return slope_derivative(h, dh);
  };
  lh.query.half_slope = normal_to_slope(h);
  lh.query.dhalf_duv = glm::dmat2(dhalf(m_dpdu_l), dhalf(m_dpdv_l));
  return lh;
}

GlintEval GlintBsdf::eval_linearized(glm::vec3 wo, glm::vec3 wi, const DirectionSource& wo_source,
                                     const DirectionSource& wi_source, glm::dvec3 residual_u) const {
  const LinearizationPoint lp = linearization_point(wo, wi, wo_source, wi_source);
  if (m_params->is_dielectric()) return eval_linearized_dielectric(lp, residual_u);
  const std::optional<LinearizedHalf> lh = linearized_half(lp);
  if (!lh) return {};
  NdfQuery q = lh->query;
  q.residual_u = residual_u;
  const NdfResult r = linearized_ndf(q);
  if (!(r.value > 0.0)) return {};  // most smooth queries of a sparse map find nothing
  const glm::vec3 pre = prefactor_where_found(r, wo, wi, wo_source, wi_source, lp, glm::vec3(lh->half.h));
  return {pre * static_cast<float>(r.value), pre * static_cast<float>(r.deterministic)};
}

std::optional<GlintBsdf::WholeLight> GlintBsdf::sphere_light_region(glm::vec3 wo, const DirectionSource& wo_source,
                                                                    glm::vec3 centre, float radius) const {
  const glm::vec3 to_centre = centre - m_p;
  const float d = glm::length(to_centre);
  if (!(d > radius) || !(radius > 0.0f)) return std::nullopt;
  const double sin_max = double(radius) / double(d);
  if (sin_max > kMaxWholeLightSin) return std::nullopt;
  // The cone's directions through the disc c + (x a + y b), x² + y² ≤ 1, perpendicular to
  // the axis, of radius d tan θ.
  const glm::vec3 axis = to_centre / d;
  const glm::vec3 e1 = glm::normalize(std::abs(axis.x) < 0.9f ? glm::cross(axis, glm::vec3(1, 0, 0))
                                                               : glm::cross(axis, glm::vec3(0, 1, 0)));
  const glm::vec3 e2 = glm::cross(axis, e1);
  const float r = static_cast<float>(double(d) * sin_max / std::sqrt(1.0 - sin_max * sin_max));
  return light_region(wo, wo_source, centre, e1 * r, e2 * r, false);
}

std::optional<GlintBsdf::WholeLight> GlintBsdf::parallelogram_light_region(glm::vec3 wo,
                                                                          const DirectionSource& wo_source,
                                                                          glm::vec3 centre, glm::vec3 a, glm::vec3 b,
                                                                          glm::vec3 normal) const {
  const glm::vec3 to_centre = centre - m_p;
  const float d = glm::length(to_centre);
  // Seen from its emitting side, and no wider than the cones taken whole.
  if (!(glm::dot(m_p - centre, normal) > 0.0f)) return std::nullopt;
  if (!(std::max(glm::length(a), glm::length(b)) <= kMaxWholeLightSin * d)) return std::nullopt;
  return light_region(wo, wo_source, centre, a, b, true);
}

std::optional<GlintBsdf::WholeLight> GlintBsdf::light_region(glm::vec3 wo, const DirectionSource& wo_source,
                                                             glm::vec3 centre, glm::vec3 a, glm::vec3 b,
                                                             bool square) const {
  const LinearizationPoint lp = linearization_point(wo, glm::normalize(centre - m_p), wo_source,
                                                    DirectionSource{centre, false});
  std::optional<LinearizedHalf> lh = linearized_half(lp);
  if (!lh) return std::nullopt;
  // The light's points c + x a + y b over the unit disc or square, and their half-vector
  // slopes. Disc (a sphere): to second order the ellipse {c~ + x M_a + y M_b}, fitted through
  // the points (±1, 0) and (0, ±1) (their mean gives the centre c~, which the quadratic terms
  // move off the axis's slope h~_c; their halves the columns M_a, M_b), then mapped to the
  // unit disc by L = (M_a M_b)⁻¹. Square (a parallelogram): the octagon of the slopes of its
  // corners and side midpoints (quad_light_region).
  const glm::dvec3 o(lp.wo_l);
  auto half_slope = [&](double x, double y, glm::dvec2* out) {
    const glm::vec3 point = centre + static_cast<float>(x) * a + static_cast<float>(y) * b;
    const glm::dvec3 w(linearization_point(wo, glm::normalize(point - m_p), wo_source, DirectionSource{point, false}).wi_l);
    const std::optional<DielectricHalf> hv = half_vector(o, w);
    if (!hv || hv->reflect != lh->half.reflect) return false;
    *out = normal_to_slope(hv->h);
    return true;
  };
  glm::dvec2 a1, b1, a2, b2;
  if (!half_slope(1, 0, &a1) || !half_slope(-1, 0, &b1) || !half_slope(0, 1, &a2) || !half_slope(0, -1, &b2))
    return std::nullopt;
  const glm::dmat2 region(0.5 * (a1 - b1), 0.5 * (a2 - b2));
  const double det = glm::determinant(region);
  if (!(std::abs(det) > 1e-14)) return std::nullopt;
  const double size = std::sqrt(std::abs(det));
  if (square) return quad_light_region(lp, *lh, half_slope, a1, b1, a2, b2, size);
  const glm::dvec2 centre_shift = 0.25 * (a1 + b1 + a2 + b2) - lh->query.half_slope;
  // The fit only where it holds: the rim's diagonal points must lie within 3% of the
  // region's size of it (near grazing half vectors, or refraction close to its limit, they
  // do not; there the point estimate takes over).
  for (const glm::dvec2 diagonal : {glm::dvec2(1, 1), glm::dvec2(1, -1), glm::dvec2(-1, 1), glm::dvec2(-1, -1)}) {
    const glm::dvec2 unit = diagonal / std::sqrt(2.0);
    glm::dvec2 exact;
    if (!half_slope(unit.x, unit.y, &exact)) return std::nullopt;
    const glm::dvec2 fitted = lh->query.half_slope + centre_shift + region * unit;
    if (!(glm::length(exact - fitted) <= 0.03 * size)) return std::nullopt;
  }
  // The ellipse's shorter semi-axis (the smaller singular value of (M_a M_b)): a rough lobe
  // must be a few times narrower (eval_whole_light moves the region by one lobe sample,
  // whose noise grows with α over the region's size).
  const glm::dmat2 mtm = glm::transpose(region) * region;
  const double tr = mtm[0][0] + mtm[1][1], d2 = glm::determinant(mtm);
  if (!lobe_fits(std::sqrt(std::max(0.0, 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4.0 * d2)))))))
    return std::nullopt;
  WholeLight whole;
  whole.query = lh->query;
  whole.query.alpha = glm::dvec2(0.0);
  whole.query.mode = NdfMode::Smooth;
  whole.query.light_ellipse = glm::inverse(region);
  whole.query.half_slope += centre_shift;
  whole.pass = whole_light_pass(lp, *lh);
  return whole;
}

template <class HalfSlope>
std::optional<GlintBsdf::WholeLight> GlintBsdf::quad_light_region(const LinearizationPoint& lp,
                                                                  const LinearizedHalf& lh, HalfSlope&& half_slope,
                                                                  glm::dvec2 right, glm::dvec2 left, glm::dvec2 top,
                                                                  glm::dvec2 bottom, double size) const {
  // The square's sides map to curves: the region is the octagon of the images of its
  // corners and side midpoints, in order around it, star-shaped about the centre's image,
  // each of its edges passing within 3% of the region's size of the image of its own
  // midpoint (else the point estimate takes over).
  constexpr int n = 8;
  static_assert(n <= NdfQuery::kMaxLightPolygon);
  const glm::dvec2 at[n] = {{-1, -1}, {0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}};
  glm::dvec2 vertex[n];
  for (int k = 0; k < n; ++k) {
    if (at[k] == glm::dvec2(0, -1)) vertex[k] = bottom;
    else if (at[k] == glm::dvec2(1, 0)) vertex[k] = right;
    else if (at[k] == glm::dvec2(0, 1)) vertex[k] = top;
    else if (at[k] == glm::dvec2(-1, 0)) vertex[k] = left;
    else if (!half_slope(at[k].x, at[k].y, &vertex[k])) return std::nullopt;
  }
  const glm::dvec2 centre_slope = lh.query.half_slope;
  double turn = 0.0;
  for (int k = 0; k < n; ++k) {
    const glm::dvec2 p = vertex[k], q = vertex[(k + 1) % n];
    const glm::dvec2 mid_at = 0.5 * (at[k] + at[(k + 1) % n]);
    glm::dvec2 mid;
    if (!half_slope(mid_at.x, mid_at.y, &mid)) return std::nullopt;
    if (!(glm::length(mid - 0.5 * (p + q)) <= 0.03 * size)) return std::nullopt;
    const glm::dvec2 u = p - centre_slope, v = q - centre_slope;
    const double cross = u.x * v.y - u.y * v.x;
    if (cross == 0.0 || (turn != 0.0 && cross * turn < 0.0)) return std::nullopt;  // not star-shaped
    turn = cross;
  }
  // The inner radius: the smaller of the half distances between opposite sides' midpoints.
  if (!lobe_fits(0.5 * std::min(glm::length(right - left), glm::length(top - bottom)))) return std::nullopt;
  WholeLight whole;
  whole.query = lh.query;
  whole.query.alpha = glm::dvec2(0.0);
  whole.query.mode = NdfMode::Smooth;
  whole.query.light_polygon_count = n;
  for (int k = 0; k < n; ++k) whole.query.light_polygon[k] = lh.query.half_slope - vertex[k];
  whole.pass = whole_light_pass(lp, lh);
  return whole;
}

bool GlintBsdf::lobe_fits(double inner_radius) const {
  return kWholeLightLobeRatio * std::max(m_params->alpha.x, m_params->alpha.y) <= inner_radius;
}

glm::vec3 GlintBsdf::whole_light_pass(const LinearizationPoint& lp, const LinearizedHalf& lh) const {
  // What a covered point passes on of the light's radiance: BSDF sampling's weight at the
  // half vector towards the light's centre, G |wo·h| / (|cos θo| cos θh), times the Fresnel
  // term (reflection) or its complement and the radiance factor 1/etap² (refraction).
  const glm::dvec3 o(lp.wo_l), h = lh.half.h;
  const double wo_h = glm::dot(o, h);
  const double weight = masking(lp.wo_l, lp.wi_l) * std::abs(wo_h) / (std::abs(o.z) * h.z);
  if (m_params->is_dielectric()) {
    const double F = fresnel_dielectric(static_cast<float>(wo_h), m_params->dielectric_eta);
    return glm::vec3(static_cast<float>(lh.half.reflect ? F * weight : (1.0 - F) * weight / sqr(double(lh.half.etap))));
  }
  return fresnel_conductor(static_cast<float>(wo_h), m_params->eta, m_params->k) * static_cast<float>(weight);
}

GlintEval GlintBsdf::eval_whole_light(const WholeLight& whole, glm::dvec2 lobe_u) const {
  NdfQuery q = whole.query;
  // A rough map: a microfacet of slope n~ + s, s ~ P (the translated lobe), reaches the
  // light when h~ − s − n~ lies in its region: with one s for the whole query, the fraction
  // is unbiased for the rough one (E_s of the smooth fraction of the moved region).
  if (m_params->alpha.x > 0.0 && m_params->alpha.y > 0.0) q.half_slope -= sample_ggx_slope(lobe_u, m_params->alpha);
  const NdfResult r = linearized_ndf(q);
  return GlintEval{whole.pass * static_cast<float>(r.value), whole.pass * static_cast<float>(r.deterministic)};
}

GlintEval GlintBsdf::eval(glm::vec3 wo, glm::vec3 wi, glm::dvec3 residual_u) const {
  const glm::vec3 wo_l = m_frame.to_local(wo), wi_l = m_frame.to_local(wi);
  if (m_params->is_dielectric()) return eval_dielectric(wo_l, wi_l, residual_u);
  if (wo_l.z <= 0.0f || wi_l.z <= 0.0f) return {};
  const glm::vec3 h = glm::normalize(wo_l + wi_l);
  if (!(h.z > 0.0f)) return {};
  NdfQuery q = m_query;
  q.residual_u = residual_u;
  const NdfResult r = pdf_microfacet_slope(m_params->map->tree(), m_kernel, q,
                                           normal_to_slope(glm::dvec3(h)));
  const glm::vec3 pre = prefactor(wo_l, wi_l, h);
  return {pre * static_cast<float>(r.value), pre * static_cast<float>(r.deterministic),
          reflection_density(r.deterministic, wo_l, h)};
}

float GlintBsdf::pdf_mis(glm::vec3 wo, glm::vec3 wi) const {
  const glm::vec3 wo_l = m_frame.to_local(wo), wi_l = m_frame.to_local(wi);
  if (m_params->is_dielectric()) return eval_dielectric(wo_l, wi_l, m_query.residual_u).pdf_mis;
  if (wo_l.z <= 0.0f || wi_l.z <= 0.0f) return 0.0f;
  const glm::vec3 h = glm::normalize(wo_l + wi_l);
  if (!(h.z > 0.0f)) return 0.0f;
  const NdfResult r = pdf_microfacet_slope(m_params->map->tree(), m_kernel, m_query,
                                           normal_to_slope(glm::dvec3(h)));
  return reflection_density(r.deterministic, wo_l, h);
}

float GlintBsdf::pdf_mis_proxy(glm::vec3 wo, glm::vec3 wi) const {
  if (!m_proxy_ready) proxy_lobe();
  const glm::vec3 wo_l = m_frame.to_local(wo), wi_l = m_frame.to_local(wi);
  if (m_params->is_dielectric()) {
    const auto d = dielectric_at(wo_l, wi_l);
    if (!d) return 0.0f;
    const glm::dvec3 h = d->half.h;
    return static_cast<float>(pdf_ggx_slope(normal_to_slope(h) - m_proxy_mean, m_proxy_alpha) / (h.z * h.z * h.z) *
                              d->terms.jacobian);
  }
  if (wo_l.z <= 0.0f || wi_l.z <= 0.0f) return 0.0f;
  const glm::vec3 h = glm::normalize(wo_l + wi_l);
  if (!(h.z > 0.0f)) return 0.0f;
  return reflection_density(pdf_ggx_slope(normal_to_slope(glm::dvec3(h)) - m_proxy_mean, m_proxy_alpha), wo_l, h);
}

std::optional<BsdfSample> GlintBsdf::sample(glm::vec3 wo, const double u[5], double u_lobe) const {
  const glm::vec3 wo_l = m_frame.to_local(wo);
  if (m_params->is_dielectric()) return sample_dielectric(wo_l, u, u_lobe);
  if (samples_pixel()) return sample_pixel(u);
  if (wo_l.z <= 0.0f) return std::nullopt;
  return reflect_sample(wo_l, sample_microfacet_slope(m_params->map->tree(), m_kernel, m_query, u));
}

std::optional<BsdfSample> GlintBsdf::reflect_sample(glm::vec3 wo_l, glm::dvec2 m_slope) const {
  const glm::vec3 m = glm::vec3(slope_to_normal(m_slope));
  const float wo_m = glm::dot(wo_l, m);
  if (!(wo_m > 0.0f)) return std::nullopt;
  const glm::vec3 wi_l = reflect_dir(wo_l, m);
  if (!(wi_l.z > 0.0f)) return std::nullopt;
  BsdfSample s;
  s.wi = m_frame.to_world(wi_l);
  // f cos θi / pdf = F G |wo·m| / (cos θo cos θm): P̄ cancels between f and the marginal pdf.
  s.pdf = 1.0f;
  s.has_density = false;
  s.f = fresnel_masking(wo_l, wi_l, wo_m) * (wo_m / (wo_l.z * m.z * wi_l.z));
  return s;
}

std::optional<BsdfSample> GlintBsdf::sample_pixel(const double u[5]) const {
  // t ~ W of the pixel footprint, the lobe at the map's slope there plus the base normal's
  // (its curvature taken from the hit, as linearized_query does: shifted to the pixel centre).
  glm::dvec2 texel;
  const FootprintKernel& kernel = *m_pixel_kernel;
  const glm::dvec2 m_slope = sample_microfacet_slope(m_params->map->tree(), kernel, m_query, u, &texel) +
                             m_query.dnormal_duv * m_pixel_shift;
  // The point of the tangent plane at t and the view from the camera there: the same
  // first-order surface as the linearized evaluation's, without its linearized h~.
  const NormalMap& map = m_params->map->map();
  const glm::dvec2 duv = (texel - kernel.centre()) / glm::dvec2(map.width(), map.height());
  const glm::dvec3 p_l = m_pixel_offset_l + m_dpdu_l * duv.x + m_dpdv_l * duv.y;
  const glm::vec3 wo_l = glm::vec3(glm::normalize(m_camera_l - p_l));
  if (wo_l.z <= 0.0f) return std::nullopt;
  std::optional<BsdfSample> s = reflect_sample(wo_l, m_slope);
  if (s) s->origin_offset = m_frame.to_world(glm::vec3(p_l));
  return s;
}

// ---- Dielectric base -------------------------------------------------------------------------
// The conductor's structure with the generalized half vector (Walter et al. 2007 Eq. 16) and
// the terms of dielectric_terms (slope_lobe.h): f = D(h) · value with D = P̄/cos⁴θh, and the
// fixed-h density P̄_det/cos³θh · jacobian (docs/method.md §7).

double GlintBsdf::masking(glm::vec3 wo_l, glm::vec3 wi_l) const {
  if (m_query.mode == NdfMode::Smooth) return 1.0;
  const GgxDistribution ggx(static_cast<float>(m_params->alpha.x), static_cast<float>(m_params->alpha.y));
  return ggx.G(wo_l, wi_l);
}

std::optional<GlintBsdf::DielectricAt> GlintBsdf::dielectric_at(glm::vec3 wo_l, glm::vec3 wi_l) const {
  const float eta = m_params->dielectric_eta;
  const glm::dvec3 o(wo_l), i(wi_l);
  const auto hv = dielectric_half(o, i, eta);
  if (!hv) return std::nullopt;
  return DielectricAt{*hv, dielectric_terms(*hv, o, i, eta, masking(wo_l, wi_l))};
}

GlintEval GlintBsdf::eval_linearized_dielectric(const LinearizationPoint& lp, glm::dvec3 residual_u) const {
  const std::optional<LinearizedHalf> lh = linearized_half(lp);
  if (!lh) return {};
  NdfQuery q = lh->query;
  q.residual_u = residual_u;
  const NdfResult r = linearized_ndf(q);
  const DielectricTerms terms = dielectric_terms(lh->half, glm::dvec3(lp.wo_l), glm::dvec3(lp.wi_l),
                                                 m_params->dielectric_eta, masking(lp.wo_l, lp.wi_l));
  const glm::dvec3 h = lh->half.h;
  const double c2 = h.z * h.z, pre = terms.value / (c2 * c2);
  return {glm::vec3(static_cast<float>(pre * r.value)), glm::vec3(static_cast<float>(pre * r.deterministic))};
}

GlintEval GlintBsdf::eval_dielectric(glm::vec3 wo_l, glm::vec3 wi_l, glm::dvec3 residual_u) const {
  const auto d = dielectric_at(wo_l, wi_l);
  if (!d) return {};
  const glm::dvec3 h = d->half.h;
  const DielectricTerms& t = d->terms;
  NdfQuery q = m_query;
  q.residual_u = residual_u;
  const NdfResult r = pdf_microfacet_slope(m_params->map->tree(), m_kernel, q, normal_to_slope(h));
  const double c2 = h.z * h.z, pre = t.value / (c2 * c2);
  return {glm::vec3(static_cast<float>(pre * r.value)), glm::vec3(static_cast<float>(pre * r.deterministic)),
          static_cast<float>(r.deterministic / (c2 * h.z) * t.jacobian)};
}

std::optional<BsdfSample> GlintBsdf::sample_dielectric(glm::vec3 wo_l, const double u[5],
                                                       double u_lobe) const {
  if (wo_l.z == 0.0f) return std::nullopt;
  const float eta = m_params->dielectric_eta;
  const glm::dvec3 m = slope_to_normal(sample_microfacet_slope(m_params->map->tree(), m_kernel, m_query, u));
  const glm::dvec3 o(wo_l);
  const double wo_m = glm::dot(o, m);
  if (!(wo_m * o.z > 0.0)) return std::nullopt;  // m seen from behind
  const double F = fresnel_dielectric(static_cast<float>(wo_m), eta);
  BsdfSample s;
  glm::dvec3 i;
  double etap = 1.0;
  if (u_lobe < F) {
    i = 2.0 * wo_m * m - o;
    if (!(i.z * o.z > 0.0)) return std::nullopt;
  } else {
    float etap_f = 1.0f;
    const auto t = refract_dir(wo_l, glm::vec3(m), eta, &etap_f);
    if (!t) return std::nullopt;
    i = glm::dvec3(*t);
    if (!(i.z * o.z < 0.0)) return std::nullopt;
    etap = etap_f;
    s.is_transmission = true;
    s.eta = etap_f;
  }
  const glm::vec3 wi_l = glm::vec3(glm::normalize(i));
  if (!(wi_l.z * wo_l.z != 0.0f) || (wi_l.z * wo_l.z < 0.0f) != s.is_transmission) return std::nullopt;
  s.wi = m_frame.to_world(wi_l);
  // f |cos θi| / pdf = G |wo·m| / (|cos θo| cos θm) / etap²: P̄ and the lobe choice (F or 1 − F)
  // cancel between f and the marginal density (Walter et al. 2007 Eq. 41 with D-sampling).
  s.pdf = 1.0f;
  s.has_density = false;
  s.f = glm::vec3(static_cast<float>(masking(wo_l, wi_l) * std::abs(wo_m) /
                                     (std::abs(o.z) * m.z * std::abs(double(wi_l.z)) * etap * etap)));
  return s;
}

}  // namespace glint
