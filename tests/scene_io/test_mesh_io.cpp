// Mesh loading: OBJ and PLY (ASCII, binary), normals/uvs kept or absent, sub-mesh merging,
// to_world and flip_normals, and every kind of bad file (named in the message, no crash).
#include <glint/core/error.h>
#include <glint/scene_io/mesh_io.h>

#include "support/mesh.h"
#include "support/scratch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace glint {
namespace {

using test::error_of;

const std::string kData = std::string(GLINT_SOURCE_DIR) + "/tests/data/meshes/";

std::string scratch_dir() { return test::scratch_dir("mesh_io"); }

std::string write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// A binary PLY: vertices (x y z nx ny nz u v as float), faces as uchar/int lists.
std::string binary_ply(const std::vector<std::vector<float>>& vertices,
                       const std::vector<std::vector<int32_t>>& faces, bool big_endian = false) {
  static_assert(std::endian::native == std::endian::little, "the writer assumes a little-endian host");
  std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex " +
                  std::to_string(vertices.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\n"
                  "property float u\nproperty float v\nelement face " +
                  std::to_string(faces.size()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    std::string bytes(static_cast<const char*>(p), n);
    if (big_endian) std::reverse(bytes.begin(), bytes.end());
    s += bytes;
  };
  for (const auto& v : vertices)
    for (float x : v) put(&x, 4);
  for (const auto& f : faces) {
    const auto n = static_cast<unsigned char>(f.size());
    put(&n, 1);
    for (int32_t i : f) put(&i, 4);
  }
  return s;
}

const std::vector<std::vector<float>> kQuadVertices = {
    {0, 0, 0, 0, 0, 1, 0, 0}, {1, 0, 0, 0, 0, 1, 1, 0}, {1, 1, 0, 0, 0, 1, 1, 1}, {0, 1, 0, 0, 0, 1, 0.25f, 0.75f}};

using test::geometric_normal;
using test::total_area;

// Every vertex normal is unit and agrees with the counter-clockwise geometric normal.
void expect_winding_matches_normals(const TriangleMesh& m) {
  ASSERT_TRUE(m.has_normals());
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 ng = glm::normalize(geometric_normal(m, t));
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 n = m.normals[m.indices[3 * t + k]];
      EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
      EXPECT_GT(glm::dot(n, ng), 0.99f) << "triangle " << t;
    }
  }
}

// The uv of the vertex at position p (vertex order is Assimp's, not the file's).
glm::vec2 uv_at(const TriangleMesh& m, glm::vec3 p) {
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (glm::length(m.positions[i] - p) < 1e-6f) return m.uvs[i];
  ADD_FAILURE() << "no vertex at (" << p.x << ", " << p.y << ", " << p.z << ")";
  return glm::vec2(-1);
}

void expect_unit_quad(const TriangleMesh& m) {
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangle_count(), 2u);  // the polygon was triangulated
  EXPECT_NEAR(total_area(m), 1.0, 1e-6);
  ASSERT_TRUE(m.has_uvs());
  expect_winding_matches_normals(m);
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(MeshIo, ObjWithNormalsAndUvs) {
  const TriangleMesh m = load_mesh(kData + "quad_uv_normals.obj");
  expect_unit_quad(m);
  EXPECT_EQ(m.name, kData + "quad_uv_normals.obj");
  // OBJ default (Mitsuba 3): v flipped, because OBJ's v grows upwards.
  EXPECT_NEAR(uv_at(m, {0, 1, 0}).x, 0.25f, 1e-6f);
  EXPECT_NEAR(uv_at(m, {0, 1, 0}).y, 0.25f, 1e-6f);
  EXPECT_NEAR(uv_at(m, {1, 0, 0}).y, 1.0f, 1e-6f);
  const TriangleMesh kept = load_mesh(kData + "quad_uv_normals.obj", glm::mat4(1), false, false);
  EXPECT_NEAR(uv_at(kept, {0, 1, 0}).y, 0.75f, 1e-6f);
  EXPECT_NEAR(uv_at(kept, {1, 0, 0}).y, 0.0f, 1e-6f);
}

