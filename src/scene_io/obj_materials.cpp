// src/scene_io/obj_materials.cpp — see obj_materials.h.
#include <glint/scene_io/obj_materials.h>

#include "core/text.h"
#include "scene_io/bsdf_builder.h"

#include <glint/core/error.h>
#include <glint/core/srgb.h>
#include <glint/scene_io/mesh_io.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;

glm::vec3 linear(glm::vec3 srgb) {
  return glm::vec3(float(srgb_to_linear(srgb.x)), float(srgb_to_linear(srgb.y)), float(srgb_to_linear(srgb.z)));
}

struct MaterialBuilder {
  SceneDesc& desc;
  const ShapeDesc& shape;
  fs::path dir;  // the OBJ's directory, against which the .mtl's file names resolve

  std::string where() const { return file_line(shape.file, shape.line) + ": "; }

  // The texture file `name` as written (backslashes read as slashes), else its bare name
  // beside the OBJ; nullopt with a note when neither exists.
  std::optional<TextureRef> texture(std::string name, const std::string& material, bool raw) {
    std::replace(name.begin(), name.end(), '\\', '/');
    std::error_code ec;
    for (const fs::path& p : {dir / name, dir / fs::path(name).filename()})
      if (fs::is_regular_file(p, ec)) {
        TextureRef t;
        t.filename = fs::absolute(p, ec).lexically_normal().string();
        t.raw = raw;
        return t;
      }
    desc.notes.push_back(where() + "'" + shape.filename + "': material '" + material + "': texture '" + name +
                         "' not found, left out");
    return std::nullopt;
  }

  // Mitsuba 0.6's addMaterial (src/shapes/obj.cpp) onto glint's plugins.
  int build(const MeshMaterial& m) {
    const std::string& file = shape.filename;
    PropertyValue kd = Rgb{linear(m.kd)};
    if (!m.map_kd.empty())
      if (auto t = texture(m.map_kd, m.name, false)) kd = *t;
    int model = m.illum;
    if (model == 2 && (glm::max(m.ks.x, glm::max(m.ks.y, m.ks.z)) <= 0.0f || m.ns <= 0.0f)) model = 1;
    int index;
    if (model == 2) {
      PropertyValue ks = Rgb{linear(m.ks)};
      if (!m.map_ks.empty())
        if (auto t = texture(m.map_ks, m.name, false)) ks = *t;
      const double alpha = std::sqrt(2.0 / (double(m.ns) + 2.0));
      index = add_bsdf(desc, "roughplastic",
                       {{"diffuse_reflectance", kd}, {"specular_reflectance", ks}, {"alpha", alpha},
                        {"distribution", std::string("ggx")}, {"int_ior", 1.5}},
                       {}, file);
      desc.notes.push_back(where() + "'" + file + "': material '" + m.name +
                           "' (illum 2, Mitsuba's phong) rendered as roughplastic with alpha " + std::to_string(alpha));
    } else if (model == 4 || model == 6 || model == 7 || model == 9) {
      index = add_bsdf(desc, "dielectric", {}, {}, file);
    } else if (model == 5 || model == 8) {
      index = add_bsdf(desc, "conductor", {{"material", std::string("Al")}}, {}, file);
    } else {
      index = add_bsdf(desc, "diffuse", {{"reflectance", kd}}, {}, file);
    }
    if (!m.bump.empty())
      if (auto t = texture(m.bump, m.name, true)) index = add_bsdf(desc, "bumpmap", {{"texture", *t}}, {index}, file);
    if (!m.map_d.empty()) {
      if (auto t = texture(m.map_d, m.name, false)) index = add_bsdf(desc, "mask", {{"opacity", *t}}, {index}, file);
    } else if (m.d != 1.0f) {
      index = add_bsdf(desc, "mask", {{"opacity", Rgb{glm::vec3(std::clamp(m.d, 0.0f, 1.0f))}}}, {index}, file);
    }
    return index;
  }
};

}  // namespace

void expand_obj_materials(SceneDesc& desc) {
  std::vector<ShapeDesc> shapes;
  for (ShapeDesc& s : desc.shapes) {
    if (s.type != ShapeType::Obj || !s.load_materials || s.bsdf >= 0) {
      shapes.push_back(std::move(s));
      continue;
    }
    std::vector<MeshGroup> groups;
    try {
      groups = load_mesh_groups(s.filename, s.to_world, s.flip_normals);
    } catch (const Error& e) {
      throw Error(file_line(s.file, s.line) + ": " + e.what());
    }
    MaterialBuilder builder{desc, s, fs::path(s.filename).parent_path()};
    for (MeshGroup& g : groups) {
      ShapeDesc m = s;
      m.type = ShapeType::Mesh;
      // Assimp names a file's faces without usemtl "DefaultMaterial": those keep the default.
      if (g.material.name != "DefaultMaterial") m.bsdf = builder.build(g.material);
      if (s.face_normals) g.mesh.normals.clear();
      if (s.smooth_normals && !g.mesh.has_normals()) compute_smooth_normals(g.mesh);
      m.mesh = std::make_shared<const TriangleMesh>(std::move(g.mesh));
      shapes.push_back(std::move(m));
    }
  }
  desc.shapes = std::move(shapes);
}

}  // namespace glint
