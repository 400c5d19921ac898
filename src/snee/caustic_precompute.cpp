// src/snee/caustic_precompute.cpp — rays light → caster triangle → receiver, their boxes
// and expected irradiance (caustic_precompute.h).
#include <glint/snee/caustic_precompute.h>

#include <glint/core/rng.h>
#include <glint/ndf/slope.h>
#include <glint/render/fresnel.h>
#include <glint/snee/caustic_light.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

namespace glint {
namespace {

// A light end of a precomputation ray: where it leaves from and the light term of the
// point p_s it reaches (the flux per unit area facing it, before the caster's cosine).
struct RaySource {
  glm::vec3 l{0.0f};        // unit, p_s towards the light
  float dist = 0.0f;        // p_s to the light point (∞ at infinity)
  glm::vec3 E{0.0f};        // irradiance at p_s on a surface facing the light (W/m²)
  glm::vec3 radiance{0.0f}; // area lights, envmaps: emitted radiance (selective activation)
  glm::vec3 point{0.0f};    // the light point (not at infinity)
  bool ok = false;
};

// envmap: an environment map's bright set (its rays come from there alone), else null.
RaySource sample_source(const Light& light, const EnvmapBrightSet* envmap, glm::vec3 p_s, Rng& rng) {
  RaySource r;
  std::optional<AreaLightPoint> area_point;
  const auto* al = std::get_if<AreaLight>(&light);
  if (al) area_point = sample_area_light_point(*al, glm::vec2(rng.next_float(), rng.next_float()));
  const CausticLightPoint lp = envmap ? envmap->light_point(glm::vec2(rng.next_float(), rng.next_float()))
                                      : caustic_light_point(light, area_point);
  if (!lp.ok) return r;
  r.E = caustic_light_term(light, lp, p_s, &r.l, &r.dist);
  r.point = lp.end.p;
  if (al) r.radiance = area_light_L(*al, lp.n, -r.l);
  if (envmap) r.radiance = light_Le(light, r.l);
  r.ok = r.E.x > 0.0f || r.E.y > 0.0f || r.E.z > 0.0f;
  return r;
}

// The direction leaving the caster along `refract` at microfacet m (local, m.z > 0) for light
// arriving from the local direction l; the lobe's weight (Fresnel) in *weight. False when the
// lobe has no such direction (total internal reflection, the wrong side).
bool scatter(const CasterLobe& lobe, glm::vec3 l, glm::vec3 m, glm::vec3* out, float* weight) {
  if (l.z < 0.0f) {
    if (!lobe.dielectric) return false;  // a conductor is lit from the front only
    m = -m;
  }
  const float c = glm::dot(l, m);
  if (!(c > 0.0f)) return false;
  if (!lobe.refract) {
    *out = 2.0f * c * m - l;
    if (out->z * l.z <= 0.0f) return false;
    *weight = lobe.dielectric ? fresnel_dielectric(l.z > 0.0f ? c : -c, lobe.eta)
                              : luminance(fresnel_conductor(c, lobe.eta_c, lobe.k_c));
    return *weight > 0.0f;
  }
  const float eta = l.z > 0.0f ? lobe.eta : 1.0f / lobe.eta;  // η_t / η_i
  const float sin2_t = (1.0f - c * c) / (eta * eta);
  if (sin2_t >= 1.0f) return false;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  *out = glm::normalize(-l / eta + (c / eta - cos_t) * m);
  if (out->z * l.z >= 0.0f) return false;
  *weight = 1.0f - fresnel_dielectric(l.z > 0.0f ? c : -c, lobe.eta);
  return *weight > 0.0f;
}

struct LobeBox {
  CausticBox box;
  double flux = 0.0;        // Σ flux of the rays that reached a receiver (luminance, W)
  double weight_sum = 0.0;  // Σ lobe weight of the rays scattered (for selective activation)
  double radiance_sum = 0.0;
  uint32_t scattered = 0, hits = 0;
};

struct TracedRay {
  bool receiver = false;
  glm::vec3 hit{0.0f};
  glm::vec3 light_point{0.0f};
  float flux = 0.0f;
  float weight = 0.0f;
  float radiance = 0.0f;
  bool scattered = false;
};

// One ray of triangle c's lobe: light → uniform point → microfacet → first hit.
class RayTracer {
 public:
  RayTracer(const Scene& scene, const CasterSet& casters, const Light& light, const EnvmapBrightSet* envmap)
      : m_scene(scene), m_casters(casters), m_light(light), m_envmap(envmap) {}

