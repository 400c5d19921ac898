// glint/scene_io/mesh_io.h — loading triangle meshes from OBJ and PLY files (via Assimp).
#pragma once

#include <glint/core/math.h>
#include <glint/scene_io/mesh.h>

#include <optional>
#include <string>
#include <vector>

namespace glint {

// Loads an OBJ or PLY (ASCII or binary) file into one world-space TriangleMesh.
//  - Polygons are triangulated; identical vertices are joined; points and lines dropped.
//    All sub-meshes (OBJ groups/materials) are merged into one mesh.
//  - Normals and uvs are kept as the file has them. A file without normals gets none
//    (flat shading with the geometric normal); none are generated here (Mitsuba 3 computes
//    smooth ones; see compute_smooth_normals).
//    If some sub-meshes lack normals (or uvs), the merged mesh drops them for all.
//  - to_world transforms positions; normals by its inverse transpose, renormalized.
//    If to_world mirrors (det < 0) the winding is reversed too, so the counter-clockwise
//    geometric normal keeps agreeing with the shading normals (as pbrt does).
//  - flip_normals negates the normals and reverses the winding (Mitsuba's flip_normals).
//  - flip_tex_coords replaces v by 1 - v. Unset means Mitsuba 3's default per format:
//    OBJ flips (its v grows upwards, our images' v grows downwards), PLY keeps.
// PLY files are structure-checked before Assimp reads them (header syntax; element and
// list counts against the file size): Assimp trusts those counts, so a corrupt file could
// make it allocate gigabytes or loop forever. Faces without indices are rejected before
// triangulation (Assimp's ai_assert would abort the process).
// Throws glint::Error naming the file for: a missing file (with the path looked for), a
// format other than .obj/.ply, a corrupt or truncated file (with Assimp's message when it
// is Assimp that fails), no triangles, a NaN/Inf position, normal or uv, a zero-length
// normal, an index out of range, a singular to_world.
TriangleMesh load_mesh(const std::string& path, const glm::mat4& to_world = glm::mat4(1.0f),
                       bool flip_normals = false,
                       std::optional<bool> flip_tex_coords = std::nullopt);

// What a mesh file says of one material (an OBJ's .mtl, as Assimp reads it): the file's
// values (colours as written, sRGB-encoded by convention), texture file names as written
// (relative to the .mtl), illum the illumination model (0 when not given).
struct MeshMaterial {
  std::string name;
  glm::vec3 kd{0.0f}, ks{0.0f};
  float ns = 0.0f, d = 1.0f;
  int illum = 0;
  std::string map_kd, map_ks, map_d, bump;
};
struct MeshGroup {
  MeshMaterial material;
  TriangleMesh mesh;
};
// load_mesh split by material: one mesh per material that has triangles, in the file's
// order of materials; the same checks and conventions.
std::vector<MeshGroup> load_mesh_groups(const std::string& path, const glm::mat4& to_world = glm::mat4(1.0f),
                                        bool flip_normals = false,
                                        std::optional<bool> flip_tex_coords = std::nullopt);

// The peak memory of reading a mesh file through Assimp (its scene, post-processing copies
// and our arrays), per byte of the file: measured 8.5 for OBJ and 13.3 for binary PLY on a
// 1M-triangle grid with normals and uvs (docs/results.md "Memory"), with margin.
inline constexpr double kAssimpPeakBytesPerFileByte = 16.0;

// Loads shape `shape_index` of a Mitsuba `serialized` file (zlib-compressed shapes with a
// shape table; the layout is described in serialized_mesh.cpp), then transforms it as
// load_mesh does. Normals are dropped when the file asks for face normals; vertex colours
// are skipped. Throws glint::Error naming the file for a bad header, shape table, index,
// count or compressed stream, and for what validate_mesh rejects.
TriangleMesh load_serialized_mesh(const std::string& path, int shape_index = 0,
                                  const glm::mat4& to_world = glm::mat4(1.0f), bool flip_normals = false);
// The checks load_mesh applies after loading, usable on any mesh: sizes of normals/uvs
// match positions, index count is a multiple of 3, indices in range, values finite.
// Throws glint::Error whose message starts with `what` (e.g. the file name).
void validate_mesh(const TriangleMesh& mesh, const std::string& what);

// Replaces the mesh's normals by smooth ones: at each vertex the average of the adjacent
// triangles' normals weighted by their angles there (Thürmer and Wüthrich 1998), vertices
// at the same position sharing it (so uv seams stay smooth). The normals lie on the side
// the counter-clockwise winding points to; a vertex of degenerate triangles only gets +z.
void compute_smooth_normals(TriangleMesh& mesh);

// Applies to_world to a mesh in place (positions; normals by the inverse transpose,
// renormalized; winding reversed if to_world mirrors), then flip_normals if set.
void transform_mesh(TriangleMesh& mesh, const glm::mat4& to_world, bool flip_normals);

}  // namespace glint
