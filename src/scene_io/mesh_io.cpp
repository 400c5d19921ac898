// OBJ/PLY loading through Assimp: the only source that includes Assimp.
#include <glint/scene_io/mesh_io.h>

#include <glint/core/error.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <charconv>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <new>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// For echoing file content in a one-line message: at most 32 characters, non-printable as '?'.
std::string printable(std::string_view s) {
  std::string out(s.substr(0, 32));
  for (char& c : out)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return out;
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string vec_string(const glm::vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
  return buf;
}

// ---- PLY structure check -------------------------------------------------------
// Assimp's PLY reader sizes its buffers from the header's element counts and each list's
// count without comparing them to the file size, so a corrupt file can make it allocate
// gigabytes. This walk checks that every element fits in the file first (values are not
// decoded, only list counts).

struct PlyType {
  int size = 0;  // bytes in binary files; 0 = unknown type
  bool is_signed = false;
  bool is_integer = false;
};

PlyType ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return {1, true, true};
  if (t == "uchar" || t == "uint8") return {1, false, true};
  if (t == "short" || t == "int16") return {2, true, true};
  if (t == "ushort" || t == "uint16") return {2, false, true};
  if (t == "int" || t == "int32") return {4, true, true};
  if (t == "uint" || t == "uint32") return {4, false, true};
  if (t == "float" || t == "float32") return {4, true, false};
  if (t == "double" || t == "float64") return {8, true, false};
  return {};
}

struct PlyProperty {
  bool list = false;
  PlyType count;  // list length type
  PlyType item;   // value type (list items)
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// Reads an unsigned list length of type `t` at data[pos] (binary); false if negative.
bool read_binary_count(const std::string& data, size_t pos, PlyType t, bool big_endian, uint64_t& n) {
  uint64_t v = 0;
  for (int b = 0; b < t.size; ++b) {
    const auto byte = static_cast<unsigned char>(data[pos + size_t(big_endian ? b : t.size - 1 - b)]);
    v = (v << 8) | byte;
  }
  if (t.is_signed && (v >> (8 * t.size - 1)) != 0) return false;
  n = v;
  return true;
}

void check_ply_structure(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& why) { throw Error(what + ": corrupt PLY file: " + why); };

  // Header: "ply", "format ...", then element/property lines up to "end_header".
  std::vector<PlyElement> elements;
  enum class Format { ascii, binary_le, binary_be } format = Format::ascii;
  size_t pos = 0, line_no = 0;
  bool header_done = false;
  while (pos < data.size() && !header_done) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    const auto words = split_words(std::string_view(data).substr(pos, eol - pos));
    pos = std::min(eol + 1, data.size());
    ++line_no;
    const std::string at = "header line " + std::to_string(line_no);
    if (line_no == 1) {
      // Assimp takes any file starting with "ply" as PLY; others it rejects itself.
      if (data.compare(0, 3, "ply") != 0 && data.compare(0, 3, "PLY") != 0) return;
      if (words.size() != 1 || words[0].size() != 3) fail("first line is not 'ply'");
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "end_header") {
      header_done = true;
    } else if (words[0] == "format" && words.size() >= 2) {
      if (words[1] == "ascii") format = Format::ascii;
      else if (words[1] == "binary_little_endian") format = Format::binary_le;
      else if (words[1] == "binary_big_endian") format = Format::binary_be;
      else fail(at + ": unknown format '" + printable(words[1]) + "'");
    } else if (words[0] == "element" && words.size() == 3) {
      PlyElement e;
      e.name = printable(words[1]);
      const auto [end, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
      if (ec != std::errc() || end != words[2].data() + words[2].size())
        fail(at + ": bad element count '" + printable(words[2]) + "'");
      elements.push_back(std::move(e));
    } else if (words[0] == "property" && !elements.empty()) {
      PlyProperty prop;
      if (words.size() == 5 && words[1] == "list") {
        prop.list = true;
        prop.count = ply_type(words[2]);
        prop.item = ply_type(words[3]);
        if (prop.count.size == 0 || prop.item.size == 0 || !prop.count.is_integer)
          fail(at + ": unsupported list types");
      } else if (words.size() == 3) {
        prop.item = ply_type(words[1]);
        if (prop.item.size == 0) fail(at + ": unknown property type '" + printable(words[1]) + "'");
      } else {
        fail(at + ": malformed property");
      }
      elements.back().properties.push_back(prop);
    } else {
      // Assimp's header parser can loop forever on garbage, so it never sees any.
      fail(at + ": unexpected '" + printable(words[0]) + "'");
    }
  }
  if (!header_done) fail("no end_header");

