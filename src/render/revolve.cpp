// The sweep of a profile about +z (revolve.h).
#include "render/revolve.h"

#include <glint/core/error.h>

#include <cmath>

namespace glint {

TriangleMesh revolve(const std::vector<ProfileSample>& profile, int segments, const std::string& name) {
  if (profile.size() < 2) throw Error(name + ": a profile needs at least 2 samples");
  const auto n = uint32_t(segments);
  // Vertex rows: n + 1 on a ring (the seam twice), n on the axis.
  std::vector<uint32_t> row_start;
  size_t nv = 0;
  for (const ProfileSample& p : profile) {
    row_start.push_back(uint32_t(nv));
    nv += p.r > 0.0 ? n + 1 : n;
    if (nv > (size_t(1) << 31)) throw Error(name + ": too many vertices (segments × profile samples)");
  }

  TriangleMesh mesh;
  mesh.name = name;
  mesh.positions.reserve(nv);
  mesh.normals.reserve(nv);
  mesh.uvs.reserve(nv);
  for (const ProfileSample& p : profile) {
    const bool axis = !(p.r > 0.0);
    for (uint32_t j = 0; j < (axis ? n : n + 1); ++j) {
      const double u = (axis ? j + 0.5 : double(j)) / n;
      // The seam's second copy takes the angle of the first, so the two coincide exactly.
      const double phi = axis ? 2.0 * kPi * u : 2.0 * kPi * double(j % n) / n;
      const double c = std::cos(phi), s = std::sin(phi);
      mesh.positions.emplace_back(float(p.r * c), float(p.r * s), float(p.z));
      mesh.normals.push_back(glm::normalize(glm::vec3(float(p.n.x * c), float(p.n.x * s), float(p.n.y))));
      mesh.uvs.emplace_back(float(u), float(p.v));
    }
  }
  // Quad (i, j): a = (i, j), b = (i, j+1), c = (i+1, j+1), d = (i+1, j). a → b runs along φ,
  // a → d along the profile, and dp/dφ × dp/dprofile is the normal's side, so (a, b, c) and
  // (a, c, d) are counter-clockwise seen from it.
  mesh.indices.reserve(size_t(6) * n * (profile.size() - 1));
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const bool axis0 = !(profile[i].r > 0.0), axis1 = !(profile[i + 1].r > 0.0);
    if (axis0 && axis1) continue;
    for (uint32_t j = 0; j < n; ++j) {
      const uint32_t a = row_start[i] + j, b = a + 1, d = row_start[i + 1] + j, c = d + 1;
      if (axis0) {
        mesh.indices.insert(mesh.indices.end(), {a, c, d});
      } else if (axis1) {
        mesh.indices.insert(mesh.indices.end(), {a, b, d});
      } else {
        mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
      }
    }
  }
  return mesh;
}

}  // namespace glint
