// src/transport/caustic_nee.cpp — the caustic estimator at a receiver point (Eq. 17 with
// the stochastic pruning of Eq. 18), caustic_nee.h.
#include <glint/transport/caustic_nee.h>

#include <glint/snee/caustic_light.h>

#include <cmath>

namespace glint {
namespace {

// The piece chosen by weighted reservoir sampling (one pass, no storage): each candidate
// replaces the kept one with probability w / W, W the running sum, so the kept one was
// chosen with probability w / W_total.
struct ChosenPiece {
  CasterTriangle piece;
  uint32_t caster = 0;
  bool refract = false;
  bool whole = false;   // a rough caster triangle chosen by its proxy: its piece still to choose
  float reach = 1.0f;   // Q
  double weight = 0.0;  // ĉ / Q as used for the choice
};

// The caster end of a path from p_v along unit wv, at distance r_v: the surface point of
// caster triangle c at parent barycentrics `bary`, as the path tracer's hit there makes it.
SurfaceInteraction caster_interaction(const Scene& scene, const CasterSet& casters, uint32_t c, glm::vec2 bary,
                                      glm::vec3 p_v, glm::vec3 wv, float r_v) {
  Hit hit;
  hit.mesh_id = casters.mesh_of(c);
  hit.prim_id = casters.prim_of(c);
  hit.t = r_v;
  hit.u = bary.x;
  hit.v = bary.y;
  RayDifferential rd;
  rd.ray.o = p_v;
  rd.ray.d = wv;
  return scene.interaction(rd, hit);
}

// Whether the segment from the receiver point (geometric normal ng) along unit wv to the caster
// point r_v away is unblocked (one shadow ray, counted in *rays).
bool caster_visible(const Scene& scene, glm::vec3 p_v, glm::vec3 ng, glm::vec3 wv, float r_v, uint64_t* rays) {
  Ray to_caster;
  to_caster.o = offset_ray_origin(p_v, ng, wv);
  to_caster.d = wv;
  to_caster.tmax = r_v * (1.0f - 1e-4f);
  ++*rays;
  return !scene.occluded(to_caster);
}

// Caster sampling (snee/caustic_mis.h) at p_v for the area light of cl: one smooth candidate
// triangle chosen ∝ its solid angle, a uniform point p_s in it, the caster's specular bounce
// along the candidate's lobe, the light hit; weighted by the balance heuristic against caustic
// NEE and BSDF sampling. Its density in ω_v is (Ω_i/Ω) r_v² / (A_i |cos θ_s|). *omega gets Ω,
// the candidates' solid angle, which the other techniques' weights need too.
glm::vec3 caster_sampled_radiance(const Scene& scene, const CausticMap& map, const CausticLight& cl,
                                  const AreaLight& light, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                                  PathSampler& sampler, uint64_t* rays, double* omega) {
  const glm::vec3 p_v = si.p;
  uint32_t caster = 0;
  bool refract = false, chosen = false;
  double seen = 0.0;
  *omega = map.for_each_caster_sampling_candidate(cl, p_v, [&](uint32_t c, bool r, double o) {
    seen += o;
    if (double(sampler.next1d()) * seen < o) {
      caster = c;
      refract = r;
      chosen = true;
    }
  });
  const glm::vec2 u = sampler.next2d();
  if (!chosen) return glm::vec3(0.0f);
  const CasterSet& casters = map.casters();
  const CasterTriangle& tri = casters.triangle(caster);
  const glm::vec2 b = sample_uniform_triangle(u);
  const glm::vec3 p_s = (1.0f - b.x - b.y) * tri.p[0] + b.x * tri.p[1] + b.y * tri.p[2];
  glm::vec3 wv = p_s - p_v;
  const float r_v = glm::length(wv);
  if (!(r_v > 0.0f)) return glm::vec3(0.0f);
  wv /= r_v;
  // Its density in ω_v, which the weights take too.
  const double pdf = caster_sampling_pdf(tri, p_v, p_s, *omega);
  const glm::vec3 f_v = bsdf.eval(si.wo, wv) * std::abs(glm::dot(wv, bsdf.frame.n));
  if (!(pdf > 0.0) || !(f_v.x > 0.0f || f_v.y > 0.0f || f_v.z > 0.0f)) return glm::vec3(0.0f);
  // The caster's BSDF at p_s, as the path tracer shades it, along the candidate's lobe: its
  // throughput f |cos θ| (the lobe is chosen, not sampled).
  const glm::vec2 bary = (1.0f - b.x - b.y) * tri.bary[0] + b.x * tri.bary[1] + b.y * tri.bary[2];
  const SurfaceInteraction si_s = caster_interaction(scene, casters, caster, bary, p_v, wv, r_v);
  const ShadingBsdf bsdf_s = scene.material_of(si_s.mesh_id).at(si_s);
  if (bsdf_s.black) return glm::vec3(0.0f);
  const std::optional<BsdfSample> bs = bsdf_s.sample(si_s.wo, refract ? kOneMinusEpsilon : 0.0f, glm::vec2(0.5f));
  if (!bs || !bs->is_delta || bs->is_transmission != refract) return glm::vec3(0.0f);
  const glm::vec3 W = bs->f * std::abs(glm::dot(bs->wi, bsdf_s.frame.n));
  // Both segments: p_v → p_s unblocked, and the bounce must reach this light first.
  if (!caster_visible(scene, p_v, si.ng, wv, r_v, rays)) return glm::vec3(0.0f);
  RayDifferential to_light;
  to_light.ray.o = offset_ray_origin(si_s.p, si_s.ng, bs->wi);
  to_light.ray.d = bs->wi;
  SurfaceInteraction si_l;
  ++*rays;
  if (!scene.intersect(to_light, &si_l) || scene.light_of(si_l.mesh_id) != int(cl.light)) return glm::vec3(0.0f);
  const glm::vec3 Le = area_light_L(light, si_l.ng, si_l.wo);
  if (!(Le.x > 0.0f || Le.y > 0.0f || Le.z > 0.0f)) return glm::vec3(0.0f);
  // Only the paths caustic NEE owns, through this lobe.
  if (map.owning_lobe(cl.light, caster, p_v, bs->wi, si_l.p) != (refract ? 1 : 0)) return glm::vec3(0.0f);
  const CausticSmoothWeights w =
      caustic_smooth_weights(tri, casters.lobe(caster, refract), p_v, p_s, si_l.p, si_l.ng, cl.point_pdf(si_l.p, si_l.ng),
                             bsdf.pdf(si.wo, wv), float(pdf));
  if (!(w.caster > 0.0f)) return glm::vec3(0.0f);
  const glm::vec3 c = f_v * W * Le * static_cast<float>(double(w.caster) / pdf);
  return std::isfinite(c.x + c.y + c.z) ? c : glm::vec3(0.0f);
}

}  // namespace

glm::vec3 caustic_radiance(const Scene& scene, const CausticMap& map, const SneeSettings& settings,
                           const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                           PathSampler& sampler, uint64_t* rays, CausticQueryStats* stats) {
  glm::vec3 L(0.0f);
  if (bsdf.black) return L;
  const CasterSet& casters = map.casters();
  const glm::vec3 p_v = si.p;
  for (const CausticLight& cl : map.lights()) {
    const Light& light = scene.lights()[cl.light];
    // Smooth casters under an area light: caster sampling, and Ω for the weights.
    double omega = 0.0;
    std::optional<AreaLightPoint> area_point;
    if (const auto* al = std::get_if<AreaLight>(&light)) {
      L += caster_sampled_radiance(scene, map, cl, *al, si, bsdf, sampler, rays, &omega);
      area_point = cl.sample_point(*al, sampler.next2d());
    }
    const CausticLightPoint lp =
        cl.envmap.empty() ? caustic_light_point(light, area_point) : cl.envmap.light_point(sampler.next2d());
    if (!lp.ok) continue;
    if (stats) ++stats->queries;
    ChosenPiece chosen;
    double total = 0.0;
    // The choice weight of a piece (or of a whole rough triangle) whose transport estimate is
    // `estimate`: with the light term at its centroid and the receiver's cosine. A rough
    // piece can carry light where its estimate is 0 (a corner without a half vector): it
    // keeps a small positive weight, so the choice never drops it.
    auto choice_weight = [&](const CasterTriangle& piece, bool smooth, double estimate) {
      const glm::vec3 pc = (piece.p[0] + piece.p[1] + piece.p[2]) / 3.0f;
      glm::vec3 l;
      float dist;
      const float lt = luminance(caustic_light_term(light, lp, pc, &l, &dist));
      const glm::vec3 to_c = pc - p_v;
      const float r2 = glm::dot(to_c, to_c);
      if (!(lt > 0.0f) || !(r2 > 0.0f)) return 0.0;
      const float cos_v = std::abs(glm::dot(to_c, bsdf.frame.n)) / std::sqrt(r2);
      double w = estimate * lt * std::max(cos_v, 1e-3f);
      if (!smooth) w = std::max(w, 1e-6 * double(lt) * double(piece.area()) / double(r2));
      return w > 0.0 && std::isfinite(w) ? w : 0.0;
    };
    auto offer = [&](const CasterTriangle& piece, uint32_t caster, bool refract, bool whole, float reach, double w) {
      if (!(w > 0.0)) return;
      w /= double(reach);
      total += w;
      if (double(sampler.next1d()) * total < w) chosen = {piece, caster, refract, whole, reach, w};
    };
    // One candidate (caster triangle, lobe) reached with probability `reach`. Smooth: each
    // piece of its subdivision with its solve. Rough: the whole triangle by its proxy
    // (rough_caster_proxy); the chosen one's pieces are estimated below.
    auto on_candidate = [&](uint32_t caster, bool refract, float reach) {
      const CasterLobe& lobe = casters.lobe(caster, refract);
      if (stats) ++stats->candidates;
      const CasterTriangle& tri = casters.triangle(caster);
      if (!lobe.is_smooth()) {
        if (stats) ++stats->pieces;
        offer(tri, caster, refract, true, reach, choice_weight(tri, false, rough_caster_proxy(tri, lobe, p_v, lp.end)));
        return;
      }
      for_each_subtriangle(tri, p_v, lp.end, settings.subdivision, settings.max_subdivision,
                           [&](const CasterTriangle& piece) {
                             if (stats) ++stats->pieces;
                             const double estimate = estimate_caster_transport(piece, lobe, p_v, lp.end);
                             if (!(estimate > 0.0)) return;  // no specular point in the piece
                             offer(piece, caster, refract, false, reach, choice_weight(piece, true, estimate));
                           },
                           [&](const CasterTriangle& piece) { return smooth_piece_may_solve(piece, lobe, p_v, lp.end); });
    };
    if (settings.pruning == SneePruning::Walter && map.walter()) {
      // The baseline: every triangle the cone and spindle tests keep, of those the light's
      // boxes give caustic NEE (the same paths as the stochastic query, reach 1).
      map.walter()->query(p_v, lp.end, [&](uint32_t caster, bool refract) {
        const CasterTriangle& tri = casters.triangle(caster);
        const glm::vec3 pc = (tri.p[0] + tri.p[1] + tri.p[2]) / 3.0f;
        if (map.owns(cl.light, caster, p_v, lp.end.towards(pc), lp.end.p)) on_candidate(caster, refract, 1.0f);
      });
    } else {
      cl.bvh.query(p_v, cl.threshold, [&] { return sampler.next1d(); }, [&](uint32_t box_index, float reach) {
        // The box holds p_v for some point of the light; this light point's footprint?
        if (!cl.box_reaches(box_index, p_v, lp.end.p)) return;
        const CausticBox& box = cl.bvh.boxes()[box_index];
        on_candidate(box.triangle, box.refracted, reach);
      }, stats ? &stats->nodes : nullptr);
    }
    if (!(total > 0.0)) continue;
    double p_choice = chosen.weight / total;
    const CasterLobe& lobe = casters.lobe(chosen.caster, chosen.refract);
    if (chosen.whole && settings.max_subdivision > 0 &&
        caster_piece_is_near(chosen.piece, p_v, lp.end, settings.subdivision)) {
      // The chosen rough triangle's piece (§4.6), ∝ its estimate: p_Δ = p_triangle · p_piece.
      const CasterTriangle tri = chosen.piece;
      double piece_total = 0.0, piece_weight = 0.0;
      for_each_subtriangle(tri, p_v, lp.end, settings.subdivision, settings.max_subdivision, [&](const CasterTriangle& piece) {
        if (stats) ++stats->pieces;
        const double w = choice_weight(piece, false, estimate_caster_transport(piece, lobe, p_v, lp.end));
        if (!(w > 0.0)) return;
        piece_total += w;
        if (double(sampler.next1d()) * piece_total < w) {
          chosen.piece = piece;
          piece_weight = w;
        }
      });
      if (!(piece_total > 0.0)) continue;
      p_choice *= piece_weight / piece_total;
    }
    if (stats) ++stats->samples;
    const CasterTriangle& piece = chosen.piece;
    CasterPoint cp;
    if (lobe.is_smooth()) {
      if (!solve_caster_point(piece, lobe, p_v, lp.end, &cp)) continue;
    } else if (!sample_caster_point(piece, lobe, p_v, lp.end, sampler.next2d(), &cp)) {
      // A degenerate slope triangle: uniform in the piece.
      const glm::vec2 b = sample_uniform_triangle(sampler.next2d());
      cp.p = (1.0f - b.x - b.y) * piece.p[0] + b.x * piece.p[1] + b.y * piece.p[2];
      cp.bary = (1.0f - b.x - b.y) * piece.bary[0] + b.x * piece.bary[1] + b.y * piece.bary[2];
      cp.pdf_area = 1.0 / double(piece.area());
    }
    // The receiver end: f_v |v·n_v|.
    glm::vec3 wv = cp.p - p_v;
    const float r_v = glm::length(wv);
    if (!(r_v > 0.0f)) continue;
    wv /= r_v;
    const glm::vec3 f_v = bsdf.eval(si.wo, wv) * std::abs(glm::dot(wv, bsdf.frame.n));
    if (!(f_v.x > 0.0f || f_v.y > 0.0f || f_v.z > 0.0f)) continue;
    // The light end.
    glm::vec3 l;
    float dist = 0.0f;
    const glm::vec3 Lt = caustic_light_term(light, lp, cp.p, &l, &dist);
    if (!(Lt.x > 0.0f || Lt.y > 0.0f || Lt.z > 0.0f)) continue;
    // Only the paths it owns, through the chosen lobe: refraction iff p_v and the light lie on
    // opposite sides of the base plane; a conductor lit from behind is the path tracer's.
    if (map.owning_lobe(cl.light, chosen.caster, p_v, l, lp.end.p) != (chosen.refract ? 1 : 0)) continue;
    // A smooth caster lit by an area light: the path is shared with BSDF sampling at p_v.
    const float w = lobe.is_smooth() && area_point
                        ? caustic_smooth_weights(casters.triangle(chosen.caster), lobe, p_v, cp.p, lp.end.p, lp.n,
                                                 lp.pdf_area, bsdf.pdf(si.wo, wv),
                                                 float(caster_sampling_pdf(casters.triangle(chosen.caster), p_v, cp.p, omega)))
                              .snee
                        : 1.0f;
    if (!(w > 0.0f)) continue;
    const glm::vec3 n_s = piece.frame.n;
    // Both visibility segments.
    if (!caster_visible(scene, p_v, si.ng, wv, r_v, rays)) continue;
    Ray to_light;
    to_light.o = offset_ray_origin(cp.p, n_s, l);
    to_light.d = l;
    to_light.tmax = std::isfinite(dist) ? dist * (1.0f - 1e-4f) : std::numeric_limits<float>::infinity();
    ++*rays;
    if (scene.occluded(to_light)) continue;
    // The caster end: its BSDF at p_s, the one the path tracer shades it with.
    const SurfaceInteraction si_s = caster_interaction(scene, casters, chosen.caster, cp.bary, p_v, wv, r_v);
    const ShadingBsdf bsdf_s = scene.material_of(si_s.mesh_id).at(si_s);
    if (bsdf_s.black) continue;
    glm::vec3 X;
    if (lobe.is_smooth()) {
      X = cp.value * (chosen.refract ? bsdf_s.transmit_scale : bsdf_s.reflect_scale);
    } else {
      const glm::vec3 n = bsdf_s.frame.n;
      const glm::vec3 tau = bsdf_s.eval(-wv, l) *
                            (std::abs(glm::dot(wv, n)) * std::abs(glm::dot(l, n)) / (r_v * r_v));
      X = tau / static_cast<float>(cp.pdf_area);
    }
    const glm::vec3 c = f_v * X * Lt * (w / static_cast<float>(p_choice * double(chosen.reach)));
    if (std::isfinite(c.x + c.y + c.z)) L += c;
  }
  return L;
}

}  // namespace glint