TEST(MeshIo, ObjPositionsOnlyHasNoNormalsOrUvs) {
  const TriangleMesh m = load_mesh(kData + "tetra_positions.obj");
  EXPECT_EQ(m.positions.size(), 4u);  // identical vertices joined
  EXPECT_EQ(m.triangle_count(), 4u);
  EXPECT_FALSE(m.has_normals());  // none generated: flat shading
  EXPECT_FALSE(m.has_uvs());
  const glm::vec3 centroid(0.25f);
  for (size_t t = 0; t < m.triangle_count(); ++t)
    EXPECT_GT(glm::dot(geometric_normal(m, t), m.positions[m.indices[3 * t]] +
                                                   m.positions[m.indices[3 * t + 1]] +
                                                   m.positions[m.indices[3 * t + 2]] - 3.0f * centroid),
              0.0f);
}

TEST(MeshIo, SmoothNormalsOfATetrahedron) {
  TriangleMesh m = load_mesh(kData + "tetra_positions.obj");
  compute_smooth_normals(m);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  const glm::vec3 centroid(0.25f);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-6f);
    EXPECT_GT(glm::dot(m.normals[i], glm::normalize(m.positions[i] - centroid)), 0.5f) << i;
  }
  // The corner at the origin: its three faces are the coordinate planes, each at 90°.
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (m.positions[i] == glm::vec3(0)) {
      EXPECT_NEAR(glm::length(m.normals[i] - glm::normalize(glm::vec3(-1))), 0.0f, 1e-6f);
    }
}

TEST(MeshIo, SmoothNormalsShareSeamsAndFollowTheWinding) {
  // Two triangles folded along the shared edge x = 0, given as separate vertices (a uv
  // seam): the edge's copies get one normal, halfway between the faces'.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, 0, 0}, {1, 0, 1}, {0, 1, 0}};
  m.indices = {0, 1, 2, 3, 4, 5};
  compute_smooth_normals(m);
  EXPECT_EQ(m.normals[0], m.normals[3]);
  EXPECT_EQ(m.normals[1], m.normals[5]);
  const glm::vec3 n1(0, 0, 1), n2 = glm::normalize(glm::vec3(-1, 0, 1));
  EXPECT_NEAR(glm::length(m.normals[2] - n1), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(m.normals[4] - n2), 0.0f, 1e-6f);
  // At the origin both faces have a right angle: the normal is halfway.
  EXPECT_NEAR(glm::length(m.normals[0] - glm::normalize(n1 + n2)), 0.0f, 1e-6f);
  // At (0, 1, 0) the angles are 45° and acos(1/√3).
  const glm::vec3 weighted = glm::normalize(float(kPi / 4) * n1 + std::acos(1 / std::sqrt(3.0f)) * n2);
  EXPECT_NEAR(glm::length(m.normals[1] - weighted), 0.0f, 1e-6f);
  // Reversed winding, reversed normals.
  std::swap(m.indices[1], m.indices[2]);
  std::swap(m.indices[4], m.indices[5]);
  compute_smooth_normals(m);
  EXPECT_NEAR(glm::length(m.normals[2] - glm::vec3(0, 0, -1)), 0.0f, 1e-6f);
}

TEST(MeshIo, SubMeshesAreMerged) {
  const TriangleMesh m = load_mesh(kData + "two_objects.obj");
  EXPECT_EQ(m.triangle_count(), 3u);
  EXPECT_EQ(m.positions.size(), 7u);
  expect_winding_matches_normals(m);
  int at_z2 = 0;
  for (const glm::vec3& p : m.positions) at_z2 += p.z == 2.0f;
  EXPECT_EQ(at_z2, 4);
}

TEST(MeshIo, SubMeshWithoutNormalsDropsThemForAll) {
  const std::string path = write_file(scratch_dir() + "/mixed.obj",
                                      "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n"
                                      "o b\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf 4 5 6\n");
  const TriangleMesh m = load_mesh(path);
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_FALSE(m.has_normals());
}

TEST(MeshIo, AsciiPly) {
  const TriangleMesh m = load_mesh(kData + "quad_ascii.ply");
  expect_unit_quad(m);
  EXPECT_NEAR(uv_at(m, {0, 1, 0}).y, 0.75f, 1e-6f);  // PLY default (Mitsuba 3): kept
  const TriangleMesh flipped = load_mesh(kData + "quad_ascii.ply", glm::mat4(1), false, true);
  EXPECT_NEAR(uv_at(flipped, {0, 1, 0}).y, 0.25f, 1e-6f);
}

