// Mitsuba's `serialized` meshes (mesh_io.h). The format, as Mitsuba 0.6 and 3 document and
// write it: a file of shapes, each a little-endian header — uint16 0x041C, uint16 version
// 3 or 4 — then a zlib stream of
//   uint32 flags; (version 4) the shape's name, NUL-terminated; uint64 vertex count;
//   uint64 triangle count; positions [3V]; normals [3V] if flags & 0x1; uvs [2V] if
//   flags & 0x2; colours [3V] if flags & 0x8; indices [3T], uint32 (uint64 if V > 2^32),
// with floats in single (flags & 0x1000) or double (flags & 0x2000) precision; and at the
// end of the file a table of each shape's byte offset (uint64 in version 4, uint32 in 3)
// and the uint32 shape count. Flag 0x10 asks for face normals.
#include <glint/core/error.h>
#include <glint/core/memory_limit.h>
#include <glint/scene_io/mesh_io.h>
#include "core/text.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace glint {
namespace {

constexpr uint16_t kFormatId = 0x041C;
constexpr uint32_t kVertexNormals = 0x0001, kTexcoords = 0x0002, kColours = 0x0008, kFaceNormals = 0x0010,
                   kSingle = 0x1000, kDouble = 0x2000;
// zlib cannot expand data more than ~1032 times (deflate's best case): counts that need more
// than that from the compressed bytes are corrupt, refused before allocating.
constexpr double kMaxInflation = 1032.0;

template <class T>
T little_endian(const unsigned char* p) {
  T v{};
  for (size_t i = 0; i < sizeof(T); ++i) v = T(v | (T(p[i]) << (8 * i)));
  return v;
}

// The inflated stream of one shape, read as it is needed.
class Inflater {
 public:
  Inflater(const unsigned char* data, size_t size, const std::string& what) : m_what(what) {
    m_z.next_in = const_cast<unsigned char*>(data);
    m_z.avail_in = static_cast<uInt>(std::min<size_t>(size, std::numeric_limits<uInt>::max()));
    if (inflateInit(&m_z) != Z_OK) throw Error(what + ": zlib cannot start");
  }
  ~Inflater() { inflateEnd(&m_z); }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  void read(void* out, size_t bytes, const char* part) {
    auto* dst = static_cast<unsigned char*>(out);
    while (bytes > 0) {
      const size_t chunk = std::min<size_t>(bytes, 1u << 30);
      m_z.next_out = dst;
      m_z.avail_out = static_cast<uInt>(chunk);
      while (m_z.avail_out > 0) {
        const int r = inflate(&m_z, Z_NO_FLUSH);
        if (r == Z_STREAM_END && m_z.avail_out > 0)
          throw Error(m_what + ": the data ends inside the " + part + " (truncated or corrupt)");
        if (r != Z_OK && r != Z_STREAM_END)
          throw Error(m_what + ": corrupt compressed data in the " + part + " (zlib: " +
                      (m_z.msg ? m_z.msg : "error " + std::to_string(r)) + ")");
      }
      dst += chunk;
      bytes -= chunk;
    }
  }
  template <class T>
  T value(const char* part) {
    unsigned char b[sizeof(T)];
    read(b, sizeof b, part);
    return little_endian<T>(b);
  }

 private:
  z_stream m_z{};
  std::string m_what;
};

// n × k reals in single or double precision, as float.
std::vector<float> read_reals(Inflater& in, uint64_t n, int k, bool dbl, const char* part) {
  std::vector<float> out(size_t(n) * size_t(k));
  if (!dbl) {
    in.read(out.data(), out.size() * sizeof(float), part);
    return out;
  }
  std::vector<double> d(out.size());
  in.read(d.data(), d.size() * sizeof(double), part);
  for (size_t i = 0; i < d.size(); ++i) out[i] = float(d[i]);
  return out;
}

}  // namespace

