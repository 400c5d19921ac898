// tests/fuzz/mesh.cpp — triangle meshes from OBJ and PLY files (load_mesh, with the PLY
// structure check before Assimp reads a file), then smooth normals on what loaded.
//
// Input: the file's bytes; a file starting with "ply" is written as mesh.ply, any other as
// mesh.obj (the loader picks the format by extension).
#include "entry_points.h"
#include "fuzz_support.h"

#include <glint/core/error.h>
#include <glint/scene_io/mesh_io.h>

#include <cmath>
#include <cstring>
#include <string>

namespace glint::fuzz {

int mesh(const uint8_t* data, size_t size) {
  const bool ply = size >= 3 && std::memcmp(data, "ply", 3) == 0;
  const std::string path = write_scratch_file(ply ? "mesh.ply" : "mesh.obj", data, size);
  try {
    TriangleMesh m = load_mesh(path);
    validate_mesh(m, path);  // what load_mesh promises it has checked
    compute_smooth_normals(m);
    for (const glm::vec3& n : m.normals)
      GLINT_FUZZ_CHECK(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) &&
                           std::abs(glm::length(n) - 1.0f) < 1e-3f,
                       "a smooth normal is not a unit vector");
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace glint::fuzz
