// tests/transport/test_caustic_nee.cpp — caustic NEE against closed forms (a point light
// over a mirror, a pool), its partition with the path tracer (ownership weights, PT+SNEE =
// PT on a rough caster; more in test_caustic_partition.cpp), and what it must not do (a
// closed glass sphere).
#include <glint/snee/caustic_precompute.h>
#include <glint/transport/caustic_nee.h>
#include <glint/transport/path_tracer.h>

#include "support/estimate.h"
#include "support/render.h"
#include "support/snee_agreement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace glint {
namespace {

using test::load_scene_xml;
using test::wrap_scene;

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// A unit-albedo diffuse receiver sheet at height z facing down, half size h.
std::string ceiling(double z, double h) {
  return "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"" + num(h) +
         "\"/><rotate x=\"1\" angle=\"180\"/><translate z=\"" + num(z) +
         "\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf></shape>\n";
}

// The receiver point at (x, y) on a horizontal receiver, seen from below (above when from_above).
SurfaceInteraction receiver_hit(const Scene& scene, glm::vec3 p, bool from_above) {
  RayDifferential rd;
  rd.ray.o = p + glm::vec3(0.0f, 0.0f, from_above ? 1e-2f : -1e-2f);
  rd.ray.d = glm::vec3(0.0f, 0.0f, from_above ? -1.0f : 1.0f);
  SurfaceInteraction si;
  EXPECT_TRUE(scene.intersect(rd, &si));
  return si;
}

// E at the receiver point from caustic NEE alone: π L / ρ for a unit-albedo Lambertian.
double caustic_irradiance(const Scene& scene, const CausticMap& map, const SneeSettings& s,
                          const SurfaceInteraction& si, int samples) {
  const ShadingBsdf bsdf = scene.material_of(si.mesh_id).at(si);
  test::MeanEstimator<> acc;
  uint64_t rays = 0;
  for (int k = 0; k < samples; ++k) {
    PathSampler sampler(7, 0, uint64_t(k), SamplerType::Independent, samples);
    acc.add(double(luminance(caustic_radiance(scene, map, s, si, bsdf, sampler, &rays))) * kPi);
  }
  return acc.estimate().mean;
}

SneeSettings exact_settings() {
  SneeSettings s;
  s.prune_threshold = 0.0f;  // no pruning: deterministic for smooth casters and point lights
  s.subdivision = 20.0f;
  return s;
}

// A point light at height a over a perfect mirror (z = 0, 4 × 4), a receiver at height b
// facing down: E = I · |n_v·ω| / d², d = |p_v − p_l'|, p_l' the light mirrored in the
// plane; 0 where the reflection point is off the mirror. The far-field error of the smooth
// solve shrinks as the subdivision N grows.
TEST(CausticNee, PointLightOverMirrorMatchesTheMirroredLight) {
  const double a = 0.5, b = 1.0, I = 10.0;
  const std::string xml = wrap_scene(
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"2\"/></transform>"
      "<bsdf type=\"conductor\"><string name=\"material\" value=\"none\"/></bsdf></shape>\n" +
      ceiling(b, 9.0) + "<emitter type=\"point\"><point name=\"position\" x=\"0.1\" y=\"0\" z=\"" + num(a) +
      "\"/><rgb name=\"intensity\" value=\"" + num(I) + "\"/></emitter>\n");
  const auto scene = load_scene_xml(xml);
  SneeSettings s = exact_settings();
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_EQ(map.lights().size(), 1u);
  const glm::dvec3 light_mirrored(0.1, 0.0, -a);
  double worst[2] = {0.0, 0.0};
  const float subdivision[2] = {5.0f, 20.0f};
  for (int k = 0; k < 2; ++k) {
    s.subdivision = subdivision[k];
    for (double x : {0.1, 0.35, 0.8, 1.5, 4.0}) {
      const SurfaceInteraction si = receiver_hit(*scene, glm::vec3(float(x), 0.2f, float(b)), false);
      const double E = caustic_irradiance(*scene, map, s, si, 4);
      const glm::dvec3 d = glm::dvec3(si.p) - light_mirrored;
      const double expected = I * ((a + b) / glm::length(d)) / glm::dot(d, d);  // |n_v·ω| = (a + b)/d
      worst[k] = std::max(worst[k], std::abs(E / expected - 1.0));
    }
    // The reflection point of x = 7 is at 2.4, off the mirror.
    const SurfaceInteraction off = receiver_hit(*scene, glm::vec3(7.0f, 0.2f, float(b)), false);
    EXPECT_EQ(caustic_irradiance(*scene, map, s, off, 2), 0.0);
  }
  EXPECT_LT(worst[1], 1e-2);
  EXPECT_LT(worst[1], worst[0]);
}

// A point light at the focus of a paraboloid mirror z = r²/(4f): every reflected ray leaves
// parallel to the axis, and a plane above receives E = I / d², d = f + r²/(4f) the distance
// from the focus to the mirror point below (dΩ = dA cos α / d² and the beam's cross-section
// dA cos α). The tessellated mirror (a lathe, smooth normals) converges as it is refined.
TEST(CausticNee, PointLightAtTheFocusOfAParaboloid) {
  const double f = 0.5, h = 2.0, I = 4.0;
  auto render_error = [&](int profile_points, int segments) {
    std::string profile;
    for (int i = 0; i < profile_points; ++i) {
      const double r = 1.0 * i / (profile_points - 1);
      profile += (i ? ", " : "") + num(r) + " " + num(r * r / (4.0 * f));
    }
    const std::string xml = wrap_scene(
        "<shape type=\"lathe\"><string name=\"profile\" value=\"" + profile + "\"/><integer name=\"segments\" value=\"" +
        std::to_string(segments) + "\"/><boolean name=\"flip_normals\" value=\"true\"/>"
        "<bsdf type=\"conductor\"><string name=\"material\" value=\"none\"/></bsdf></shape>\n" +
        ceiling(h, 3.0) + "<emitter type=\"point\"><point name=\"position\" x=\"0\" y=\"0\" z=\"" + num(f) +
        "\"/><rgb name=\"intensity\" value=\"" + num(I) + "\"/></emitter>\n");
    const auto scene = load_scene_xml(xml);
    const SneeSettings s = exact_settings();
    const CausticMap map = precompute_caustics(*scene, s);
    double worst = 0.0;
    for (double r : {0.25, 0.5, 0.75}) {
      const SurfaceInteraction si = receiver_hit(*scene, glm::vec3(float(r), 0.1f, float(h)), false);
      const double rr = glm::length(glm::dvec2(si.p.x, si.p.y));
      const double d = f + rr * rr / (4.0 * f);
      worst = std::max(worst, std::abs(caustic_irradiance(*scene, map, s, si, 2) / (I / (d * d)) - 1.0));
    }
    return worst;
  };
  const double coarse = render_error(6, 32), fine = render_error(24, 128);
  EXPECT_LT(fine, 0.05);
  EXPECT_LT(fine, coarse);
}

// A point light at height a above water (η = 1.33, z = 0), a floor at depth b below it: on
// the axis E = I (1 − F₀) / (a + b/η)² (paraxial flux conservation).
TEST(CausticNee, PoolFloorBelowThePointLight) {
  const double a = 1.0, b = 0.5, eta = 1.33, I = 5.0;
  const std::string xml = wrap_scene(
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/></transform>"
      "<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.33\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"6\"/><translate z=\"" + num(-b) +
      "\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf></shape>\n"
      "<emitter type=\"point\"><point name=\"position\" x=\"0\" y=\"0\" z=\"" + num(a) +
      "\"/><rgb name=\"intensity\" value=\"" + num(I) + "\"/></emitter>\n");
  const auto scene = load_scene_xml(xml);
  const SneeSettings s = exact_settings();
  const CausticMap map = precompute_caustics(*scene, s);
  const SurfaceInteraction si = receiver_hit(*scene, glm::vec3(0.0f, 0.0f, float(-b)), true);
  const double E = caustic_irradiance(*scene, map, s, si, 4);
  const double F0 = std::pow((eta - 1.0) / (eta + 1.0), 2.0);
  const double expected = I * (1.0 - F0) / std::pow(a + b / eta, 2.0);
  EXPECT_NEAR(E, expected, 5e-3 * expected);
}

// A closed glass sphere: a refracted precomputation ray meets the sphere again (a second
// specular vertex), so caustic NEE has no refraction boxes; the path tracer keeps them.
TEST(CausticNee, ClosedGlassSphereHasNoRefractionBoxes) {
  const std::string xml = wrap_scene(
      "<shape type=\"sphere\"><float name=\"radius\" value=\"0.5\"/><point name=\"center\" x=\"0\" y=\"0\" z=\"1\"/>"
      "<bsdf type=\"dielectric\"/></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"4\"/></transform></shape>\n"
      "<emitter type=\"point\"><point name=\"position\" x=\"0\" y=\"0\" z=\"3\"/></emitter>\n");
  const auto scene = load_scene_xml(xml);
  SneeSettings s;
  s.rays_smooth = 64;
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_EQ(map.lights().size(), 1u);
  size_t refracted = 0, reflected = 0;
  for (const CausticBox& box : map.lights()[0].bvh.boxes()) (box.refracted ? refracted : reflected) += 1;
  EXPECT_EQ(refracted, 0u);
  EXPECT_GT(reflected, 0u);  // the outer reflection reaches the floor: a caustic path
}

// The partition: a path light → caster → p_v that caustic NEE owns has weight 0 for the
// emitter found after BSDF sampling at the caster; one outside every box keeps the base
// strategy's weight.
TEST(CausticNee, OwnedPathsHaveEmissionWeightZero) {
  const std::string xml = wrap_scene(
      "<shape type=\"rectangle\"><bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.2\"/>"
      "<string name=\"material\" value=\"Al\"/></bsdf></shape>\n" +
      ceiling(1.0, 6.0) +
      "<shape type=\"sphere\"><float name=\"radius\" value=\"0.05\"/><point name=\"center\" x=\"0\" y=\"0\" z=\"0.6\"/>"
      "<emitter type=\"area\"><rgb name=\"radiance\" value=\"100\"/></emitter></shape>\n");
  const auto scene = load_scene_xml(xml);
  SneeSettings s;
  s.rays_rough = 256;
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_FALSE(map.empty());
  const StandardNee standard;
  const CausticNee<StandardNee> snee(standard, standard, map, s, -1);
  const uint32_t ceiling_mesh = 1;
  const int light = scene->light_of(2);
  ASSERT_GE(light, 0);
  const CausticLight* cl = map.light(size_t(light));
  ASSERT_NE(cl, nullptr);
  const CausticBox& box = cl->bvh.boxes()[0];
  const glm::vec3 inside = 0.5f * (box.lower + box.upper);
  PrevVertex prev = test::caster_vertex(map, box, ceiling_mesh, glm::vec3(0.0f), inside);
  EXPECT_EQ(snee.emission_weight(*scene, prev, light, glm::vec3(0, 0, 1), glm::vec3(0, 0, 0.55f), glm::vec3(0, 0, -1)), 0.0f);
  prev.p_before = box.upper + glm::vec3(10.0f);  // outside every box
  EXPECT_GT(snee.emission_weight(*scene, prev, light, glm::vec3(0, 0, 1), glm::vec3(0, 0, 0.55f), glm::vec3(0, 0, -1)), 0.0f);
  prev.p_before = inside;
  prev.mesh_before = Hit::kInvalidId;  // the camera before the caster: not a caustic path
  EXPECT_GT(snee.emission_weight(*scene, prev, light, glm::vec3(0, 0, 1), glm::vec3(0, 0, 0.55f), glm::vec3(0, 0, -1)), 0.0f);
}

// The receiver of the caster tests: a diffuse wall (albedo 0.8) at x = 1.5 facing −x, and a
// sphere light of the given radius and radiance at (−1, y, 1).
std::string wall_and_sphere_light(const std::string& radius, const std::string& y, const std::string& radiance) {
  return "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"1.5\"/><rotate y=\"1\" angle=\"-90\"/>"
         "<translate x=\"1.5\" z=\"1\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n"
         "<shape type=\"sphere\"><float name=\"radius\" value=\"" + radius + "\"/><point name=\"center\" x=\"-1\" y=\"" + y +
         "\" z=\"1\"/><emitter type=\"area\"><rgb name=\"radiance\" value=\"" + radiance + "\"/></emitter></shape>\n";
}

// PT + caustic NEE converges to PT on a rough caster (area light: the path tracer samples
// every path too). 16 independent seeds of each: the 4 × 4-pixel block means agree by a
// z-test on their seed-to-seed standard errors, and so does the total energy, within
// 0.5% as well. The caustic paths caustic NEE takes over carry about a sixth of the
// image's energy; the path tracer, cheap per sample and the noisier on them, gets 32× the
// samples. Each total's standard error is ≈ 0.06–0.12%, their difference's ≈ 0.1–0.15%, so
// 0.5% is ≳ 3.5σ (a 3% bias in caustic NEE's rough estimate fails both checks).
TEST(CausticNee, RoughCasterAgreesWithThePathTracer) {
  // A rough silver mirror in z = 0 lit from the side, its caustic on a wall at x = 1.5.
  const std::string body =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/></transform>"
      "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.15\"/><string name=\"material\" value=\"Ag\"/></bsdf></shape>\n" +
      wall_and_sphere_light("0.1", "0", "30");
  const std::string xml = test::scene_xml(body, "-1.2, 0.3, 1.3", "1.5, 0, 1.2", 16, 16, 60, 4, "box", "0, 0, 1");
  SceneDesc desc = parse_scene_string(xml, GLINT_SOURCE_DIR "/tests/data/scenes", {}, "rough.xml");
  const auto scene = Scene::load(desc);
  SneeSettings s;
  s.rays_rough = 256;
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_FALSE(map.empty());
  test::expect_snee_agrees_with_pt(*scene, map, s, 16, 1024, 32, 0.005);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// A smooth curved mirror (a `waves` surface, with caustic folds) under a sphere light: the
// paths through it are shared by caustic NEE and BSDF sampling at the wall (snee/caustic_mis.h)
// and PT + caustic NEE still converges to PT. Its smooth values are linearised (the far-field
// secant of the ray map: PT + caustic NEE comes out ~0.9% low under the small light, whatever
// N), so the energy is checked to 2%. The path tracer takes 2048 samples: its fold fireflies
// are heavy-tailed, and at 512 its block means fall short and their spread is underestimated.
TEST(CausticNee, SmoothCasterUnderAnAreaLightAgreesWithThePathTracer) {
  // A small light (caustic NEE's share w ≈ 1 but at the folds) and a large near one (w ≈ 0.5–0.9).
  const struct {
    const char *radius, *y;
  } lights[] = {{"0.2", "0"}, {"0.5", "-0.9"}};
  for (const auto& [radius, y] : lights) {
    const std::string body =
        "<shape type=\"waves\"><integer name=\"resolution\" value=\"24\"/><float name=\"slope\" value=\"0.12\"/>"
        "<float name=\"wavelength\" value=\"0.6\"/><transform name=\"to_world\"><scale value=\"0.5\"/></transform>"
        "<bsdf type=\"conductor\"><string name=\"material\" value=\"Ag\"/></bsdf></shape>\n" +
        wall_and_sphere_light(radius, y, "10");
    const std::string xml = test::scene_xml(body, "-1.2, 0.3, 1.3", "1.5, 0, 1.2", 16, 16, 60, 4, "box", "0, 0, 1");
    const auto scene = test::load_scene_xml(xml);
    SneeSettings s;
    s.subdivision = 20.0f;
    const CausticMap map = precompute_caustics(*scene, s);
    ASSERT_FALSE(map.empty());
    std::printf("[ snee+pt  ] sphere light of radius %s\n", radius);
    test::expect_snee_agrees_with_pt(*scene, map, s, 16, 2048, 64, 0.02);
  }
}

// The weights of an owned smooth path: caustic NEE, caster sampling and BSDF sampling each
// strictly between 0 and 1 and summing to 1 for a receiver that samples the path; 0 at BSDF
// sampling when it does not.
TEST(CausticNee, OwnedSmoothPathsAreSharedWithBsdfSampling) {
  const std::string xml = wrap_scene(
      "<shape type=\"rectangle\"><bsdf type=\"conductor\"><string name=\"material\" value=\"Al\"/></bsdf></shape>\n" +
      ceiling(1.0, 6.0) +
      "<shape type=\"sphere\"><float name=\"radius\" value=\"0.05\"/><point name=\"center\" x=\"0\" y=\"0\" z=\"0.6\"/>"
      "<emitter type=\"area\"><rgb name=\"radiance\" value=\"100\"/></emitter></shape>\n");
  const auto scene = load_scene_xml(xml);
  const SneeSettings s;
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_FALSE(map.empty());
  const StandardNee standard;
  const CausticNee<StandardNee> snee(standard, standard, map, s, -1);
  const int light = scene->light_of(2);
  ASSERT_GE(light, 0);
  // The path (0.1, 0, 1) on the ceiling → the mirror → the light's lowest point (0, 0, 0.55).
  const glm::vec3 p_v(0.1f, 0.0f, 1.0f), p_l(0.0f, 0.0f, 0.55f), n_l(0.0f, 0.0f, -1.0f);
  const float t = p_v.z / (p_v.z + p_l.z);  // the image source: the path meets z = 0 at p_s
  const glm::vec3 p_s = p_v + t * (glm::vec3(p_l.x, p_l.y, -p_l.z) - p_v);
  const int64_t c = map.casters().index_of(0, 0) >= 0 && map.owns(size_t(light), map.casters().index_of(0, 0), p_v,
                                                                      glm::normalize(p_l - p_s), p_l)
                        ? map.casters().index_of(0, 0)
                        : map.casters().index_of(0, 1);
  ASSERT_TRUE(map.owns(size_t(light), c, p_v, glm::normalize(p_l - p_s), p_l));
  PrevVertex prev;
  prev.is_camera = false;
  prev.is_delta = true;
  prev.depth = 2;
  prev.mesh_id = map.casters().mesh_of(uint32_t(c));
  prev.prim_id = map.casters().prim_of(uint32_t(c));
  prev.mesh_before = 1;
  prev.p = p_s;
  prev.p_before = p_v;
  const glm::vec3 dir = glm::normalize(p_l - p_s);
  // A Lambertian ceiling samples the direction towards p_s with cos θ / π.
  prev.pdf_before = std::abs(glm::normalize(p_s - p_v).z) / float(kPi);
  const float w_bsdf = snee.emission_weight(*scene, prev, light, dir, p_l, n_l);
  const CausticLight* cl = map.light(size_t(light));
  const double omega = map.caster_sampling_solid_angle(*cl, p_v);
  ASSERT_GT(omega, 0.0);
  const CausticSmoothWeights w =
      caustic_smooth_weights(map.casters().triangle(uint32_t(c)), map.casters().lobe(uint32_t(c), false), p_v, p_s, p_l,
                             n_l, cl->point_pdf(p_l, n_l), prev.pdf_before,
                             float(caster_sampling_pdf(map.casters().triangle(uint32_t(c)), p_v, p_s, omega)));
  std::printf("[ weights  ] smooth owned path: caustic NEE %.4f, caster sampling %.4f, BSDF sampling %.4f\n", w.snee,
              w.caster, w_bsdf);
  EXPECT_EQ(w_bsdf, w.bsdf);
  EXPECT_GT(w_bsdf, 0.0f);
  EXPECT_GT(w.snee, 0.0f);
  EXPECT_GT(w.caster, 0.0f);
  EXPECT_NEAR(w.snee + w.caster + w_bsdf, 1.0f, 1e-6f);
  // The light's back half does not face the casters: caustic NEE never draws a point there.
  EXPECT_EQ(cl->point_pdf(glm::vec3(0.0f, 0.0f, 0.65f), glm::vec3(0.0f, 0.0f, 1.0f)), 0.0f);
  prev.pdf_before = 0.0f;
  EXPECT_EQ(snee.emission_weight(*scene, prev, light, dir, p_l, n_l), 0.0f);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// A two-sided rough mirror lit from the side by a sphere light that straddles its plane: a
// receiver point below the plane but inside the padded reflection box is reached only by
// light from behind the mirror, which a conductor's caustic NEE does not own (CausticMap::owns,
// front only). Caustic NEE must give it nothing — the path tracer keeps those paths — while
// a point above the plane gets light.
TEST(CausticNee, TwoSidedConductorLitFromBehindIsThePathTracers) {
  const std::string xml = test::wrap_scene(
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/></transform>"
      "<bsdf type=\"twosided\"><bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.2\"/>"
      "<string name=\"material\" value=\"Al\"/></bsdf></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate y=\"1\" angle=\"-90\"/><translate x=\"1\"/></transform>"
      "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n"
      "<shape type=\"sphere\"><float name=\"radius\" value=\"0.3\"/><point name=\"center\" x=\"-0.9\" y=\"0\" z=\"0\"/>"
      "<emitter type=\"area\"><rgb name=\"radiance\" value=\"10\"/></emitter></shape>\n");
  const auto scene = load_scene_xml(xml);
  SneeSettings s;
  s.rays_rough = 2000;
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_FALSE(map.empty());
  float z_low = 0.0f;
  for (const CausticBox& b : map.lights()[0].bvh.boxes()) z_low = std::min(z_low, b.lower.z);
  ASSERT_LT(z_low, -0.01f);  // the padding reaches below the plane
  for (const float z : {0.5f * z_low, 0.05f}) {
    RayDifferential rd;
    rd.ray.o = glm::vec3(0.5f, 0.0f, z);
    rd.ray.d = glm::vec3(1.0f, 0.0f, 0.0f);
    SurfaceInteraction si;
    ASSERT_TRUE(scene->intersect(rd, &si));
    const ShadingBsdf bsdf = scene->material_of(si.mesh_id).at(si);
    double sum = 0.0;
    uint64_t rays = 0;
    for (int k = 0; k < 4000; ++k) {
      PathSampler sampler(7, 0, uint64_t(k), SamplerType::Independent, 1);
      sum += double(luminance(caustic_radiance(*scene, map, s, si, bsdf, sampler, &rays)));
    }
    if (z < 0.0f) EXPECT_EQ(sum, 0.0) << "below the mirror";
    else EXPECT_GT(sum, 0.0) << "above the mirror";
  }
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Queries after a diffuse bounce are made with probability snee_indirect and weighted by its
// inverse (a Russian roulette on the technique): the image's expectation must not depend on
// it. A rough mirror throws its caustic on a wall; the camera sees a ceiling lit by that wall
// (receivers after a diffuse bounce) and by the mirror directly.
TEST(CausticNee, IndirectQueryProbabilityKeepsTheMean) {
  const std::string body =
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/></transform>"
      "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.15\"/><string name=\"material\" value=\"Ag\"/></bsdf></shape>\n"
      "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"2\"/><rotate x=\"1\" angle=\"180\"/>"
      "<translate z=\"2.2\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n" +
      wall_and_sphere_light("0.1", "0", "30");
  const std::string xml = test::scene_xml(body, "0.2, 0, 0.3", "0.4, 0, 2.2", 16, 16, 70, 5, "box", "1, 0, 0");
  const auto scene = test::load_scene_xml(xml);
  SneeSettings s;
  s.rays_rough = 256;
  const CausticMap map = precompute_caustics(*scene, s);
  ASSERT_FALSE(map.empty());
  test::MeanEstimator<> totals[2];
  for (int seed = 0; seed < 8; ++seed)
    for (int k = 0; k < 2; ++k) {
      RenderOptions o;
      o.spp = 16;
      o.seed = uint64_t(seed) + 1 + 1000 * uint64_t(k);
      o.caustics = &map;
      o.snee = s;
      o.snee.indirect_probability = k == 0 ? 1.0f : 0.25f;
      const Image im = render(*scene, o).film.develop();
      double total = 0.0;
      for (float v : im.pixels) total += double(v);
      totals[k].add(total);
    }
  const test::Estimate<> a = totals[0].estimate(test::StderrDivisor::NMinus1),
                         b = totals[1].estimate(test::StderrDivisor::NMinus1);
  const double z = (b.mean - a.mean) / std::sqrt(a.stderr_ * a.stderr_ + b.stderr_ * b.stderr_);
  std::printf("[ indirect ] p = 1: %.5g ± %.2f%%, p = 0.25: %.5g ± %.2f%% (z %.2f)\n", a.mean,
              100.0 * a.stderr_ / a.mean, b.mean, 100.0 * b.stderr_ / b.mean, z);
  EXPECT_LT(std::abs(z), 4.0);
  EXPECT_NEAR(b.mean / a.mean, 1.0, 0.02);
}

}  // namespace
}  // namespace glint