TriangleMesh load_serialized_mesh(const std::string& path, int shape_index, const glm::mat4& to_world,
                                  bool flip_normals) {
  const std::string what = "cannot load mesh " + quoted(path);
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) throw Error(what + ": cannot open the file");
  const std::streamoff size = file.tellg();
  if (size < 8) throw Error(what + ": too short for a serialized mesh (" + std::to_string(size) + " bytes)");
  ensure_memory_fits(double(size), what + ": reading it");
  std::vector<unsigned char> bytes(static_cast<size_t>(size));
  file.seekg(0);
  file.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!file) throw Error(what + ": read error");

  // The shape table at the end: the count, then the offsets before it.
  const uint16_t version = little_endian<uint16_t>(&bytes[2]);
  if (little_endian<uint16_t>(&bytes[0]) != kFormatId || (version != 3 && version != 4))
    throw Error(what + ": not a Mitsuba serialized mesh (header " + std::to_string(little_endian<uint16_t>(&bytes[0])) +
                ", version " + std::to_string(version) + "; expected 1052, version 3 or 4)");
  const uint32_t count = little_endian<uint32_t>(&bytes[bytes.size() - 4]);
  const size_t entry = version == 4 ? 8 : 4;
  if (count == 0 || uint64_t(count) * entry + 4 > bytes.size())
    throw Error(what + ": corrupt shape table (" + std::to_string(count) + " shapes in " + std::to_string(size) +
                " bytes)");
  if (shape_index < 0 || uint32_t(shape_index) >= count)
    throw Error(what + ": shape_index " + std::to_string(shape_index) + " out of range (the file holds " +
                std::to_string(count) + " shape" + (count == 1 ? "" : "s") + ")");
  const size_t table = bytes.size() - 4 - size_t(count) * entry;
  const auto offset_of = [&](uint32_t i) -> uint64_t {
    const unsigned char* p = &bytes[table + size_t(i) * entry];
    return version == 4 ? little_endian<uint64_t>(p) : little_endian<uint32_t>(p);
  };
  const uint64_t begin = offset_of(uint32_t(shape_index));
  const uint64_t end = uint32_t(shape_index) + 1 < count ? offset_of(uint32_t(shape_index) + 1) : table;
  if (begin + 4 > end || end > table)
    throw Error(what + ": corrupt shape table (shape " + std::to_string(shape_index) + " at bytes " +
                std::to_string(begin) + " to " + std::to_string(end) + ")");
  if (little_endian<uint16_t>(&bytes[begin]) != kFormatId || little_endian<uint16_t>(&bytes[begin + 2]) != version)
    throw Error(what + ": shape " + std::to_string(shape_index) + " has no serialized header at byte " +
                std::to_string(begin));

  const size_t compressed = size_t(end - begin - 4);
  Inflater in(&bytes[begin + 4], compressed, what);
  const uint32_t flags = in.value<uint32_t>("header");
  if (version == 4) {
    std::string name;
    for (char c; (c = char(in.value<uint8_t>("shape name"))) != '\0';)
      if (name.size() < 4096) name += c;
  }
  const uint64_t nv = in.value<uint64_t>("header"), nt = in.value<uint64_t>("header");
  const bool dbl = (flags & kDouble) != 0;
  if (dbl == ((flags & kSingle) != 0))
    throw Error(what + ": the flags give neither or both of single and double precision");
  const double real = dbl ? 8.0 : 4.0, index = nv > 0xffffffffull ? 8.0 : 4.0;
  const double stream = double(nv) * real *
                            (3.0 + ((flags & kVertexNormals) ? 3.0 : 0.0) + ((flags & kTexcoords) ? 2.0 : 0.0) +
                             ((flags & kColours) ? 3.0 : 0.0)) +
                        double(nt) * 3.0 * index;
  if (nv == 0 || nt == 0 || stream > double(compressed) * kMaxInflation)
    throw Error(what + ": corrupt counts (" + std::to_string(nv) + " vertices, " + std::to_string(nt) +
                " triangles in " + std::to_string(compressed) + " compressed bytes)");
  if (nv > std::numeric_limits<uint32_t>::max()) throw Error(what + ": more than 2^32 - 1 vertices");
  // The stream's arrays and the mesh made from them (floats, uint32 indices).
  ensure_memory_fits(stream + double(nv) * 32.0 + double(nt) * 12.0, what + ": reading it");

  TriangleMesh mesh;
  mesh.name = path;
  const std::vector<float> p = read_reals(in, nv, 3, dbl, "positions");
  mesh.positions.resize(size_t(nv));
  std::memcpy(mesh.positions.data(), p.data(), p.size() * sizeof(float));
  if (flags & kVertexNormals) {
    const std::vector<float> n = read_reals(in, nv, 3, dbl, "normals");
    if (!(flags & kFaceNormals)) {
      mesh.normals.resize(size_t(nv));
      std::memcpy(mesh.normals.data(), n.data(), n.size() * sizeof(float));
    }
  }
  if (flags & kTexcoords) {
    const std::vector<float> t = read_reals(in, nv, 2, dbl, "texture coordinates");
    mesh.uvs.resize(size_t(nv));
    std::memcpy(mesh.uvs.data(), t.data(), t.size() * sizeof(float));
  }
  if (flags & kColours) {
    const std::vector<float> c = read_reals(in, nv, 3, dbl, "vertex colours");
    mesh.colors.resize(size_t(nv));
    std::memcpy(mesh.colors.data(), c.data(), c.size() * sizeof(float));
  }
  mesh.indices.resize(size_t(nt) * 3);
  if (index == 4.0) {
    in.read(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t), "indices");
  } else {
    std::vector<uint64_t> wide(mesh.indices.size());
    in.read(wide.data(), wide.size() * sizeof(uint64_t), "indices");
    for (size_t i = 0; i < wide.size(); ++i)
      mesh.indices[i] = wide[i] > 0xffffffffull ? 0xffffffffu : uint32_t(wide[i]);
  }
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float) && sizeof(glm::vec2) == 2 * sizeof(float));

  validate_mesh(mesh, what);  // indices in range, finite values, unit-length normals
  transform_mesh(mesh, to_world, flip_normals);
  validate_mesh(mesh, what);
  return mesh;
}

}  // namespace glint
