// OBJ/PLY loading through Assimp: the only source that includes Assimp.
#include <glint/scene_io/mesh_io.h>

#include <glint/core/error.h>
#include <glint/core/memory_limit.h>

#include "core/text.h"
#include "scene_io/ply_check.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/ObjMaterial.h>
#include <assimp/material.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <limits>
#include <new>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

std::string vec_string(const glm::vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
  return buf;
}

// Rejects faces without indices or with indices out of range, and recomputes each mesh's
// primitive types from its faces (aiProcess_Triangulate trusts them).
void check_faces(const aiScene& scene, const std::string& what) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    aiMesh* am = scene.mMeshes[m];
    if (!am) continue;
    unsigned types = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      const std::string at = "face " + std::to_string(f) + " of sub-mesh " + std::to_string(m);
      if (face.mNumIndices == 0 || !face.mIndices) throw Error(what + ": " + at + " has no vertices");
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          throw Error(what + ": " + at + " has vertex index " + std::to_string(face.mIndices[k]) +
                      " out of range (" + std::to_string(am->mNumVertices) + " vertices)");
      types |= face.mNumIndices == 1   ? aiPrimitiveType_POINT
               : face.mNumIndices == 2 ? aiPrimitiveType_LINE
               : face.mNumIndices == 3 ? aiPrimitiveType_TRIANGLE
                                       : aiPrimitiveType_POLYGON;
    }
    am->mPrimitiveTypes = types;
  }
}

// Appends Assimp's meshes (those of material `material`, or all for −1) to `mesh`; the
// caller validates the result.
void merge_meshes(const aiScene& scene, const std::string& what, bool flip_v, TriangleMesh& mesh,
                  int material = -1) {
  const auto wanted = [&](const aiMesh* am) { return material < 0 || am->mMaterialIndex == unsigned(material); };
  bool all_normals = true, all_uvs = true, all_colors = true;
  size_t triangles = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* am = scene.mMeshes[m];
    if (!am || !am->HasPositions() || !am->HasFaces() || !wanted(am)) continue;
    for (unsigned f = 0; f < am->mNumFaces; ++f) triangles += am->mFaces[f].mNumIndices == 3;
  }
  mesh.indices.reserve(3 * triangles);

  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* am = scene.mMeshes[m];
    if (!am || !am->HasPositions() || !wanted(am)) continue;
    const size_t base = mesh.positions.size();
    if (base + am->mNumVertices > std::numeric_limits<uint32_t>::max())
      throw Error(what + ": more than 2^32 - 1 vertices");
    const bool has_n = am->HasNormals(), has_uv = am->HasTextureCoords(0), has_c = am->HasVertexColors(0);
    all_normals = all_normals && has_n;
    all_uvs = all_uvs && has_uv;
    all_colors = all_colors && has_c;
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      const aiVector3D& p = am->mVertices[i];
      mesh.positions.emplace_back(p.x, p.y, p.z);
      if (has_n) {
        const aiVector3D& n = am->mNormals[i];
        mesh.normals.emplace_back(n.x, n.y, n.z);
      } else {
        mesh.normals.emplace_back(0.0f);
      }
      if (has_uv) {
        const aiVector3D& t = am->mTextureCoords[0][i];
        mesh.uvs.emplace_back(t.x, flip_v ? 1.0f - t.y : t.y);
      } else {
        mesh.uvs.emplace_back(0.0f);
      }
      mesh.colors.push_back(has_c ? glm::vec3(am->mColors[0][i].r, am->mColors[0][i].g, am->mColors[0][i].b)
                                  : glm::vec3(0.0f));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3 || !face.mIndices) continue;  // points and lines
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= am->mNumVertices)
          throw Error(what + ": face " + std::to_string(f) + " of sub-mesh " + std::to_string(m) +
                      " has vertex index " + std::to_string(face.mIndices[k]) + " out of range (" +
                      std::to_string(am->mNumVertices) + " vertices)");
        mesh.indices.push_back(uint32_t(base + face.mIndices[k]));
      }
    }
  }
  if (!all_normals || mesh.positions.empty()) mesh.normals.clear();
  if (!all_uvs || mesh.positions.empty()) mesh.uvs.clear();
  if (!all_colors || mesh.positions.empty()) mesh.colors.clear();
}

