// glTF 2.0 assets through Assimp (gltf_io.h).
#include <glint/scene_io/gltf_io.h>

#include "scene_io/bsdf_builder.h"

#include <glint/core/error.h>
#include <glint/core/memory_limit.h>
#include <glint/scene_io/mesh_io.h>
#include "core/text.h"
#include "io/atomic_write.h"
#include "scene_io/scene_parser_internal.h"

#include <assimp/GltfMaterial.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

namespace glint {
namespace {

namespace fs = std::filesystem;

glm::mat4 to_glm(const aiMatrix4x4& m) {  // Assimp is row-major, GLM column-major
  glm::mat4 g;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = m[r][c];
  return g;
}

// The texture of `type` as a file: external ones resolved against the asset's directory,
// embedded ones ("*0") written into texture_dir once.
std::string texture_file(const aiScene& scene, const aiMaterial& mat, aiTextureType type, const fs::path& dir,
                         const std::string& stem, const std::string& texture_dir, const std::string& what) {
  aiString name;
  if (mat.GetTextureCount(type) == 0 || mat.GetTexture(type, 0, &name) != AI_SUCCESS) return "";
  const std::string ref = name.C_Str();
  if (const aiTexture* tex = scene.GetEmbeddedTexture(name.C_Str())) {
    if (tex->mHeight != 0) throw Error(what + ": embedded texture '" + ref + "' is not a compressed image file");
    const std::string ext = tex->achFormatHint[0] ? std::string(tex->achFormatHint) : std::string("png");
    std::string index = ref.size() > 1 && ref[0] == '*' ? ref.substr(1) : std::to_string(std::hash<std::string>{}(ref));
    const fs::path out = fs::path(texture_dir) / (stem + "-texture" + index + "." + ext);
    std::error_code ec;
    if (!fs::exists(out, ec) || fs::file_size(out, ec) != tex->mWidth) {
      fs::create_directories(texture_dir, ec);
      write_atomically(out.string(), [&](const std::string& tmp) {
        std::ofstream f(tmp, std::ios::binary);
        f.write(reinterpret_cast<const char*>(tex->pcData), std::streamsize(tex->mWidth));
        if (!f) throw Error("write failed");
      });
    }
    return out.string();
  }
  const fs::path file = dir / ref;
  std::error_code ec;
  if (!fs::exists(file, ec)) throw Error(what + ": texture '" + ref + "' not found (looked for " + quoted(file.string()) + ")");
  return file.string();
}

GltfMaterial read_material(const aiScene& scene, const aiMaterial& mat, const fs::path& dir, const std::string& stem,
                           const std::string& texture_dir, const std::string& what) {
  GltfMaterial m;
  aiString name;
  if (mat.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) m.name = name.C_Str();
  aiColor4D base(1.0f, 1.0f, 1.0f, 1.0f);
  if (mat.Get(AI_MATKEY_BASE_COLOR, base) == AI_SUCCESS || mat.Get(AI_MATKEY_COLOR_DIFFUSE, base) == AI_SUCCESS)
    m.base_color = glm::vec3(base.r, base.g, base.b), m.alpha = base.a;
  aiString alpha_mode;
  if (mat.Get(AI_MATKEY_GLTF_ALPHAMODE, alpha_mode) == AI_SUCCESS) m.alpha_mode = alpha_mode.C_Str();
  ai_real cutoff = 0.5f;
  if (mat.Get(AI_MATKEY_GLTF_ALPHACUTOFF, cutoff) == AI_SUCCESS) m.alpha_cutoff = float(cutoff);
  ai_real metallic = 1.0f, roughness = 1.0f;
  if (mat.Get(AI_MATKEY_METALLIC_FACTOR, metallic) == AI_SUCCESS) m.metallic = float(metallic);
  if (mat.Get(AI_MATKEY_ROUGHNESS_FACTOR, roughness) == AI_SUCCESS) m.roughness = float(roughness);
  int two_sided = 0;
  if (mat.Get(AI_MATKEY_TWOSIDED, two_sided) == AI_SUCCESS) m.double_sided = two_sided != 0;
  aiColor3D emissive(0.0f, 0.0f, 0.0f);
  if (mat.Get(AI_MATKEY_COLOR_EMISSIVE, emissive) == AI_SUCCESS) m.emissive = glm::vec3(emissive.r, emissive.g, emissive.b);
  m.base_color_texture = texture_file(scene, mat, aiTextureType_BASE_COLOR, dir, stem, texture_dir, what);
  if (m.base_color_texture.empty())
    m.base_color_texture = texture_file(scene, mat, aiTextureType_DIFFUSE, dir, stem, texture_dir, what);
  m.normal_texture = texture_file(scene, mat, aiTextureType_NORMALS, dir, stem, texture_dir, what);
  const auto finite = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite(m.base_color) || !finite(m.emissive) || !std::isfinite(m.metallic) || !std::isfinite(m.roughness) ||
      !std::isfinite(m.alpha) || !std::isfinite(m.alpha_cutoff))
    throw Error(what + ": material '" + m.name + "' has a non-finite factor");
  m.base_color = glm::clamp(m.base_color, 0.0f, 1.0f);
  m.metallic = std::clamp(m.metallic, 0.0f, 1.0f);
  m.roughness = std::clamp(m.roughness, 0.0f, 1.0f);
  m.alpha = std::clamp(m.alpha, 0.0f, 1.0f);
  if (m.alpha_mode != "OPAQUE" && m.alpha_mode != "MASK" && m.alpha_mode != "BLEND")
    throw Error(what + ": material '" + m.name + "' has the unknown alphaMode '" + m.alpha_mode + "'");
  return m;
}

// The meshes below `node`, with the node transforms accumulated onto `to_world`.
void collect(const aiScene& scene, const aiNode& node, const glm::mat4& parent, const std::string& path,
             GltfAsset& asset) {
  const glm::mat4 world = parent * to_glm(node.mTransformation);
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh* am = scene.mMeshes[node.mMeshes[i]];
    if (!am || !am->HasPositions() || !am->HasFaces()) continue;
    TriangleMesh mesh;
    mesh.name = path + (am->mName.length ? " (" + std::string(am->mName.C_Str()) + ")" : std::string());
    mesh.positions.reserve(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      mesh.positions.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
      if (am->HasNormals()) mesh.normals.emplace_back(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z);
      // Assimp turns glTF's v (down the image) into 1 - v; glint's v runs down the image too.
      if (am->HasTextureCoords(0)) mesh.uvs.emplace_back(am->mTextureCoords[0][v].x, 1.0f - am->mTextureCoords[0][v].y);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= am->mNumVertices)
          throw Error("cannot load " + quoted(path) + ": face " + std::to_string(f) + " has an index out of range");
        mesh.indices.push_back(face.mIndices[k]);
      }
    }
    if (mesh.indices.empty()) continue;
    const std::string what = "cannot load " + quoted(path);
    validate_mesh(mesh, what);
    transform_mesh(mesh, world, false);
    validate_mesh(mesh, what);
    asset.mesh_material.push_back(int(am->mMaterialIndex));
    asset.meshes.push_back(std::move(mesh));
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    if (node.mChildren[c]) collect(scene, *node.mChildren[c], world, path, asset);
}

