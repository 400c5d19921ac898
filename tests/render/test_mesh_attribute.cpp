// Mitsuba 3's mesh_attribute texture (vertex_color): colours read from PLY files,
// interpolated at the hit, scaled, and rendered as a diffuse reflectance.
#include <glint/core/error.h>
#include <glint/render/material.h>
#include <glint/scene_io/mesh_io.h>

#include "support/expect_vec.h"
#include "support/render.h"

#include <gtest/gtest.h>

#include <string>

namespace glint {
namespace {

const std::string kQuad = GLINT_SOURCE_DIR "/tests/data/meshes/colored_quad.ply";

TEST(MeshAttribute, PlyVertexColoursAreRead) {
  const TriangleMesh m = load_mesh(kQuad);
  ASSERT_TRUE(m.has_colors());
  ASSERT_EQ(m.colors.size(), 4u);
  test::expect_vec(m.colors[0], {1.0f, 0.0f, 0.0f});
  test::expect_vec(m.colors[2], {0.0f, 0.0f, 1.0f});
  EXPECT_FALSE(load_mesh(GLINT_SOURCE_DIR "/tests/data/meshes/quad_uv_normals.obj").has_colors());
}

TEST(MeshAttribute, DiffuseReflectanceIsTheScaledVertexColour) {
  const SceneDesc d = parse_scene_string(
      test::wrap_scene("<bsdf type=\"diffuse\" id=\"c\"><texture type=\"mesh_attribute\" name=\"reflectance\">"
                       "<string name=\"name\" value=\"vertex_color\"/><float name=\"scale\" value=\"0.5\"/></texture></bsdf>\n"),
      ".", {}, "attr.xml");
  TextureCache textures;
  const Material m = build_material(d, 0, textures);
  SurfaceInteraction si;
  si.wo = glm::vec3(0.0f, 0.0f, 1.0f);
  si.vertex_color = glm::vec3(0.2f, 0.4f, 0.6f);
  const ShadingBsdf b = m.at(si);
  test::expect_vec(b.eval(si.wo, si.wo), glm::vec3(0.1f, 0.2f, 0.3f) / float(kPi), 1e-6f);
  EXPECT_THROW(parse_scene_string(test::wrap_scene("<bsdf type=\"diffuse\"><texture type=\"mesh_attribute\" "
                                                   "name=\"reflectance\"><string name=\"name\" value=\"face_color\"/>"
                                                   "</texture></bsdf>\n"),
                                  ".", {}, "attr.xml"),
               Error);
}

// Under a white environment a diffuse plane of albedo ρ facing the camera has radiance ρ:
// the quad's centre is the mean of its two triangles' colours there.
TEST(MeshAttribute, RendersTheInterpolatedColour) {
  const auto scene = test::load_scene_xml(test::scene_xml(
      "<shape type=\"ply\"><string name=\"filename\" value=\"" + kQuad +
          "\"/><bsdf type=\"diffuse\"><texture type=\"mesh_attribute\" name=\"reflectance\">"
          "<string name=\"name\" value=\"vertex_color\"/><float name=\"scale\" value=\"0.8\"/></texture></bsdf></shape>\n"
          "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n",
      "0.5, 0.5, 3", "0.5, 0.5, 0", 8, 8, 2.0, 2));
  const Image img = test::render_image(*scene, 256);
  // At the centre (0.5, 0.5), on the diagonal 0–2, the colour is (c0 + c2) / 2 = (0.5, 0, 0.5);
  // a pixel away it changes by about 0.02.
  glm::vec3 mean(0.0f);
  for (int y = 3; y < 5; ++y)
    for (int x = 3; x < 5; ++x) mean += glm::vec3(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)) / 4.0f;
  test::expect_vec(mean, 0.8f * glm::vec3(0.5f, 0.0f, 0.5f), 0.03f);
}

}  // namespace
}  // namespace glint
