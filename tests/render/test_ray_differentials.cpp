// test_ray_differentials.cpp — differential geometry and specular propagation against finite
// differences of analytically traced rays (plane, triangle, sphere; no Embree).
#include <glint/render/camera.h>
#include <glint/render/ray_differentials.h>

#include "support/camera.h"
#include "support/rel_err.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace glint {
namespace {

constexpr float kTwoPi = 2.0f * kPiF;

using test::lookat;
using test::rel_err;

// ---- analytic surfaces ----------------------------------------------------------------
// The plane q + u U + v V.
struct Plane {
  glm::vec3 q, U, V;
  glm::vec3 n() const { return glm::cross(U, V); }
  std::optional<glm::vec3> hit(const Ray& r) const {
    const float t = glm::dot(n(), q - r.o) / glm::dot(n(), r.d);
    if (!(t > 0.0f)) return std::nullopt;
    return r.at(t);
  }
  glm::vec2 uv(glm::vec3 p) const {  // solve [U V] uv = p − q by the normal equations
    const glm::vec3 w = p - q;
    const float a = glm::dot(U, U), b = glm::dot(U, V), c = glm::dot(V, V);
    const float x = glm::dot(U, w), y = glm::dot(V, w), det = a * c - b * b;
    return {(c * x - b * y) / det, (a * y - b * x) / det};
  }
};

// Hits of the rays through film positions f ± eps in x and in y (central differences).
struct OffsetHits {
  glm::vec3 x1, x0, y1, y0;
};
template <class Surface>
std::optional<OffsetHits> offset_hits(const Surface& surface, const PerspectiveCamera& cam,
                                      glm::vec2 f, float eps) {
  const auto x1 = surface.hit(cam.generate_ray(f + glm::vec2(eps, 0)).ray);
  const auto x0 = surface.hit(cam.generate_ray(f - glm::vec2(eps, 0)).ray);
  const auto y1 = surface.hit(cam.generate_ray(f + glm::vec2(0, eps)).ray);
  const auto y0 = surface.hit(cam.generate_ray(f - glm::vec2(0, eps)).ray);
  if (!x1 || !x0 || !y1 || !y0) return std::nullopt;
  return OffsetHits{*x1, *x0, *y1, *y0};
}

// The sphere |p − c| = r, outside hits, uv = (φ/2π, θ/π).
struct Sphere {
  glm::vec3 c;
  float r;
  std::optional<glm::vec3> hit(const Ray& ray) const {
    const glm::vec3 oc = ray.o - c;
    const float b = glm::dot(oc, ray.d), cc = glm::dot(oc, oc) - r * r;
    const float disc = b * b - cc;
    if (disc < 0.0f) return std::nullopt;
    const float t = -b - std::sqrt(disc);
    if (!(t > 0.0f)) return std::nullopt;
    return ray.at(t);
  }
  glm::vec2 angles(glm::vec3 p) const {  // (φ, θ)
    const glm::vec3 d = (p - c) / r;
    float phi = std::atan2(d.y, d.x);
    if (phi < 0.0f) phi += kTwoPi;
    return {phi, std::acos(std::clamp(d.z, -1.0f, 1.0f))};
  }
  glm::vec2 uv(glm::vec3 p) const {
    const glm::vec2 a = angles(p);
    return {a.x / kTwoPi, a.y / kPiF};
  }
  void dpduv(glm::vec3 p, glm::vec3* dpdu, glm::vec3* dpdv) const {
    const glm::vec2 a = angles(p);
    const float sp = std::sin(a.x), cp = std::cos(a.x), st = std::sin(a.y), ct = std::cos(a.y);
    *dpdu = kTwoPi * r * glm::vec3(-st * sp, st * cp, 0.0f);
    *dpdv = kPiF * r * glm::vec3(ct * cp, ct * sp, -st);
  }
};

glm::vec3 reflect_dir(glm::vec3 d, glm::vec3 n) { return d - 2.0f * glm::dot(d, n) * n; }

// pbrt-v4 Refract with wo = −d, n towards wo, eta = η_t/η_i.
std::optional<glm::vec3> refract_dir(glm::vec3 d, glm::vec3 n, float eta) {
  const glm::vec3 wo = -d;
  const float ci = glm::dot(wo, n);
  const float s2 = (1.0f - ci * ci) / (eta * eta);
  if (s2 >= 1.0f) return std::nullopt;
  return -wo / eta + (ci / eta - std::sqrt(1.0f - s2)) * n;
}

PerspectiveCamera random_camera(std::mt19937& rng, glm::vec3 target, float dist) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  glm::vec3 dir;
  do dir = {u(rng), u(rng), u(rng)};
  while (glm::length(dir) > 1.0f || glm::length(dir) < 0.2f);
  const glm::vec3 origin = target + dist * glm::normalize(dir);
  return PerspectiveCamera(40.0, FovAxis::X, 256, 192, 1e-3, 1e4,
                           lookat(origin, target, glm::vec3(0.1f, 1.0f, 0.2f)));
}

