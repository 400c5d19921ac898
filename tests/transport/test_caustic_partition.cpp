// tests/transport/test_caustic_partition.cpp — the partition of caustic paths between caustic
// NEE and the path tracer (CausticMap::owns): caustic NEE alone renders what the path tracer
// renders restricted to the paths it owns (light → caster → receiver seen from the camera),
// and CausticNee's weights at the caster vertex are the base strategy's minus exactly the
// owned light samples and emitter hits.
#include <glint/snee/caustic_precompute.h>
#include <glint/transport/caustic_nee.h>
#include <glint/transport/path_tracer.h>

#include "support/estimate.h"
#include "support/render.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace glint {
namespace {

using test::load_scene_xml;
using test::wrap_scene;

bool is_receiver(const Scene& scene, uint32_t mesh_id) {
  return mesh_id != Hit::kInvalidId && scene.material_of(mesh_id).is_receiver();
}

// Caustic NEE alone: caustic_radiance at receivers seen directly from the camera, nothing
// else (no emission, no other light).
class SneeAlone {
 public:
  SneeAlone(const CausticMap& map, const SneeSettings& settings) : m_map(map), m_settings(settings) {}

  glm::vec3 direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                   const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const {
    if (!prev.is_camera || !is_receiver(scene, si.mesh_id)) return glm::vec3(0.0f);
    return caustic_radiance(scene, m_map, m_settings, si, bsdf, sampler, rays);
  }
  float emission_weight(const Scene&, const PrevVertex&, int, glm::vec3, glm::vec3, glm::vec3) const {
    return 0.0f;
  }
  // No light sampling of its own.
  float light_weight(const Scene&, const SurfaceInteraction&, const ShadingBsdf&, const PrevVertex&, int,
                     const LightSample&) const {
    return 0.0f;
  }

 private:
  const CausticMap& m_map;
  SneeSettings m_settings;
};

// The path tracer restricted to camera → receiver → caster → light paths that caustic NEE
// owns: next event estimation at a caster reached from a receiver first hit keeping only the
// owned light samples (the complement of CausticNee's), and the emitter found from there
// only when owned. Both techniques keep the standard strategy's weights (its DirectMode:
// MIS, or BSDF sampling alone, emission weight 1), so they still sum to 1 per path.
class PtOwnedOnly {
 public:
  PtOwnedOnly(const StandardNee& standard, const CausticMap& map) : m_standard(standard), m_map(map) {}

  glm::vec3 direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                   const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const {
    const int64_t c = m_map.casters().index_of(si.mesh_id, si.prim_id);
    if (c < 0 || prev.is_camera || prev.depth != 1 || !is_receiver(scene, prev.mesh_id)) return glm::vec3(0.0f);
    return StandardNee::sum_over_lights(scene, prev, sampler, [&](size_t index, float pmf, glm::vec2 u2) {
      const std::optional<LightSample> ls = m_standard.sample_light(scene, index, pmf, si, u2);
      if (!ls || bsdf.black || !m_map.owns(index, c, prev.p, ls->wi, si.p + ls->wi * ls->dist)) return glm::vec3(0.0f);
      return m_standard.shade(scene, si, bsdf, *ls, pmf, bsdf.eval(si.wo, ls->wi), true,
                              [&] { return bsdf.pdf(si.wo, ls->wi); }, rays);
    });
  }
  float emission_weight(const Scene& scene, const PrevVertex& prev, int light_index, glm::vec3 dir,
                        glm::vec3 p_light, glm::vec3 n_light) const {
    if (prev.is_camera || prev.depth != 2 || !is_receiver(scene, prev.mesh_before)) return 0.0f;
    const int64_t c = m_map.casters().index_of(prev.mesh_id, prev.prim_id);
    if (!m_map.owns(size_t(light_index), c, prev.p_before, dir, p_light)) return 0.0f;
    return m_standard.emission_weight(scene, prev, light_index, dir, p_light, n_light);
  }
  float light_weight(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf, const PrevVertex& prev,
                     int light_index, const LightSample& ls) const {
    const int64_t c = m_map.casters().index_of(si.mesh_id, si.prim_id);
    if (c < 0 || prev.is_camera || prev.depth != 1 || !is_receiver(scene, prev.mesh_id) ||
        !m_map.owns(size_t(light_index), c, prev.p, ls.wi, si.p + ls.wi * ls.dist))
      return 0.0f;
    return m_standard.light_weight(scene, si, bsdf, prev, light_index, ls);
  }

