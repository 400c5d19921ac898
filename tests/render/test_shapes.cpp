// Tessellated shapes (Mitsuba 3's): areas against the closed forms (within the stated
// tessellation error), unit outward normals, winding consistent with the normals, uv
// conventions, to_world and flip_normals, bad parameters.
#include <glint/core/error.h>
#include <glint/render/shapes.h>

#include "support/mesh.h"
#include "support/scratch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace glint {
namespace {

using test::error_of;

using test::check_shape;
using test::corner;
using test::geometric_normal;
using test::total_area;

// Signed uv area of triangle t: > 0 when dp/du × dp/dv points along the winding's normal.
float uv_orientation(const TriangleMesh& m, size_t t) {
  const glm::vec2 a = m.uvs[m.indices[3 * t]], b = m.uvs[m.indices[3 * t + 1]], c = m.uvs[m.indices[3 * t + 2]];
  return cross2(b - a, c - a);
}

// translate(t) · rotate(angle about the unit axis) · scale(s).
glm::mat4 trs(glm::vec3 t, float angle, glm::vec3 axis, glm::vec3 s) {
  const float c = std::cos(angle), sn = std::sin(angle);
  const glm::vec3 a = glm::normalize(axis);
  glm::mat3 r(1.0f);
  // Rodrigues: R = c I + sn [a]x + (1 - c) a aᵀ (columns).
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r[j][i] = (i == j ? c : 0.0f) + (1 - c) * a[i] * a[j];
  r[1][0] -= sn * a.z; r[0][1] += sn * a.z;
  r[2][0] += sn * a.y; r[0][2] -= sn * a.y;
  r[2][1] -= sn * a.x; r[1][2] += sn * a.x;
  glm::mat4 m(r);
  for (int j = 0; j < 3; ++j) m[j] *= s[j];
  m[3] = glm::vec4(t, 1.0f);
  return m;
}

const glm::mat4 kToWorld = trs({1, -2, 3}, 0.7f, {1, 2, -1}, {2, 2, 2});  // uniform scale 2

TEST(Shapes, Rectangle) {
  const TriangleMesh m = make_rectangle();
  EXPECT_EQ(m.name, "rectangle");
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_NEAR(total_area(m), 4.0, 1e-6);
  check_shape(m, 0.9999f);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i];
    EXPECT_EQ(p.z, 0.0f);
    EXPECT_EQ(std::abs(p.x), 1.0f);
    EXPECT_EQ(std::abs(p.y), 1.0f);
    EXPECT_EQ(m.normals[i], glm::vec3(0, 0, 1));
    EXPECT_EQ(m.uvs[i], glm::vec2((p.x + 1) / 2, (p.y + 1) / 2));  // Mitsuba 3
  }
  for (size_t t = 0; t < m.triangle_count(); ++t) EXPECT_GT(uv_orientation(m, t), 0.0f);

  const TriangleMesh w = make_rectangle(kToWorld);
  EXPECT_NEAR(total_area(w), 16.0, 1e-4);
  check_shape(w, 0.9999f);
  const glm::vec3 n = glm::normalize(glm::mat3(kToWorld) * glm::vec3(0, 0, 1));
  for (size_t i = 0; i < w.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(w.normals[i] - n), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::length(w.positions[i] - glm::vec3(kToWorld * glm::vec4(m.positions[i], 1))), 0.0f, 1e-5f);
  }
}

TEST(Shapes, Cube) {
  const TriangleMesh m = make_cube();
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_NEAR(total_area(m), 24.0, 1e-5);
  check_shape(m, 0.9999f, glm::vec3(0));
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i], n = m.normals[i];
    EXPECT_EQ(std::abs(p.x) + std::abs(p.y) + std::abs(p.z), 3.0f);  // a corner of [-1,1]³
    EXPECT_EQ(glm::dot(p, n), 1.0f);                                  // on its face
    EXPECT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);  // an axis
  }
  // Each face covers [0,1]² once, u and v right-handed about the outward normal.
  for (size_t t = 0; t < m.triangle_count(); ++t) EXPECT_NEAR(uv_orientation(m, t), 1.0f, 1e-6f);
  // The +z face has the rectangle's layout.
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (m.normals[i].z == 1.0f) {
      EXPECT_EQ(m.uvs[i], glm::vec2((m.positions[i].x + 1) / 2, (m.positions[i].y + 1) / 2));
    }

  const glm::vec3 c = glm::vec3(kToWorld[3]);
  const TriangleMesh w = make_cube(kToWorld);
  EXPECT_NEAR(total_area(w), 96.0, 1e-3);
  check_shape(w, 0.9999f, c);
  // A non-uniform scale: normals stay face normals (inverse transpose).
  const TriangleMesh s = make_cube(trs({0, 0, 1}, 0.3f, {0, 1, 1}, {1, 3, 0.5f}));
  EXPECT_NEAR(total_area(s), 2 * (4 * 3 + 4 * 0.5 + 4 * 1.5), 1e-4);
  check_shape(s, 0.9999f, glm::vec3(0, 0, 1));
}

