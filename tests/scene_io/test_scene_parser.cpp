// Scene parser: a Cornell-box-like file, transforms against hand-computed matrices,
// defaults and -D overrides, include, ref, and every error case with its file:line.
#include <glint/core/error.h>
#include <glint/scene_io/scene_desc.h>

#include "support/scene_xml.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace glint {
namespace {

namespace fs = std::filesystem;

const std::string kDir = std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes";

std::string parse_error_of(const std::string& xml, const std::map<std::string, std::string>& defines = {}) {
  try {
    parse_scene_string(xml, kDir, defines, "err.xml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// The message must name `where` ("err.xml:3") and contain `what`.
void expect_error(const std::string& xml, const std::string& where, const std::string& what) {
  const std::string m = parse_error_of(xml);
  EXPECT_NE(m.find(where + ": "), std::string::npos) << "message: " << m;
  EXPECT_NE(m.find(what), std::string::npos) << "message: " << m;
}

using test::wrap_scene;

void expect_mat(const glm::mat4& m, const glm::mat4& want) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], want[c][r], 1e-5) << "column " << c << " row " << r;
}

const ShapeDesc& shape_by_id(const SceneDesc& s, const std::string& id) {
  for (const ShapeDesc& sh : s.shapes)
    if (sh.id == id) return sh;
  throw std::runtime_error("no shape " + id);
}

TEST(SceneParser, CornellBox) {
  const SceneDesc s = parse_scene_file(kDir + "/cornell.xml");
  ASSERT_TRUE(s.has_sensor);
  EXPECT_DOUBLE_EQ(s.sensor.fov, 39.3077);
  EXPECT_EQ(s.sensor.fov_axis, FovAxis::Y);
  EXPECT_DOUBLE_EQ(s.sensor.near_clip, 0.1);
  EXPECT_DOUBLE_EQ(s.sensor.far_clip, 100.0);
  // lookat origin (0,1,6.8) target (0,1,0) up +y: left = up x dir = -x, dir = -z.
  expect_mat(s.sensor.to_world, glm::mat4(glm::vec4(-1, 0, 0, 0), glm::vec4(0, 1, 0, 0),
                                          glm::vec4(0, 0, -1, 0), glm::vec4(0, 1, 6.8f, 1)));
  EXPECT_EQ(s.sensor.width, 256);
  EXPECT_EQ(s.sensor.height, 256);
  EXPECT_EQ(s.sensor.rfilter, FilterType::Box);
  EXPECT_DOUBLE_EQ(s.sensor.rfilter_radius, 0.5);
  EXPECT_EQ(s.sensor.sampler, SamplerType::Stratified);
  EXPECT_EQ(s.sensor.sample_count, 64);
  EXPECT_EQ(s.integrator.type, "path");
  EXPECT_EQ(s.integrator.max_depth, 8);
  EXPECT_EQ(s.integrator.rr_depth, 4);
  ASSERT_EQ(s.shapes.size(), 7u);

  // scale (0.3,0.6,0.3), rotate y 30 deg, translate (0.3,0.6,-0.2): T R S by hand.
  const ShapeDesc& box = shape_by_id(s, "box");
  EXPECT_EQ(box.type, ShapeType::Cube);
  expect_mat(box.to_world, glm::mat4(glm::vec4(0.2598076f, 0, -0.15f, 0), glm::vec4(0, 0.6f, 0, 0),
                                     glm::vec4(0.15f, 0, 0.2598076f, 0), glm::vec4(0.3f, 0.6f, -0.2f, 1)));
  ASSERT_GE(box.bsdf, 0);
  const BsdfDesc& twosided = s.bsdfs[box.bsdf];
  EXPECT_EQ(twosided.type, "twosided");
  ASSERT_EQ(twosided.children.size(), 1u);
  const BsdfDesc& gold = s.bsdfs[twosided.children[0]];
  EXPECT_EQ(gold.type, "roughconductor");
  EXPECT_EQ(gold.params.get_string("material", ""), "Au");
  EXPECT_DOUBLE_EQ(gold.params.get_float("alpha", 0.0), 0.05);
  EXPECT_EQ(std::get<BsdfRef>(twosided.params.find("bsdf")->value).index, twosided.children[0]);

  // The floor faces up: rotate x -90 maps the rectangle's +z normal to +y.
  const glm::vec4 n = shape_by_id(s, "floor").to_world * glm::vec4(0, 0, 1, 0);
  EXPECT_NEAR(n.x, 0, 1e-6);
  EXPECT_NEAR(n.y, 1, 1e-6);
  EXPECT_NEAR(n.z, 0, 1e-6);

  // Refs: "white" from this file ($wall), "red" from the included file.
  const BsdfDesc& white = s.bsdfs[shape_by_id(s, "floor").bsdf];
  EXPECT_EQ(white.id, "white");
  EXPECT_NEAR(white.params.get_rgb("reflectance", {}).y, 0.71f, 1e-6);
  const BsdfDesc& red = s.bsdfs[shape_by_id(s, "left").bsdf];
  EXPECT_EQ(red.id, "red");
  EXPECT_NE(red.file.find("cornell_materials.xml"), std::string::npos);
  EXPECT_EQ(red.line, 4);
  EXPECT_NEAR(red.params.get_rgb("reflectance", {}).x, 0.63f, 1e-6);

  const ShapeDesc& light = shape_by_id(s, "light");
  ASSERT_TRUE(light.emitter.has_value());
  EXPECT_EQ(light.emitter->type, EmitterType::Area);
  EXPECT_EQ(light.emitter->radiance, glm::vec3(17, 12, 4));
  EXPECT_EQ(light.bsdf, shape_by_id(s, "floor").bsdf);
  EXPECT_NEAR((light.to_world * glm::vec4(0, 0, 0, 1)).y, 1.98f, 1e-6);

  const ShapeDesc& ball = shape_by_id(s, "ball");
  EXPECT_EQ(ball.type, ShapeType::Sphere);
  EXPECT_DOUBLE_EQ(ball.radius, 0.3);
  EXPECT_EQ(ball.centre, glm::vec3(-0.4f, 0.3f, 0.3f));
  EXPECT_DOUBLE_EQ(s.bsdfs[ball.bsdf].params.get_float("int_ior", 0), 1.5046);  // named "bk7"

  const ShapeDesc& mesh = shape_by_id(s, "mesh");
  EXPECT_EQ(mesh.type, ShapeType::Obj);
  EXPECT_TRUE(fs::path(mesh.filename).is_absolute());
  EXPECT_TRUE(fs::equivalent(mesh.filename, kDir + "/tri.obj"));
  EXPECT_TRUE(mesh.flip_normals);
  const BsdfDesc& nm = s.bsdfs[mesh.bsdf];
  EXPECT_EQ(nm.type, "normalmap");
  const auto& tex = std::get<TextureRef>(nm.params.find("normalmap")->value);
  EXPECT_TRUE(tex.raw);
  EXPECT_TRUE(fs::equivalent(tex.filename, std::string(GLINT_SOURCE_DIR) +
                                               "/tests/data/normalmaps/copper_brushed_normal.png"));
  ASSERT_EQ(nm.children.size(), 1u);
  EXPECT_EQ(s.bsdfs[nm.children[0]].params.get_rgb("reflectance", {}), glm::vec3(0.25f));  // grey spectrum

  ASSERT_EQ(s.emitters.size(), 1u);
  EXPECT_EQ(s.emitters[0].type, EmitterType::Constant);
  EXPECT_EQ(s.emitters[0].radiance, glm::vec3(0.1f));
}

TEST(SceneParser, DefinesOverrideDefaults) {
  const SceneDesc s = parse_scene_file(kDir + "/cornell.xml", {{"spp", "16"}, {"wall", "0.5"}});
  EXPECT_EQ(s.sensor.sample_count, 16);
  EXPECT_EQ(s.sensor.width, 256);  // still the <default>
  EXPECT_EQ(s.bsdfs[shape_by_id(s, "floor").bsdf].params.get_rgb("reflectance", {}), glm::vec3(0.5f));
}

TEST(SceneParser, SubstitutionInsideValues) {
  const SceneDesc s = parse_scene_string(wrap_scene(R"(<default name="n" value="3"/>
<sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="1$n"/></sampler></sensor>
)"), kDir, {});
  EXPECT_EQ(s.sensor.sample_count, 13);
  EXPECT_EQ(s.sensor.sampler, SamplerType::Independent);
}

TEST(SceneParser, Defaults) {
  const SceneDesc s = parse_scene_string(wrap_scene("<sensor type=\"perspective\"/>\n"), kDir, {});
  EXPECT_EQ(s.sensor.width, 768);
  EXPECT_EQ(s.sensor.height, 576);
  EXPECT_EQ(s.sensor.rfilter, FilterType::Gaussian);
  EXPECT_DOUBLE_EQ(s.sensor.rfilter_stddev, 0.5);
  EXPECT_EQ(s.sensor.sample_count, 4);
  EXPECT_EQ(s.integrator.max_depth, -1);
  EXPECT_EQ(s.integrator.rr_depth, 5);
  EXPECT_EQ(s.sensor.fov_axis, FovAxis::X);
  const SceneDesc g = parse_scene_string(wrap_scene(R"(<sensor type="perspective"><film type="hdrfilm">
<rfilter type="gaussian"><float name="stddev" value="0.25"/></rfilter></film></sensor>
)"), kDir, {});
  EXPECT_DOUBLE_EQ(g.sensor.rfilter_stddev, 0.25);
  EXPECT_DOUBLE_EQ(g.sensor.rfilter_radius, 1.0);
  const SceneDesc t = parse_scene_string(wrap_scene(R"(<sensor type="perspective"><film type="hdrfilm">
<rfilter type="tent"><float name="radius" value="1.5"/></rfilter></film></sensor>
)"), kDir, {});
  EXPECT_EQ(t.sensor.rfilter, FilterType::Tent);
  EXPECT_DOUBLE_EQ(t.sensor.rfilter_radius, 1.5);
  for (const char* name : {"ldsampler", "paddedsobol"}) {
    const SceneDesc l = parse_scene_string(wrap_scene(std::string("<sensor type=\"perspective\"><sampler type=\"") + name +
                                                      "\"><integer name=\"sample_count\" value=\"32\"/></sampler></sensor>\n"),
                                           kDir, {});
    EXPECT_EQ(l.sensor.sampler, SamplerType::LowDiscrepancy) << name;
    EXPECT_EQ(l.sensor.sample_count, 32) << name;
  }
  expect_error(wrap_scene("<sensor type=\"perspective\"><sampler type=\"ldsampler\">\n<boolean name=\"jitter\" value=\"false\"/>"
                          "</sampler></sensor>\n"),
               "err.xml:3", "unknown parameter 'jitter' of sampler 'ldsampler'");
  expect_error(wrap_scene("<sensor type=\"perspective\">\n<float name=\"fov\" value=\"180\"/>\n</sensor>\n"),
               "err.xml:2", "for 'fov' (must be < 180)");
}

// Every sampler name, its type and the sample count it rounds `sample_count` 10 to (Mitsuba 3's
// and pbrt-v4's roundings); jitter where the type has it; an unknown name or an orthogonal
// strength other than 2 is an error naming it.
TEST(SceneParser, SamplerTypesAndTheirSampleCounts) {
  struct Case {
    const char* name;
    SamplerType type;
    int64_t count;  // for sample_count 10
  };
  for (const Case& c : {Case{"independent", SamplerType::Independent, 10}, Case{"stratified", SamplerType::Stratified, 16},
                        Case{"multijitter", SamplerType::Multijitter, 12}, Case{"orthogonal", SamplerType::Orthogonal, 16},
                        Case{"ldsampler", SamplerType::LowDiscrepancy, 10}, Case{"paddedsobol", SamplerType::LowDiscrepancy, 10},
                        Case{"zsobol", SamplerType::ZSobol, 8}}) {
    const SceneDesc d = parse_scene_string(
        wrap_scene(std::string("<sensor type=\"perspective\"><sampler type=\"") + c.name +
                   "\"><integer name=\"sample_count\" value=\"10\"/></sampler></sensor>\n"),
        kDir, {});
    EXPECT_EQ(d.sensor.sampler, c.type) << c.name;
    EXPECT_EQ(d.sensor.sample_count, c.count) << c.name;
    EXPECT_EQ(d.sensor.requested_sample_count, 10) << c.name;
  }
  for (const char* name : {"stratified", "multijitter", "orthogonal"}) {
    const SceneDesc d = parse_scene_string(
        wrap_scene(std::string("<sensor type=\"perspective\"><sampler type=\"") + name +
                   "\"><boolean name=\"jitter\" value=\"false\"/></sampler></sensor>\n"),
        kDir, {});
    EXPECT_FALSE(d.sensor.jitter) << name;
  }
  expect_error(wrap_scene("<sensor type=\"perspective\">\n<sampler type=\"halton\"/></sensor>\n"), "err.xml:3",
               "unknown sampler type 'halton' (supported: ");
  expect_error(wrap_scene("<sensor type=\"perspective\">\n<sampler type=\"orthogonal\"><integer name=\"strength\" "
                          "value=\"3\"/></sampler></sensor>\n"),
               "err.xml:3", "strength 2 only");
  expect_error(wrap_scene("<sensor type=\"perspective\">\n<sampler type=\"orthogonal\"><integer name=\"sample_count\" "
                          "value=\"2000000\"/></sampler></sensor>\n"),
               "err.xml:3", "above its limit");
}

TEST(SceneParser, TransformOperations) {
  const SceneDesc s = parse_scene_string(wrap_scene(R"(
<shape type="rectangle" id="m"><transform name="to_world">
  <matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>
</transform></shape>
<shape type="disk" id="r"><transform name="to_world">
  <rotate value="0, 0, 1" angle="90"/>
  <scale value="2"/>
</transform></shape>
)"), kDir, {});
  expect_mat(shape_by_id(s, "m").to_world,
             glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, 0, 1, 0), glm::vec4(5, 6, 7, 1)));
  // S(2) R_z(90): x -> 2y, y -> -2x.
  expect_mat(shape_by_id(s, "r").to_world,
             glm::mat4(glm::vec4(0, 2, 0, 0), glm::vec4(-2, 0, 0, 0), glm::vec4(0, 0, 2, 0), glm::vec4(0, 0, 0, 1)));
}

TEST(SceneParser, TextureRefAndEmitters) {
  const SceneDesc s = parse_scene_string(wrap_scene(R"(
<texture type="bitmap" id="tex"><string name="filename" value="../normalmaps/water_normals.jpg"/></texture>
<bsdf type="diffuse" id="d"><ref name="reflectance" id="tex"/></bsdf>
<emitter type="point"><point name="position" value="1, 2, 3"/><rgb name="intensity" value="5"/></emitter>
<emitter type="spot"><float name="cutoff_angle" value="40"/></emitter>
<emitter type="directional"><vector name="direction" x="0" y="-2" z="0"/></emitter>
<emitter type="envmap"><string name="filename" value="../normalmaps/water_normals.jpg"/>
  <float name="scale" value="2"/></emitter>
)"), kDir, {});
  const auto& tex = std::get<TextureRef>(s.bsdfs[0].params.find("reflectance")->value);
  EXPECT_NE(tex.filename.find("water_normals.jpg"), std::string::npos);
  EXPECT_FALSE(tex.raw);
  ASSERT_EQ(s.emitters.size(), 4u);
  EXPECT_EQ(s.emitters[0].position, glm::vec3(1, 2, 3));
  EXPECT_EQ(s.emitters[0].intensity, glm::vec3(5));
  EXPECT_DOUBLE_EQ(s.emitters[1].beam_width, 30.0);
  EXPECT_EQ(s.emitters[2].direction, glm::vec3(0, -1, 0));
  EXPECT_EQ(s.emitters[3].type, EmitterType::Envmap);
  EXPECT_TRUE(fs::path(s.emitters[3].filename).is_absolute());
  EXPECT_DOUBLE_EQ(s.emitters[3].scale, 2.0);
  EXPECT_EQ(s.emitters[3].line, 8);
}

TEST(SceneParser, GlintBsdf) {
  const SceneDesc s = parse_scene_string(wrap_scene(R"(
<bsdf type="glint" id="g">
  <string name="normalmap" value="scratches:8192:seed=3"/>
  <float name="tiling" value="4"/>
  <float name="alpha" value="0.005"/>
  <string name="material" value="Cu"/>
  <string name="mode" value="conservative"/>
</bsdf>
)"), kDir, {});
  EXPECT_EQ(s.bsdfs[0].params.get_string("normalmap", ""), "scratches:8192:seed=3");
  EXPECT_EQ(s.bsdfs[0].params.get_string("mode", ""), "conservative");
  expect_error(wrap_scene("<bsdf type=\"glint\">\n<string name=\"normalmap\" value=\"flat:64\"/>\n"
                    "<string name=\"mode\" value=\"fast\"/>\n</bsdf>\n"),
               "err.xml:4", "expected one of rough|conservative");
  expect_error(wrap_scene("<bsdf type=\"glint\">\n<float name=\"alpha\" value=\"0.1\"/>\n</bsdf>\n"), "err.xml:2",
               "needs the parameter 'normalmap'");
}

// Mitsuba 3's plastic, roughplastic, thindielectric and blendbsdf: their parameters (named
// IORs stored as numbers), nesting, and the errors for bad values.
TEST(SceneParser, PlasticsThinDielectricAndBlend) {
  const SceneDesc s = parse_scene_string(wrap_scene(R"(
<bsdf type="plastic" id="p">
  <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.3"/>
  <float name="specular_reflectance" value="0.8"/>
  <string name="int_ior" value="polypropylene"/>
  <string name="ext_ior" value="air"/>
  <boolean name="nonlinear" value="true"/>
</bsdf>
<bsdf type="roughplastic" id="r">
  <string name="distribution" value="ggx"/>
  <float name="alpha" value="0.2"/>
  <float name="int_ior" value="1.6"/>
  <boolean name="sample_visible" value="true"/>
</bsdf>
<bsdf type="thindielectric" id="t">
  <string name="int_ior" value="bk7"/>
  <rgb name="specular_transmittance" value="0.5"/>
</bsdf>
<bsdf type="twosided" id="b">
  <bsdf type="blendbsdf">
    <float name="weight" value="0.25"/>
    <ref id="p"/>
    <bsdf type="diffuse"/>
  </bsdf>
</bsdf>
)"), kDir, {});
  ASSERT_EQ(s.bsdfs.size(), 6u);
  const Properties& p = s.bsdfs[0].params;
  EXPECT_EQ(s.bsdfs[0].type, "plastic");
  EXPECT_DOUBLE_EQ(p.get_float("int_ior", 0), 1.49);
  EXPECT_DOUBLE_EQ(p.get_float("ext_ior", 0), 1.00028);
  EXPECT_EQ(p.get_rgb("diffuse_reflectance", glm::vec3(0)), glm::vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(p.get_rgb("specular_reflectance", glm::vec3(0)), glm::vec3(0.8f));
  EXPECT_TRUE(p.get_bool("nonlinear", false));
  EXPECT_DOUBLE_EQ(s.bsdfs[1].params.get_float("alpha", 0), 0.2);
  EXPECT_DOUBLE_EQ(s.bsdfs[2].params.get_float("int_ior", 0), 1.5046);
  const BsdfDesc& blend = s.bsdfs[4];
  EXPECT_EQ(blend.type, "blendbsdf");
  ASSERT_EQ(blend.children.size(), 2u);
  EXPECT_EQ(blend.children[0], 0);
  EXPECT_EQ(s.bsdfs[blend.children[1]].type, "diffuse");
  EXPECT_DOUBLE_EQ(blend.params.get_rgb("weight", glm::vec3(0)).x, 0.25);
  EXPECT_EQ(s.bsdfs[5].children, std::vector<int>{4});

  expect_error(wrap_scene("<bsdf type=\"roughplastic\">\n<string name=\"distribution\" value=\"beckmann\"/>\n</bsdf>\n"),
               "err.xml:3", "distribution 'beckmann' of bsdf 'roughplastic' is not supported: glint implements GGX only");
  expect_error(wrap_scene("<bsdf type=\"roughconductor\">\n<string name=\"distribution\" value=\"beckmann\"/>\n</bsdf>\n"),
               "err.xml:3", "glint implements GGX only");
  expect_error(wrap_scene("<bsdf type=\"roughplastic\">\n<string name=\"distribution\" value=\"phong\"/>\n</bsdf>\n"),
               "err.xml:3", "expected one of ggx|beckmann");
  expect_error(wrap_scene("<bsdf type=\"roughplastic\">\n<float name=\"alpha_u\" value=\"0.1\"/>\n</bsdf>\n"),
               "err.xml:3", "unknown parameter 'alpha_u' of bsdf 'roughplastic'");
  expect_error(wrap_scene("<bsdf type=\"plastic\">\n<float name=\"int_ior\" value=\"-1.5\"/>\n</bsdf>\n"),
               "err.xml:3", "bad value -1.5 for 'int_ior' of bsdf 'plastic' (must be > 0)");
  expect_error(wrap_scene("<bsdf type=\"plastic\">\n<string name=\"int_ior\" value=\"plexiglass\"/>\n</bsdf>\n"),
               "err.xml:3", "unknown IOR name 'plexiglass'");
  expect_error(wrap_scene("<bsdf type=\"plastic\">\n<string name=\"nonlinear\" value=\"yes\"/>\n</bsdf>\n"),
               "err.xml:3", "must be a <boolean>");
  expect_error(wrap_scene("<bsdf type=\"thindielectric\">\n<float name=\"alpha\" value=\"0.1\"/>\n</bsdf>\n"),
               "err.xml:3", "unknown parameter 'alpha' of bsdf 'thindielectric'");
  expect_error(wrap_scene("<bsdf type=\"blendbsdf\">\n<float name=\"weight\" value=\"1.5\"/>\n"
                          "<bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/>\n</bsdf>\n"),
               "err.xml:3", "bad value 1.5 for 'weight' of bsdf 'blendbsdf' (must be in [0, 1])");
  expect_error(wrap_scene("<bsdf type=\"blendbsdf\">\n<bsdf type=\"diffuse\"/>\n</bsdf>\n"), "err.xml:2",
               "bsdf 'blendbsdf' takes exactly two nested bsdfs, got 1");
}

TEST(SceneParser, IncludeFromStringAndInlineIds) {
  const SceneDesc s = parse_scene_string(wrap_scene(R"(<include filename="cornell_materials.xml"/>
<default name="kind" value="conductor"/>
<shape type="sphere" id="a"><bsdf type="$kind" id="metal"><string name="material" value="Ag"/></bsdf></shape>
<shape type="sphere" id="b"><ref id="metal"/></shape>
<shape type="sphere" id="c"><ref id="green"/></shape>
)"), kDir, {});
  ASSERT_EQ(s.bsdfs.size(), 3u);
  EXPECT_EQ(shape_by_id(s, "a").bsdf, 2);
  EXPECT_EQ(shape_by_id(s, "b").bsdf, 2);
  EXPECT_EQ(s.bsdfs[2].type, "conductor");
  EXPECT_EQ(s.bsdfs[shape_by_id(s, "c").bsdf].id, "green");
}

TEST(SceneParser, PropertiesRememberQueries) {
  Properties p;
  p.set("a", 1.5, "f.xml", 3);
  p.set("b", std::string("x"), "f.xml", 4);
  EXPECT_THROW(p.set("a", 2.0, "f.xml", 9), Error);
  EXPECT_DOUBLE_EQ(p.get_float("a", 0), 1.5);
  EXPECT_EQ(p.unqueried(), std::vector<std::string>{"b"});
  try {
    p.get_float("b", 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("f.xml:4: "), std::string::npos) << e.what();
  }
  EXPECT_TRUE(p.unqueried().empty());
}

TEST(SceneParserErrors, UnknownElementAttributeTypeParameter) {
  expect_error(wrap_scene("\n<camera type=\"perspective\"/>\n"), "err.xml:3", "unknown element <camera>");
  expect_error(wrap_scene("<shape type=\"sphere\">\n  <color name=\"x\" value=\"1\"/>\n</shape>\n"), "err.xml:3",
               "unknown element <color>");
  expect_error(wrap_scene("<shape type=\"sphere\"\n colour=\"red\"/>\n"), "err.xml:2", "unknown attribute 'colour'");
  expect_error(wrap_scene("<shape type=\"sphere\">\n<float name=\"radius\" value=\"1\" unit=\"m\"/>\n</shape>\n"),
               "err.xml:3", "unknown attribute 'unit'");
  expect_error(wrap_scene("<bsdf type=\"hair\"/>\n"), "err.xml:2", "unknown bsdf type 'hair'");
  expect_error(wrap_scene("<bsdf type=\"diffuse\">\n\n<float name=\"foo\" value=\"1\"/>\n</bsdf>\n"), "err.xml:4",
               "unknown parameter 'foo' of bsdf 'diffuse'");
  expect_error(wrap_scene("<shape type=\"cube\"><transform name=\"to_world\">\n<shear value=\"1\"/>\n</transform></shape>\n"),
               "err.xml:3", "unknown element <shear> in <transform>");
  expect_error(wrap_scene("<sensor type=\"orthographic\"/>\n"), "err.xml:2", "unknown sensor type");
  expect_error(wrap_scene("<emitter type=\"area\"/>\n"), "err.xml:2", "must be inside a <shape>");
}

TEST(SceneParserErrors, BadValues) {
  auto sphere = [](const std::string& prop) { return wrap_scene("<shape type=\"sphere\">\n" + prop + "\n</shape>\n"); };
  expect_error(sphere("<float name=\"radius\" value=\"1.0abc\"/>"), "err.xml:3",
               "bad value '1.0abc' for 'radius' of shape 'sphere'");
  expect_error(sphere("<float name=\"size\" value=\"abc\"/>"), "err.xml:3", "unknown parameter 'size'");
  expect_error(sphere("<float name=\"radius\" value=\"nan\"/>"), "err.xml:3", "bad value 'nan'");
  expect_error(sphere("<float name=\"radius\" value=\"inf\"/>"), "err.xml:3", "bad value 'inf'");
  expect_error(sphere("<float name=\"radius\" value=\"-2\"/>"), "err.xml:3", "bad value -2 for 'radius'");
  expect_error(sphere("<string name=\"radius\" value=\"big\"/>"), "err.xml:3", "must be a <float>");
  expect_error(sphere("<boolean name=\"flip_normals\" value=\"yes\"/>"), "err.xml:3", "expected true or false");
  expect_error(sphere("<point name=\"center\" value=\"1, 2\"/>"), "err.xml:3", "expected 3 numbers");
  expect_error(sphere("<vector name=\"center\" value=\"1, 2, 3\"/>"), "err.xml:3", "must be a <point>");
  // Caustic NEE's integrator parameters.
  auto path = [](const std::string& prop) { return wrap_scene("<integrator type=\"path\">\n" + prop + "\n</integrator>\n"); };
  expect_error(path("<float name=\"snee_threshold\" value=\"-1\"/>"), "err.xml:3", "bad value -1 for 'snee_threshold'");
  expect_error(path("<integer name=\"snee_max_subdivision\" value=\"25\"/>"), "err.xml:2",
               "bad value 25 for 'snee_max_subdivision' (0 to 20)");
  expect_error(path("<float name=\"snee_indirect\" value=\"2\"/>"), "err.xml:2", "for 'snee_indirect'");
  expect_error(path("<float name=\"snee_env_fraction\" value=\"1.5\"/>"), "err.xml:2", "for 'snee_env_fraction' (0 to 1)");
  expect_error(path("<float name=\"snee_env_fraction\" value=\"-0.1\"/>"), "err.xml:3", "for 'snee_env_fraction'");
  expect_error(path("<integer name=\"snee_rays\" value=\"0\"/>"), "err.xml:3", "bad value 0 for 'snee_rays'");
  expect_error(path("<string name=\"snee_pruning\" value=\"fast\"/>"), "err.xml:3", "expected one of stochastic|walter");
  expect_error(sphere("<boolean name=\"caustics\" value=\"maybe\"/>"), "err.xml:3", "expected true or false");
  expect_error(wrap_scene("<sensor type=\"perspective\"><film type=\"hdrfilm\">\n<integer name=\"width\" value=\"0\"/>\n"
                    "</film></sensor>\n"),
               "err.xml:3", "bad value 0 for 'width'");
  expect_error(wrap_scene("<sensor type=\"perspective\"><film type=\"hdrfilm\">\n<integer name=\"width\" value=\"6.5\"/>\n"
                    "</film></sensor>\n"),
               "err.xml:3", "expected an integer");
  expect_error(wrap_scene("<sensor type=\"perspective\">\n<string name=\"fov_axis\" value=\"z\"/>\n</sensor>\n"),
               "err.xml:3", "expected one of x|y|diagonal|smaller|larger");
  expect_error(wrap_scene("<bsdf type=\"diffuse\">\n<rgb name=\"reflectance\" value=\"0.5, 0.5\"/>\n</bsdf>\n"),
               "err.xml:3", "expected 1 or 3 numbers");
  expect_error(wrap_scene("<bsdf type=\"diffuse\">\n<spectrum name=\"reflectance\" value=\"400:0.1, 700:0.5\"/>\n</bsdf>\n"),
               "err.xml:3", "spectra are not supported");
  expect_error(wrap_scene("<bsdf type=\"dielectric\">\n<string name=\"int_ior\" value=\"glass\"/>\n</bsdf>\n"),
               "err.xml:3", "unknown IOR name 'glass'");
  expect_error(wrap_scene("<bsdf type=\"conductor\">\n<string name=\"material\" value=\"Unobtainium\"/>\n</bsdf>\n"),
               "err.xml:3", "unknown conductor material 'Unobtainium'");
  expect_error(wrap_scene("<shape type=\"cube\"><transform name=\"to_world\">\n<scale x=\"0\"/>\n</transform></shape>\n"),
               "err.xml:3", "zero factor");
  expect_error(wrap_scene("<shape type=\"cube\"><transform name=\"to_world\">\n<lookat origin=\"0,0,0\" target=\"0,0,0\"/>\n"
                    "</transform></shape>\n"),
               "err.xml:3", "bad <lookat>");
  expect_error(wrap_scene("<bsdf type=\"diffuse\">\n<float name=\"reflectance\" value=\"0.5\"/>\n"
                    "<rgb name=\"reflectance\" value=\"0.5\"/>\n</bsdf>\n"),
               "err.xml:4", "duplicate parameter 'reflectance'");
}

TEST(SceneParser, CylinderWavesLathe) {
  const SceneDesc s = parse_scene_string(wrap_scene(R"(
<shape type="cylinder" id="c"><point name="p0" value="0, 0, 1"/><point name="p1" x="1" y="2" z="3"/>
  <float name="radius" value="0.25"/><boolean name="flip_normals" value="true"/></shape>
<shape type="cylinder" id="c0"/>
<shape type="waves" id="w"><integer name="resolution" value="950"/><float name="wavelength" value="0.5"/>
  <float name="slope" value="0.2"/><integer name="waves" value="24"/><integer name="seed" value="3"/></shape>
<shape type="waves" id="w0"/>
<shape type="lathe" id="l"><string name="profile" value="0.3 0, 0.5 0.4,0.25  1"/>
  <integer name="segments" value="64"/><integer name="subdivisions" value="4"/></shape>
<shape type="obj" id="o"><string name="filename" value="tri.obj"/><boolean name="smooth_normals" value="true"/></shape>
)"), kDir, {}, "s.xml");
  const ShapeDesc& c = shape_by_id(s, "c");
  EXPECT_EQ(c.type, ShapeType::Cylinder);
  EXPECT_EQ(c.p0, glm::vec3(0, 0, 1));
  EXPECT_EQ(c.p1, glm::vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(c.radius, 0.25);
  EXPECT_TRUE(c.flip_normals);
  const ShapeDesc& c0 = shape_by_id(s, "c0");  // Mitsuba 3's defaults
  EXPECT_EQ(c0.p0, glm::vec3(0, 0, 0));
  EXPECT_EQ(c0.p1, glm::vec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(c0.radius, 1.0);
  const WavesDesc& w = shape_by_id(s, "w").waves;
  EXPECT_EQ(shape_by_id(s, "w").type, ShapeType::Waves);
  EXPECT_EQ(w.resolution, 950);
  EXPECT_DOUBLE_EQ(w.wavelength, 0.5);
  EXPECT_DOUBLE_EQ(w.slope, 0.2);
  EXPECT_EQ(w.count, 24);
  EXPECT_EQ(w.seed, 3);
  const WavesDesc& w0 = shape_by_id(s, "w0").waves;
  EXPECT_EQ(w0.resolution, 246);
  EXPECT_DOUBLE_EQ(w0.wavelength, 0.25);
  EXPECT_DOUBLE_EQ(w0.slope, 0.1);
  EXPECT_EQ(w0.count, 16);
  EXPECT_EQ(w0.seed, 1);
  const ShapeDesc& l = shape_by_id(s, "l");
  EXPECT_EQ(l.type, ShapeType::Lathe);
  EXPECT_EQ(l.lathe.profile, (std::vector<glm::dvec2>{{0.3, 0.0}, {0.5, 0.4}, {0.25, 1.0}}));
  EXPECT_EQ(l.lathe.segments, 64);
  EXPECT_EQ(l.lathe.subdivisions, 4);
  EXPECT_TRUE(shape_by_id(s, "o").smooth_normals);
  EXPECT_FALSE(shape_by_id(s, "o").face_normals);
}

TEST(SceneParserErrors, ShapeParameters) {
  auto shape = [](const std::string& type, const std::string& prop) {
    return wrap_scene("<shape type=\"" + type + "\">\n" + prop + "\n</shape>\n");
  };
  expect_error(shape("cylinder", "<float name=\"radius\" value=\"0\"/>"), "err.xml:3",
               "bad value 0 for 'radius' of shape 'cylinder' (must be > 0)");
  expect_error(shape("cylinder", "<point name=\"p0\" value=\"0, 0, 1\"/>"), "err.xml:2",
               "shape 'cylinder': 'p0' and 'p1' coincide");
  expect_error(shape("cylinder", "<vector name=\"p1\" value=\"0, 0, 2\"/>"), "err.xml:3", "must be a <point>");
  expect_error(shape("waves", "<integer name=\"resolution\" value=\"1\"/>"), "err.xml:3",
               "bad value 1 for 'resolution' of shape 'waves' (must be >= 2)");
  expect_error(shape("waves", "<float name=\"resolution\" value=\"100.5\"/>"), "err.xml:3", "must be an <integer>");
  expect_error(shape("waves", "<float name=\"wavelength\" value=\"0\"/>"), "err.xml:3",
               "bad value 0 for 'wavelength' of shape 'waves' (must be > 0)");
  expect_error(shape("waves", "<float name=\"slope\" value=\"-0.1\"/>"), "err.xml:3",
               "bad value -0.1 for 'slope' of shape 'waves' (must be >= 0)");
  expect_error(shape("waves", "<integer name=\"waves\" value=\"0\"/>"), "err.xml:3",
               "bad value 0 for 'waves' of shape 'waves' (must be > 0)");
  expect_error(shape("waves", "<integer name=\"seed\" value=\"-1\"/>"), "err.xml:3",
               "bad value -1 for 'seed' of shape 'waves' (must be >= 0)");
  expect_error(shape("waves", "<float name=\"radius\" value=\"1\"/>"), "err.xml:3",
               "unknown parameter 'radius' of shape 'waves'");
  expect_error(shape("lathe", ""), "err.xml:2", "shape 'lathe' needs the parameter 'profile'");
  const std::string bad = "bad value '";
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0, 0.5\"/>"), "err.xml:3",
               bad + "0.3 0, 0.5' for 'profile' of shape 'lathe' (point 2: expected 'r z'");
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0 0.5 1\"/>"), "err.xml:3",
               "(point 1: expected 'r z'; points are separated by commas)");
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0, 0.5 1,\"/>"), "err.xml:3",
               "(point 3: expected 'r z'");
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0, -0.5 1\"/>"), "err.xml:3",
               "(point 2: r must be >= 0)");
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0, 0.3 0\"/>"), "err.xml:3",
               "(points 1 and 2 coincide)");
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0\"/>"), "err.xml:3", "(at least 2 points)");
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0, 1 1\"/><integer name=\"segments\" value=\"2\"/>"),
               "err.xml:3", "bad value 2 for 'segments' of shape 'lathe' (must be >= 3)");
  expect_error(shape("lathe", "<string name=\"profile\" value=\"0.3 0, 1 1\"/><integer name=\"subdivisions\" value=\"0\"/>"),
               "err.xml:3", "bad value 0 for 'subdivisions' of shape 'lathe' (must be > 0)");
  expect_error(shape("obj", "<string name=\"filename\" value=\"tri.obj\"/><boolean name=\"face_normals\" value=\"true\"/>"
                            "<boolean name=\"smooth_normals\" value=\"true\"/>"),
               "err.xml:2", "give either 'face_normals' or 'smooth_normals'");
}

