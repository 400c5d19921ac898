// Cut-outs (Mitsuba's mask, src/render/cutout.h): holes the ray intersector skips for
// intersect and occluded alike; fractional opacity kept with its probability; the mask
// bsdf's placement rules; a masked furnace that stays white.
#include <glint/core/error.h>
#include <glint/core/rng.h>
#include "render/accel.h"
#include "render/cutout.h"

#include "support/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace glint {
namespace {

// The unit square z = 0, uv = xy.
TriangleMesh unit_square() {
  TriangleMesh m;
  m.name = "square";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Ray down_at(float x, float y) {
  Ray r;
  r.o = glm::vec3(x, y, 1.0f);
  r.d = glm::vec3(0.0f, 0.0f, -1.0f);
  r.tmin = 0.0f;
  r.tmax = 10.0f;
  return r;
}

TEST(Cutout, HolesAreSkippedByIntersectAndOccludedAlike) {
  const std::vector<TriangleMesh> meshes{unit_square()};
  ColorTexture checker;
  checker.checkerboard = true;
  checker.checker.color0 = glm::vec3(1.0f);  // opaque where u, v lie in the same half
  checker.checker.color1 = glm::vec3(0.0f);
  const Cutout cutout(checker, meshes[0]);
  const Accel accel(meshes, {}, {&cutout});
  const Accel solid(meshes);
  int kept = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const float x = (float(i) + 0.5f) / 20.0f, y = (float(j) + 0.5f) / 20.0f;
      const bool opaque = (x > 0.5f) == (y > 0.5f);
      Hit hit;
      EXPECT_EQ(accel.intersect(down_at(x, y), &hit), opaque) << x << ", " << y;
      EXPECT_EQ(accel.occluded(down_at(x, y)), opaque) << x << ", " << y;
      EXPECT_TRUE(solid.occluded(down_at(x, y)));
      kept += opaque;
    }
  EXPECT_EQ(kept, 200);
}

TEST(Cutout, HitsBehindAHoleAreFound) {
  std::vector<TriangleMesh> meshes{unit_square(), unit_square()};
  for (glm::vec3& p : meshes[1].positions) p.z = -1.0f;
  ColorTexture clear;
  clear.value = glm::vec3(0.0f);
  const Cutout cutout(clear, meshes[0]);
  const Accel accel(meshes, {}, {&cutout, nullptr});
  Hit hit;
  ASSERT_TRUE(accel.intersect(down_at(0.3f, 0.6f), &hit));
  EXPECT_EQ(hit.mesh_id, 1u);
  EXPECT_NEAR(hit.t, 2.0f, 1e-5f);
}

// Opacity α keeps a hit with probability α over rays; one ray's decision never changes.
TEST(Cutout, FractionalOpacityKeepsThatFractionOfRays) {
  const std::vector<TriangleMesh> meshes{unit_square()};
  for (const float alpha : {0.1f, 0.4f, 0.85f}) {
    ColorTexture opacity;
    opacity.value = glm::vec3(alpha);
    const Cutout cutout(opacity, meshes[0]);
    const Accel accel(meshes, {}, {&cutout});
    Rng rng(7);
    const int n = 40000;
    int hits = 0;
    for (int k = 0; k < n; ++k) {
      Ray r = down_at(rng.next_float(), rng.next_float());
      r.o.z = 0.5f + rng.next_float();
      const bool hit = accel.occluded(r);
      hits += hit;
      if (k < 200) {
        Hit h;
        EXPECT_EQ(accel.intersect(r, &h), hit);  // intersect and occluded agree on the same ray
        EXPECT_EQ(accel.occluded(r), hit);
      }
    }
    const double se = std::sqrt(alpha * (1.0 - alpha) / n);
    EXPECT_NEAR(double(hits) / n, alpha, 4.0 * se) << "alpha " << alpha;
  }
}

TEST(Cutout, OpacityIsTheLuminanceAtTheHitsUv) {
  TriangleMesh m = unit_square();
  m.uvs = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};  // the texture twice across
  ColorTexture checker;
  checker.checkerboard = true;
  checker.checker.color0 = glm::vec3(1.0f, 0.0f, 0.0f);
  checker.checker.color1 = glm::vec3(0.0f, 0.0f, 1.0f);
  const Cutout cutout(checker, m);
  // Triangle 0 is (0, 1, 2): barycentrics (b1, b2) weigh vertices 1 and 2.
  EXPECT_NEAR(cutout.opacity(0, 0.1f, 0.05f), 0.2126f, 1e-6f);  // uv (0.3, 0.1): color0
  EXPECT_NEAR(cutout.opacity(0, 0.3f, 0.1f), 0.0722f, 1e-6f);   // uv (0.8, 0.2): color1
}