TEST(Shapes, SphereAreaWithinTessellationError) {
  for (int n : {2, 3, 4, 8, 16, 32, 64}) {
    const TriangleMesh m = make_sphere(glm::vec3(0), 1.0f, glm::mat4(1), n);
    EXPECT_EQ(m.triangle_count(), size_t(2 * n) * (2 * n - 2));
    const double rel = 1.0 - total_area(m) / (4 * kPi);
    const double x = sqr(kPi / n);
    EXPECT_GT(rel, 0.0) << n;
    EXPECT_LT(rel, x / 4) << n;                                // stated bound
    if (n >= 16) {
      EXPECT_NEAR(rel, 5.0 / 24.0 * x, 0.01 * x) << n;  // stated asymptote
    }
  }
}

TEST(Shapes, Sphere) {
  const glm::vec3 centre(0.5f, -1.0f, 2.0f);
  const float radius = 1.5f;
  const TriangleMesh m = make_sphere(centre, radius, glm::mat4(1), 32);
  EXPECT_EQ(m.name, "sphere");
  check_shape(m, 0.995f, centre);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 d = (m.positions[i] - centre) / radius;
    EXPECT_NEAR(glm::length(d), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(m.normals[i] - d), 0.0f, 1e-5f);  // analytic normal
    // Mitsuba 3: u = φ / 2π, v = θ / π (v = 0 at +z).
    EXPECT_NEAR(m.uvs[i].y, std::acos(std::clamp(d.z, -1.0f, 1.0f)) / kPiF, 2e-3f);
    if (std::abs(d.z) < 0.999f) {
      float phi = std::atan2(d.y, d.x);
      if (phi < 0) phi += 2 * kPiF;
      const float u = m.uvs[i].x;
      EXPECT_NEAR(std::min(std::abs(u - phi / (2 * kPiF)), std::abs(std::abs(u - phi / (2 * kPiF)) - 1)), 0.0f, 1e-5f);
    }
  }
  // Mitsuba 3's sphere uvs: dp/du × dp/dv points inwards (u along φ, v along θ).
  for (size_t t = 0; t < m.triangle_count(); ++t) EXPECT_LT(uv_orientation(m, t), 0.0f);

  // to_world after centre and radius: world centre to_world(centre), radius 2·radius.
  const TriangleMesh w = make_sphere(centre, radius, kToWorld, 32);
  const glm::vec3 wc = glm::vec3(kToWorld * glm::vec4(centre, 1));
  check_shape(w, 0.995f, wc);
  for (const glm::vec3& p : w.positions) EXPECT_NEAR(glm::length(p - wc), 2 * radius, 1e-4f);
  const double rel = 1.0 - total_area(w) / (4 * kPi * sqr(2.0 * radius));
  EXPECT_GT(rel, 0.0);
  EXPECT_LT(rel, sqr(kPi / 32) / 4);

  // An ellipsoid: normals by the inverse transpose still agree with the faces.
  const TriangleMesh e = make_sphere(glm::vec3(0), 1.0f, trs({0, 0, 0}, 0.4f, {1, 0, 1}, {1, 2, 0.5f}), 48);
  check_shape(e, 0.98f, glm::vec3(0));
}