TEST(SceneParserErrors, RefsAndIds) {
  expect_error(wrap_scene("<shape type=\"cube\">\n<ref id=\"nope\"/>\n</shape>\n"), "err.xml:3", "unknown id 'nope'");
  expect_error(wrap_scene("<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/>\n"), "err.xml:3",
               "duplicate id 'a'");
  expect_error(wrap_scene("<bsdf type=\"twosided\">\n</bsdf>\n"), "err.xml:2", "one or two nested bsdfs, got 0");
  expect_error(wrap_scene("<bsdf type=\"diffuse\">\n<bsdf type=\"diffuse\"/>\n</bsdf>\n"), "err.xml:2", "no nested bsdf");
  expect_error(wrap_scene("<shape type=\"obj\">\n</shape>\n"), "err.xml:2", "needs the parameter 'filename'");
  expect_error(wrap_scene("<shape type=\"ply\">\n<string name=\"filename\" value=\"meshes/missing.ply\"/>\n</shape>\n"),
               "err.xml:3", (fs::absolute(kDir) / "meshes/missing.ply").lexically_normal().string());
}

TEST(SceneParserErrors, UndefinedVariable) {
  expect_error(wrap_scene("<sensor type=\"perspective\">\n\n<float name=\"fov\" value=\"$fov\"/>\n</sensor>\n"), "err.xml:4",
               "undefined parameter '$fov'");
  // A -D definition makes it defined.
  EXPECT_EQ(parse_error_of(wrap_scene("<sensor type=\"perspective\"><float name=\"fov\" value=\"$fov\"/></sensor>\n"),
                     {{"fov", "30"}}),
            "(no error)");
}