// The BSDFs of one glTF material; returns the index of the outermost.
int add_material(SceneDesc& desc, const GltfMaterial& m, bool glints, const std::string& file) {
  const double alpha = double(m.roughness) * double(m.roughness);
  int index;
  if (m.metallic >= 0.5f) {
    glm::vec3 eta, k;
    artist_friendly_conductor(m.base_color, m.base_color, &eta, &k);
    if (glints && !m.normal_texture.empty())
      return add_bsdf(desc, "glint",
                      {{"normalmap", m.normal_texture}, {"eta", Rgb{eta}}, {"k", Rgb{k}}, {"alpha", alpha}}, {}, file);
    if (alpha < 1e-4)
      index = add_bsdf(desc, "conductor", {{"eta", Rgb{eta}}, {"k", Rgb{k}}}, {}, file);
    else
      index = add_bsdf(desc, "roughconductor",
                       {{"distribution", std::string("ggx")}, {"eta", Rgb{eta}}, {"k", Rgb{k}}, {"alpha", alpha}}, {}, file);
  } else {
    // glTF's dielectric: a diffuse base under a specular layer of IOR 1.5 (F0 = 0.04), which
    // Mitsuba's plastics model with their internal scattering.
    PropertyValue base = Rgb{m.base_color};
    if (!m.base_color_texture.empty()) {
      TextureRef t;
      t.filename = m.base_color_texture;
      base = t;
    }
    if (alpha < 1e-4)
      index = add_bsdf(desc, "plastic", {{"diffuse_reflectance", base}, {"int_ior", 1.5}}, {}, file);
    else
      index = add_bsdf(desc, "roughplastic",
                       {{"diffuse_reflectance", base}, {"int_ior", 1.5}, {"distribution", std::string("ggx")},
                        {"alpha", alpha}},
                       {}, file);
  }
  if (!m.normal_texture.empty()) {
    TextureRef t;
    t.filename = m.normal_texture;
    t.raw = true;
    index = add_bsdf(desc, "normalmap", {{"normalmap", t}}, {index}, file);
  }
  if (m.double_sided) index = add_bsdf(desc, "twosided", {}, {index}, file);
  // Alpha (glTF 2.0 §3.9.4) as a mask around it all: the base colour texture's alpha, or
  // without a texture the factor's; MASK cuts a constant alpha at alphaCutoff exactly and
  // keeps a texture's alpha as the fraction it is (no threshold).
  if (m.alpha_mode == "OPAQUE") return index;
  if (!m.base_color_texture.empty()) {
    TextureRef t;
    t.filename = m.base_color_texture;
    t.channel = "a";
    return add_bsdf(desc, "mask", {{"opacity", t}}, {index}, file);
  }
  const float opacity = m.alpha_mode == "MASK" ? (m.alpha >= m.alpha_cutoff ? 1.0f : 0.0f) : m.alpha;
  if (opacity >= 1.0f) return index;
  return add_bsdf(desc, "mask", {{"opacity", Rgb{glm::vec3(opacity)}}}, {index}, file);
}

}  // namespace

