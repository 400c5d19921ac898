// glTF 2.0 assets: meshes placed by the node hierarchy with glTF's texture orientation,
// metallic-roughness materials mapped onto glint's BSDFs (conductors of the base colour's
// reflectivity; glint BSDFs over the normal texture when asked), embedded textures written
// out, and `glint render asset.gltf` rendering with glints.
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/io/image.h>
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