TEST(SceneParserErrors, Includes) {
  try {
    parse_scene_file(kDir + "/bad_include.xml");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_include.xml:3: "), std::string::npos) << m;
    EXPECT_NE(m.find("missing/nowhere.xml"), std::string::npos) << m;
  }
  try {
    parse_scene_file(kDir + "/cycle_a.xml");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cycle_b.xml:3: "), std::string::npos) << m;
    EXPECT_NE(m.find("include cycle"), std::string::npos) << m;
  }
  try {
    parse_scene_file(kDir + "/no_such_scene.xml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene.xml"), std::string::npos) << e.what();
  }
}

// A file name longer than the file system allows (255 bytes per component on Linux) cannot
// be looked up at all: the element fails with the system's reason, like a missing file.
TEST(SceneParserErrors, PathsThatCannotBeLookedUp) {
  const std::string name(300, 'e');
  expect_error(wrap_scene("<include filename=\"" + name + ".xml\"/>\n"), "err.xml:2", "cannot look up");
  expect_error(wrap_scene("<shape type=\"obj\">\n<string name=\"filename\" value=\"" + name +
                          ".obj\"/>\n</shape>\n"),
               "err.xml:3", "cannot look up");
}

TEST(SceneParserErrors, MalformedXml) {
  expect_error(wrap_scene("<shape type=\"cube\">\n\n<float name=\"x\" value=\"1\">\n</shape>\n"), "err.xml:5",
               "malformed XML");
  expect_error("<scene version=\"3.0.0\">\n\n<bsdf type=\"diffuse\" id=\"a/>\n</scene>\n", "err.xml:3",
               "malformed XML");
  expect_error("<scene>\n</scene>\n", "err.xml:1", "needs the attribute 'version'");
  expect_error("<mitsuba version=\"3.0.0\"/>\n", "err.xml:1", "root element must be <scene>");
}

}  // namespace
}  // namespace glint