TEST(MeshIo, BinaryPlyLittleAndBigEndianMatchAscii) {
  const std::string dir = scratch_dir();
  const std::string path = write_file(dir + "/quad.ply", binary_ply(kQuadVertices, {{0, 1, 2, 3}}));
  const TriangleMesh m = load_mesh(path);
  expect_unit_quad(m);
  const TriangleMesh a = load_mesh(kData + "quad_ascii.ply");
  const std::string be =
      write_file(dir + "/quad_be.ply", binary_ply(kQuadVertices, {{0, 1, 2, 3}}, true));
  const TriangleMesh b = load_mesh(be);
  expect_unit_quad(b);
  for (const glm::vec3& p : a.positions) {
    EXPECT_NEAR(uv_at(b, p).x, uv_at(a, p).x, 1e-6f);
    EXPECT_NEAR(uv_at(b, p).y, uv_at(a, p).y, 1e-6f);
    EXPECT_NEAR(uv_at(m, p).x, uv_at(a, p).x, 1e-6f);
    EXPECT_NEAR(uv_at(m, p).y, uv_at(a, p).y, 1e-6f);
  }
}

TEST(MeshIo, PolygonsAreTriangulated) {
  // A convex pentagon (area 1 + 1/4) next to a unit quad, both in z = 0, normal +z.
  const std::string path = write_file(scratch_dir() + "/polygons.obj",
                                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\n"
                                      "v 2 0 0\nv 3 0 0\nv 3 1 0\nv 2 1 0\nvn 0 0 1\n"
                                      "f 1//1 2//1 3//1 4//1 5//1\nf 6//1 7//1 8//1 9//1\n");
  const TriangleMesh m = load_mesh(path);
  EXPECT_EQ(m.triangle_count(), 5u);
  EXPECT_NEAR(total_area(m), 2.25, 1e-6);
  expect_winding_matches_normals(m);
}

TEST(MeshIo, Teapot) {
  const auto start = std::chrono::steady_clock::now();
  const TriangleMesh m = load_mesh(kData + "teapot.obj");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(m.triangle_count(), 6320u);
  // The file's 3,644 v lines hold duplicates; joined, every position is distinct.
  EXPECT_LE(m.positions.size(), 3644u);
  EXPECT_GT(m.positions.size(), 3000u);
  std::vector<std::tuple<float, float, float>> sorted;
  for (const glm::vec3& p : m.positions) sorted.emplace_back(p.x, p.y, p.z);
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  EXPECT_FALSE(m.has_normals());
  EXPECT_FALSE(m.has_uvs());
  EXPECT_LT(seconds, 1.0);

  // Smooth normals agree with the faces around them, but at the creases of the lid's rim
  // and knob (1.6% of the corners).
  TriangleMesh s = m;
  compute_smooth_normals(s);
  size_t close = 0;
  for (size_t t = 0; t < s.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k)
      close += glm::dot(s.normals[s.indices[3 * t + k]], glm::normalize(geometric_normal(s, t))) > 0.9f;
  EXPECT_GT(double(close) / double(3 * s.triangle_count()), 0.98);
}

