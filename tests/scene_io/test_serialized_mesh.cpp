// Mitsuba's serialized meshes: both format versions, single and double precision, the
// shape table and shape_index; corrupt files (header, table, counts, compressed stream)
// refused naming the file (the Mitsuba 0.6 scene of these files against Mitsuba's render:
// tests/app/test_mitsuba_scenes.cpp).
#include "support/files.h"
#include "support/scratch.h"

#include <glint/scene_io/mesh_io.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

namespace glint {
namespace {

const std::string kMeshes = GLINT_SOURCE_DIR "/tests/data/meshes";

using test::read_bytes;
using test::write_bytes;
template <class T>
std::string le(T v) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &v, sizeof(T));
  return s;
}
// One version-4 shape whose header claims nv vertices and nt triangles over `payload`.
std::string forged_file(uint64_t nv, uint64_t nt, const std::string& payload) {
  const std::string body = le<uint32_t>(0x1000) + "x" + std::string(1, '\0') + le(nv) + le(nt) + payload;
  uLongf size = compressBound(uLong(body.size()));
  std::string z(size, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(body.data()), uLong(body.size()));
  z.resize(size);
  return le<uint16_t>(0x041C) + le<uint16_t>(4) + z + le<uint64_t>(0) + le<uint32_t>(1);
}

TEST(SerializedMesh, ReadsBothVersionsAndEveryShape) {
  for (const char* file : {"two_shapes_v3.serialized", "two_shapes_v4.serialized"}) {
    const std::string path = kMeshes + "/" + file;
    const TriangleMesh quad = load_serialized_mesh(path, 0);
    EXPECT_EQ(quad.positions.size(), 4u) << file;
    EXPECT_EQ(quad.triangle_count(), 2u);
    ASSERT_TRUE(quad.has_normals());
    ASSERT_TRUE(quad.has_uvs());
    EXPECT_EQ(quad.normals[2], glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(quad.uvs[2], glm::vec2(1.0f, 1.0f));
    EXPECT_EQ(quad.positions[1], glm::vec3(1.0f, -1.0f, 0.0f));
    const TriangleMesh tetra = load_serialized_mesh(path, 1);
    EXPECT_EQ(tetra.triangle_count(), 4u);
    EXPECT_FALSE(tetra.has_normals());  // double precision, no normals in the file
    EXPECT_EQ(tetra.positions[3], glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(tetra.indices[11], 3u);
    // to_world and flip_normals as for OBJ and PLY.
    const TriangleMesh moved = load_serialized_mesh(path, 0, glm::mat4(1.0f), true);
    EXPECT_EQ(moved.normals[0], glm::vec3(0.0f, 0.0f, -1.0f));
  }
}

TEST(SerializedMesh, CorruptFilesAreErrorsNamingTheFile) {
  const std::string dir = test::scratch_dir("serialized");
  const std::string good = read_bytes(kMeshes + "/two_shapes_v4.serialized");
  const auto error_for = [&](const std::string& bytes, int index = 0) {
    write_bytes(dir + "/m.serialized", bytes);
    return test::error_of([&] { load_serialized_mesh(dir + "/m.serialized", index); });
  };
  EXPECT_CONTAINS(test::error_of([&] { load_serialized_mesh(kMeshes + "/two_shapes_v4.serialized", 2); }),
                  "shape_index 2 out of range (the file holds 2 shapes)");
  EXPECT_CONTAINS(error_for("abc"), "too short");
  EXPECT_CONTAINS(error_for(std::string(64, 'x')), "not a Mitsuba serialized mesh");
  std::string table = good;
  table[table.size() - 4] = char(200);  // 200 shapes claimed
  EXPECT_CONTAINS(error_for(table), "corrupt shape table");
  std::string stream = good;
  for (size_t i = 10; i < 30; ++i) stream[i] = char(~stream[i]);
  EXPECT_CONTAINS(error_for(stream), "m.serialized");
  const std::string cut = good.substr(0, 40) + good.substr(good.size() - 12);  // shape 0 truncated
  EXPECT_CONTAINS(error_for(cut), "m.serialized");
  EXPECT_CONTAINS(error_for(forged_file(uint64_t(1) << 40, 1, std::string(64, '\0'))), "corrupt counts");
  EXPECT_CONTAINS(error_for(forged_file(3, 1, std::string(36, '\0') + le<uint32_t>(0) + le<uint32_t>(1) +
                                                  le<uint32_t>(7))),
                  "out of range");
  const float nan = std::nanf("");
  EXPECT_CONTAINS(error_for(forged_file(3, 1, le(nan) + std::string(32, '\0') + le<uint32_t>(0) +
                                                  le<uint32_t>(1) + le<uint32_t>(2))),
                  "non-finite position");
}

}  // namespace
}  // namespace glint
