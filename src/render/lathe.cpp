// glint's surface of revolution from a spline profile (shapes.h, make_lathe).
#include <glint/render/shapes.h>

#include <glint/core/error.h>
#include <glint/scene_io/mesh_io.h>

#include "render/revolve.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace glint {
namespace {

constexpr int kMaxSegments = 1 << 20;
constexpr int kMaxSubdivisions = 1 << 16;

struct CurvePoint {
  glm::dvec2 p, dp;  // position and derivative in the knot parameter
};

// The centripetal Catmull–Rom segment from p[1] to p[2] at s in [0, 1]: Barry and Goldman's
// pyramid with knot gaps |p[i+1] − p[i]|^½ (Yuksel et al. 2011), differentiated level by level.
CurvePoint catmull_rom(const glm::dvec2 p[4], double s) {
  double t[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 1; i < 4; ++i) t[i] = t[i - 1] + std::sqrt(glm::length(p[i] - p[i - 1]));
  const double x = t[1] + s * (t[2] - t[1]);
  // The blend of (a, da) and (b, db) over the knots [t0, t1].
  auto lerp = [x](const CurvePoint& a, const CurvePoint& b, double t0, double t1) {
    const double w = (x - t0) / (t1 - t0);
    return CurvePoint{(1.0 - w) * a.p + w * b.p, (b.p - a.p) / (t1 - t0) + (1.0 - w) * a.dp + w * b.dp};
  };
  const CurvePoint q[4] = {{p[0], {}}, {p[1], {}}, {p[2], {}}, {p[3], {}}};
  const CurvePoint a1 = lerp(q[0], q[1], t[0], t[1]), a2 = lerp(q[1], q[2], t[1], t[2]),
                   a3 = lerp(q[2], q[3], t[2], t[3]);
  const CurvePoint b1 = lerp(a1, a2, t[0], t[2]), b2 = lerp(a2, a3, t[1], t[3]);
  return lerp(b1, b2, t[1], t[2]);
}

}  // namespace

TriangleMesh make_lathe(const LatheDesc& d, const glm::mat4& to_world, bool flip_normals) {
  const std::vector<glm::dvec2>& pts = d.profile;
  if (pts.size() < 2) throw Error("lathe: the profile needs at least 2 points");
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y) || pts[i].x < 0.0)
      throw Error("lathe: profile point " + std::to_string(i + 1) + " must be finite with r >= 0");
    if (i > 0 && pts[i] == pts[i - 1])
      throw Error("lathe: profile points " + std::to_string(i) + " and " + std::to_string(i + 1) + " coincide");
  }
  if (d.segments < 3 || d.segments > kMaxSegments)
    throw Error("lathe: segments must be in [3, " + std::to_string(kMaxSegments) + "], got " +
                std::to_string(d.segments));
  if (d.subdivisions < 1 || d.subdivisions > kMaxSubdivisions)
    throw Error("lathe: subdivisions must be in [1, " + std::to_string(kMaxSubdivisions) + "], got " +
                std::to_string(d.subdivisions));

  // The control points with a mirrored point at each end: the end segments leave straight.
  std::vector<glm::dvec2> c;
  c.push_back(2.0 * pts[0] - pts[1]);
  c.insert(c.end(), pts.begin(), pts.end());
  c.push_back(2.0 * pts.back() - pts[pts.size() - 2]);

  std::vector<ProfileSample> profile;
  const size_t segs = pts.size() - 1;
  profile.reserve(segs * d.subdivisions + 1);
  double length = 0.0;
  for (size_t i = 0; i < segs; ++i) {
    for (int k = 0; k < d.subdivisions + (i + 1 == segs ? 1 : 0); ++k) {
      const CurvePoint q = catmull_rom(&c[i], double(k) / d.subdivisions);
      glm::dvec2 tangent = q.dp;
      if (!(glm::length(tangent) > 0.0)) tangent = pts[i + 1] - pts[i];
      tangent = glm::normalize(tangent);
      ProfileSample s;
      s.r = std::max(q.p.x, 0.0);
      s.z = q.p.y;
      s.n = {tangent.y, -tangent.x};
      if (!profile.empty()) length += std::hypot(s.r - profile.back().r, s.z - profile.back().z);
      s.v = length;
      profile.push_back(s);
    }
  }
  for (ProfileSample& s : profile) s.v /= length;

  TriangleMesh mesh = revolve(profile, d.segments, "lathe");
  transform_mesh(mesh, to_world, flip_normals);
  validate_mesh(mesh, mesh.name);
  return mesh;
}

}  // namespace glint