 private:
  StandardNee m_standard;
  const CausticMap& m_map;
};

static_assert(LightTransportStrategy<SneeAlone>);
static_assert(LightTransportStrategy<PtOwnedOnly>);

// Per pixel: the mean luminance of trace_path's samples with its standard error (sample
// variance / n), over `seeds` independent seeds of `spp` samples each (box filter).
struct PixelStats {
  int width = 0, height = 0;
  std::vector<test::MeanEstimator<>> pixels;
  const test::MeanEstimator<>& at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
};

template <LightTransportStrategy S>
PixelStats render_stats(const Scene& scene, const S& strategy, int64_t spp, int seeds, uint64_t seed0) {
  const SensorDesc& sensor = scene.desc().sensor;
  const PathSettings path = PathSettings::from_desc(scene.desc().integrator);
  PixelStats out;
  out.width = sensor.width;
  out.height = sensor.height;
  out.pixels.resize(size_t(out.width) * size_t(out.height));
  tbb::parallel_for(tbb::blocked_range<int>(0, out.height), [&](const tbb::blocked_range<int>& rows) {
    uint64_t rays = 0;
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < out.width; ++x) {
        const uint64_t pixel_index = uint64_t(y) * uint64_t(out.width) + uint64_t(x);
        test::MeanEstimator<>& acc = out.pixels[pixel_index];
        for (int k = 0; k < seeds; ++k)
          for (int64_t s = 0; s < spp; ++s) {
            PathSampler sampler(seed0 + uint64_t(k), pixel_index, uint64_t(s), SamplerType::Independent, spp);
            const glm::vec2 u = sampler.pixel2d();
            const RayDifferential rd = scene.camera().generate_ray(glm::vec2(float(x) + u.x, float(y) + u.y));
            const glm::vec3 L = trace_path(scene, strategy, path, rd, sampler, &rays);
            acc.add(std::isfinite(L.x + L.y + L.z) ? double(luminance(L)) : 0.0);
          }
      }
  });
  return out;
}

// Two renders compared on square blocks of pixels: z = (a − b) / √(σa² + σb²) per block,
// each block mean's σ² the sum of its pixels' squared standard errors over their count².
// Blocks below 1% of the brightest are not z-tested: a handful of non-zero samples there
// (or none) gives no usable variance.
struct BlockComparison {
  double max_abs_z = 0.0, mean_z2 = 0.0;
  int blocks = 0;                 // blocks z-tested
  int constant_mismatch = 0;      // blocks where both renders are constant (0) but differ
  double total_a = 0.0, total_b = 0.0;          // all pixels' mean
  double total_a_err = 0.0, total_b_err = 0.0;  // … and its standard error
  double total_z = 0.0;
};