TEST(Shapes, Disk) {
  for (int n : {3, 8, 64, 256}) {
    const TriangleMesh m = make_disk(glm::mat4(1), n);
    EXPECT_EQ(m.triangle_count(), size_t(n));
    const double area = total_area(m);
    EXPECT_NEAR(area, n / 2.0 * std::sin(2 * kPi / n), 1e-5);  // inscribed polygon
    const double rel = 1.0 - area / kPi, x = sqr(2 * kPi / n);
    EXPECT_GT(rel, 0.0);
    EXPECT_LT(rel, x / 6);
    if (n >= 64) {
      EXPECT_NEAR(rel, x / 6, 0.01 * x);
    }
  }
  const TriangleMesh m = make_disk();
  EXPECT_EQ(m.name, "disk");
  check_shape(m, 0.9999f);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i];
    EXPECT_EQ(p.z, 0.0f);
    EXPECT_EQ(m.normals[i], glm::vec3(0, 0, 1));
    const float r = glm::length(p);
    EXPECT_NEAR(m.uvs[i].x, r, 1e-6f);  // Mitsuba 3: u = r, v = φ / 2π
    if (r > 0.5f) {
      float phi = std::atan2(p.y, p.x);
      if (phi < 0) phi += 2 * kPiF;
      const float v = m.uvs[i].y;
      EXPECT_NEAR(std::min(std::abs(v - phi / (2 * kPiF)), std::abs(std::abs(v - phi / (2 * kPiF)) - 1)), 0.0f, 1e-5f);
    }
  }
  for (size_t t = 0; t < m.triangle_count(); ++t) EXPECT_GT(uv_orientation(m, t), 0.0f);

  const TriangleMesh w = make_disk(kToWorld, 64);
  EXPECT_NEAR(total_area(w), 4 * total_area(m), 1e-4);
  check_shape(w, 0.9999f);
}

TEST(Shapes, CylinderAreaWithinTessellationError) {
  for (int n : {3, 8, 64, 128, 512}) {
    const TriangleMesh m = make_cylinder(glm::vec3(0), glm::vec3(0, 0, 2), 0.5f, glm::mat4(1), n, 3);
    EXPECT_EQ(m.triangle_count(), size_t(2 * 3 * n));
    const double area = total_area(m), exact = 2 * kPi * 0.5 * 2;
    EXPECT_NEAR(area, exact * n * std::sin(kPi / n) / kPi, 1e-5);  // inscribed polygon
    const double rel = 1.0 - area / exact, x = sqr(kPi / n);
    EXPECT_GT(rel, 0.0);
    EXPECT_LT(rel, x / 6 + 1e-6);  // + float rounding of the positions
    if (n >= 64) {
      EXPECT_NEAR(rel, x / 6, 0.01 * x);
    }
  }
}

// Distance of p from the line through p0 along the unit axis, and the radial direction.
glm::vec3 radial(glm::vec3 p, glm::vec3 p0, glm::vec3 axis) {
  const glm::vec3 d = p - p0;
  return d - axis * glm::dot(d, axis);
}

TEST(Shapes, Cylinder) {
  // Mitsuba 3's defaults: the axis from the origin along +z, the frame the identity.
  const TriangleMesh d = make_cylinder();
  EXPECT_EQ(d.name, "cylinder");
  check_shape(d, 0.999f);
  for (size_t i = 0; i < d.positions.size(); ++i) {
    const glm::vec3 p = d.positions[i];
    EXPECT_NEAR(glm::length(glm::vec2(p)), 1.0f, 1e-5f);
    EXPECT_NEAR(d.uvs[i].y, p.z, 1e-6f);  // Mitsuba 3: v along the axis, u = φ / 2π
    float phi = std::atan2(p.y, p.x);
    if (phi < 0) phi += 2 * kPiF;
    const float u = d.uvs[i].x;
    EXPECT_NEAR(std::min(std::abs(u - phi / (2 * kPiF)), std::abs(std::abs(u - phi / (2 * kPiF)) - 1)), 0.0f, 1e-5f);
  }
  for (size_t t = 0; t < d.triangle_count(); ++t) EXPECT_GT(uv_orientation(d, t), 0.0f);

  const glm::vec3 p0(1, -1, 0.5f), p1(0.5f, 2, 1.5f);
  const float r = 0.4f, len = glm::length(p1 - p0);
  const glm::vec3 axis = (p1 - p0) / len;
  const TriangleMesh m = make_cylinder(p0, p1, r);
  // Rings: enough for quads about as long as wide.
  const int rings = int(std::ceil(128 * len / (2 * kPi * r)));
  EXPECT_EQ(m.triangle_count(), size_t(2 * 128 * rings));
  check_shape(m, 0.999f);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 rad = radial(m.positions[i], p0, axis);
    EXPECT_NEAR(glm::length(rad), r, 1e-5f);
    EXPECT_NEAR(glm::length(m.normals[i] - rad / r), 0.0f, 1e-5f);  // analytic, outwards
    const float along = glm::dot(m.positions[i] - p0, axis);
    EXPECT_NEAR(m.uvs[i].y, along / len, 1e-5f);
  }
  for (size_t t = 0; t < m.triangle_count(); ++t)
    EXPECT_GT(glm::dot(geometric_normal(m, t), radial(corner(m, t, 0), p0, axis)), 0.0f) << "triangle " << t;
  // An open tube, consistently wound: its boundary is the two end rings.
  const test::EdgeCount e = test::count_edges(m);
  EXPECT_EQ(e.repeated, 0u);
  EXPECT_EQ(e.boundary, 2u * 128u);
  EXPECT_NEAR(total_area(m), 2 * kPi * r * len, 2 * kPi * r * len * sqr(kPi / 128) / 5);

  // to_world after the axis frame: uniform scale 2 quadruples the area.
  const TriangleMesh w = make_cylinder(p0, p1, r, kToWorld);
  EXPECT_NEAR(total_area(w), 4 * total_area(m), 1e-3);
  check_shape(w, 0.999f);
  const TriangleMesh f = make_cylinder(p0, p1, r, glm::mat4(1), 128, 0, true);
  check_shape(f, 0.999f);
  for (size_t i = 0; i < f.positions.size(); ++i)
    EXPECT_LT(glm::dot(f.normals[i], radial(f.positions[i], p0, axis)), 0.0f);
}

