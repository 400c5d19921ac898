// tests/transport/test_mis_weights.cpp — the rule of every light-transport strategy
// (transport/strategy.h), checked deterministically: for one path, the weight light sampling
// gives its last segment (light_weight) and the weight BSDF sampling keeps for the emission
// it finds along the same segment (emission_weight) sum to 1 — at every vertex kind (closed
// BSDFs, glint conductors with and without the pixel footprint, rough and smooth, glint
// dielectrics reflecting and refracting) and every light kind (sphere, rectangle,
// environment map, several lights chosen by power). Image tests would need a 10% error in
// one side's density to move their means by more than their noise; here it fails outright.
#include "support/render.h"

#include <glint/core/rng.h>
#include <glint/transport/glint_nee.h>
#include <glint/transport/path_tracer.h>

#include <gtest/gtest.h>

#include <string>

namespace glint::test {
namespace {

constexpr int kRes = 32;
const glm::vec3 kEye(0.0f, 3.0f, 3.0f);

std::string sphere_light(const std::string& centre, double radius, double radiance = 20.0) {
  return "<shape type=\"sphere\"><point name=\"center\" " + centre + "/><float name=\"radius\" value=\"" +
         std::to_string(radius) + "\"/><emitter type=\"area\"><rgb name=\"radiance\" value=\"" +
         std::to_string(radiance) + "\"/></emitter></shape>\n";
}

const std::string kSky = "<emitter type=\"envmap\"><string name=\"filename\" value=\"" GLINT_SOURCE_DIR
                         "/scenes/textures/sky.exr\"/></emitter>\n";
// A large rectangle light above and behind the plate, facing it.
const std::string kPanel =
    "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"1.5\"/><rotate x=\"1\" angle=\"60\"/>"
    "<translate y=\"2.5\" z=\"-2.5\"/></transform><emitter type=\"area\"><rgb name=\"radiance\" value=\"5\"/>"
    "</emitter></shape>\n";

// A 6×6 plate (the view sees nothing else) of `bsdf` under `lights`, Gaussian pixel filter.
std::unique_ptr<Scene> plate(const std::string& bsdf, const std::string& lights) {
  SceneLoadOptions options;
  options.map_cache_dir = GLINT_TEST_TMP_DIR "/glint-maps";
  const std::string xml = scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                                    "<rotate x=\"1\" angle=\"-90\"/></transform>" + bsdf + "</shape>\n" + lights,
                                    "0, 3, 3", "0, 0, 0", kRes, kRes, 30.0, -1, "gaussian");
  return load_scene_xml(xml, options, "mis-weights.xml");
}

// Bumps steep enough that the lobe does not cover a footprint's slopes (GlintBsdf::choose).
std::string glint(double alpha, double tiling, const std::string& base = "<string name=\"material\" value=\"Cu\"/>") {
  return "<bsdf type=\"glint\"><string name=\"normalmap\" value=\"bumps:128:seed=2:strength=0.3:feature=16\"/>"
         "<float name=\"alpha\" value=\"" +
         std::to_string(alpha) + "\"/><float name=\"tiling\" value=\"" + std::to_string(tiling) + "\"/>" + base +
         "</bsdf>";
}
const std::string kGlass = "<float name=\"int_ior\" value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/>";

struct WeightCounts {
  int paths = 0;  // BSDF-sampled segments that found emission
  int mixed = 0;  // of which both weights lie in (0.01, 0.99)
  int glint = 0;  // of which at glint vertices
  int delta = 0;  // delta-lobe samples that found emission (light sampling cannot make them)
};

// For BSDF samples at pixels across the plate — first hits (the camera's PixelSample, the
// renderer's) or, with `secondary`, the same points reached from a previous diffuse-like
// vertex — trace each sampled ray; where it finds emission, the light sample of the same
// segment must have light_weight = 1 − emission_weight.
template <LightTransportStrategy Strategy>
WeightCounts expect_weights_sum_to_one(const Scene& scene, const Strategy& strategy, bool secondary,
                                       const std::string& what) {
  WeightCounts counts;
  Rng rng(17);
  for (int py = 1; py < kRes; py += 3)
    for (int px = 1; px < kRes; px += 3) {
      PixelSample pixel;
      pixel.filter_sigma = 0.5f;
      pixel.filter_radius = 2.0f;
      pixel.centre = scene.camera().generate_ray(glm::vec2(float(px) + 0.5f, float(py) + 0.5f));
      pixel.offset = glm::vec2(rng.next_float() - 0.5f, rng.next_float() - 0.5f);
      const RayDifferential rd = scene.camera().generate_ray(glm::vec2(float(px) + 0.5f, float(py) + 0.5f) + pixel.offset);
      SurfaceInteraction si;
      if (!scene.intersect(rd, &si)) continue;
      PrevVertex prev;
      prev.p = rd.ray.o;
      prev.is_camera = !secondary;
      prev.is_delta = !secondary;
      prev.has_density = true;
      prev.pdf = 0.3f;  // a density the previous vertex drew the ray with (secondary hits)
      prev.depth = secondary ? 1 : 0;
      const glm::vec2 u_hit(rng.next_float(), rng.next_float());
      const ShadingBsdf bsdf = scene.material_of(si.mesh_id).at(si, u_hit, secondary ? nullptr : &pixel);
      if (bsdf.black || bsdf.is_delta()) continue;
      for (int k = 0; k < 24; ++k) {
        const glm::vec2 u2(rng.next_float(), rng.next_float()), u2b(rng.next_float(), rng.next_float());
        const std::optional<BsdfSample> bs = bsdf.sample(si.wo, rng.next_float(), u2, u2b, rng.next_float());
        if (!bs || !(bs->pdf > 0.0f)) continue;
        const PrevVertex at = PrevVertex::after_sample(si, *bs, prev.depth + 1, prev, &bsdf);
        const RayDifferential ray = spawn_ray(rd, si, bsdf.frame.n, bs->wi, bs->is_delta, bs->is_transmission,
                                              bs->eta, 0.1f, bs->origin_offset);
        // The light sample of the same light point, as light sampling at si would have drawn
        // it (a sample from the pixel footprint leaves from p(t), BsdfSample::origin_offset).
        auto check = [&](int light_index, glm::vec3 p_light, glm::vec3 n_light, bool infinite) {
          const Light& light = scene.lights()[static_cast<size_t>(light_index)];
          LightSample ls;
          ls.wi = infinite ? bs->wi : glm::normalize(p_light - si.p);
          ls.dist = infinite ? std::numeric_limits<float>::infinity() : glm::length(p_light - si.p);
          ls.pdf = light_pdf_li(light, LightSampleContext{si.p}, ls.wi, p_light, n_light);
          if (!(ls.pdf > 0.0f)) return;
          const float w_bsdf = strategy.emission_weight(scene, at, light_index, bs->wi, p_light, n_light);
          if (bs->is_delta) {  // a delta lobe of a BSDF with smooth lobes too (plastic): BSDF sampling's alone
            ++counts.delta;
            EXPECT_EQ(w_bsdf, 1.0f) << what << ": pixel " << px << "," << py << ", a delta sample";
            return;
          }
          const float w_light = strategy.light_weight(scene, si, bsdf, prev, light_index, ls);
          ++counts.paths;
          counts.glint += bsdf.glint.has_value();
          counts.mixed += w_light > 0.01f && w_light < 0.99f;
          // Single-precision densities, recomputed from the two ends of the segment.
          EXPECT_NEAR(w_light + w_bsdf, 1.0f, 3e-4f)
              << what << ": pixel " << px << "," << py << ", light " << light_index << ": light sampling "
              << w_light << " + BSDF sampling " << w_bsdf;
        };
        SurfaceInteraction hit;
        if (!scene.intersect(ray, &hit)) {
          for (uint32_t li : scene.infinite_lights()) check(static_cast<int>(li), glm::vec3(0.0f), glm::vec3(0.0f), true);
        } else if (const int li = scene.light_of(hit.mesh_id); li >= 0 && glm::dot(hit.wo, hit.ng) > 0.0f) {
          check(li, hit.p, hit.ng, false);
        }
      }
    }
  return counts;
}

struct Case {
  std::string name, bsdf, lights;
  bool glint;         // the vertices are glint vertices
  bool expect_mixed;  // MIS mixes the techniques here (else one takes each path alone)
  bool expect_delta = false;  // delta-lobe samples find emission
};

void run(const Case& c) {
  const auto scene = plate(c.bsdf, c.lights);
  const StandardNee standard;
  const GlintNee strategy(standard);
  for (bool secondary : {false, true}) {
    const std::string what = c.name + (secondary ? ", secondary hit" : ", first hit");
    const WeightCounts n = expect_weights_sum_to_one(*scene, strategy, secondary, what);
    EXPECT_GE(n.paths, 100) << what << ": too few BSDF samples found emission";
    if (c.glint) {
      // (a few hit footprints, whose slopes the lobe covers, go to plain normal mapping)
      EXPECT_GE(n.glint, 0.9 * n.paths) << what << ": the vertices must be glint vertices";
    }
    if (c.expect_mixed) {
      EXPECT_GE(n.mixed, 20) << what << ": MIS must mix the techniques";
    }
    EXPECT_EQ(n.delta > 0, c.expect_delta) << what << ": " << n.delta << " delta samples found emission";
  }
}

TEST(MisWeights, ClosedFormBsdfsSumToOne) {
  run({"diffuse", "<bsdf type=\"diffuse\"/>", sphere_light("x=\"0\" y=\"2.2\" z=\"-2\"", 0.8) + kSky, false, true});
  run({"rough conductor", "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.3\"/></bsdf>",
       kPanel + kSky, false, true});
  run({"rough dielectric", "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.3\"/>" + kGlass + "</bsdf>",
       kPanel + sphere_light("x=\"0\" y=\"-2.2\" z=\"-1\"", 1.0), false, true});
  // Mitsuba's plastics and a blend with a mirror: the smooth lobes shared by MIS, the delta
  // lobes BSDF sampling's alone.
  run({"plastic", "<bsdf type=\"plastic\"/>", kPanel + kSky, false, true, true});
  run({"rough plastic", "<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.2\"/></bsdf>", kPanel + kSky,
       false, true});
  run({"blend of diffuse and mirror", "<bsdf type=\"blendbsdf\"><bsdf type=\"diffuse\"/><bsdf type=\"conductor\"/></bsdf>",
       kPanel + kSky, false, true, true});
}

TEST(MisWeights, SeveralLightsChosenByPowerSumToOne) {
  std::string lights;
  for (int i = 0; i < 6; ++i)
    lights += sphere_light("x=\"" + std::to_string(-2.5 + i) + "\" y=\"2\" z=\"-2\"", 0.4, 5.0 + 3.0 * i);
  run({"six sphere lights", "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.4\"/></bsdf>", lights, false, true});
}

// A dim point light keeps the glints under the wide panel (GlintBsdf::choose); it is a delta
// light, which no BSDF sample finds, so the segments checked are still the panel's and the sky's.
const std::string kPoint = "<emitter type=\"point\"><point name=\"position\" x=\"1\" y=\"3\" z=\"-1\"/>"
                           "<rgb name=\"intensity\" value=\"1\"/></emitter>\n";

TEST(MisWeights, GlintConductorsSumToOne) {
  // First hits have the pixel footprint (BSDF sampling from it, MIS with environments),
  // secondary hits their own footprint: ~6 texels per pixel at tiling 4, ~35 at 24.
  run({"rough glint conductor", glint(0.1, 4.0), kPanel + kSky + kPoint, true, true});
  run({"rough glint conductor, pixel footprint", glint(0.1, 24.0), kPanel + kSky + kPoint, true, true});
  run({"smooth glint conductor", glint(0.0, 4.0), kPanel + kSky + kPoint, true, false});
}

TEST(MisWeights, GlintDielectricsSumToOne) {
  const std::string below = sphere_light("x=\"0\" y=\"-2.2\" z=\"-1\"", 1.0);
  run({"rough glint dielectric", glint(0.1, 4.0, kGlass), kPanel + below + kSky + kPoint, true, true});
  run({"rough glint dielectric, tiling 24", glint(0.1, 24.0, kGlass), kPanel + below + kSky + kPoint, true, true});
  run({"smooth glint dielectric", glint(0.0, 4.0, kGlass), kPanel + below + kSky + kPoint, true, false});
}

}  // namespace
}  // namespace glint::test