  const size_t size = data.size();
  for (const PlyElement& e : elements) {
    // Fast bound first: a binary element takes at least the bytes of its scalars and list
    // lengths, an ASCII one two characters per property (value and separator).
    uint64_t min_bytes = 0;
    bool fixed = true;
    for (const PlyProperty& p : e.properties) {
      min_bytes += format == Format::ascii ? 2u : uint64_t(p.list ? p.count.size : p.item.size);
      fixed = fixed && !p.list;
    }
    const uint64_t left = size - pos;
    if (e.count > left || (min_bytes > 0 && e.count > left / min_bytes))
      fail("the header declares " + std::to_string(e.count) + " " + e.name + " elements but only " +
           std::to_string(left) + " bytes follow");
    const std::string past = "element '" + e.name + "' runs past the end of the file (truncated?)";
    if (format != Format::ascii) {
      if (fixed) {
        pos += size_t(e.count * min_bytes);
        continue;
      }
      for (uint64_t i = 0; i < e.count; ++i) {
        for (const PlyProperty& p : e.properties) {
          if (!p.list) {
            if (size - pos < size_t(p.item.size)) fail(past);
            pos += size_t(p.item.size);
            continue;
          }
          uint64_t n = 0;
          if (size - pos < size_t(p.count.size)) fail(past);
          if (!read_binary_count(data, pos, p.count, format == Format::binary_be, n))
            fail("negative list length in element '" + e.name + "'");
          pos += size_t(p.count.size);
          if (n > (size - pos) / size_t(p.item.size)) fail(past);
          pos += size_t(n * uint64_t(p.item.size));
        }
      }
    } else {
      auto skip_token = [&]() -> std::string_view {
        while (pos < size && std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
        const size_t start = pos;
        while (pos < size && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
        if (pos == start) fail(past);
        return std::string_view(data).substr(start, pos - start);
      };
      for (uint64_t i = 0; i < e.count; ++i) {
        for (const PlyProperty& p : e.properties) {
          if (!p.list) {
            skip_token();
            continue;
          }
          const std::string_view t = skip_token();
          uint64_t n = 0;
          const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
          if (ec != std::errc() || end != t.data() + t.size())
            fail("bad list length '" + printable(t) + "' in element '" + printable(e.name) + "'");
          if (n > (size - pos) / 2 + 1) fail(past);
          for (uint64_t k = 0; k < n; ++k) skip_token();
        }
      }
    }
  }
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

// Appends Assimp's meshes to `mesh`; the caller validates the result.
void merge_meshes(const aiScene& scene, const std::string& what, bool flip_v, TriangleMesh& mesh) {
  bool all_normals = true, all_uvs = true;
  size_t triangles = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* am = scene.mMeshes[m];
    if (!am || !am->HasPositions() || !am->HasFaces()) continue;
    for (unsigned f = 0; f < am->mNumFaces; ++f) triangles += am->mFaces[f].mNumIndices == 3;
  }
  mesh.indices.reserve(3 * triangles);

  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* am = scene.mMeshes[m];
    if (!am || !am->HasPositions()) continue;
    const size_t base = mesh.positions.size();
    if (base + am->mNumVertices > std::numeric_limits<uint32_t>::max())
      throw Error(what + ": more than 2^32 - 1 vertices");
    const bool has_n = am->HasNormals(), has_uv = am->HasTextureCoords(0);
    all_normals = all_normals && has_n;
    all_uvs = all_uvs && has_uv;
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
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= nv)
      throw Error(what + ": triangle " + std::to_string(i / 3) + " has vertex index " +
                  std::to_string(mesh.indices[i]) + " out of range (" + std::to_string(nv) +
                  " vertices)");
}

void transform_mesh(TriangleMesh& mesh, const glm::mat4& to_world, bool flip_normals) {
  transform_impl(mesh, to_world, flip_normals, mesh.name);
}

TriangleMesh load_mesh(const std::string& path, const glm::mat4& to_world, bool flip_normals,
                       std::optional<bool> flip_tex_coords) {
  const std::string what = "cannot load mesh " + quoted(path);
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

  TriangleMesh mesh;
  mesh.name = path;
  if (ext == ".ply") check_ply_structure(path, what);
  try {
    Assimp::Importer importer;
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
    merge_meshes(*scene, what, flip_v, mesh);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(what + ": out of memory while reading (corrupt element counts?)");
  } catch (const std::exception& e) {
    throw Error(what + ": " + e.what());
  }

  validate_mesh(mesh, what);
  transform_impl(mesh, to_world, flip_normals, what);
  validate_mesh(mesh, what);  // a huge to_world can overflow to Inf
  return mesh;
}

}  // namespace glint