  // Traces both lobes (the reflection always, the refraction for dielectrics) of one ray.
  void trace(uint32_t c, Rng& rng, TracedRay out[2], uint64_t* rays) const {
    out[0] = out[1] = TracedRay{};
    const CasterTriangle& tri = m_casters.triangle(c);
    const glm::vec2 b = sample_uniform_triangle(glm::vec2(rng.next_float(), rng.next_float()));
    const glm::vec3 p_s = tri.p[0] + b.x * (tri.p[1] - tri.p[0]) + b.y * (tri.p[2] - tri.p[0]);
    const RaySource src = sample_source(m_light, m_envmap, p_s, rng);
    if (!src.ok) return;
    const glm::vec3 n = tri.frame.n;
    const float cos_s = std::abs(glm::dot(n, src.l));
    if (!(cos_s > 0.0f)) return;
    // Unblocked between the light and p_s.
    Ray shadow;
    shadow.o = offset_ray_origin(p_s, n, src.l);
    shadow.d = src.l;
    shadow.tmax = std::isfinite(src.dist) ? src.dist * (1.0f - 1e-4f) : std::numeric_limits<float>::infinity();
    ++*rays;
    if (m_scene.occluded(shadow)) return;
    const float flux = luminance(src.E) * cos_s * tri.area();  // × 1/N by the caller
    // The microfacet normal: the mean one, or one drawn from the rough lobe.
    const CasterLobe& reflect = m_casters.lobe(c, false);
    glm::vec2 slope = (1.0f - b.x - b.y) * tri.slope[0] + b.x * tri.slope[1] + b.y * tri.slope[2];
    if (!reflect.is_smooth())
      slope += sample_ggx_slope(glm::vec2(rng.next_float(), rng.next_float()), reflect.alpha);
    const glm::vec3 m = slope_to_normal(slope);
    const glm::vec3 l = tri.frame.to_local(src.l);
    const int lobes = m_casters.is_dielectric(c) ? 2 : 1;
    for (int k = 0; k < lobes; ++k) {
      const CasterLobe& lobe = m_casters.lobe(c, k == 1);
      glm::vec3 v;
      float w = 0.0f;
      if (!scatter(lobe, l, m, &v, &w)) continue;
      TracedRay& t = out[k];
      t.scattered = true;
      t.weight = w;
      t.radiance = luminance(src.radiance);
      const glm::vec3 dir = tri.frame.to_world(v);
      Ray ray;
      ray.o = offset_ray_origin(p_s, n, dir);
      ray.d = dir;
      Hit hit;
      ++*rays;
      if (!m_scene.intersect(ray, &hit)) continue;
      if (!m_scene.material_of(hit.mesh_id).is_receiver()) continue;
      if (m_scene.light_of(hit.mesh_id) >= 0) continue;  // an emitter is no receiver
      t.receiver = true;
      t.hit = ray.o + hit.t * dir;
      t.light_point = src.point;
      t.flux = flux * w;
    }
  }