TEST(MeshIo, ToWorldMovesPositionsAndNormals) {
  const glm::mat4 rot(glm::vec4(0, 1, 0, 0), glm::vec4(-1, 0, 0, 0), glm::vec4(0, 0, 1, 0),
                      glm::vec4(0, 0, 0, 1));  // 90° about z
  glm::mat4 scale(1.0f);
  scale[0][0] = 2.0f;
  scale[1][1] = 3.0f;
  scale[2][2] = 0.5f;
  glm::mat4 translate(1.0f);
  translate[3] = glm::vec4(1, -2, 5, 1);
  const glm::mat4 to_world = translate * rot * scale;

  const TriangleMesh ref = load_mesh(kData + "tetra_positions.obj");
  const TriangleMesh m = load_mesh(kData + "tetra_positions.obj", to_world);
  ASSERT_EQ(m.positions.size(), ref.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 expect = glm::vec3(to_world * glm::vec4(ref.positions[i], 1));
    EXPECT_NEAR(glm::length(m.positions[i] - expect), 0.0f, 1e-5f);
  }
  EXPECT_NEAR(total_area(load_mesh(kData + "quad_uv_normals.obj", to_world)), 6.0, 1e-5);

  // A slanted triangle under a non-uniform scale: normals by the inverse transpose.
  const std::string path = write_file(scratch_dir() + "/slant.obj",
                                      "v 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 1 1\nf 1//1 2//1 3//1\n");
  glm::mat4 stretch(1.0f);
  stretch[0][0] = 2.0f;
  const TriangleMesh s = load_mesh(path, stretch);
  expect_winding_matches_normals(s);
  for (const glm::vec3& n : s.normals) EXPECT_NEAR(glm::length(n - glm::vec3(1, 2, 2) / 3.0f), 0.0f, 1e-6f);
  const TriangleMesh r = load_mesh(kData + "quad_uv_normals.obj", rot);
  for (const glm::vec3& n : r.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(MeshIo, FlipNormalsAndMirrors) {
  const TriangleMesh f = load_mesh(kData + "quad_uv_normals.obj", glm::mat4(1), true);
  expect_winding_matches_normals(f);
  for (const glm::vec3& n : f.normals) EXPECT_NEAR(n.z, -1.0f, 1e-6f);

  // A mirror keeps winding and normals consistent (winding reversed with the handedness).
  glm::mat4 mirror(1.0f);
  mirror[0][0] = -1.0f;
  const TriangleMesh m = load_mesh(kData + "quad_uv_normals.obj", mirror);
  expect_winding_matches_normals(m);
  const TriangleMesh mf = load_mesh(kData + "quad_uv_normals.obj", mirror, true);
  expect_winding_matches_normals(mf);
  for (const glm::vec3& n : mf.normals) EXPECT_NEAR(n.z, -1.0f, 1e-6f);
}

// ---- bad input ---------------------------------------------------------------

TEST(MeshIoErrors, MissingFileNamesThePath) {
  const std::string path = scratch_dir() + "/nowhere/absent.obj";
  const std::string msg = error_of([&] { load_mesh(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "no such file");
}

TEST(MeshIoErrors, DirectoryAndUnsupportedFormat) {
  const std::string dir = scratch_dir();
  EXPECT_CONTAINS(error_of([&] { load_mesh(dir); }), "is a directory");
  const std::string stl = write_file(dir + "/mesh.stl", "solid x\nendsolid x\n");
  const std::string msg = error_of([&] { load_mesh(stl); });
  EXPECT_CONTAINS(msg, stl);
  EXPECT_CONTAINS(msg, ".stl");
}

TEST(MeshIoErrors, TruncatedBinaryPly) {
  const std::string full = binary_ply(kQuadVertices, {{0, 1, 2, 3}});
  const std::string dir = scratch_dir();
  // Cut inside the vertex data, inside the face list, and right after the header.
  const size_t header = full.find("end_header\n") + 11;
  for (size_t keep : {full.size() - 3, full.size() - 17, header + 50, header + 1, header}) {
    const std::string path = write_file(dir + "/cut" + std::to_string(keep) + ".ply", full.substr(0, keep));
    EXPECT_CONTAINS(error_of([&] { load_mesh(path); }), path);
  }
  // A header promising far more than the file holds.
  std::string liar = full;
  liar.replace(liar.find("vertex 4"), 8, "vertex 2000000000");
  const std::string path = write_file(dir + "/liar.ply", liar);
  EXPECT_CONTAINS(error_of([&] { load_mesh(path); }), path);
}

TEST(MeshIoErrors, RandomBytes) {
  const std::string dir = scratch_dir();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 8; ++trial) {
    std::string bytes(size_t(64 + 97 * trial), '\0');
    for (char& c : bytes) c = char(rng() & 0xff);
    // Assimp's PLY header parser loops forever on some of these; load_mesh must not.
    if (trial % 4 == 1) bytes = "ply\nformat binary_little_endian 1.0\n" + bytes;
    if (trial % 4 == 2) bytes = "ply" + bytes;
    if (trial % 4 == 3) bytes = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n" + bytes;
    for (const char* ext : {".ply", ".obj"}) {
      const std::string path = write_file(dir + "/junk" + std::to_string(trial) + ext, bytes);
      EXPECT_CONTAINS(error_of([&] { load_mesh(path); }), path);
    }
  }
}

TEST(MeshIoErrors, NoTriangles) {
  const std::string dir = scratch_dir();
  for (const std::string& body : {std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
                                  std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"),
                                  std::string("# nothing\n"), std::string()}) {
    const std::string path = write_file(dir + "/empty" + std::to_string(body.size()) + ".obj", body);
    EXPECT_CONTAINS(error_of([&] { load_mesh(path); }), path);
  }
  const std::string ply = write_file(dir + "/empty.ply", binary_ply(kQuadVertices, {}));
  EXPECT_CONTAINS(error_of([&] { load_mesh(ply); }), ply);
}

TEST(MeshIoErrors, NonFiniteValues) {
  const std::string dir = scratch_dir();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 3; ++k) {
    auto v = kQuadVertices;
    if (k == 0) v[2][0] = nan;
    if (k == 1) v[1][2] = inf;
    if (k == 2) v[3][4] = nan;  // a normal
    const std::string path =
        write_file(dir + "/bad" + std::to_string(k) + ".ply", binary_ply(v, {{0, 1, 2, 3}}));
    const std::string msg = error_of([&] { load_mesh(path); });
    EXPECT_CONTAINS(msg, path);
    EXPECT_CONTAINS(msg, k < 2 ? "non-finite position" : "non-finite normal");
  }
  // A to_world that overflows positions to Inf.
  glm::mat4 huge(1.0f);
  huge[0][0] = 3e38f;
  huge[3] = glm::vec4(3e38f, 0, 0, 1);
  const std::string path = write_file(dir + "/ok.ply", binary_ply(kQuadVertices, {{0, 1, 2, 3}}));
  EXPECT_CONTAINS(error_of([&] { load_mesh(path, huge); }), path);
  EXPECT_CONTAINS(error_of([&] { load_mesh(path, glm::mat4(0.0f)); }), "singular");
}

TEST(MeshIoErrors, ZeroLengthNormal) {
  const std::string path = write_file(scratch_dir() + "/zero.obj",
                                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n");
  const std::string msg = error_of([&] { load_mesh(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "zero-length normal");
}

TEST(MeshIoErrors, FaceWithoutVertices) {
  // Assimp's validation passes this and its triangulation would abort the process.
  const std::string path =
      write_file(scratch_dir() + "/no_vertices.ply", binary_ply(kQuadVertices, {{0, 1, 2}, {}}));
  const std::string msg = error_of([&] { load_mesh(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "face 1 of sub-mesh 0 has no vertices");
}

TEST(MeshIoErrors, IndexOutOfRange) {
  const std::string dir = scratch_dir();
  const std::string ply = write_file(dir + "/index.ply", binary_ply(kQuadVertices, {{0, 1, 7}}));
  EXPECT_CONTAINS(error_of([&] { load_mesh(ply); }), ply);
  const std::string neg = write_file(dir + "/negative.ply", binary_ply(kQuadVertices, {{0, -5, 2}}));
  EXPECT_CONTAINS(error_of([&] { load_mesh(neg); }), neg);
  const std::string obj = write_file(dir + "/index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_CONTAINS(error_of([&] { load_mesh(obj); }), obj);

  // The check run after loading, on a mesh built by hand.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 3};
  EXPECT_CONTAINS(error_of([&] { validate_mesh(m, "hand.obj"); }), "hand.obj: triangle 0 has vertex index 3 out of range");
  m.indices = {0, 1};
  EXPECT_CONTAINS(error_of([&] { validate_mesh(m, "hand.obj"); }), "not a multiple of 3");
  m.indices = {0, 1, 2};
  m.normals = {{0, 0, 1}};
  EXPECT_CONTAINS(error_of([&] { validate_mesh(m, "hand.obj"); }), "1 normals for 3 vertices");
}

}  // namespace
}  // namespace glint