TEST(RayDifferentials, PlaneMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), fx(40.0f, 216.0f), fy(30.0f, 162.0f);
  const float eps = 0.25f;
  int tested = 0;
  for (int i = 0; i < 200; ++i) {
    const Plane pl{{u(rng), u(rng), u(rng)}, {1.0f + 0.3f * u(rng), 0.2f * u(rng), 0.1f * u(rng)},
                   {0.3f * u(rng), 0.1f * u(rng), 0.8f + 0.2f * u(rng)}};
    const PerspectiveCamera cam = random_camera(rng, pl.q, 3.0f);
    const glm::vec2 f{fx(rng), fy(rng)};
    const RayDifferential rd = cam.generate_ray(f);
    const auto p = pl.hit(rd.ray);
    const auto off = offset_hits(pl, cam, f, eps);
    if (!p || !off) continue;
    if (std::abs(glm::dot(glm::normalize(pl.n()), rd.ray.d)) < 0.2f) continue;  // grazing
    ++tested;
    const SurfaceDifferentials sd = compute_surface_differentials(rd, *p, pl.n(), pl.U, pl.V);
    const glm::vec3 fd_px = (off->x1 - off->x0) / (2.0f * eps), fd_py = (off->y1 - off->y0) / (2.0f * eps);
    EXPECT_LT(rel_err(sd.dpdx, fd_px, 1e-6f), 2e-2f) << i;
    EXPECT_LT(rel_err(sd.dpdy, fd_py, 1e-6f), 2e-2f) << i;
    const glm::vec2 fd_uvx = (pl.uv(off->x1) - pl.uv(off->x0)) / (2.0f * eps);
    const glm::vec2 fd_uvy = (pl.uv(off->y1) - pl.uv(off->y0)) / (2.0f * eps);
    EXPECT_LT(rel_err(sd.duvdx, fd_uvx, 1e-6f), 2e-2f) << i;
    EXPECT_LT(rel_err(sd.duvdy, fd_uvy, 1e-6f), 2e-2f) << i;
  }
  EXPECT_GT(tested, 100);
}

