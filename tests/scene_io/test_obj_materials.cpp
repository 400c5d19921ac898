// OBJ files with their .mtl materials (glint/scene_io/obj_materials.h): one mesh per
// material, bsdfs as Mitsuba 0.6 makes them, the switch that asks for it, and Mitsuba
// 0.6 files asking by default.
#include <glint/core/error.h>
#include <glint/scene_io/mesh_io.h>
#include <glint/scene_io/obj_materials.h>
#include <glint/scene_io/scene_desc.h>

#include "support/files.h"
#include "support/scratch.h"

#include <gtest/gtest.h>

#include <string>

namespace glint {
namespace {

const std::string kPanels = GLINT_SOURCE_DIR "/tests/data/meshes/mtl/panels.obj";

SceneDesc panels_scene(const std::string& version, const std::string& extra = "") {
  return parse_scene_string("<scene version=\"" + version + "\"><shape type=\"obj\"><string name=\"filename\" value=\"" +
                                kPanels + "\"/>" + extra + "</shape></scene>\n",
                            ".", {}, "obj.xml");
}

const BsdfDesc& bsdf_of(const SceneDesc& d, const ShapeDesc& s) { return d.bsdfs[size_t(s.bsdf)]; }

TEST(ObjMaterials, OneMeshPerMaterialWithMitsuba06sBsdfs) {
  const std::vector<MeshGroup> groups = load_mesh_groups(kPanels);
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_EQ(groups[0].material.name, "paint");
  EXPECT_EQ(groups[0].mesh.triangle_count(), 2u);
  EXPECT_EQ(groups[2].material.illum, 5);
  EXPECT_EQ(groups[1].material.map_kd, "checker.png");

  SceneDesc d = panels_scene("3.0.0", "<boolean name=\"load_materials\" value=\"true\"/>");
  expand_obj_materials(d);
  ASSERT_EQ(d.shapes.size(), 4u);
  for (const ShapeDesc& s : d.shapes) {
    EXPECT_EQ(s.type, ShapeType::Mesh);
    ASSERT_TRUE(s.mesh);
    EXPECT_EQ(s.mesh->triangle_count(), 2u);
    ASSERT_GE(s.bsdf, 0);
  }
  // paint: diffuse of the sRGB-decoded Kd.
  const BsdfDesc& paint = bsdf_of(d, d.shapes[0]);
  EXPECT_EQ(paint.type, "diffuse");
  const glm::vec3 kd = paint.params.get_rgb("reflectance", glm::vec3(0.0f));
  EXPECT_NEAR(kd.x, 0.603827, 1e-5);  // sRGB 0.8
  EXPECT_NEAR(kd.y, 0.033105, 1e-5);  // sRGB 0.2
  // label: bumpmap (raw height) over a diffuse with the map_Kd texture.
  const BsdfDesc& label = bsdf_of(d, d.shapes[1]);
  EXPECT_EQ(label.type, "bumpmap");
  const auto* height = std::get_if<TextureRef>(&label.params.find("texture")->value);
  ASSERT_TRUE(height);
  EXPECT_TRUE(height->raw);
  EXPECT_NE(height->filename.find("mtl/bumps.png"), std::string::npos);
  ASSERT_EQ(label.children.size(), 1u);
  EXPECT_EQ(d.bsdfs[size_t(label.children[0])].type, "diffuse");
  EXPECT_TRUE(std::holds_alternative<TextureRef>(d.bsdfs[size_t(label.children[0])].params.find("reflectance")->value));
  // metal: illum 5 is Mitsuba's aluminium conductor.
  const BsdfDesc& metal = bsdf_of(d, d.shapes[2]);
  EXPECT_EQ(metal.type, "conductor");
  EXPECT_EQ(metal.params.get_string("material", ""), "Al");
  // lace: a mask of the map_d texture over the diffuse.
  const BsdfDesc& lace = bsdf_of(d, d.shapes[3]);
  EXPECT_EQ(lace.type, "mask");
  EXPECT_TRUE(std::holds_alternative<TextureRef>(lace.params.find("opacity")->value));
}

TEST(ObjMaterials, OnlyWhereTheSceneAsksAndGivesNoBsdf) {
  SceneDesc plain = panels_scene("3.0.0");  // Mitsuba 3: the default material
  expand_obj_materials(plain);
  ASSERT_EQ(plain.shapes.size(), 1u);
  EXPECT_EQ(plain.shapes[0].type, ShapeType::Obj);

  SceneDesc given = panels_scene("3.0.0", "<boolean name=\"load_materials\" value=\"true\"/><bsdf type=\"diffuse\"/>");
  expand_obj_materials(given);
  ASSERT_EQ(given.shapes.size(), 1u);

  SceneDesc legacy = panels_scene("0.6.0");  // Mitsuba 0.6 reads them unless loadMaterials is false
  expand_obj_materials(legacy);
  EXPECT_EQ(legacy.shapes.size(), 4u);
  SceneDesc off = panels_scene("0.6.0", "<boolean name=\"loadMaterials\" value=\"false\"/>");
  expand_obj_materials(off);
  EXPECT_EQ(off.shapes.size(), 1u);
}

TEST(ObjMaterials, PhongAndMissingTexturesAreNotedOpacityBecomesAMask) {
  const std::string dir = test::scratch_dir("obj_materials");
  test::write_bytes(dir + "/m.obj", test::read_bytes(kPanels));
  test::write_bytes(dir + "/panels.mtl",
                    "newmtl paint\nKd 0.5 0.5 0.5\nKs 0.2 0.2 0.2\nNs 30\nillum 2\n"
                    "newmtl label\nKd 0.5 0.5 0.5\nmap_Kd C:\\textures\\gone.png\n"
                    "newmtl metal\nKd 0.1 0.1 0.1\nd 0.25\n"
                    "newmtl lace\nillum 7\n");
  SceneDesc d = parse_scene_string("<scene version=\"0.6.0\"><shape type=\"obj\"><string name=\"filename\" value=\"m.obj\"/>"
                                   "</shape></scene>\n",
                                   dir, {}, "obj.xml");
  d.notes.clear();
  expand_obj_materials(d);
  ASSERT_EQ(d.shapes.size(), 4u);
  EXPECT_EQ(bsdf_of(d, d.shapes[0]).type, "roughplastic");
  EXPECT_NEAR(bsdf_of(d, d.shapes[0]).params.get_float("alpha", 0.0), 0.25, 1e-9);  // √(2 / 32)
  EXPECT_EQ(bsdf_of(d, d.shapes[1]).type, "diffuse");  // the texture left out: Kd
  EXPECT_EQ(bsdf_of(d, d.shapes[2]).type, "mask");
  EXPECT_EQ(bsdf_of(d, d.shapes[2]).params.get_rgb("opacity", glm::vec3(1.0f)), glm::vec3(0.25f));
  EXPECT_EQ(bsdf_of(d, d.shapes[3]).type, "dielectric");
  ASSERT_EQ(d.notes.size(), 2u);
  EXPECT_NE(d.notes[0].find("obj.xml:1: '" + dir + "/m.obj': material 'paint' (illum 2, Mitsuba's phong) rendered as roughplastic"),
            std::string::npos)
      << d.notes[0];
  EXPECT_NE(d.notes[1].find("material 'label': texture 'C:/textures/gone.png' not found, left out"), std::string::npos)
      << d.notes[1];
}

TEST(ObjMaterials, UnreadableMeshNamesTheShape) {
  const std::string dir = test::scratch_dir("obj_materials");
  test::write_bytes(dir + "/bad.obj", "mtllib x.mtl\nusemtl a\nf 1 2 3\n");
  SceneDesc d = parse_scene_string("<scene version=\"0.6.0\">\n<shape type=\"obj\"><string name=\"filename\" value=\"bad.obj\"/>"
                                   "</shape></scene>\n",
                                   dir, {}, "obj.xml");
  try {
    expand_obj_materials(d);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("obj.xml:2: cannot load mesh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace glint