BlockComparison compare_blocks(const PixelStats& a, const PixelStats& b, int block) {
  struct Block {
    double mean[2] = {0.0, 0.0}, var[2] = {0.0, 0.0};
  };
  std::vector<Block> blocks;
  const double n = double(block) * double(block);
  for (int by = 0; by + block <= a.height; by += block)
    for (int bx = 0; bx + block <= a.width; bx += block) {
      Block& bl = blocks.emplace_back();
      for (int y = by; y < by + block; ++y)
        for (int x = bx; x < bx + block; ++x) {
          const test::MeanEstimator<>* px[2] = {&a.at(x, y), &b.at(x, y)};
          for (int k = 0; k < 2; ++k) {
            const test::Estimate<> e = px[k]->estimate(test::StderrDivisor::NMinus1);
            bl.mean[k] += e.mean / n;
            bl.var[k] += e.stderr_ * e.stderr_ / (n * n);
          }
        }
    }
  double brightest = 0.0;
  for (const Block& bl : blocks) brightest = std::max({brightest, bl.mean[0], bl.mean[1]});
  BlockComparison r;
  double var_total[2] = {0.0, 0.0};
  const double count = double(blocks.size());
  for (const Block& bl : blocks) {
    r.total_a += bl.mean[0] / count;
    r.total_b += bl.mean[1] / count;
    for (int k = 0; k < 2; ++k) var_total[k] += bl.var[k] / (count * count);
    if (bl.var[0] + bl.var[1] == 0.0) {
      r.constant_mismatch += bl.mean[0] != bl.mean[1];
      continue;
    }
    if (std::max(bl.mean[0], bl.mean[1]) < 1e-2 * brightest) continue;
    const double z = (bl.mean[0] - bl.mean[1]) / std::sqrt(bl.var[0] + bl.var[1]);
    r.max_abs_z = std::max(r.max_abs_z, std::abs(z));
    r.mean_z2 += z * z;
    ++r.blocks;
  }
  if (r.blocks > 0) r.mean_z2 /= r.blocks;
  r.total_a_err = std::sqrt(var_total[0]);
  r.total_b_err = std::sqrt(var_total[1]);
  r.total_z = (r.total_a - r.total_b) / std::sqrt(var_total[0] + var_total[1]);
  return r;
}

struct AloneCase {
  const char* name;
  std::string xml;
  // Samples per pixel of caustic NEE, of the restricted path tracer with MIS, and with BSDF
  // sampling alone at the caster (0: not rendered).
  int64_t spp_snee, spp_mis, spp_bsdf_only;
};

// The camera sees a receiver the caster's caustic lands on (max_depth 3: nothing beyond
// light → caster → first hit).
std::string mirror_and_wall(const std::string& caster_bsdf, const std::string& light) {
  // A mirror in z = 0 lit from −x; its caustic on a wall at x = 1.5.
  const std::string body =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/></transform>" + caster_bsdf +
      "</shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"1.5\"/><rotate y=\"1\" angle=\"-90\"/>"
      "<translate x=\"1.5\" z=\"1\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n" +
      light;
  return test::scene_xml(body, "-1.2, 0.3, 1.3", "1.5, 0, 1.2", 32, 32, 60, 3, "box", "0, 0, 1");
}

std::string glass_pane() {
  // A rough glass interface at z = 0.6 under a small panel light facing down; the camera,
  // below the pane, sees the floor where the refracted light lands.
  const std::string body =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.4\"/><translate z=\"0.6\"/></transform>"
      "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.3\"/><float name=\"int_ior\" value=\"1.5\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"2\"/></transform>"
      "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.2\"/><rotate x=\"1\" angle=\"180\"/>"
      "<translate x=\"0.2\" z=\"1.4\"/></transform><emitter type=\"area\"><rgb name=\"radiance\" value=\"10\"/></emitter></shape>\n";
  return test::scene_xml(body, "1.6, 0.3, 0.35", "0, 0, 0", 32, 32, 55, 3, "box", "0, 0, 1");
}

const std::string kRoughSilver =
    "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.15\"/><string name=\"material\" value=\"Ag\"/></bsdf>";
const std::string kSphereLight =
    "<shape type=\"sphere\"><float name=\"radius\" value=\"0.1\"/><point name=\"center\" x=\"-1\" y=\"0\" z=\"1\"/>"
    "<emitter type=\"area\"><rgb name=\"radiance\" value=\"30\"/></emitter></shape>\n";

// Rough casters under area and point lights.
std::vector<AloneCase> alone_cases() {
  return {
      {"RoughSilverSphereLight", mirror_and_wall(kRoughSilver, kSphereLight), 32, 4096, 8192},
      {"RoughGlassPanelLight", glass_pane(), 32, 10240, 4096},
      {"RoughAluminiumPointLight",
       mirror_and_wall("<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.25\"/>"
                       "<string name=\"material\" value=\"Al\"/></bsdf>",
                       "<emitter type=\"point\"><point name=\"position\" x=\"-0.8\" y=\"0.1\" z=\"0.9\"/>"
                       "<rgb name=\"intensity\" value=\"3\"/></emitter>\n"),
       8, 8192, 0},
  };
}