 private:
  const Scene& m_scene;
  const CasterSet& m_casters;
  const Light& m_light;
  const EnvmapBrightSet* m_envmap;
};

bool is_delta_light(const Light& light) {
  return std::holds_alternative<PointLight>(light) || std::holds_alternative<SpotLight>(light) ||
         std::holds_alternative<DirectionalLight>(light);
}

// The area over which a box's flux lands: its largest face, at least eps².
float landing_area(const CausticBox& b, float eps) {
  const glm::vec3 d = glm::max(b.upper - b.lower, glm::vec3(0.0f));
  return std::max({d.x * d.y, d.y * d.z, d.z * d.x, eps * eps});
}

// Seeds of the per-(light, triangle) streams: boxes, then coverage rays.
uint64_t stream_seed(uint64_t seed, size_t light, uint32_t c, uint64_t pass) {
  return mix_bits(seed ^ mix_bits(uint64_t(light) * 0x9e3779b97f4a7c15ULL + pass) ^
                  mix_bits(uint64_t(c) + 0x632be59bd9b4e019ULL));
}

// Whether the plane through p with normal n (any length) faces some corner of the box
// [lower, upper]: an emitter triangle in it can light a point of the box.
bool plane_faces_box(glm::vec3 p, glm::vec3 n, glm::vec3 lower, glm::vec3 upper) {
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 corner((k & 1) ? upper.x : lower.x, (k & 2) ? upper.y : lower.y, (k & 4) ? upper.z : lower.z);
    if (glm::dot(n, corner - p) > 0.0f) return true;
  }
  return false;
}

// The emitter triangles that face some corner of the box [lower, upper] (caustic_map.h).
void set_facing_triangles(const AreaLight& light, glm::vec3 lower, glm::vec3 upper, CausticLight* cl) {
  std::vector<float> areas;
  double total = 0.0;
  for (uint32_t t = 0; t < light.mesh->triangle_count(); ++t) {
    const uint32_t* idx = &light.mesh->indices[3 * size_t(t)];
    const glm::vec3 q0 = light.mesh->positions[idx[0]], q1 = light.mesh->positions[idx[1]],
                    q2 = light.mesh->positions[idx[2]];
    const glm::vec3 ng = glm::cross(q1 - q0, q2 - q0);
    const float area = 0.5f * glm::length(ng);
    if (!plane_faces_box(q0, ng, lower, upper) || !(area > 0.0f)) continue;
    areas.push_back(area);
    cl->facing_index.push_back(t);
    total += double(area);
  }
  cl->facing_area = static_cast<float>(total);
  if (!areas.empty()) cl->facing_triangles = AliasTable(areas);
}

}  // namespace

bool is_caustic_light(const Light& light) {
  return std::holds_alternative<PointLight>(light) || std::holds_alternative<SpotLight>(light) ||
         std::holds_alternative<DirectionalLight>(light) || std::holds_alternative<AreaLight>(light) ||
         std::holds_alternative<EnvmapLight>(light);
}