void transform_impl(TriangleMesh& mesh, const glm::mat4& to_world, bool flip_normals,
                    const std::string& what) {
  const glm::mat3 linear(to_world);
  const float det = glm::determinant(linear);
  if (!std::isfinite(det) || det == 0.0f) throw Error(what + ": to_world is singular or not finite");
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
  for (glm::vec3& p : mesh.positions) p = glm::vec3(to_world * glm::vec4(p, 1.0f));
  const float sign = flip_normals ? -1.0f : 1.0f;
  for (size_t i = 0; i < mesh.normals.size(); ++i) {
    const glm::vec3 n = normal_matrix * mesh.normals[i];
    const float len = glm::length(n);
    if (!(len > 0.0f) || !std::isfinite(len))
      throw Error(what + ": vertex " + std::to_string(i) + " has a zero-length normal " +
                  vec_string(mesh.normals[i]));
    mesh.normals[i] = n * (sign / len);
  }
  // Reversing the winding flips the geometric normal: once for flip_normals, once for a
  // mirroring to_world (whose cross products point the other way).
  if (flip_normals != (det < 0.0f))
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
}

}  // namespace

void validate_mesh(const TriangleMesh& mesh, const std::string& what) {
  const size_t nv = mesh.positions.size();
  if (mesh.indices.empty() || nv == 0) throw Error(what + ": mesh has no triangles");
  if (mesh.indices.size() % 3 != 0)
    throw Error(what + ": index count " + std::to_string(mesh.indices.size()) +
                " is not a multiple of 3");
  if (!mesh.normals.empty() && mesh.normals.size() != nv)
    throw Error(what + ": " + std::to_string(mesh.normals.size()) + " normals for " +
                std::to_string(nv) + " vertices");
  if (!mesh.uvs.empty() && mesh.uvs.size() != nv)
    throw Error(what + ": " + std::to_string(mesh.uvs.size()) + " uvs for " + std::to_string(nv) +
                " vertices");
  for (size_t i = 0; i < nv; ++i)
    if (!finite(mesh.positions[i]))
      throw Error(what + ": vertex " + std::to_string(i) + " has a non-finite position " +
                  vec_string(mesh.positions[i]));
  for (size_t i = 0; i < mesh.normals.size(); ++i)
    if (!finite(mesh.normals[i]))
      throw Error(what + ": vertex " + std::to_string(i) + " has a non-finite normal " +
                  vec_string(mesh.normals[i]));
  for (size_t i = 0; i < mesh.uvs.size(); ++i)
    if (!finite(mesh.uvs[i]))
      throw Error(what + ": vertex " + std::to_string(i) + " has a non-finite uv");
  if (!mesh.colors.empty() && mesh.colors.size() != nv)
    throw Error(what + ": " + std::to_string(mesh.colors.size()) + " colours for " + std::to_string(nv) + " vertices");
  for (size_t i = 0; i < mesh.colors.size(); ++i)
    if (!finite(mesh.colors[i]))
      throw Error(what + ": vertex " + std::to_string(i) + " has a non-finite colour " + vec_string(mesh.colors[i]));
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= nv)
      throw Error(what + ": triangle " + std::to_string(i / 3) + " has vertex index " +
                  std::to_string(mesh.indices[i]) + " out of range (" + std::to_string(nv) +
                  " vertices)");
}

