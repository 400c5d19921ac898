// glTF 2.0 assets: meshes placed by the node hierarchy with glTF's texture orientation,
// metallic-roughness materials mapped onto glint's BSDFs (conductors of the base colour's
// reflectivity; glint BSDFs over the normal texture when asked), embedded textures written
// out, and `glint render asset.gltf` rendering with glints.
#include "support/cli.h"
#include "support/files.h"
#include "support/scratch.h"

#include <glint/io/image.h>
#include <glint/render/material.h>
#include <glint/scene_io/gltf_io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

namespace glint {
namespace {

const std::string kGltf = GLINT_SOURCE_DIR "/tests/data/gltf";

TEST(Gltf, MeshesArePlacedByTheNodesWithGltfsTextureOrientation) {
  const std::string dir = test::scratch_dir("gltf");
  for (const char* file : {"plate.gltf", "plate.glb"}) {
    const GltfAsset a = load_gltf(kGltf + "/" + file, glm::mat4(1.0f), dir + "/textures");
    ASSERT_EQ(a.meshes.size(), 2u) << file;
    // The plate's node is translated by 0.1 in y; its first vertex is (-1, 0, -1) with uv (0, 0).
    const TriangleMesh& plate = a.meshes[0];  // the first node's mesh
    EXPECT_NEAR(plate.positions[0].y, 0.1f, 1e-6f);
    ASSERT_TRUE(plate.has_uvs());
    for (size_t v = 0; v < plate.positions.size(); ++v) {
      if (plate.positions[v].x < 0.0f && plate.positions[v].z < 0.0f) {
        EXPECT_EQ(plate.uvs[v], glm::vec2(0.0f, 0.0f)) << file;
      }
    }
    EXPECT_NEAR(a.lower.y, 0.0f, 1e-6f);  // the floor at -0.1 + 0.1
    EXPECT_NEAR(a.upper.x, 4.0f, 1e-6f);
    ASSERT_GE(a.materials.size(), 2u);  // Assimp may add its default material
    const GltfMaterial& gold = a.materials[size_t(a.mesh_material[0])];
    EXPECT_EQ(gold.name, "scratched gold");
    EXPECT_FLOAT_EQ(gold.metallic, 1.0f);
    EXPECT_FLOAT_EQ(gold.roughness, 0.1f);
    EXPECT_NEAR(gold.base_color.y, 0.78f, 1e-6f);
    ASSERT_FALSE(gold.normal_texture.empty());
    EXPECT_TRUE(std::filesystem::exists(gold.normal_texture)) << gold.normal_texture;
    // The embedded texture is the file's own bytes.
    EXPECT_EQ(read_image(gold.normal_texture).width, 256);
    EXPECT_EQ(a.materials[size_t(a.mesh_material[1])].name, "floor");
    EXPECT_FLOAT_EQ(a.materials[size_t(a.mesh_material[1])].metallic, 0.0f);
  }
}

TEST(Gltf, ArtistFriendlyConductorHasTheBaseColourAtNormalIncidence) {
  for (const glm::vec3 r : {glm::vec3(1.0f, 0.78f, 0.34f), glm::vec3(0.04f, 0.5f, 0.95f)}) {
    for (const glm::vec3 g : {r, glm::vec3(1.0f), glm::vec3(0.0f)}) {
      glm::vec3 eta, k;
      artist_friendly_conductor(r, g, &eta, &k);
      for (int c = 0; c < 3; ++c) {
        const double n = eta[c], kk = k[c];
        const double f0 = ((n - 1) * (n - 1) + kk * kk) / ((n + 1) * (n + 1) + kk * kk);
        EXPECT_NEAR(f0, std::clamp(double(r[c]), 1e-4, 0.99), 1e-4) << c;
      }
    }
  }
}

TEST(Gltf, MaterialsMapOntoGlintsBsdfs) {
  const std::string dir = test::scratch_dir("gltf");
  for (const bool glints : {true, false}) {
    SceneDesc d;
    ShapeDesc s;
    s.type = ShapeType::Gltf;
    s.filename = kGltf + "/plate.gltf";
    s.glints = glints;
    s.file = "scene.xml";
    s.line = 3;
    d.shapes.push_back(s);
    expand_gltf_shapes(d, dir);
    ASSERT_EQ(d.shapes.size(), 2u);
    for (const ShapeDesc& m : d.shapes) {
      EXPECT_EQ(m.type, ShapeType::Mesh);
      ASSERT_TRUE(m.mesh);
      ASSERT_GE(m.bsdf, 0);
    }
    std::string types;
    for (const BsdfDesc& b : d.bsdfs) types += b.type + " ";
    EXPECT_EQ(types, glints ? "glint roughplastic " : "roughconductor normalmap roughplastic ") << types;
    const BsdfDesc& metal = d.bsdfs[0];
    EXPECT_NEAR(metal.params.get_float("alpha", 0.0), 0.01, 1e-7);  // roughness²
  }
  SceneDesc bad;
  ShapeDesc s;
  s.type = ShapeType::Gltf;
  s.filename = dir + "/gone.gltf";
  s.file = "scene.xml";
  s.line = 7;
  bad.shapes.push_back(s);
  EXPECT_CONTAINS(test::error_of([&] { expand_gltf_shapes(bad, dir); }), "scene.xml:7: cannot load '");
}

// plate.gltf with the floor's material given an alpha mode (and `extra` JSON members),
// written beside a copy of its texture.
std::string plate_with_floor(const std::string& dir, const std::string& name, const std::string& members,
                             float alpha = 1.0f) {
  std::string json = test::read_bytes(kGltf + "/plate.gltf");
  const std::string floor = "\"name\": \"floor\",";
  json.replace(json.find(floor), floor.size(), floor + " " + members);
  const std::string factor = "0.5,\n     1.0\n";
  json.replace(json.find(factor), factor.size(), "0.5,\n     " + std::to_string(alpha) + "\n");
  test::write_bytes(dir + "/scratches.png", test::read_bytes(kGltf + "/scratches.png"));
  test::write_bytes(dir + "/" + name, json);
  return dir + "/" + name;
}

const BsdfDesc& floor_bsdf(SceneDesc& d, const std::string& file, const std::string& dir) {
  ShapeDesc s;
  s.type = ShapeType::Gltf;
  s.filename = file;
  s.file = "scene.xml";
  s.line = 3;
  d.shapes.push_back(s);
  expand_gltf_shapes(d, dir);
  return d.bsdfs[size_t(d.shapes.at(1).bsdf)];
}

// glTF's alpha modes become masks: BLEND of a factor is its opacity, MASK cuts it at
// alphaCutoff, a base colour texture's alpha is read as the opacity.
TEST(Gltf, AlphaModesBecomeMasks) {
  const std::string dir = test::scratch_dir("gltf_alpha");
  SceneDesc blend;
  const BsdfDesc& b = floor_bsdf(blend, plate_with_floor(dir, "blend.gltf", "\"alphaMode\": \"BLEND\",", 0.25f), dir);
  EXPECT_EQ(b.type, "mask");
  EXPECT_EQ(b.params.get_rgb("opacity", glm::vec3(1.0f)), glm::vec3(0.25f));
  SceneDesc cut;
  const BsdfDesc& c = floor_bsdf(cut, plate_with_floor(dir, "cut.gltf", "\"alphaMode\": \"MASK\", \"alphaCutoff\": 0.3,", 0.25f), dir);
  EXPECT_EQ(c.type, "mask");
  EXPECT_EQ(c.params.get_rgb("opacity", glm::vec3(1.0f)), glm::vec3(0.0f));
  SceneDesc kept;
  EXPECT_EQ(floor_bsdf(kept, plate_with_floor(dir, "kept.gltf", "\"alphaMode\": \"MASK\", \"alphaCutoff\": 0.2,", 0.25f), dir).type,
            "roughplastic");
  SceneDesc opaque;
  EXPECT_EQ(floor_bsdf(opaque, plate_with_floor(dir, "opaque.gltf", "", 0.25f), dir).type, "roughplastic");

  // A base colour texture: its alpha channel is the opacity, read as it is (not decoded).
  Image rgba{2, 1, 4, {0.2f, 0.4f, 0.6f, 0.0f, 0.2f, 0.4f, 0.6f, 1.0f}};
  write_png_raw(dir + "/leaf.png", rgba);
  std::string json = test::read_bytes(plate_with_floor(dir, "tex.gltf", "\"alphaMode\": \"MASK\","));
  const auto insert_after = [&](const std::string& at, size_t from, const std::string& text) {
    const size_t i = json.find(at, from);
    ASSERT_NE(i, std::string::npos) << at;
    json.insert(i + at.size(), text);
  };
  insert_after("\"pbrMetallicRoughness\": {", json.find("\"name\": \"floor\""), "\"baseColorTexture\": {\"index\": 1}, ");
  insert_after("\"sampler\": 0\n  }", 0, ", {\"source\": 1, \"sampler\": 0}");
  insert_after("\"uri\": \"scratches.png\"\n  }", 0, ", {\"uri\": \"leaf.png\"}");
  test::write_bytes(dir + "/tex.gltf", json);
  SceneDesc tex;
  const BsdfDesc& t = floor_bsdf(tex, dir + "/tex.gltf", dir);
  ASSERT_EQ(t.type, "mask");
  const auto* ref = std::get_if<TextureRef>(&t.params.find("opacity")->value);
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->channel, "a");
  TextureCache textures;
  const Material m = build_material(tex, tex.shapes.at(1).bsdf, textures);
  ASSERT_NE(m.cutout(), nullptr);
  EXPECT_NEAR(m.cutout()->eval({0.25f, 0.5f}).x, 0.0f, 1e-6f);
  EXPECT_NEAR(m.cutout()->eval({0.75f, 0.5f}).x, 1.0f, 1e-6f);
}

TEST(Gltf, RenderAnAssetWithGlintsOnlyWhenAsked) {
  const std::string dir = test::scratch_dir("gltf");
  const std::string cache = " --map-cache '" + dir + "/cache'", log = dir + "/log.txt";
  ASSERT_EQ(test::run_cli("render '" + kGltf + "/plate.glb' --glints on --spp 4 -D res=8 -o '" + dir + "/x.exr'", log),
            2);  // -D belongs to XML scenes
  EXPECT_CONTAINS(test::read_text(log), "not of glTF assets");
  ASSERT_EQ(test::run_cli("render '" + kGltf + "/plate.glb' --glints on --spp 4" + cache + " -o '" + dir + "/on.exr'", log), 0)
      << test::read_text(log);
  EXPECT_CONTAINS(test::read_text(log), "ndf queries");  // glint BSDFs were queried
  ASSERT_EQ(test::run_cli("render '" + kGltf + "/plate.gltf' --spp 4" + cache + " -o '" + dir + "/off.exr'", log), 0)
      << test::read_text(log);
  EXPECT_EQ(test::read_text(log).find("ndf queries"), std::string::npos);  // plain normal mapping
  for (const char* name : {"/on.exr", "/off.exr"}) {
    const Image img = read_image(dir + name);
    EXPECT_EQ(img.width, 640);
    double sum = 0.0;
    for (float v : img.pixels) {
      ASSERT_TRUE(std::isfinite(v));
      sum += v;
    }
    EXPECT_GT(sum, 0.0);
  }
  // A gltf shape inside an XML scene.
  std::ofstream(dir + "/s.xml") << "<scene version=\"3.0.0\">\n<shape type=\"gltf\"><string name=\"filename\" value=\""
                                << kGltf << "/plate.gltf\"/><boolean name=\"glints\" value=\"true\"/></shape>\n"
                                << "<sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0,3,6\" "
                                   "target=\"0,0,0\" up=\"0,1,0\"/></transform><film type=\"hdrfilm\"><integer "
                                   "name=\"width\" value=\"32\"/><integer name=\"height\" value=\"24\"/></film></sensor>\n"
                                << "<emitter type=\"point\"><point name=\"position\" value=\"0,3,-6\"/>"
                                   "<rgb name=\"intensity\" value=\"40\"/></emitter>\n</scene>\n";
  ASSERT_EQ(test::run_cli("render '" + dir + "/s.xml' --spp 4" + cache + " -o '" + dir + "/s.exr'", log), 0)
      << test::read_text(log);
  EXPECT_CONTAINS(test::read_text(log), "ndf queries");
}

}  // namespace
}  // namespace glint