// A curved mesh, triangle by triangle: random triangles with random uvs, each hit through the
// film position of a random interior point; dp/du from triangle_dpduv.
TEST(RayDifferentials, TriangleMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), b01(0.1f, 0.8f);
  const float eps = 0.25f;
  int tested = 0;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 p0{u(rng), u(rng), u(rng)}, p1 = p0 + glm::vec3(1.0f, 0.2f * u(rng), 0.3f * u(rng)),
                    p2 = p0 + glm::vec3(0.3f * u(rng), 1.0f, 0.3f * u(rng));
    const glm::vec2 uv0{u(rng), u(rng)}, uv1 = uv0 + glm::vec2(0.5f, 0.1f * u(rng)),
                    uv2 = uv0 + glm::vec2(0.1f * u(rng), 0.7f);
    glm::vec3 dpdu, dpdv;
    ASSERT_TRUE(triangle_dpduv(p0, p1, p2, uv0, uv1, uv2, &dpdu, &dpdv));
    // dp/du reproduces the edges.
    EXPECT_LT(rel_err(dpdu * (uv1 - uv0).x + dpdv * (uv1 - uv0).y, p1 - p0, 1e-6f), 1e-4f);
    EXPECT_LT(rel_err(dpdu * (uv2 - uv0).x + dpdv * (uv2 - uv0).y, p2 - p0, 1e-6f), 1e-4f);
    float b1 = b01(rng), b2 = b01(rng);
    if (b1 + b2 > 0.9f) { b1 *= 0.5f; b2 *= 0.5f; }
    const glm::vec3 target = (1.0f - b1 - b2) * p0 + b1 * p1 + b2 * p2;
    const PerspectiveCamera cam = random_camera(rng, target + 0.3f * glm::vec3(u(rng), u(rng), u(rng)), 4.0f);
    const glm::vec2 f = cam.project(target);
    if (f.x < 1 || f.y < 1 || f.x > 255 || f.y > 191) continue;
    const Plane pl{p0, dpdu, dpdv};  // the triangle's plane, uv-parametrized (uv − uv0)
    const RayDifferential rd = cam.generate_ray(f);
    const glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
    if (std::abs(glm::dot(glm::normalize(ng), rd.ray.d)) < 0.2f) continue;
    const auto p = pl.hit(rd.ray);
    const auto off = offset_hits(pl, cam, f, eps);
    if (!p || !off) continue;
    ++tested;
    const SurfaceDifferentials sd = compute_surface_differentials(rd, *p, ng, dpdu, dpdv);
    EXPECT_LT(rel_err(sd.dpdx, (off->x1 - off->x0) / (2.0f * eps), 1e-6f), 2e-2f) << i;
    EXPECT_LT(rel_err(sd.dpdy, (off->y1 - off->y0) / (2.0f * eps), 1e-6f), 2e-2f) << i;
    EXPECT_LT(rel_err(sd.duvdx, (pl.uv(off->x1) - pl.uv(off->x0)) / (2.0f * eps), 1e-6f), 2e-2f) << i;
    EXPECT_LT(rel_err(sd.duvdy, (pl.uv(off->y1) - pl.uv(off->y0)) / (2.0f * eps), 1e-6f), 2e-2f) << i;
  }
  EXPECT_GT(tested, 100);
}

TEST(RayDifferentials, DegenerateUvFallsBackToTangentFrame) {
  glm::vec3 dpdu, dpdv;
  const glm::vec3 p0{0, 0, 0}, p1{1, 0, 0}, p2{0, 1, 0};
  const glm::vec2 uv{0.3f, 0.3f};
  EXPECT_FALSE(triangle_dpduv(p0, p1, p2, uv, uv, uv, &dpdu, &dpdv));
  EXPECT_NEAR(glm::length(dpdu), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(dpdv), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(dpdu, dpdv), 0.0f, 1e-6f);
  EXPECT_NEAR(std::abs(glm::dot(glm::cross(dpdu, dpdv), glm::vec3(0, 0, 1))), 1.0f, 1e-6f);
  glm::vec3 dndu, dndv;
  EXPECT_FALSE(triangle_dnduv({0, 0, 1}, {0, 0, 1}, {0, 0, 1}, uv, uv, uv, {0.2f, 0.2f}, &dndu, &dndv));
  EXPECT_EQ(dndu, glm::vec3(0.0f));
}