void artist_friendly_conductor(glm::vec3 r, glm::vec3 g, glm::vec3* eta, glm::vec3* k) {
  for (int c = 0; c < 3; ++c) {
    const double rc = std::clamp(double(r[c]), 1e-4, 0.99), gc = std::clamp(double(g[c]), 0.0, 1.0);
    const double sr = std::sqrt(rc);
    const double n = gc * (1.0 - rc) / (1.0 + rc) + (1.0 - gc) * (1.0 + sr) / (1.0 - sr);
    const double k2 = (rc * (n + 1.0) * (n + 1.0) - (n - 1.0) * (n - 1.0)) / (1.0 - rc);
    (*eta)[c] = float(n);
    (*k)[c] = float(std::sqrt(std::max(k2, 0.0)));
  }
}

GltfAsset load_gltf(const std::string& path, const glm::mat4& to_world, const std::string& texture_dir) {
  const std::string what = "cannot load " + quoted(path);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(what + ": no such file");
  ensure_memory_fits(double(fs::file_size(path, ec)) * kAssimpPeakBytesPerFileByte, what + ": reading it");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode) {
    std::string msg = importer.GetErrorString();
    while (!msg.empty() && std::isspace(static_cast<unsigned char>(msg.back()))) msg.pop_back();
    throw Error(what + ": " + (msg.empty() ? std::string("unreadable file") : msg));
  }
  GltfAsset asset;
  const fs::path dir = fs::path(path).parent_path();
  const std::string stem = fs::path(path).stem().string();
  for (unsigned i = 0; i < scene->mNumMaterials; ++i)
    asset.materials.push_back(read_material(*scene, *scene->mMaterials[i], dir, stem, texture_dir, what));
  collect(*scene, *scene->mRootNode, to_world, path, asset);
  if (asset.meshes.empty()) throw Error(what + ": no triangles");
  asset.lower = asset.upper = asset.meshes[0].positions[0];
  for (const TriangleMesh& m : asset.meshes)
    for (const glm::vec3& p : m.positions) {
      asset.lower = glm::min(asset.lower, p);
      asset.upper = glm::max(asset.upper, p);
    }
  for (int& m : asset.mesh_material)
    if (m < 0 || size_t(m) >= asset.materials.size()) m = -1;
  return asset;
}

