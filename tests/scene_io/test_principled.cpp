// Mitsuba 3's principled bsdf as glint renders it (src/scene_io/principled.h): the parts and
// their parameters, f as the weighted sum of the parts' f, the notes and errors.
#include <glint/core/error.h>
#include <glint/core/rng.h>
#include <glint/render/material.h>
#include <glint/scene_io/gltf_io.h>
#include <glint/scene_io/scene_desc.h>

#include "support/directions.h"
#include "support/scene_xml.h"

#include <gtest/gtest.h>

#include <string>

namespace glint {
namespace {

SceneDesc parse(const std::string& bsdfs) {
  return parse_scene_string(test::wrap_scene(bsdfs), ".", {}, "p.xml");
}
// The bsdf with id `id`.
int index_of(const SceneDesc& d, const std::string& id) {
  for (size_t i = 0; i < d.bsdfs.size(); ++i)
    if (d.bsdfs[i].id == id) return int(i);
  return -1;
}

TEST(Principled, DefaultsAreTheDielectricBase) {
  const SceneDesc d = parse("<bsdf type=\"principled\" id=\"p\"/>\n");
  const BsdfDesc& b = d.bsdfs[size_t(index_of(d, "p"))];
  EXPECT_EQ(b.type, "roughplastic");
  EXPECT_DOUBLE_EQ(b.params.get_float("int_ior", 0.0), 1.5);
  EXPECT_DOUBLE_EQ(b.params.get_float("alpha", 0.0), 0.25);  // roughness 0.5, squared
  EXPECT_EQ(b.params.get_rgb("diffuse_reflectance", glm::vec3(0.0f)), glm::vec3(0.5f));
  // `specular` sets eta: 0.5 is 1.5 (Mitsuba 3's default), 1 is 2/(1 − √0.08) − 1.
  const SceneDesc s = parse("<bsdf type=\"principled\" id=\"p\"><float name=\"specular\" value=\"1\"/></bsdf>\n");
  EXPECT_NEAR(s.bsdfs[size_t(index_of(s, "p"))].params.get_float("int_ior", 0.0), 2.0 / (1.0 - std::sqrt(0.08)) - 1.0,
              1e-12);
}

TEST(Principled, AMetalIsTheArtistFriendlyConductorOfItsColour) {
  const SceneDesc d = parse(
      "<bsdf type=\"principled\" id=\"p\"><rgb name=\"base_color\" value=\"0.9, 0.6, 0.2\"/>"
      "<float name=\"metallic\" value=\"1\"/><float name=\"roughness\" value=\"0.3\"/>"
      "<float name=\"anisotropic\" value=\"0.5\"/></bsdf>\n");
  const BsdfDesc& b = d.bsdfs[size_t(index_of(d, "p"))];
  EXPECT_EQ(b.type, "roughconductor");
  glm::vec3 eta, k;
  artist_friendly_conductor({0.9f, 0.6f, 0.2f}, {0.9f, 0.6f, 0.2f}, &eta, &k);
  EXPECT_EQ(b.params.get_rgb("eta", glm::vec3(0.0f)), eta);
  EXPECT_EQ(b.params.get_rgb("k", glm::vec3(0.0f)), k);
  const double aspect = std::sqrt(1.0 - 0.45);
  EXPECT_NEAR(b.params.get_float("alpha_u", 0.0), 0.09 / aspect, 1e-12);
  EXPECT_NEAR(b.params.get_float("alpha_v", 0.0), 0.09 * aspect, 1e-12);
}

// f of the principled = (1 − m)(1 − t) f_base + m f_metal + (1 − m) t f_transmission, for
// directions on both sides.
TEST(Principled, FIsTheWeightedSumOfItsParts) {
  const std::string common = "<rgb name=\"base_color\" value=\"0.7, 0.5, 0.3\"/><float name=\"roughness\" value=\"0.4\"/>"
                             "<float name=\"eta\" value=\"1.45\"/>";
  const SceneDesc d = parse("<bsdf type=\"principled\" id=\"p\">" + common +
                            "<float name=\"metallic\" value=\"0.3\"/><float name=\"spec_trans\" value=\"0.6\"/></bsdf>\n"
                            "<bsdf type=\"principled\" id=\"base\">" + common + "</bsdf>\n"
                            "<bsdf type=\"principled\" id=\"metal\">" + common + "<float name=\"metallic\" value=\"1\"/></bsdf>\n"
                            "<bsdf type=\"principled\" id=\"glass\">" + common +
                            "<float name=\"spec_trans\" value=\"1\"/></bsdf>\n");
  TextureCache textures;
  const Material p = build_material(d, index_of(d, "p"), textures), base = build_material(d, index_of(d, "base"), textures),
                 metal = build_material(d, index_of(d, "metal"), textures),
                 glass = build_material(d, index_of(d, "glass"), textures);
  Rng rng(11);
  int nonzero = 0;
  for (int i = 0; i < 2000; ++i) {
    SurfaceInteraction si;
    si.wo = test::dir_from(0.05 + 0.95 * rng.next_double(), 2.0 * kPi * rng.next_double());
    const glm::vec3 wi = test::dir_from(1.0 - 2.0 * rng.next_double(), 2.0 * kPi * rng.next_double());
    const glm::vec3 f = p.at(si).eval(si.wo, wi);
    const glm::vec3 sum = 0.4f * 0.7f * base.at(si).eval(si.wo, wi) + 0.3f * metal.at(si).eval(si.wo, wi) +
                          0.7f * 0.6f * glass.at(si).eval(si.wo, wi);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(f[c], sum[c], 1e-4f * std::max(1.0f, sum[c])) << i;
    nonzero += f.x > 0.0f;
  }
  EXPECT_GT(nonzero, 500);
}

TEST(Principled, UnrenderedLobesAreNotedAndRangesChecked) {
  const SceneDesc d = parse("<bsdf type=\"principled\" id=\"p\"><float name=\"sheen\" value=\"0.5\"/>"
                            "<float name=\"clearcoat\" value=\"1\"/><float name=\"clearcoat_gloss\" value=\"0.3\"/></bsdf>\n"
                            "<shape type=\"sphere\"><ref id=\"p\"/></shape>\n");
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_NE(d.notes[0].find("p.xml:2: principled: 'sheen', 'clearcoat' not rendered"), std::string::npos) << d.notes[0];
  EXPECT_EQ(d.bsdfs[size_t(d.shapes[0].bsdf)].type, "roughplastic");  // the reference still points to it
  try {
    parse("<bsdf type=\"principled\"><float name=\"metallic\" value=\"1.5\"/></bsdf>\n");
    ADD_FAILURE() << "metallic 1.5 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("p.xml:2: bad value 1.500000 for 'metallic' of bsdf 'principled' (must be in [0, 1])"),
              std::string::npos)
        << e.what();
  }
  const SceneDesc t = parse("<bsdf type=\"principled\" id=\"p\"><texture type=\"checkerboard\" name=\"base_color\"/>"
                            "<float name=\"metallic\" value=\"0.5\"/></bsdf>\n");
  EXPECT_EQ(t.bsdfs[size_t(index_of(t, "p"))].type, "blendbsdf");
  ASSERT_EQ(t.notes.size(), 1u);
  EXPECT_NE(t.notes[0].find("a textured base_color on the metal weighs a mirror"), std::string::npos);
}

}  // namespace
}  // namespace glint