CausticMap precompute_caustics(const Scene& scene, const SneeSettings& settings,
                               const std::vector<bool>& casts,
                               const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  CasterSet casters = CasterSet::collect(scene, casts);
  CausticPrecomputeStats stats;
  std::vector<CausticLight> lights;
  if (casters.empty() || !settings.enabled) {
    return CausticMap(std::move(casters), std::move(lights), scene.lights().size(), stats);
  }
  const float eps = 1e-4f * scene.bounding_sphere().radius;
  glm::vec3 casters_lower(std::numeric_limits<float>::infinity()), casters_upper(-std::numeric_limits<float>::infinity());
  for (const CasterTriangle& t : casters.triangles())
    for (const glm::vec3& p : t.p) {
      casters_lower = glm::min(casters_lower, p);
      casters_upper = glm::max(casters_upper, p);
    }
  std::vector<size_t> caustic_lights;
  for (size_t i = 0; i < scene.lights().size(); ++i)
    if (is_caustic_light(scene.lights()[i])) caustic_lights.push_back(i);

  const size_t n = casters.size();
  const double total_work = double(n) * double(caustic_lights.size());
  std::atomic<uint64_t> done{0}, rays{0}, coverage_rays{0}, outside{0}, inside{0}, skipped{0};
  for (size_t li : caustic_lights) {
    const Light& light = scene.lights()[li];
    const bool delta = is_delta_light(light);
    // An environment map lights caustics from its bright set alone (caustic_envmap.h).
    EnvmapBrightSet envmap;
    if (const auto* el = std::get_if<EnvmapLight>(&light)) {
      envmap = EnvmapBrightSet(*el, settings.env_fraction);
      if (envmap.empty()) continue;
    }
    const RayTracer tracer(scene, casters, light, envmap.empty() ? nullptr : &envmap);
    std::vector<CausticBox> slots(2 * n);  // per caster and lobe; irradiance 0: none
    const bool shifted = std::holds_alternative<AreaLight>(light);  // light_shifted_box.h
    std::vector<LightShiftedBox> slot_shift(shifted ? 2 * n : 0);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, uint32_t(n), 64), [&](const tbb::blocked_range<uint32_t>& r) {
      uint64_t local_rays = 0, local_cov = 0, local_out = 0, local_in = 0, local_skipped = 0;
      std::vector<glm::vec3> light_points[2], hits[2];  // per lobe, reused across triangles
      for (uint32_t c = r.begin(); c != r.end(); ++c) {
        const int count = casters.is_rough(c) ? settings.rays_rough : settings.rays_smooth;
        Rng rng(stream_seed(settings.seed, li, c, 0), c);
        LobeBox lb[2];
        TracedRay traced[2];
        for (int j = 0; j < 2; ++j) {
          light_points[j].clear();
          hits[j].clear();
        }
        for (int k = 0; k < count; ++k) {
          tracer.trace(c, rng, traced, &local_rays);
          for (int j = 0; j < 2; ++j) {
            const TracedRay& t = traced[j];
            if (!t.scattered) continue;
            ++lb[j].scattered;
            lb[j].weight_sum += t.weight;
            lb[j].radiance_sum += t.radiance;
            if (!t.receiver) continue;
            ++lb[j].hits;
            lb[j].flux += t.flux;
            lb[j].box.lower = glm::min(lb[j].box.lower, t.hit);
            lb[j].box.upper = glm::max(lb[j].box.upper, t.hit);
            if (shifted) {
              light_points[j].push_back(t.light_point);
              hits[j].push_back(t.hit);
            }
          }
        }
        for (int j = 0; j < 2; ++j) {
          LobeBox& b = lb[j];
          if (b.hits == 0 || !(b.flux > 0.0)) continue;
          // Selective activation: the value a plain path-tracing sample of these paths has.
          if (!delta && b.radiance_sum / b.scattered * (b.weight_sum / b.scattered) < settings.activation) {
            ++local_skipped;
            continue;
          }
          CausticBox box = b.box;
          box.irradiance = static_cast<float>(b.flux / double(count) / landing_area(box, eps));
          const glm::vec3 pad(settings.box_margin * glm::length(box.upper - box.lower) + eps);
          box.lower -= pad;
          box.upper += pad;
          box.triangle = c;
          box.refracted = j == 1;
          box.prunable = casters.is_rough(c);
          if (!(box.irradiance > 0.0f && std::isfinite(box.irradiance))) continue;
          slots[2 * c + j] = box;
          if (shifted)
            slot_shift[2 * c + j] = fit_light_shifted_box(light_points[j].data(), hits[j].data(), hits[j].size(),
                                                          settings.box_margin, eps);
        }
        // Coverage: independent rays against the finished boxes.
        const int test = std::max(8, count / 8);
        Rng test_rng(stream_seed(settings.seed, li, c, 1), c);
        for (int k = 0; k < test; ++k) {
          tracer.trace(c, test_rng, traced, &local_cov);
          for (int j = 0; j < 2; ++j) {
            if (!traced[j].receiver) continue;
            const CausticBox& box = slots[2 * c + j];
            if (box.irradiance > 0.0f && box.contains(traced[j].hit) &&
                (!shifted || slot_shift[2 * c + j].contains(traced[j].hit, traced[j].light_point)))
              ++local_in;
            else
              ++local_out;
          }
        }
      }
      rays += local_rays;
      coverage_rays += local_cov;
      outside += local_out;
      inside += local_in;
      skipped += local_skipped;
      const uint64_t d = done.fetch_add(r.size()) + r.size();
      if (progress) progress(double(d) / total_work);
    });
    CausticLight cl;
    cl.light = static_cast<uint32_t>(li);
    cl.casters_lower = casters_lower;
    cl.casters_upper = casters_upper;
    if (const auto* al = std::get_if<AreaLight>(&light)) set_facing_triangles(*al, casters_lower, casters_upper, &cl);
    cl.envmap = std::move(envmap);
    cl.box_of.assign(2 * n, -1);
    std::vector<CausticBox> boxes;
    double flux = 0.0;
    CausticBox cover;
    for (size_t s = 0; s < slots.size(); ++s) {
      if (!(slots[s].irradiance > 0.0f)) continue;
      boxes.push_back(slots[s]);
      flux += double(slots[s].irradiance) * double(landing_area(slots[s], eps));
      cover.lower = glm::min(cover.lower, slots[s].lower);
      cover.upper = glm::max(cover.upper, slots[s].upper);
    }
    if (boxes.empty()) continue;
    // T: a multiple of the light's mean caustic irradiance over the region its boxes cover,
    // what a receiver point typically gathers; pruning adds a relative variance ≲ T/E there.
    cl.threshold = static_cast<float>(settings.prune_threshold * flux / double(landing_area(cover, eps)));
    cl.bvh = CausticBvh(std::move(boxes));
    // The BVH reorders its boxes: map each (caster, lobe) to its box there.
    const std::vector<CausticBox>& built = cl.bvh.boxes();
    for (size_t b = 0; b < built.size(); ++b)
      cl.box_of[2 * size_t(built[b].triangle) + (built[b].refracted ? 1 : 0)] = static_cast<int32_t>(b);
    if (shifted) {
      cl.shifted.resize(built.size());
      for (size_t b = 0; b < built.size(); ++b)
        cl.shifted[b] = slot_shift[2 * size_t(built[b].triangle) + (built[b].refracted ? 1 : 0)];
    }
    stats.boxes += built.size();
    stats.bvh_bytes += cl.bvh.bytes() + cl.box_of.size() * sizeof(int32_t) + cl.shifted.size() * sizeof(LightShiftedBox);
    lights.push_back(std::move(cl));
  }
  stats.rays = rays.load();
  stats.coverage_rays = coverage_rays.load();
  stats.triangles_skipped = skipped.load();
  const uint64_t reached = outside.load() + inside.load();
  stats.outside_share = reached > 0 ? double(outside.load()) / double(reached) : -1.0;
  WalterBvh walter;
  if (settings.pruning == SneePruning::Walter && !lights.empty()) {
    std::vector<WalterLobeInfo> info(casters.size());
    for (uint32_t c = 0; c < casters.size(); ++c) {
      const CasterLobe& lobe = casters.lobe(c, false);
      info[c] = {lobe.dielectric, lobe.eta, std::max(lobe.alpha.x, lobe.alpha.y)};
    }
    walter = WalterBvh(casters.triangles(), info);
    stats.bvh_bytes += walter.bytes();
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CausticMap map(std::move(casters), std::move(lights), scene.lights().size(), stats);
  if (walter.size() > 0) map.set_walter(std::move(walter));
  return map;
}