TEST(Shapes, FlipNormals) {
  const TriangleMesh sphere = make_sphere(glm::vec3(0), 1.0f, kToWorld, 16, true);
  check_shape(sphere, 0.98f, glm::vec3(kToWorld[3]), -1.0f);
  const TriangleMesh cube = make_cube(kToWorld, true);
  check_shape(cube, 0.9999f, glm::vec3(kToWorld[3]), -1.0f);
  const TriangleMesh plain = make_rectangle(kToWorld), flipped = make_rectangle(kToWorld, true);
  check_shape(flipped, 0.9999f);
  for (size_t i = 0; i < plain.normals.size(); ++i)
    EXPECT_NEAR(glm::length(plain.normals[i] + flipped.normals[i]), 0.0f, 1e-6f);
  const TriangleMesh disk = make_disk(glm::mat4(1), 16, true);
  check_shape(disk, 0.9999f);
  for (const glm::vec3& n : disk.normals) EXPECT_EQ(n, glm::vec3(0, 0, -1));
  EXPECT_NEAR(total_area(disk), total_area(make_disk(glm::mat4(1), 16)), 1e-6);
}

TEST(Shapes, MirroringToWorldKeepsOrientation) {
  const glm::mat4 mirror = trs({0, 1, 0}, 0.2f, {0, 0, 1}, {-1, 1, 1});
  check_shape(make_cube(mirror), 0.9999f, glm::vec3(0, 1, 0));
  check_shape(make_sphere(glm::vec3(0), 1.0f, mirror, 16), 0.98f, glm::vec3(0, 1, 0));
  check_shape(make_rectangle(mirror), 0.9999f);
}

TEST(Shapes, BadParameters) {
  EXPECT_CONTAINS(error_of([] { make_sphere(glm::vec3(0), 0.0f); }), "radius");
  EXPECT_CONTAINS(error_of([] { make_sphere(glm::vec3(0), -1.0f); }), "radius");
  EXPECT_CONTAINS(error_of([] { make_sphere(glm::vec3(0), 1.0f, glm::mat4(1), 1); }), "subdivisions");
  EXPECT_CONTAINS(error_of([] { make_disk(glm::mat4(1), 2); }), "segments");
  EXPECT_CONTAINS(error_of([] { make_cylinder(glm::vec3(0), glm::vec3(0, 0, 1), 0.0f); }), "cylinder: radius");
  EXPECT_CONTAINS(error_of([] { make_cylinder(glm::vec3(1), glm::vec3(1), 1.0f); }), "p0 and p1");
  EXPECT_CONTAINS(error_of([] { make_cylinder(glm::vec3(0), glm::vec3(0, 0, 1), 1.0f, glm::mat4(1), 2); }),
                  "cylinder: segments");
  EXPECT_CONTAINS(error_of([] { make_cylinder(glm::vec3(0), glm::vec3(0, 0, 1), 1.0f, glm::mat4(1), 8, -1); }),
                  "cylinder: rings");
  EXPECT_CONTAINS(error_of([] { make_cube(glm::mat4(0.0f)); }), "cube: to_world is singular");
  glm::mat4 flat(1.0f);
  flat[2][2] = 0.0f;
  EXPECT_CONTAINS(error_of([] { make_rectangle(glm::mat4(0.0f)); }), "rectangle");
  EXPECT_CONTAINS(error_of([&] { make_disk(flat); }), "singular");
}

}  // namespace
}  // namespace glint
