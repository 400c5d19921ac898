// Mitsuba 0.6 scenes (version < 2.0): upgraded as Mitsuba 3 upgrades them, mapped onto
// glint's plugins with a note for each change, and refused with the line where nothing
// is equivalent. The 0.6 test scene renders the same pixels as its Mitsuba 3 twin.
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/io/image.h>
#include <glint/scene_io/scene_desc.h>

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace glint {
namespace {

const std::string kDir = GLINT_SOURCE_DIR "/tests/data/scenes/mitsuba06";

SceneDesc parse06(const std::string& body) {
  return parse_scene_string("<scene version=\"0.6.0\">\n" + body + "\n</scene>\n", ".", {}, "old.xml");
}
std::string error06(const std::string& body) {
  return test::error_of([&] { parse06(body); });
}
bool has_note(const SceneDesc& d, const std::string& text) {
  for (const std::string& n : d.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

TEST(Mitsuba06, MaterialsSceneRendersAsItsMitsuba3Twin) {
  const std::string dir = test::scratch_dir("mitsuba06");
  const std::string a = dir + "/old.exr", b = dir + "/new.exr", log = dir + "/log.txt";
  ASSERT_EQ(test::run_cli("render '" + kDir + "/materials.xml' --seed 3 --no-png -o '" + a + "'", log), 0)
      << test::read_text(log);
  const std::string out = test::read_text(log);
  EXPECT_CONTAINS(out, "materials.xml:23: Mitsuba 0.6 film 'ldrfilm' rendered as 'hdrfilm'");
  EXPECT_CONTAINS(out, "distribution rendered as GGX");
  ASSERT_EQ(test::run_cli("render '" + kDir + "/materials-mitsuba3.xml' --seed 3 --no-png -q -o '" + b + "'", log), 0)
      << test::read_text(log);
  const Image x = read_image(a), y = read_image(b);
  ASSERT_EQ(x.pixels.size(), y.pixels.size());
  EXPECT_EQ(std::memcmp(x.pixels.data(), y.pixels.data(), x.pixels.size() * sizeof(float)), 0);
}

TEST(Mitsuba06, NamesBecomeSnakeCaseAsInMitsuba3) {
  const SceneDesc d = parse06(
      "<integrator type=\"path\"><integer name=\"maxDepth\" value=\"7\"/><integer name=\"rrDepth\" value=\"3\"/>"
      "<boolean name=\"hideEmitters\" value=\"true\"/></integrator>\n"
      "<sensor type=\"perspective\"><string name=\"fovAxis\" value=\"y\"/><float name=\"fov\" value=\"30\"/>"
      "<transform name=\"toWorld\"><lookAt origin=\"0,0,5\" target=\"0,0,0\" up=\"0,1,0\"/></transform>"
      "<sampler type=\"independent\"><integer name=\"sampleCount\" value=\"9\"/></sampler></sensor>\n"
      "<bsdf type=\"roughdielectric\" id=\"g\"><string name=\"distribution\" value=\"ggx\"/>"
      "<float name=\"alphaU\" value=\"0.1\"/><float name=\"alphaV\" value=\"0.3\"/>"
      "<float name=\"intIOR\" value=\"1.33\"/></bsdf>");
  EXPECT_EQ(d.integrator.max_depth, 7);
  EXPECT_EQ(d.integrator.rr_depth, 3);
  EXPECT_TRUE(d.integrator.hide_emitters);
  EXPECT_EQ(d.sensor.fov_axis, FovAxis::Y);
  EXPECT_EQ(d.sensor.sample_count, 9);
  ASSERT_EQ(d.bsdfs.size(), 1u);
  EXPECT_DOUBLE_EQ(d.bsdfs[0].params.get_float("alpha_v", 0.0), 0.3);
  EXPECT_DOUBLE_EQ(d.bsdfs[0].params.get_float("int_ior", 0.0), 1.33);
  EXPECT_TRUE(d.notes.empty()) << d.notes.front();
}

TEST(Mitsuba06, SrgbValuesAreLinearized) {
  const SceneDesc d = parse06("<bsdf type=\"diffuse\"><srgb name=\"diffuseReflectance\" value=\"#b0b0a0\"/></bsdf>"
                              "<bsdf type=\"diffuse\"><srgb name=\"reflectance\" value=\"0.5\"/></bsdf>");
  ASSERT_EQ(d.bsdfs.size(), 2u);
  const glm::vec3 a = d.bsdfs[0].params.get_rgb("reflectance", glm::vec3(-1.0f));
  EXPECT_NEAR(a.x, 0.434153636, 1e-6);  // ((176/255 + 0.055) / 1.055)^2.4
  EXPECT_NEAR(a.z, 0.3515326, 1e-6);
  EXPECT_NEAR(d.bsdfs[1].params.get_rgb("reflectance", glm::vec3(-1.0f)).y, 0.214041144, 1e-6);
  EXPECT_CONTAINS(error06("<bsdf type=\"diffuse\"><srgb name=\"reflectance\" value=\"#12\"/></bsdf>"),
                  "old.xml:2: bad <srgb> value '#12'");
}

TEST(Mitsuba06, PluginsGlintHasInAnotherFormAreMappedWithANote) {
  const SceneDesc d = parse06(
      "<integrator type=\"direct\"><integer name=\"emitterSamples\" value=\"4\"/></integrator>\n"
      "<sensor type=\"perspective\"><sampler type=\"halton\"><integer name=\"scramble\" value=\"1\"/></sampler>"
      "<film type=\"hdrfilm\"><boolean name=\"banner\" value=\"false\"/><rfilter type=\"mitchell\"/></film></sensor>");
  EXPECT_EQ(d.integrator.max_depth, 2);
  EXPECT_FALSE(d.integrator.snee.enabled);  // no caustic path has two segments
  EXPECT_EQ(d.sensor.sampler, SamplerType::LowDiscrepancy);
  EXPECT_EQ(d.sensor.rfilter, FilterType::Gaussian);
  EXPECT_TRUE(has_note(d, "old.xml:2: Mitsuba 0.6 direct integrator: 'emitter_samples' taken as 1"));
  EXPECT_TRUE(has_note(d, "sampler 'halton' rendered with glint's low-discrepancy 'ldsampler'"));
  EXPECT_TRUE(has_note(d, "'scramble' dropped"));
  EXPECT_TRUE(has_note(d, "rfilter 'mitchell' rendered with a Gaussian"));
  EXPECT_TRUE(has_note(d, "'banner' dropped"));
  const SceneDesc vol = parse06("<integrator type=\"volpath_simple\"><integer name=\"maxDepth\" value=\"4\"/></integrator>");
  EXPECT_EQ(vol.integrator.max_depth, 4);
  EXPECT_TRUE(has_note(vol, "rendered as 'path'"));
}

TEST(Mitsuba06, UvOffsetsAndScalesBecomeToUvAsMitsuba06AppliesThem) {
  const SceneDesc d = parse06("<bsdf type=\"diffuse\"><texture type=\"checkerboard\" name=\"reflectance\">"
                              "<float name=\"uscale\" value=\"4\"/><float name=\"uoffset\" value=\"0.1\"/>"
                              "<float name=\"vscale\" value=\"3\"/></texture></bsdf>");
  const Properties::Entry* e = d.bsdfs.at(0).params.find("reflectance");
  ASSERT_TRUE(e);
  const auto* t = std::get_if<TextureRef>(&e->value);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->type, "checkerboard");
  const glm::vec4 uv = t->to_uv * glm::vec4(0.5f, 0.5f, 0.0f, 1.0f);  // uv · scale + offset
  EXPECT_NEAR(uv.x, 2.1f, 1e-6f);
  EXPECT_NEAR(uv.y, 1.5f, 1e-6f);
}

// 0.6 scales a bump map by nesting its texture in `scale` textures (here two, one through a
// <ref>), and reads data maps with gamma 1: Mitsuba 3's bumpmap `scale` and `raw`.
TEST(Mitsuba06, BumpScaleTexturesFoldIntoTheScaleAndGammaOneIsRaw) {
  const SceneDesc d = parse06(
      "<texture type=\"bitmap\" id=\"h\"><string name=\"filename\" value=\"" + kDir +
      "/bumps.png\"/><float name=\"gamma\" value=\"1\"/></texture>\n"
      "<bsdf type=\"bumpmap\"><texture type=\"scale\"><float name=\"scale\" value=\"0.5\"/>"
      "<texture type=\"scale\"><float name=\"scale\" value=\"0.2\"/><ref id=\"h\"/></texture></texture>"
      "<bsdf type=\"diffuse\"/></bsdf>");
  const BsdfDesc& b = d.bsdfs.back();
  EXPECT_EQ(b.type, "bumpmap");
  EXPECT_NEAR(b.params.get_float("scale", 0.0), 0.1, 1e-12);
  const auto* t = std::get_if<TextureRef>(&b.params.find("texture")->value);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->type, "bitmap");
  EXPECT_TRUE(t->raw);
  EXPECT_TRUE(has_note(d, "old.xml:2: gamma 1 became raw true"));
  EXPECT_TRUE(has_note(d, "the scale texture of a bumpmap became its 'scale' parameter"));
  EXPECT_CONTAINS(error06("<bsdf type=\"bumpmap\"><texture type=\"scale\"><rgb name=\"scale\" value=\"1, 2, 3\"/>"
                          "<texture type=\"checkerboard\"/></texture><bsdf type=\"diffuse\"/></bsdf>"),
                  "old.xml:2: only a float 'scale' of a bump map's scale texture is supported");
}

TEST(Mitsuba06, BeckmannIsRenderedAsGgxWithANoteAndAsIsRefused) {
  const SceneDesc d = parse06("<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.1\"/></bsdf>\n"
                              "<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/></bsdf>");
  EXPECT_TRUE(has_note(d, "old.xml:2: Mitsuba 0.6 bsdf 'roughconductor': the beckmann (0.6's default) distribution"));
  EXPECT_EQ(d.notes.size(), 1u);
  const SceneDesc p = parse06("<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.1\"/></bsdf>");
  EXPECT_TRUE(has_note(p, "bsdf 'roughplastic': the beckmann (0.6's default) distribution rendered as GGX"));
  EXPECT_CONTAINS(error06("<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"as\"/></bsdf>"),
                  "old.xml:2: the anisotropic Ashikhmin-Shirley distribution");
}

TEST(Mitsuba06, WhatHasNoEquivalentFailsNamingTheLine) {
  EXPECT_CONTAINS(error06("<integrator type=\"bdpt\"/>"), "old.xml:2: Mitsuba 0.6 integrator 'bdpt' has no equivalent");
  EXPECT_CONTAINS(error06("<sensor type=\"thinlens\"/>"), "old.xml:2: Mitsuba 0.6 sensor 'thinlens'");
  EXPECT_CONTAINS(error06("<sensor type=\"perspective\"><film type=\"hdrfilm\">\n"
                          "<integer name=\"cropOffsetX\" value=\"4\"/></film></sensor>"),
                  "old.xml:3: film crop windows ('crop_offset_x'): use glint render --crop");
  EXPECT_CONTAINS(error06("<bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\">\n"
                          "<string name=\"wrapModeU\" value=\"clamp\"/><string name=\"wrapModeV\" value=\"repeat\"/>"
                          "</texture></bsdf>"),
                  "old.xml:3: different wrap modes along u and v are not supported");
  EXPECT_CONTAINS(error06("<bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"400:0.1, 700:0.5\"/></bsdf>"),
                  "old.xml:2:");
  EXPECT_CONTAINS(test::error_of([] { parse_scene_string("<scene version=\"9.0.0\"/>", ".", {}, "v.xml"); }),
                  "unsupported scene version '9.0.0'");
}

}  // namespace
}  // namespace glint