SceneDesc parse(const std::string& bsdf, const std::string& emitter = "") {
  return parse_scene_string(test::wrap_scene(bsdf + "<shape type=\"rectangle\"><ref id=\"m\"/>" + emitter + "</shape>\n"),
                            ".", {}, "mask.xml");
}

std::string error_loading(const std::string& bsdf, const std::string& emitter = "") {
  try {
    Scene::load(parse(bsdf, emitter));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Cutout, MaskIsTheOutermostBsdfOrInsideTheOutermostTwosided) {
  const SceneDesc outer = parse(
      "<bsdf type=\"mask\" id=\"m\"><float name=\"opacity\" value=\"0.25\"/><bsdf type=\"diffuse\"/></bsdf>\n");
  TextureCache textures;
  const Material a = build_material(outer, int(outer.bsdfs.size()) - 1, textures);
  ASSERT_NE(a.cutout(), nullptr);
  EXPECT_EQ(a.cutout()->value, glm::vec3(0.25f));

  const SceneDesc inner = parse(
      "<bsdf type=\"twosided\" id=\"m\"><bsdf type=\"mask\"><texture type=\"checkerboard\" name=\"opacity\"/>"
      "<bsdf type=\"diffuse\"/></bsdf></bsdf>\n");
  const Material b = build_material(inner, int(inner.bsdfs.size()) - 1, textures);
  ASSERT_NE(b.cutout(), nullptr);
  EXPECT_TRUE(b.cutout()->checkerboard);

  // A masked conductor is no caster: caustic NEE would not see its holes.
  const SceneDesc mirror = parse("<bsdf type=\"mask\" id=\"m\"><bsdf type=\"conductor\"/></bsdf>\n");
  EXPECT_FALSE(build_material(mirror, int(mirror.bsdfs.size()) - 1, textures).is_caster());

  EXPECT_NE(error_loading("<bsdf type=\"blendbsdf\" id=\"m\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf>"
                          "<bsdf type=\"diffuse\"/></bsdf>\n")
                .find("mask.xml:2: a mask must be a shape's outermost bsdf or the child of its outermost twosided"),
            std::string::npos);
  EXPECT_NE(error_loading("<bsdf type=\"twosided\" id=\"m\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf>"
                          "<bsdf type=\"diffuse\"/></bsdf>\n")
                .find("only one side of the twosided carries a mask"),
            std::string::npos);
  EXPECT_NE(error_loading("<bsdf type=\"mask\" id=\"m\"><bsdf type=\"diffuse\"/></bsdf>\n",
                          "<emitter type=\"area\"/>")
                .find("an area emitter on a shape with a mask is not supported"),
            std::string::npos);
  try {
    parse("<bsdf type=\"mask\" id=\"m\"><float name=\"opacity\" value=\"1.5\"/><bsdf type=\"diffuse\"/></bsdf>\n");
    ADD_FAILURE() << "opacity 1.5 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("for 'opacity' of bsdf 'mask' (must be in [0, 1])"), std::string::npos)
        << e.what();
  }
}

// A white twosided sphere cut by a checkerboard and by a constant 0.5, in a white
// environment: every path ends in the environment with weight 1, so every pixel is 1.
TEST(Cutout, MaskedWhiteFurnaceStaysWhite) {
  for (const std::string& opacity :
       {std::string("<texture type=\"checkerboard\" name=\"opacity\"><rgb name=\"color0\" value=\"1\"/>"
                    "<rgb name=\"color1\" value=\"0\"/></texture>"),
        std::string("<float name=\"opacity\" value=\"0.5\"/>")}) {
    const auto scene = test::load_scene_xml(test::scene_xml(
        "<shape type=\"sphere\"><bsdf type=\"mask\">" + opacity +
            "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf></bsdf>"
            "</bsdf></shape>\n<emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n",
        "0, 0, 4", "0, 0, 0", 16, 16, 40, 64));
    const Image img = test::render_image(*scene, 64);
    double sum = 0.0;
    for (float v : img.pixels) sum += v;
    const double mean = sum / double(img.pixels.size());
    EXPECT_NEAR(mean, 1.0, 0.01) << opacity;
    for (float v : img.pixels) ASSERT_TRUE(std::isfinite(v));
  }
}

}  // namespace
}  // namespace glint
