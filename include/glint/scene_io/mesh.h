// glint/scene_io/mesh.h — triangle meshes as the renderer stores them (structure of arrays).
#pragma once

#include <glint/core/math.h>

#include <cstdint>
#include <string>
#include <vector>

namespace glint {

// A triangle mesh in world space after loading (to_world applied). Normals and uvs are
// per vertex and either empty or of the same length as positions.
struct TriangleMesh {
  std::string name;                 // file name or shape kind, for messages
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;   // unit shading normals, or empty (flat shading)
  std::vector<glm::vec2> uvs;       // texture coordinates, or empty
  std::vector<glm::vec3> colors;    // vertex colours (Mitsuba's vertex_color), or empty
  std::vector<uint32_t> indices;    // 3 per triangle, counter-clockwise = front

  size_t triangle_count() const { return indices.size() / 3; }
  bool has_normals() const { return !normals.empty(); }
  bool has_uvs() const { return !uvs.empty(); }
  bool has_colors() const { return !colors.empty(); }
};

}  // namespace glint