class SneeAloneEqualsOwnedPathTracing : public ::testing::TestWithParam<int> {};

// Caustic NEE's estimate and the path tracer restricted to the same paths agree per 8 × 8
// block (z-test on per-pixel sample variances) and in total: the two sample the same set
// of paths, so a missing factor, a lobe or a light point caustic NEE cannot reach shows.
// With BSDF sampling alone the path tracer's part is the emitter found from the caster,
// which checks emission ownership apart from next event estimation.
TEST_P(SneeAloneEqualsOwnedPathTracing, BlockMeansAndTotal) {
  const AloneCase c = alone_cases()[size_t(GetParam())];
  const auto scene = load_scene_xml(c.xml);
  SneeSettings s;
  s.rays_rough = 512;
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_FALSE(map.empty());
  constexpr int kSeeds = 4;
  const PixelStats sn = render_stats(*scene, SneeAlone(map, s), c.spp_snee / kSeeds, kSeeds, 1);
  for (const DirectMode mode : {DirectMode::Mis, DirectMode::BsdfOnly}) {
    const int64_t spp = mode == DirectMode::Mis ? c.spp_mis : c.spp_bsdf_only;
    if (spp == 0) continue;
    const char* label = mode == DirectMode::Mis ? "MIS" : "BSDF sampling only";
    SCOPED_TRACE(label);
    const PixelStats pt = render_stats(*scene, PtOwnedOnly(StandardNee(mode), map), spp / kSeeds, kSeeds, 101);
    const BlockComparison r = compare_blocks(sn, pt, 8);
    std::printf("[ %s, %s ] %d blocks: max |z| %.2f, mean z² %.2f; total SNEE %.5g ± %.2f%%, PT %.5g ± %.2f%% "
                "(ratio %.4f, z %.2f)\n",
                c.name, label, r.blocks, r.max_abs_z, r.mean_z2, r.total_a, 100.0 * r.total_a_err / r.total_a,
                r.total_b, 100.0 * r.total_b_err / r.total_b, r.total_a / r.total_b, r.total_z);
    EXPECT_GE(r.blocks, 6);  // the caustic covers several blocks
    EXPECT_EQ(r.constant_mismatch, 0);
    EXPECT_LT(r.max_abs_z, 4.0);
    EXPECT_LT(r.mean_z2, 2.5);
    EXPECT_LT(std::abs(r.total_z), 3.5);
    EXPECT_GT(r.total_a, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(CausticPartition, SneeAloneEqualsOwnedPathTracing, ::testing::Range(0, 3),
                         [](const ::testing::TestParamInfo<int>& p) { return alone_cases()[size_t(p.param)].name; });

// ---- the weights at the caster vertex ----------------------------------------------------

// A caster and a receiver, a caustic light A and a dim area light B that selective
// activation leaves without boxes (no caustic light): at the caster vertex of the path
// A or B → p_s → p_v, caustic NEE owns A's paths (p_v inside A's box), never B's.
struct WeightCase {
  const char* name;
  std::string caster, receiver;  // XML: meshes 0 and 1
  bool a_is_point;               // A: a point light, else a small sphere light
  glm::vec3 a, b;                // the lights' centres
  glm::vec3 p_s, p_v;            // a caster point; a receiver point A's box holds
};

std::vector<WeightCase> weight_cases() {
  const std::string mirror =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/></transform>"
      "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.2\"/><string name=\"material\" value=\"Al\"/></bsdf></shape>\n";
  const std::string ceiling =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/><rotate x=\"1\" angle=\"180\"/>"
      "<translate z=\"1\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf></shape>\n";
  const std::string pane =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/><translate z=\"0.5\"/></transform>"
      "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.2\"/><float name=\"int_ior\" value=\"1.5\"/></bsdf></shape>\n";
  const std::string floor =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/></transform>"
      "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf></shape>\n";
  // p_v near where A's light leaves p_s specularly (reflected, refracted): well inside A's box.
  return {
      {"RoughMirrorSphereLight", mirror, ceiling, false, {0, 0, 0.6f}, {0.4f, -0.3f, 0.4f}, {0.1f, 0.05f, 0}, {0.267f, 0.133f, 1}},
      {"RoughMirrorPointLight", mirror, ceiling, true, {0, 0, 0.6f}, {0.4f, -0.3f, 0.4f}, {0.1f, 0.05f, 0}, {0.267f, 0.133f, 1}},
      {"RoughGlassSphereLight", pane, floor, false, {0, 0, 1.1f}, {0.25f, -0.15f, 1.0f}, {0.1f, 0.05f, 0.5f}, {0.15f, 0.08f, 0}},
  };
}

std::string xml_point(glm::vec3 p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "x=\"%.9g\" y=\"%.9g\" z=\"%.9g\"", p.x, p.y, p.z);
  return buf;
}

// Meshes: 0 the caster, 1 the receiver, 2 light B (radiance 1), then light A (radiance 100,
// or intensity 1).
std::string weight_scene(const WeightCase& c) {
  auto sphere = [](glm::vec3 centre, float radius, const char* radiance) {
    return "<shape type=\"sphere\"><float name=\"radius\" value=\"" + std::to_string(radius) + "\"/><point name=\"center\" " +
           xml_point(centre) + "/><emitter type=\"area\"><rgb name=\"radiance\" value=\"" + radiance + "\"/></emitter></shape>\n";
  };
  const std::string light_a =
      c.a_is_point ? "<emitter type=\"point\"><point name=\"position\" " + xml_point(c.a) +
                         "/><rgb name=\"intensity\" value=\"1\"/></emitter>\n"
                   : sphere(c.a, 0.05f, "100");
  return wrap_scene(c.caster + c.receiver + sphere(c.b, 0.08f, "1") + light_a);
}

class CasterVertexWeights : public ::testing::TestWithParam<int> {
 protected:
  static constexpr uint32_t kCasterMesh = 0, kReceiverMesh = 1, kLightBMesh = 2;

  void SetUp() override {
    c = weight_cases()[size_t(GetParam())];
    scene = load_scene_xml(weight_scene(c));
    settings.rays_rough = 512;
    settings.activation = 10.0f;  // B (radiance 1) falls below, A (100, or a point light) stays
    map = precompute_caustics(*scene, settings);
    ASSERT_EQ(scene->lights().size(), 2u);
    light_b = size_t(scene->light_of(kLightBMesh));
    light_a = 1 - light_b;
    ASSERT_NE(map.light(light_a), nullptr);
    ASSERT_EQ(map.light(light_b), nullptr);
    // The receiver point on its surface, then the caster point seen from it.
    Ray to_v;
    to_v.o = c.p_s + glm::vec3(0.0f, 0.0f, c.p_v.z > c.p_s.z ? 1e-3f : -1e-3f);
    to_v.d = glm::normalize(c.p_v - c.p_s);
    Hit hv;
    ASSERT_TRUE(scene->intersect(to_v, &hv));
    ASSERT_EQ(hv.mesh_id, kReceiverMesh);
    p_v = to_v.o + hv.t * to_v.d;
    RayDifferential to_s;
    to_s.ray.o = offset_ray_origin(p_v, -to_v.d, -to_v.d);
    to_s.ray.d = -to_v.d;
    ASSERT_TRUE(scene->intersect(to_s, &si));
    ASSERT_EQ(si.mesh_id, kCasterMesh);
    bsdf = scene->material_of(si.mesh_id).at(si);
    ASSERT_FALSE(bsdf.black);
    caster = map.casters().index_of(si.mesh_id, si.prim_id);
    ASSERT_GE(caster, 0);
    ASSERT_TRUE(map.owns(light_a, caster, p_v, glm::normalize(c.a - si.p), c.a));
    // The receiver vertex the path reached the caster from: a first hit.
    from_receiver.p = p_v;
    from_receiver.wo = glm::vec3(0.0f, 0.0f, c.p_v.z > c.p_s.z ? -1.0f : 1.0f);  // unused at the caster
    from_receiver.is_camera = false;
    from_receiver.is_delta = false;
    from_receiver.depth = 1;
    from_receiver.mesh_id = kReceiverMesh;
    from_receiver.p_before = p_v - glm::vec3(0.0f, 0.0f, 1.0f);
    from_receiver.mesh_before = Hit::kInvalidId;
  }

  // A point outside every box of every light.
  glm::vec3 outside_every_box() const {
    glm::vec3 upper(-std::numeric_limits<float>::infinity());
    for (const CausticLight& cl : map.lights())
      for (const CausticBox& b : cl.bvh.boxes()) upper = glm::max(upper, b.upper);
    return upper + glm::vec3(1.0f);
  }

  // The base strategy's light samples at the caster, per light (the streams direct() reads).
  std::vector<glm::vec3> base_per_light(const PrevVertex& prev, PathSampler& sampler) const {
    std::vector<glm::vec3> per_light(scene->lights().size(), glm::vec3(0.0f));
    uint64_t rays = 0;
    StandardNee::sum_over_lights(*scene, prev, sampler, [&](size_t index, float pmf, glm::vec2 u2) {
      const std::optional<LightSample> ls = standard.sample_light(*scene, index, pmf, si, u2);
      if (!ls) return glm::vec3(0.0f);
      per_light[index] = standard.shade(*scene, si, bsdf, *ls, pmf, bsdf.eval(si.wo, ls->wi), true,
                                        [&] { return bsdf.pdf(si.wo, ls->wi); }, &rays);
      return per_light[index];
    });
    return per_light;
  }

  WeightCase c;
  std::unique_ptr<Scene> scene;
  SneeSettings settings;
  CausticMap map;
  StandardNee standard;
  size_t light_a = 0, light_b = 0;
  glm::vec3 p_v{0.0f};
  SurfaceInteraction si;
  ShadingBsdf bsdf;
  int64_t caster = -1;
  PrevVertex from_receiver;
};

void expect_same(glm::vec3 a, glm::vec3 b, int k) {
  EXPECT_EQ(a.x, b.x) << "sample " << k;
  EXPECT_EQ(a.y, b.y) << "sample " << k;
  EXPECT_EQ(a.z, b.z) << "sample " << k;
}

// Next event estimation at the caster reached from an owned receiver point is the base
// strategy's without A's samples (all of them: A's box holds p_v whichever light point is
// drawn) and with B's unchanged, sample by sample on the same random streams.
TEST_P(CasterVertexWeights, NeeAtTheCasterDropsExactlyTheOwnedLightSamples) {
  const CausticNee<StandardNee> snee(standard, standard, map, settings, -1);
  int a_nonzero = 0, b_nonzero = 0;
  for (int k = 0; k < 256; ++k) {
    uint64_t rays = 0;
    PathSampler s1(3, 0, uint64_t(k), SamplerType::Independent, 1), s2 = s1, s3 = s1;
    const glm::vec3 L = snee.direct(*scene, si, bsdf, from_receiver, s1, &rays);
    const std::vector<glm::vec3> per_light = base_per_light(from_receiver, s2);
    const glm::vec3 base = standard.direct(*scene, si, bsdf, from_receiver, s3, &rays);
    glm::vec3 sum(0.0f);
    for (const glm::vec3& v : per_light) sum += v;
    expect_same(base, sum, k);  // the decomposition is the base strategy's estimate
    expect_same(L, per_light[light_b], k);
    a_nonzero += luminance(per_light[light_a]) > 0.0f;
    b_nonzero += luminance(per_light[light_b]) > 0.0f;
  }
  std::printf("[ %s ] of 256 samples A (owned) lit %d, B %d\n", c.name, a_nonzero, b_nonzero);
  EXPECT_GT(a_nonzero, 64);  // dropping A's samples took light away
  EXPECT_GT(b_nonzero, 64);
}

// The same vertex on paths caustic NEE does not own keeps the base strategy's estimate: the
// receiver point outside every box, the camera or a caster (not a receiver) before p_s.
TEST_P(CasterVertexWeights, NeeAtTheCasterOfNonOwnedPathsIsTheBase) {
  const CausticNee<StandardNee> snee(standard, standard, map, settings, -1);
  PrevVertex outside = from_receiver;
  outside.p = outside_every_box();
  ASSERT_FALSE(map.owns(light_a, caster, outside.p, glm::normalize(c.a - si.p), c.a));
  PrevVertex camera = from_receiver;
  camera.is_camera = true;
  camera.is_delta = true;
  camera.depth = 0;
  PrevVertex other_caster = from_receiver;
  other_caster.mesh_id = kCasterMesh;
  other_caster.prim_id = 1 - si.prim_id;
  int nonzero = 0;
  for (const PrevVertex* prev : {&outside, &camera, &other_caster})
    for (int k = 0; k < 64; ++k) {
      uint64_t rays = 0;
      PathSampler s1(5, 0, uint64_t(k), SamplerType::Independent, 1), s2 = s1;
      const glm::vec3 L = snee.direct(*scene, si, bsdf, *prev, s1, &rays);
      const glm::vec3 base = standard.direct(*scene, si, bsdf, *prev, s2, &rays);
      expect_same(L, base, k);
      nonzero += luminance(base) > 0.0f;
    }
  EXPECT_GT(nonzero, 96);
}

// The emitter found by BSDF sampling at the caster (trace_path's vertex): weight 0 for A
// on the owned path, the base strategy's weight for B, and for A on the same path from a
// receiver point outside every box or from the camera.
TEST_P(CasterVertexWeights, EmissionWeightOfTheBsdfSampledEmitter) {
  const CausticNee<StandardNee> snee(standard, standard, map, settings, -1);
  int hits[2] = {0, 0};
  Rng rng(11);
  for (int k = 0; k < 20000; ++k) {
    const std::optional<BsdfSample> bs =
        bsdf.sample(si.wo, rng.next_float(), {rng.next_float(), rng.next_float()}, {rng.next_float(), rng.next_float()});
    if (!bs || !(bs->pdf > 0.0f)) continue;
    RayDifferential rd;
    rd.ray.o = offset_ray_origin(si.p, si.ng, bs->wi);
    rd.ray.d = bs->wi;
    SurfaceInteraction hit;
    if (!scene->intersect(rd, &hit)) continue;
    const int light = scene->light_of(hit.mesh_id);
    if (light < 0) continue;
    PrevVertex prev{si.p, si.wo, bs->pdf, bs->is_delta, false, bs->has_density, bs->is_transmission, 2,
                    si.mesh_id, si.prim_id, p_v, kReceiverMesh, 1.0f / float(kPi), &bsdf};
    const float base = standard.emission_weight(*scene, prev, light, bs->wi, hit.p, hit.ng);
    const float w = snee.emission_weight(*scene, prev, light, bs->wi, hit.p, hit.ng);
    ASSERT_GT(base, 0.0f);
    if (size_t(light) == light_a) {
      EXPECT_EQ(w, 0.0f) << "sample " << k;
      PrevVertex outside = prev;
      outside.p_before = outside_every_box();
      EXPECT_EQ(snee.emission_weight(*scene, outside, light, bs->wi, hit.p, hit.ng), base);
      PrevVertex first_hit = prev;  // the camera saw p_s: no receiver before it
      first_hit.depth = 1;
      first_hit.mesh_before = Hit::kInvalidId;
      EXPECT_EQ(snee.emission_weight(*scene, first_hit, light, bs->wi, hit.p, hit.ng), base);
    } else {
      EXPECT_EQ(w, base) << "sample " << k;
    }
    ++hits[size_t(light) == light_a ? 0 : 1];
  }
  std::printf("[ %s ] BSDF-sampled hits: A %d, B %d\n", c.name, hits[0], hits[1]);
  if (!c.a_is_point) {
    EXPECT_GT(hits[0], 20);
  }
  EXPECT_GT(hits[1], 10);
}

INSTANTIATE_TEST_SUITE_P(CausticPartition, CasterVertexWeights, ::testing::Range(0, 3),
                         [](const ::testing::TestParamInfo<int>& p) { return weight_cases()[size_t(p.param)].name; });

}  // namespace
}  // namespace glint