void compute_smooth_normals(TriangleMesh& mesh) {
  const size_t nv = mesh.positions.size();
  // Vertices grouped by position: sorted, then equal runs share one group.
  std::vector<uint32_t> order(nv), group(nv);
  for (size_t i = 0; i < nv; ++i) order[i] = uint32_t(i);
  const auto less = [&](uint32_t a, uint32_t b) {
    const glm::vec3 &p = mesh.positions[a], &q = mesh.positions[b];
    return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
  };
  std::sort(order.begin(), order.end(), less);
  uint32_t groups = 0;
  for (size_t k = 0; k < nv; ++k) {
    if (k > 0 && less(order[k - 1], order[k])) ++groups;
    group[order[k]] = groups;
  }
  std::vector<glm::dvec3> sum(nv > 0 ? groups + 1 : 0, glm::dvec3(0.0));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t v[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    const glm::dvec3 p[3] = {mesh.positions[v[0]], mesh.positions[v[1]], mesh.positions[v[2]]};
    const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
    const double len = glm::length(n);
    if (!(len > 0.0)) continue;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
      sum[group[v[k]]] += angle / len * n;
    }
  }
  mesh.normals.resize(nv);
  for (size_t i = 0; i < nv; ++i) {
    const glm::dvec3 n = sum[group[i]];
    const double len = glm::length(n);
    mesh.normals[i] = len > 0.0 ? glm::vec3(n / len) : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

void transform_mesh(TriangleMesh& mesh, const glm::mat4& to_world, bool flip_normals) {
  transform_impl(mesh, to_world, flip_normals, mesh.name);
}

namespace {

// Assimp 5.2's OBJ reader parses numbers straight out of a buffer that holds exactly the
// file, unterminated: a file that ends in a number makes strtol read past the buffer
// (fuzz_mesh found it). The OBJ file is therefore served from memory with a newline and
// a NUL appended; every other file (its .mtl) comes from disk as before.
class TerminatedObjFiles : public Assimp::DefaultIOSystem {
 public:
  TerminatedObjFiles(std::string path, std::vector<uint8_t> bytes) : m_path(std::move(path)), m_bytes(std::move(bytes)) {
    m_bytes.push_back('\n');
    m_bytes.push_back('\0');
  }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (m_path == file) return new Assimp::MemoryIOStream(m_bytes.data(), m_bytes.size());
    return DefaultIOSystem::Open(file, mode);
  }

 private:
  std::string m_path;
  std::vector<uint8_t> m_bytes;
};

// Reads `path` (OBJ or PLY) through Assimp, checked and triangulated, and passes the scene
// to `use`; *flip_v receives whether v is to be flipped (flip_tex_coords, else the format's
// default). Errors name the file ("<what>: ...").
template <class F>
void read_with_assimp(const std::string& path, const std::string& what, std::optional<bool> flip_tex_coords,
                      F use) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    const fs::path abs = fs::absolute(path, ec);
    throw Error(what + ": no such file (looked for " + quoted(ec ? path : abs.string()) + ")");
  }
  if (fs::is_directory(path, ec)) throw Error(what + ": is a directory");
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply")
    throw Error(what + ": unsupported format " + quoted(ext) + " (expected .obj or .ply)");
  const bool flip_v = flip_tex_coords.value_or(ext == ".obj");
  if (ext == ".ply") check_ply_structure(path, what);
  ensure_memory_fits(double(fs::file_size(path, ec)) * kAssimpPeakBytesPerFileByte, what + ": reading it");
  try {
    Assimp::Importer importer;
    if (ext == ".obj") {
      std::ifstream in(path, std::ios::binary);
      std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      if (!in.good() && !in.eof()) throw Error(what + ": cannot read the file");
      importer.SetIOHandler(new TerminatedObjFiles(path, std::move(bytes)));  // the importer owns it
    }
    auto assimp_error = [&] {
      std::string msg = importer.GetErrorString();
      while (!msg.empty() && std::isspace(static_cast<unsigned char>(msg.back()))) msg.pop_back();
      return Error(what + ": " + (msg.empty() ? std::string("unreadable file") : msg));
    };
    // Read and validate first, check faces, then post-process: Assimp's triangulation
    // aborts (ai_assert) on faces with no indices, which its validation lets through.
    const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
    if (!scene) throw assimp_error();
    if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) throw Error(what + ": incomplete scene");
    check_faces(*scene, what);
    // No aiProcess_GenNormals: a file without normals stays flat-shaded.
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!scene) throw assimp_error();
    // OBJ and PLY scenes have identity node transforms, so mMeshes is used directly.
    use(*scene, flip_v);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(what + ": out of memory while reading (corrupt element counts?)");
  } catch (const std::exception& e) {
    throw Error(what + ": " + e.what());
  }
}

