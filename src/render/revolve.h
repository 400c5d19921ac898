// revolve.h — a profile in the (r, z) half-plane swept about +z into a triangle mesh: the
// sweep shared by the cylinder and the lathe (shapes.h).
#pragma once

#include <glint/core/math.h>
#include <glint/scene_io/mesh.h>

#include <string>
#include <vector>

namespace glint {

struct ProfileSample {
  double r = 0.0, z = 0.0;      // r >= 0
  glm::dvec2 n{1.0, 0.0};       // unit normal (n_r, n_z): the tangent towards the next sample turned clockwise
  double v = 0.0;               // the uv's v
};

// In object space, before to_world: `segments` (≥ 3) steps in φ, u = φ / 2π with the seam
// at φ = 0 duplicated (both copies at the same position), normals (n_r cos φ, n_r sin φ, n_z).
// Triangles are counter-clockwise seen from the normals' side; a sample with r = 0 gets one
// vertex per triangle (at the column's middle angle) and no degenerate triangles.
// Throws glint::Error naming `name` for fewer than 2 samples or too many vertices.
TriangleMesh revolve(const std::vector<ProfileSample>& profile, int segments, const std::string& name);

}  // namespace glint