TEST(RayDifferentials, NoDifferentialsGivesZero) {
  RayDifferential rd;
  const SurfaceDifferentials sd = compute_surface_differentials(rd, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(sd.duvdx, glm::vec2(0.0f));
  EXPECT_EQ(sd.dpdy, glm::vec3(0.0f));
}

TEST(RayDifferentials, TriangleNormalDerivativesMatchFiniteDifferences) {
  const glm::vec3 n0 = glm::normalize(glm::vec3(0.1f, 0.2f, 1.0f)),
                  n1 = glm::normalize(glm::vec3(0.6f, -0.1f, 1.0f)),
                  n2 = glm::normalize(glm::vec3(-0.2f, 0.5f, 0.8f));
  const glm::vec2 uv0{0.1f, 0.2f}, uv1{0.7f, 0.25f}, uv2{0.2f, 0.9f};
  const glm::vec2 b{0.3f, 0.25f};
  glm::vec3 dndu, dndv;
  ASSERT_TRUE(triangle_dnduv(n0, n1, n2, uv0, uv1, uv2, b, &dndu, &dndv));
  // Barycentrics as an affine function of uv: uv = uv0 + M b.
  const glm::mat2 M(uv1 - uv0, uv2 - uv0);
  const glm::mat2 Minv = glm::inverse(M);
  auto normal_at = [&](glm::vec2 uvq) {
    const glm::vec2 bb = Minv * (uvq - uv0);
    return glm::normalize((1.0f - bb.x - bb.y) * n0 + bb.x * n1 + bb.y * n2);
  };
  const glm::vec2 uvc = uv0 + M * b;
  const float h = 1e-3f;
  const glm::vec3 fdu = (normal_at(uvc + glm::vec2(h, 0)) - normal_at(uvc - glm::vec2(h, 0))) / (2 * h);
  const glm::vec3 fdv = (normal_at(uvc + glm::vec2(0, h)) - normal_at(uvc - glm::vec2(0, h))) / (2 * h);
  EXPECT_LT(rel_err(dndu, fdu, 1e-6f), 1e-2f);
  EXPECT_LT(rel_err(dndv, fdv, 1e-6f), 1e-2f);
  EXPECT_NEAR(glm::dot(dndu, normal_at(uvc)), 0.0f, 1e-5f);
}

// The sphere, with analytic normals: dp/dx, du/dx and the reflected and refracted offset
// directions against central differences of the exactly traced rays.
TEST(RayDifferentials, SphereReflectionAndRefractionMatchFiniteDifferences) {
  const Sphere sph{{0.2f, -0.1f, 0.3f}, 1.0f};
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), fx(60.0f, 196.0f), fy(45.0f, 147.0f);
  const float eps = 0.25f, eta = 1.5f;
  int tested = 0;
  for (int i = 0; i < 300; ++i) {
    const PerspectiveCamera cam = random_camera(rng, sph.c + 0.4f * glm::vec3(u(rng), u(rng), u(rng)), 4.0f);
    const glm::vec2 f{fx(rng), fy(rng)};
    auto trace = [&](glm::vec2 g) -> std::optional<std::pair<Ray, glm::vec3>> {
      const Ray r = cam.generate_ray(g).ray;
      const auto h = sph.hit(r);
      if (!h) return std::nullopt;
      return std::make_pair(r, *h);
    };
    const auto c = trace(f);
    const auto x1 = trace(f + glm::vec2(eps, 0)), x0 = trace(f - glm::vec2(eps, 0));
    const auto y1 = trace(f + glm::vec2(0, eps)), y0 = trace(f - glm::vec2(0, eps));
    if (!c || !x1 || !x0 || !y1 || !y0) continue;
    const glm::vec3 p = c->second, n = (p - sph.c) / sph.r;
    const RayDifferential rd = cam.generate_ray(f);
    if (-glm::dot(n, rd.ray.d) < 0.3f) continue;  // grazing: differentials blow up
    const glm::vec2 a = sph.angles(p);
    if (a.y < 0.3f || a.y > kPiF - 0.3f || a.x < 0.3f || a.x > kTwoPi - 0.3f) continue;  // poles, seam
    ++tested;
    glm::vec3 dpdu, dpdv;
    sph.dpduv(p, &dpdu, &dpdv);
    const SurfaceDifferentials sd = compute_surface_differentials(rd, p, n, dpdu, dpdv);
    const float tol = 3e-2f;
    EXPECT_LT(rel_err(sd.dpdx, (x1->second - x0->second) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(sd.dpdy, (y1->second - y0->second) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(sd.duvdx, (sph.uv(x1->second) - sph.uv(x0->second)) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(sd.duvdy, (sph.uv(y1->second) - sph.uv(y0->second)) / (2 * eps), 1e-6f), tol) << i;

    // n = (p − c)/r ⇒ dn/du = dp/du / r.
    const NormalDifferentials dn = normal_differentials(sd, dpdu / sph.r, dpdv / sph.r);
    auto normal = [&](glm::vec3 q) { return (q - sph.c) / sph.r; };

    Ray refl{p, reflect_dir(rd.ray.d, n), 1e-4f};
    const RayDifferential rr = reflect_differentials(rd, refl, p, n, sd, dn);
    ASSERT_TRUE(rr.has_differentials);
    auto refl_of = [&](const std::pair<Ray, glm::vec3>& h) {
      return reflect_dir(h.first.d, normal(h.second));
    };
    EXPECT_LT(rel_err(rr.rx_d - refl.d, (refl_of(*x1) - refl_of(*x0)) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(rr.ry_d - refl.d, (refl_of(*y1) - refl_of(*y0)) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(glm::length(rr.rx_o - (p + sd.dpdx)), 1e-6f);

    const auto t = refract_dir(rd.ray.d, n, eta);
    ASSERT_TRUE(t.has_value());
    Ray refr{p, *t, 1e-4f};
    const RayDifferential rt = refract_differentials(rd, refr, p, n, eta, sd, dn);
    ASSERT_TRUE(rt.has_differentials);
    auto refr_of = [&](const std::pair<Ray, glm::vec3>& h) {
      return *refract_dir(h.first.d, normal(h.second), eta);
    };
    EXPECT_LT(rel_err(rt.rx_d - refr.d, (refr_of(*x1) - refr_of(*x0)) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(rt.ry_d - refr.d, (refr_of(*y1) - refr_of(*y0)) / (2 * eps), 1e-6f), tol) << i;
    // Passing the normal from the other side must not change anything.
    const RayDifferential rt2 = refract_differentials(
        rd, refr, p, -n, eta, sd, NormalDifferentials{-dn.dndx, -dn.dndy});
    EXPECT_LT(glm::length(rt2.rx_d - rt.rx_d), 1e-6f);
  }
  EXPECT_GT(tested, 100);
}

// A sphere-like triangle mesh (a latitude band of a UV sphere, per-vertex normals and uvs),
// traced by brute force: dp/dx, du/dx from triangle_dpduv, and reflection with the
// interpolated shading normal (dn/du from triangle_dnduv), against finite differences of
// rays that hit the same triangle.
struct MeshHit {
  int prim = -1;
  float t = 0.0f, b1 = 0.0f, b2 = 0.0f;
};

struct UvSphereMesh {
  std::vector<glm::vec3> p, n;
  std::vector<glm::vec2> uv;
  std::vector<glm::ivec3> tri;

  UvSphereMesh(glm::vec3 c, float r, int nphi, int ntheta) {
    for (int j = 0; j <= ntheta; ++j)
      for (int i = 0; i <= nphi; ++i) {
        const float u = float(i) / float(nphi), v = float(j) / float(ntheta);
        const float phi = kTwoPi * u, theta = kPiF * (0.15f + 0.7f * v);
        const glm::vec3 d{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                          std::cos(theta)};
        p.push_back(c + r * d);
        n.push_back(d);
        uv.push_back({u, v});
      }
    for (int j = 0; j < ntheta; ++j)
      for (int i = 0; i < nphi; ++i) {
        const int a = j * (nphi + 1) + i, b = a + 1, cc = a + nphi + 2, d = a + nphi + 1;
        tri.push_back({a, b, cc});
        tri.push_back({a, cc, d});
      }
  }

  MeshHit trace(const Ray& r) const {  // Möller–Trumbore over every triangle
    MeshHit best;
    best.t = std::numeric_limits<float>::infinity();
    for (size_t k = 0; k < tri.size(); ++k) {
      const glm::vec3 p0 = p[tri[k].x], e1 = p[tri[k].y] - p0, e2 = p[tri[k].z] - p0;
      const glm::vec3 pv = glm::cross(r.d, e2);
      const float det = glm::dot(e1, pv);
      if (std::abs(det) < 1e-12f) continue;
      const glm::vec3 tv = r.o - p0;
      const float b1 = glm::dot(tv, pv) / det;
      const glm::vec3 qv = glm::cross(tv, e1);
      const float b2 = glm::dot(r.d, qv) / det;
      const float t = glm::dot(e2, qv) / det;
      if (b1 < 0.0f || b2 < 0.0f || b1 + b2 > 1.0f || t <= 0.0f || t >= best.t) continue;
      best = {int(k), t, b1, b2};
    }
    return best;
  }
  glm::vec3 interp_n(const MeshHit& h) const {
    const glm::ivec3 t = tri[h.prim];
    return glm::normalize((1.0f - h.b1 - h.b2) * n[t.x] + h.b1 * n[t.y] + h.b2 * n[t.z]);
  }
  glm::vec2 interp_uv(const MeshHit& h) const {
    const glm::ivec3 t = tri[h.prim];
    return (1.0f - h.b1 - h.b2) * uv[t.x] + h.b1 * uv[t.y] + h.b2 * uv[t.z];
  }
};

TEST(RayDifferentials, CurvedMeshMatchesFiniteDifferences) {
  const glm::vec3 c{0.1f, 0.2f, -0.3f};
  const UvSphereMesh mesh(c, 1.0f, 12, 6);
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), fx(64.0f, 192.0f), fy(48.0f, 144.0f);
  const float eps = 0.25f, tol = 3e-2f;
  int tested = 0;
  for (int i = 0; i < 120; ++i) {
    const PerspectiveCamera cam = random_camera(rng, c + 0.3f * glm::vec3(u(rng), u(rng), u(rng)), 4.0f);
    const glm::vec2 f{fx(rng), fy(rng)};
    const RayDifferential rd = cam.generate_ray(f);
    const MeshHit h = mesh.trace(rd.ray);
    if (h.prim < 0) continue;
    const Ray rx1 = cam.generate_ray(f + glm::vec2(eps, 0)).ray, rx0 = cam.generate_ray(f - glm::vec2(eps, 0)).ray;
    const Ray ry1 = cam.generate_ray(f + glm::vec2(0, eps)).ray, ry0 = cam.generate_ray(f - glm::vec2(0, eps)).ray;
    const MeshHit hx1 = mesh.trace(rx1), hx0 = mesh.trace(rx0), hy1 = mesh.trace(ry1), hy0 = mesh.trace(ry0);
    if (hx1.prim != h.prim || hx0.prim != h.prim || hy1.prim != h.prim || hy0.prim != h.prim) continue;
    const glm::ivec3 t = mesh.tri[h.prim];
    const glm::vec3 p0 = mesh.p[t.x], p1 = mesh.p[t.y], p2 = mesh.p[t.z];
    const glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
    if (std::abs(glm::dot(glm::normalize(ng), rd.ray.d)) < 0.3f) continue;
    ++tested;
    glm::vec3 dpdu, dpdv, dndu, dndv;
    ASSERT_TRUE(triangle_dpduv(p0, p1, p2, mesh.uv[t.x], mesh.uv[t.y], mesh.uv[t.z], &dpdu, &dpdv));
    ASSERT_TRUE(triangle_dnduv(mesh.n[t.x], mesh.n[t.y], mesh.n[t.z], mesh.uv[t.x], mesh.uv[t.y],
                               mesh.uv[t.z], {h.b1, h.b2}, &dndu, &dndv));
    const glm::vec3 p = rd.ray.at(h.t);
    const SurfaceDifferentials sd = compute_surface_differentials(rd, p, ng, dpdu, dpdv);
    EXPECT_LT(rel_err(sd.dpdx, (rx1.at(hx1.t) - rx0.at(hx0.t)) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(sd.dpdy, (ry1.at(hy1.t) - ry0.at(hy0.t)) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(sd.duvdx, (mesh.interp_uv(hx1) - mesh.interp_uv(hx0)) / (2 * eps), 1e-6f), tol) << i;
    EXPECT_LT(rel_err(sd.duvdy, (mesh.interp_uv(hy1) - mesh.interp_uv(hy0)) / (2 * eps), 1e-6f), tol) << i;

    const glm::vec3 ns = mesh.interp_n(h);
    const NormalDifferentials dn = normal_differentials(sd, dndu, dndv);
    const Ray refl{p, reflect_dir(rd.ray.d, ns), 1e-4f};
    const RayDifferential rr = reflect_differentials(rd, refl, p, ns, sd, dn);
    ASSERT_TRUE(rr.has_differentials);
    const glm::vec3 fdx = (reflect_dir(rx1.d, mesh.interp_n(hx1)) - reflect_dir(rx0.d, mesh.interp_n(hx0))) / (2 * eps);
    const glm::vec3 fdy = (reflect_dir(ry1.d, mesh.interp_n(hy1)) - reflect_dir(ry0.d, mesh.interp_n(hy0))) / (2 * eps);
    EXPECT_LT(rel_err(rr.rx_d - refl.d, fdx, 1e-6f), tol) << i;
    EXPECT_LT(rel_err(rr.ry_d - refl.d, fdy, 1e-6f), tol) << i;
  }
  EXPECT_GT(tested, 40);
}

TEST(RayDifferentials, TotalInternalReflectionDropsDifferentials) {
  RayDifferential rd;
  rd.ray.d = glm::normalize(glm::vec3(1.0f, 0.0f, -0.2f));
  rd.rx_d = rd.ry_d = rd.ray.d;
  rd.has_differentials = true;
  const RayDifferential out = refract_differentials(rd, Ray{}, {0, 0, 0}, {0, 0, 1}, 1.0f / 1.5f,
                                                    SurfaceDifferentials{}, NormalDifferentials{});
  EXPECT_FALSE(out.has_differentials);
}

TEST(RayDifferentials, ScaleAndWiden) {
  RayDifferential rd;
  rd.ray.o = {1, 2, 3};
  rd.ray.d = {0, 0, 1};
  rd.rx_o = {1.2f, 2, 3};
  rd.ry_o = {1, 2.4f, 3};
  rd.rx_d = {0.1f, 0, 1};
  rd.ry_d = {0, -0.2f, 1};
  rd.has_differentials = true;
  scale_differentials(rd, 0.5f);
  EXPECT_NEAR(rd.rx_o.x, 1.1f, 1e-6f);
  EXPECT_NEAR(rd.ry_o.y, 2.2f, 1e-6f);
  EXPECT_NEAR(rd.rx_d.x, 0.05f, 1e-6f);
  EXPECT_NEAR(rd.ry_d.y, -0.1f, 1e-6f);

  SurfaceDifferentials sd;
  sd.dpdx = {0.01f, 0, 0};
  sd.dpdy = {0, 0.01f, 0};
  const Ray out{{0, 0, 0}, glm::normalize(glm::vec3(0.3f, 0.2f, 1.0f)), 1e-4f};
  const float spread = 0.1f;
  const RayDifferential w = widen_differentials(out, {0, 0, 0}, sd, spread);
  ASSERT_TRUE(w.has_differentials);
  EXPECT_NEAR(std::acos(glm::dot(w.rx_d, out.d)), spread, 1e-4f);
  EXPECT_NEAR(std::acos(glm::dot(w.ry_d, out.d)), spread, 1e-4f);
  EXPECT_NEAR(glm::dot(w.rx_d - out.d, w.ry_d - out.d), 0.0f, 1e-3f);
  EXPECT_EQ(w.rx_o, sd.dpdx);
  // Far away the footprint is spread·distance wide per pixel.
  const glm::vec3 far = w.rx_o + 10.0f / glm::dot(w.rx_d, out.d) * w.rx_d;
  const glm::vec3 far_main = out.at(10.0f);
  EXPECT_NEAR(glm::length(far - far_main), 10.0f * std::tan(spread), 0.02f);

  // Offsets pointing any way (here against the tangent frame of +z): the footprint grows
  // monotonically with distance, it never converges through zero.
  const Ray up{{0, 0, 0}, {0, 0, 1}, 1e-4f};
  SurfaceDifferentials back;
  back.dpdx = {-0.1f, 0, 0};
  back.dpdy = {0, -0.1f, 0};
  const RayDifferential wb = widen_differentials(up, {0, 0, 0}, back, spread);
  float previous_x = 0.1f, previous_y = 0.1f;
  for (float z : {0.25f, 0.5f, 1.0f, 2.0f, 5.0f}) {
    const SurfaceDifferentials at = compute_surface_differentials(wb, {0, 0, z}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0});
    EXPECT_GT(glm::length(at.dpdx), previous_x) << z;
    EXPECT_GT(glm::length(at.dpdy), previous_y) << z;
    EXPECT_NEAR(glm::length(at.dpdx), 0.1f + z * std::tan(spread), 1e-4f) << z;
    previous_x = glm::length(at.dpdx);
    previous_y = glm::length(at.dpdy);
  }
}

TEST(RayDifferentials, FootprintCovariance) {
  SurfaceDifferentials sd;
  sd.duvdx = {0.01f, 0.002f};
  sd.duvdy = {-0.001f, 0.02f};
  const double sigma = 0.5 / std::sqrt(2.0);
  const Footprint fp = footprint_from_differentials({0.25f, 0.75f}, sd, sigma);
  EXPECT_NEAR(fp.centre.x, 0.25, 1e-7);
  EXPECT_NEAR(fp.centre.y, 0.75, 1e-7);
  // covariance = σ² J Jᵀ, J = [duvdx duvdy].
  const double j00 = 0.01, j10 = 0.002, j01 = -0.001, j11 = 0.02;
  EXPECT_NEAR(fp.covariance[0][0], sigma * sigma * (j00 * j00 + j01 * j01), 1e-10);
  EXPECT_NEAR(fp.covariance[1][1], sigma * sigma * (j10 * j10 + j11 * j11), 1e-10);
  EXPECT_NEAR(fp.covariance[0][1], sigma * sigma * (j00 * j10 + j01 * j11), 1e-10);
}

}  // namespace
}  // namespace glint