glm::vec3 material_color(const aiMaterial& m, const char* key, unsigned type, unsigned index, glm::vec3 def) {
  aiColor3D c;
  return m.Get(key, type, index, c) == AI_SUCCESS ? glm::vec3(c.r, c.g, c.b) : def;
}

std::string material_texture(const aiMaterial& m, aiTextureType type) {
  aiString file;
  return m.GetTextureCount(type) > 0 && m.GetTexture(type, 0, &file) == AI_SUCCESS ? std::string(file.C_Str()) : "";
}

MeshMaterial read_mesh_material(const aiMaterial& m) {
  MeshMaterial out;
  aiString name;
  if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
  out.kd = material_color(m, AI_MATKEY_COLOR_DIFFUSE, glm::vec3(0.0f));
  out.ks = material_color(m, AI_MATKEY_COLOR_SPECULAR, glm::vec3(0.0f));
  float f = 0.0f;
  if (m.Get(AI_MATKEY_SHININESS, f) == AI_SUCCESS) out.ns = f;
  if (m.Get(AI_MATKEY_OPACITY, f) == AI_SUCCESS) out.d = f;
  int illum = 0;
  if (m.Get(AI_MATKEY_OBJ_ILLUM, illum) == AI_SUCCESS) out.illum = illum;
  out.map_kd = material_texture(m, aiTextureType_DIFFUSE);
  out.map_ks = material_texture(m, aiTextureType_SPECULAR);
  out.map_d = material_texture(m, aiTextureType_OPACITY);
  out.bump = material_texture(m, aiTextureType_HEIGHT);
  return out;
}

void finish_mesh(TriangleMesh& mesh, const glm::mat4& to_world, bool flip_normals, const std::string& what) {
  validate_mesh(mesh, what);
  transform_impl(mesh, to_world, flip_normals, what);
  validate_mesh(mesh, what);  // a huge to_world can overflow to Inf
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const glm::mat4& to_world, bool flip_normals,
                       std::optional<bool> flip_tex_coords) {
  const std::string what = "cannot load mesh " + quoted(path);
  TriangleMesh mesh;
  mesh.name = path;
  read_with_assimp(path, what, flip_tex_coords,
                   [&](const aiScene& scene, bool flip_v) { merge_meshes(scene, what, flip_v, mesh); });
  finish_mesh(mesh, to_world, flip_normals, what);
  return mesh;
}

std::vector<MeshGroup> load_mesh_groups(const std::string& path, const glm::mat4& to_world, bool flip_normals,
                                        std::optional<bool> flip_tex_coords) {
  const std::string what = "cannot load mesh " + quoted(path);
  std::vector<MeshGroup> groups;
  read_with_assimp(path, what, flip_tex_coords, [&](const aiScene& scene, bool flip_v) {
    for (unsigned m = 0; m < std::max(scene.mNumMaterials, 1u); ++m) {
      MeshGroup g;
      g.mesh.name = path;
      merge_meshes(scene, what, flip_v, g.mesh, int(m));
      if (g.mesh.triangle_count() == 0) continue;
      if (m < scene.mNumMaterials && scene.mMaterials[m]) g.material = read_mesh_material(*scene.mMaterials[m]);
      groups.push_back(std::move(g));
    }
  });
  if (groups.empty()) throw Error(what + ": no triangles");
  for (MeshGroup& g : groups) finish_mesh(g.mesh, to_world, flip_normals, what + " (material '" + g.material.name + "')");
  return groups;
}

}  // namespace glint