void expand_gltf_shapes(SceneDesc& desc, const std::string& texture_dir) {
  std::vector<ShapeDesc> shapes;
  for (ShapeDesc& s : desc.shapes) {
    if (s.type != ShapeType::Gltf) {
      shapes.push_back(std::move(s));
      continue;
    }
    const std::string where = file_line(s.file, s.line) + ": ";
    GltfAsset asset;
    try {
      asset = load_gltf(s.filename, s.to_world, texture_dir);
    } catch (const Error& e) {
      throw Error(where + e.what());
    }
    std::vector<int> bsdf_of(asset.materials.size(), -1);
    bool glints_used = false;
    for (size_t i = 0; i < asset.meshes.size(); ++i) {
      ShapeDesc m = s;
      m.type = ShapeType::Mesh;
      const int mat = asset.mesh_material[i];
      if (mat >= 0) {
        if (bsdf_of[size_t(mat)] < 0) bsdf_of[size_t(mat)] = add_material(desc, asset.materials[size_t(mat)], s.glints, s.filename);
        m.bsdf = bsdf_of[size_t(mat)];
        const GltfMaterial& gm = asset.materials[size_t(mat)];
        glints_used = glints_used || (s.glints && gm.metallic >= 0.5f && !gm.normal_texture.empty());
        if (glm::max(gm.emissive.x, glm::max(gm.emissive.y, gm.emissive.z)) > 0.0f) {
          EmitterDesc e;
          e.type = EmitterType::Area;
          e.radiance = gm.emissive;
          e.file = s.file;
          e.line = s.line;
          m.emitter = e;
        }
      }
      m.mesh = std::make_shared<const TriangleMesh>(std::move(asset.meshes[i]));
      shapes.push_back(std::move(m));
    }
    if (s.glints && !glints_used)
      desc.notes.push_back(where + "'" + s.filename + "': no metallic material with a normal texture: no glints");
  }
  desc.shapes = std::move(shapes);
}

}  // namespace glint

namespace glint {

SceneDesc gltf_scene(const std::string& path, bool glints, const std::string& texture_dir, int width, int height,
                     int64_t spp) {
  SceneDesc desc;
  desc.source = path;
  desc.has_sensor = true;
  ShapeDesc s;
  s.type = ShapeType::Gltf;
  s.filename = fs::absolute(path).string();
  s.glints = glints;
  s.file = path;
  s.line = 1;
  desc.shapes.push_back(s);
  expand_gltf_shapes(desc, texture_dir);

  glm::dvec3 lower(std::numeric_limits<double>::max()), upper(-std::numeric_limits<double>::max());
  for (const ShapeDesc& m : desc.shapes)
    for (const glm::vec3& p : m.mesh->positions) {
      lower = glm::min(lower, glm::dvec3(p));
      upper = glm::max(upper, glm::dvec3(p));
    }
  const glm::dvec3 centre = 0.5 * (lower + upper);
  const double radius = std::max(0.5 * glm::length(upper - lower), 1e-6);
  // The bounding sphere fills the vertical field of view of 35° from the front, 20° above.
  SensorDesc& cam = desc.sensor;
  cam.fov = 35.0;
  cam.fov_axis = FovAxis::Y;
  const double distance = radius / std::sin(glm::radians(0.5 * cam.fov));
  const glm::dvec3 view = glm::normalize(glm::dvec3(0.0, std::tan(glm::radians(20.0)), 1.0));
  const glm::dvec3 origin = centre + distance * view;
  cam.near_clip = std::max(1e-4, 1e-3 * distance);
  cam.far_clip = 10.0 * (distance + radius);
  cam.to_world = glm::mat4(*scene_detail::lookat_matrix(origin, centre, glm::dvec3(0.0, 1.0, 0.0)));
  cam.width = width;
  cam.height = height;
  cam.sampler = SamplerType::LowDiscrepancy;
  cam.requested_sample_count = spp;
  cam.sample_count = sampler_sample_count(cam.sampler, spp);

  // A point light beyond the asset, near the mirror direction of the view about the up
  // axis (where a horizontal metal shows its highlight and its glints), irradiance ~3 at
  // the centre, and an environment of 0.1.
  EmitterDesc light;
  light.type = EmitterType::Point;
  light.position = glm::vec3(centre + distance * glm::normalize(glm::dvec3(0.15, view.y / view.z, -1.0)));
  const double d2 = glm::dot(glm::dvec3(light.position) - centre, glm::dvec3(light.position) - centre);
  light.intensity = glm::vec3(float(3.0 * d2));
  light.file = path;
  light.line = 1;
  desc.emitters.push_back(light);
  EmitterDesc sky;
  sky.type = EmitterType::Constant;
  sky.radiance = glm::vec3(0.1f);
  sky.file = path;
  sky.line = 1;
  desc.emitters.push_back(sky);
  return desc;
}

}  // namespace glint