std::optional<AreaLightPoint> CausticLight::sample_point(const AreaLight& emitter, glm::vec2 u) const {
  if (!(facing_area > 0.0f)) return std::nullopt;
  float pmf = 0.0f, u_tri = 0.0f;
  const size_t k = facing_triangles.sample(u.x, &pmf, &u_tri);
  if (!(pmf > 0.0f)) return std::nullopt;
  return area_light_triangle_point(emitter, facing_index[k], {u_tri, u.y}, 1.0f / facing_area);
}

float CausticLight::point_pdf(glm::vec3 p, glm::vec3 n) const {
  if (!(facing_area > 0.0f)) return 0.0f;
  // The test set_facing_triangles made, on the plane of the triangle through p.
  return plane_faces_box(p, n, casters_lower, casters_upper) ? 1.0f / facing_area : 0.0f;
}

CausticMap::CausticMap(CasterSet casters, std::vector<CausticLight> lights, size_t scene_light_count,
                       CausticPrecomputeStats stats)
    : m_casters(std::move(casters)), m_lights(std::move(lights)), m_slot(scene_light_count, -1),
      m_stats(stats) {
  for (size_t i = 0; i < m_lights.size(); ++i) m_slot[m_lights[i].light] = static_cast<int32_t>(i);
}

}  // namespace glint
