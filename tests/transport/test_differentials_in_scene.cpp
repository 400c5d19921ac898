// tests/transport/test_differentials_in_scene.cpp — ray differentials measured through a
// real Scene against finite differences: camera rays on a textured plane (dp/dx, duv/dx and
// the uv footprint), propagation through a smooth mirror sphere and through a glass sphere
// (spawn_ray as the path tracer calls it), and the widening after a diffuse bounce.
//
// Three measures per pixel: the analytic differentials with the camera's offsets scaled to
// 1/16 px (scale_differentials), divided back, against central differences
// (p(f + h) − p(f − h)) / 2h of actually traced rays (the derivative: tight tolerances); the
// renderer's one-pixel differentials against the same derivative (they differ at second
// order over one pixel: loose tolerances); and the one-pixel differentials against traced
// one-pixel steps p(f + 1) − p(f).
#include "support/rel_err.h"
#include "support/render.h"

#include <glint/core/math.h>
#include <glint/ndf/slope.h>
#include <glint/render/bsdfs.h>
#include <glint/render/material.h>
#include <glint/render/ray_differentials.h>
#include <glint/transport/path_tracer.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace glint::test {
namespace {

std::unique_ptr<Scene> load_with(const std::string& xml, int sphere_subdivisions) {
  SceneLoadOptions options;
  options.sphere_subdivisions = sphere_subdivisions;
  return load_scene_xml(xml, options);
}

// A traced path: the hit at its last vertex (nullopt when the chain of hits does not go as
// expected, e.g. a neighbouring ray misses the sphere).
using Tracer = std::function<std::optional<SurfaceInteraction>(const RayDifferential&)>;

struct FiniteDiff {
  glm::dvec3 dpdx{0.0}, dpdy{0.0};
  glm::dvec2 duvdx{0.0}, duvdy{0.0};
};

// Central differences of the last hit of `trace` through film positions f ± (h, 0), f ± (0, h).
std::optional<FiniteDiff> finite_differences(const PerspectiveCamera& cam, const Tracer& trace,
                                             glm::vec2 f, float h) {
  const auto xp = trace(cam.generate_ray(f + glm::vec2(h, 0))), xm = trace(cam.generate_ray(f - glm::vec2(h, 0)));
  const auto yp = trace(cam.generate_ray(f + glm::vec2(0, h))), ym = trace(cam.generate_ray(f - glm::vec2(0, h)));
  if (!xp || !xm || !yp || !ym) return std::nullopt;
  FiniteDiff d;
  const double s = 1.0 / (2.0 * h);
  d.dpdx = (glm::dvec3(xp->p) - glm::dvec3(xm->p)) * s;
  d.dpdy = (glm::dvec3(yp->p) - glm::dvec3(ym->p)) * s;
  d.duvdx = (glm::dvec2(xp->uv) - glm::dvec2(xm->uv)) * s;
  d.duvdy = (glm::dvec2(yp->uv) - glm::dvec2(ym->uv)) * s;
  return d;
}

// The analytic differentials of the last hit of `trace`, with the camera ray's offsets
// scaled by s (scale_differentials) and the result divided by s: s → 0 gives the
// derivative, s = 1 the one-pixel differentials the renderer uses.
std::optional<FiniteDiff> analytic(const PerspectiveCamera& cam, const Tracer& trace, glm::vec2 f,
                                   float s, SurfaceInteraction* hit = nullptr) {
  RayDifferential rd = cam.generate_ray(f);
  EXPECT_TRUE(rd.has_differentials);
  scale_differentials(rd, s);
  const auto si = trace(rd);
  if (!si) return std::nullopt;
  if (hit) *hit = *si;
  FiniteDiff d;
  d.dpdx = glm::dvec3(si->diff.dpdx) / double(s);
  d.dpdy = glm::dvec3(si->diff.dpdy) / double(s);
  d.duvdx = glm::dvec2(si->diff.duvdx) / double(s);
  d.duvdy = glm::dvec2(si->diff.duvdy) / double(s);
  return d;
}

// The one-pixel steps of traced rays: p(f + (1, 0)) − p(f), p(f + (0, 1)) − p(f).
std::optional<FiniteDiff> pixel_steps(const PerspectiveCamera& cam, const Tracer& trace, glm::vec2 f) {
  const auto c = trace(cam.generate_ray(f)), x = trace(cam.generate_ray(f + glm::vec2(1, 0))),
             y = trace(cam.generate_ray(f + glm::vec2(0, 1)));
  if (!c || !x || !y) return std::nullopt;
  FiniteDiff d;
  d.dpdx = glm::dvec3(x->p) - glm::dvec3(c->p);
  d.dpdy = glm::dvec3(y->p) - glm::dvec3(c->p);
  d.duvdx = glm::dvec2(x->uv) - glm::dvec2(c->uv);
  d.duvdy = glm::dvec2(y->uv) - glm::dvec2(c->uv);
  return d;
}

double p_err(const FiniteDiff& a, const FiniteDiff& ref) {
  return std::max(rel_err(a.dpdx, ref.dpdx), rel_err(a.dpdy, ref.dpdy));
}
double uv_err(const FiniteDiff& a, const FiniteDiff& ref) {
  return std::max(rel_err(a.duvdx, ref.duvdx), rel_err(a.duvdy, ref.duvdy));
}

// Worst relative errors over the pixels checked.
struct Errors {
  int checked = 0;
  double deriv = 0.0;   // analytic at s = 1/16 against central differences (the derivative)
  double pixel = 0.0;   // analytic at s = 1 against the same derivative (second-order gap)
  double step = 0.0;    // analytic at s = 1 against traced one-pixel steps
  double deriv_uv = 0.0, footprint = 0.0;
};

constexpr float kSmallStep = 1.0f / 16.0f;

// ---- a) camera rays on a textured plane --------------------------------------------------
// plate.obj (2×2 in y = 0, uv tiled 4×; the OBJ loader flips v as Mitsuba does) scaled to
// 4×4: u = x + const, v = z + const in world units.
std::string plate_scene() {
  return scene_xml("<shape type=\"obj\"><string name=\"filename\" value=\"" GLINT_SOURCE_DIR
                   "/scenes/meshes/plate.obj\"/><transform name=\"to_world\"><scale value=\"2\"/>"
                   "</transform><bsdf type=\"diffuse\"/></shape>\n",
                   "0.3, 1.2, 2.5", "0, 0, -0.3", 48, 48, 50.0, -1);
}

TEST(DifferentialsInScene, CameraRaysOnTexturedPlaneMatchFiniteDifferences) {
  const auto scene = load_with(plate_scene(), 64);
  const PerspectiveCamera& cam = scene->camera();
  const Tracer trace = [&](const RayDifferential& rd) -> std::optional<SurfaceInteraction> {
    SurfaceInteraction si;
    if (!scene->intersect(rd, &si)) return std::nullopt;
    return si;
  };
  Errors e;
  for (int j = 2; j < 48; j += 7) {
    for (int i = 3; i < 48; i += 7) {
      const glm::vec2 f(float(i) + 0.5f, float(j) + 0.3f);
      SurfaceInteraction si;
      const auto a1 = analytic(cam, trace, f, 1.0f, &si);
      const auto a0 = analytic(cam, trace, f, kSmallStep);
      const auto steps = pixel_steps(cam, trace, f);
      if (!a1 || !a0 || !steps) continue;  // off the plate
      // On a plane the offset rays hit the tangent plane where the traced neighbours hit the
      // plate: the one-pixel differentials are exact one-pixel steps (float rounding only).
      const double es = std::max(p_err(*a1, *steps), uv_err(*a1, *steps));
      e.step = std::max(e.step, es);
      EXPECT_LT(es, 1e-3) << "pixel " << i << "," << j;
      // duv = (dp.x, dp.z) per world unit, dp in the plane.
      EXPECT_NEAR(si.diff.duvdx.x, si.diff.dpdx.x, 1e-4f);
      EXPECT_NEAR(si.diff.duvdx.y, si.diff.dpdx.z, 1e-4f);
      EXPECT_NEAR(si.diff.duvdy.y, si.diff.dpdy.z, 1e-4f);
      EXPECT_NEAR(si.diff.dpdx.y, 0.0f, 1e-5f);
      for (float h : {0.05f, 0.25f}) {
        const auto fd = finite_differences(cam, trace, f, h);
        if (!fd) continue;
        ++e.checked;
        const double ed = p_err(*a0, *fd), eu = uv_err(*a0, *fd), ep = p_err(*a1, *fd);
        e.deriv = std::max(e.deriv, ed);
        e.deriv_uv = std::max(e.deriv_uv, eu);
        e.pixel = std::max(e.pixel, ep);
        EXPECT_LT(ed, 0.01) << "pixel " << i << "," << j << " h " << h;
        EXPECT_LT(eu, 0.01) << "pixel " << i << "," << j << " h " << h;
        // One pixel is not infinitesimal: towards grazing incidence (the top rows) the
        // projective map's curvature over one pixel reaches ≈ 7% here.
        EXPECT_LT(ep, 0.1) << "pixel " << i << "," << j << " h " << h;

        // The footprint: centre uv, covariance σ² J Jᵀ with J = [duv/dx duv/dy], exactly,
        // and against the covariance of the finite-difference Jacobian (given the
        // derivative's differentials, relative in the trace norm).
        for (double sigma : {0.35355339, 1.0}) {
          const Footprint fp = footprint_from_differentials(si.uv, si.diff, sigma);
          EXPECT_EQ(fp.centre.x, double(si.uv.x));
          EXPECT_EQ(fp.centre.y, double(si.uv.y));
          const glm::dvec2 jx(si.diff.duvdx), jy(si.diff.duvdy);
          const double s2 = sigma * sigma;
          const double cxx = s2 * (jx.x * jx.x + jy.x * jy.x), cyy = s2 * (jx.y * jx.y + jy.y * jy.y),
                       cxy = s2 * (jx.x * jx.y + jy.x * jy.y);
          EXPECT_NEAR(fp.covariance[0][0], cxx, 1e-6 * cxx);
          EXPECT_NEAR(fp.covariance[1][1], cyy, 1e-6 * cyy);
          EXPECT_NEAR(fp.covariance[0][1], cxy, 1e-6 * (cxx + cyy));
          EXPECT_NEAR(fp.covariance[1][0], cxy, 1e-6 * (cxx + cyy));

          SurfaceDifferentials deriv;
          deriv.duvdx = glm::vec2(a0->duvdx);
          deriv.duvdy = glm::vec2(a0->duvdy);
          const Footprint fd_fp = footprint_from_differentials(si.uv, deriv, sigma);
          const double fxx = s2 * (fd->duvdx.x * fd->duvdx.x + fd->duvdy.x * fd->duvdy.x);
          const double fyy = s2 * (fd->duvdx.y * fd->duvdx.y + fd->duvdy.y * fd->duvdy.y);
          const double fxy = s2 * (fd->duvdx.x * fd->duvdx.y + fd->duvdy.x * fd->duvdy.y);
          const double ef = (std::abs(fd_fp.covariance[0][0] - fxx) + std::abs(fd_fp.covariance[1][1] - fyy) +
                             2.0 * std::abs(fd_fp.covariance[0][1] - fxy)) / (fxx + fyy);
          e.footprint = std::max(e.footprint, ef);
          EXPECT_LT(ef, 0.02) << "pixel " << i << "," << j;
        }
      }
    }
  }
  EXPECT_GE(e.checked, 40);
  std::printf("[plate] %d checks: worst rel. error: derivative dp %.4f duv %.4f footprint %.4f; "
              "one-pixel vs derivative %.4f, vs traced one-pixel steps %.2g\n",
              e.checked, e.deriv, e.deriv_uv, e.footprint, e.pixel, e.step);
}

// ---- b) through a smooth mirror sphere -------------------------------------------------
// Camera at z = 5 looking at a unit sphere (poles turned to ±y, so the image centre sees the
// equator, not the pole's fan of triangles), 64×64 px at 30°: the sphere spans ≈ 24 px in
// radius. A big plane catches the rays leaving the sphere.
constexpr int kSphereRes = 64;
constexpr float kCentre = 32.0f;

std::string sphere_scene(const std::string& sphere_bsdf, const std::string& plane_to_world) {
  return scene_xml("<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/>"
                   "<transform name=\"to_world\"><rotate x=\"1\" angle=\"90\"/></transform>" +
                       sphere_bsdf +
                       "</shape>\n<shape type=\"rectangle\"><transform name=\"to_world\">" +
                       plane_to_world + "</transform><bsdf type=\"diffuse\"/></shape>\n",
                   "0, 0, 5", "0, 0, 0", kSphereRes, kSphereRes, 30.0, -1);
}

// Hits the sphere (mesh 0) `sphere_hits` times, scattering specularly each time, then the
// plane (mesh 1): the plane hit, with the differentials propagated by spawn_ray exactly as
// trace_path does. `transmission` picks the refracted lobe of a dielectric.
std::optional<SurfaceInteraction> trace_specular(const Scene& scene, RayDifferential rd,
                                                 bool transmission, int sphere_hits) {
  for (int k = 0; k < sphere_hits; ++k) {
    SurfaceInteraction si;
    if (!scene.intersect(rd, &si) || si.mesh_id != 0) return std::nullopt;
    const ShadingBsdf bsdf = scene.material_of(si.mesh_id).at(si);
    if (!bsdf.is_delta()) return std::nullopt;
    const std::optional<BsdfSample> bs = bsdf.sample(si.wo, transmission ? 0.99999f : 0.0f, {0.5f, 0.5f});
    if (!bs || !bs->is_delta || bs->is_transmission != transmission) return std::nullopt;
    EXPECT_TRUE(si.has_base) << "a caster mesh";
    if (!transmission) {  // the mirror direction about the caster's facet (slope_lobe.h)
      const glm::vec3 m = si.base.to_world(slope_to_normal(si.base_slope));
      EXPECT_LT(glm::length(reflect_dir(si.wo, m) - bs->wi), 1e-5f);
    }
    const glm::vec3 n = specular_normal(si.wo, bs->wi, bs->eta, si.ns);
    rd = spawn_ray(rd, si, n, bs->wi, true, bs->is_transmission, bs->eta, 0.1f);
    if (!rd.has_differentials) ADD_FAILURE() << "spawn_ray dropped the differentials";
  }
  SurfaceInteraction si;
  if (!scene.intersect(rd, &si) || si.mesh_id != 1) return std::nullopt;
  return si;
}

Errors check_specular(const Scene& scene, bool transmission, int sphere_hits, int max_offset_px,
                      double deriv_tol, double pixel_tol, double step_tol) {
  const PerspectiveCamera& cam = scene.camera();
  const Tracer trace = [&](const RayDifferential& rd) {
    return trace_specular(scene, rd, transmission, sphere_hits);
  };
  Errors e;
  for (int dy = -max_offset_px; dy <= max_offset_px; dy += 4) {
    for (int dx = -max_offset_px; dx <= max_offset_px; dx += 4) {
      if (dx * dx + dy * dy > max_offset_px * max_offset_px) continue;  // a disk, off the silhouette
      const glm::vec2 f(kCentre + float(dx) + 0.37f, kCentre + float(dy) + 0.61f);
      const auto a1 = analytic(cam, trace, f, 1.0f), a0 = analytic(cam, trace, f, kSmallStep);
      const auto steps = pixel_steps(cam, trace, f);
      if (!a1 || !a0 || !steps) {
        ADD_FAILURE() << "pixel offset " << dx << "," << dy << " (or a neighbour) missed the chain";
        continue;
      }
      const double es = p_err(*a1, *steps);
      e.step = std::max(e.step, es);
      EXPECT_LT(es, step_tol) << "offset " << dx << "," << dy;
      for (float h : {0.05f, 0.2f}) {
        const auto fd = finite_differences(cam, trace, f, h);
        if (!fd) {
          ADD_FAILURE() << "a neighbour of pixel offset " << dx << "," << dy << " missed the chain";
          continue;
        }
        ++e.checked;
        const double ed = p_err(*a0, *fd), ep = p_err(*a1, *fd);
        e.deriv = std::max(e.deriv, ed);
        e.pixel = std::max(e.pixel, ep);
        EXPECT_LT(ed, deriv_tol) << "offset " << dx << "," << dy << " h " << h << ": dpdx "
                                 << a0->dpdx.x << " " << a0->dpdx.y << " " << a0->dpdx.z << " vs "
                                 << fd->dpdx.x << " " << fd->dpdx.y << " " << fd->dpdx.z;
        EXPECT_LT(ep, pixel_tol) << "offset " << dx << "," << dy << " h " << h;
      }
    }
  }
  return e;
}

TEST(DifferentialsInScene, MirrorSphereReflectionMatchesFiniteDifferences) {
  // The plane at z = 10, behind the camera, facing the sphere. Offsets ≤ 12 px keep the
  // normals within ≈ 30° of the view axis. The dn/dx term dominates the reflected spread
  // (dwi ≈ 2 dn): without the normal's curvature the footprint would be many times smaller.
  const auto scene = load_with(
      sphere_scene("<bsdf type=\"conductor\"><string name=\"material\" value=\"none\"/></bsdf>",
                   "<scale value=\"40\"/><rotate y=\"1\" angle=\"180\"/><translate z=\"10\"/>"),
      256);
  // Derivative (differentials scaled to 1/16 px): within 3% (facets of the 256-band
  // sphere). One pixel: the reflected rays spread ≈ 0.07 rad per pixel and meet the
  // plane up to ≈ 55° off its normal, so the one-pixel differentials differ from the
  // derivative at second order, by up to ≈ tan 55° · 0.07 · 2 ≈ 20%, and from
  // the traced one-pixel steps by less; the test prints the worst errors.
  const Errors e = check_specular(*scene, false, 1, 12, 0.03, 0.25, 0.1);
  EXPECT_GE(e.checked, 50);
  std::printf("[mirror sphere] %d checks: worst rel. error: derivative dp %.4f; one-pixel vs "
              "derivative %.4f, vs traced one-pixel steps %.4f\n",
              e.checked, e.deriv, e.pixel, e.step);
}

// ---- c) through a glass sphere ------------------------------------------------------------
TEST(DifferentialsInScene, GlassSphereRefractionMatchesFiniteDifferences) {
  // Two refractions (in and out; the ball lens images the camera near z ≈ −2.1), then the
  // plane at z = −8 behind the sphere. Offsets ≤ 8 px stay well inside the lens (normals ≤ 20°).
  // eta is the sample's (η_t/η_i: 1.5 in, 1/1.5 out), as trace_path passes it; the test
  // prints the worst errors.
  const auto scene = load_with(
      sphere_scene("<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.5\"/>"
                   "<float name=\"ext_ior\" value=\"1\"/></bsdf>",
                   "<scale value=\"40\"/><translate z=\"-8\"/>"),
      256);
  const Errors e = check_specular(*scene, true, 2, 8, 0.03, 0.05, 0.06);
  EXPECT_GE(e.checked, 20);
  std::printf("[glass sphere] %d checks: worst rel. error: derivative dp %.4f; one-pixel vs "
              "derivative %.4f, vs traced one-pixel steps %.4f\n",
              e.checked, e.deriv, e.pixel, e.step);
}

// ---- d) a diffuse bounce ------------------------------------------------------------------
// The camera sees a diffuse floor (y = 0); from its hits, continuation rays in several
// directions reach a wall (z = −6). The widened differentials must give a footprint on the
// wall at least as large (in area) as the unwidened one (spread 0: the current footprint
// carried along parallel offset rays), and never a zero one, even from a zero incoming
// footprint. Two films: 32×32 (small incoming footprints) and 4×4 (footprints ≈ 1 unit).
std::string bounce_scene(int res) {
  return scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"20\"/>"
                   "<rotate x=\"1\" angle=\"-90\"/></transform><bsdf type=\"diffuse\"/></shape>\n"
                   "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"40\"/>"
                   "<translate z=\"-6\"/></transform><bsdf type=\"diffuse\"/></shape>\n",
                   "0, 2, 4", "0, 0, 0", res, res, 40.0, -1);
}

double world_area(const SurfaceDifferentials& d) { return glm::length(glm::cross(d.dpdx, d.dpdy)); }
double uv_area(const SurfaceDifferentials& d) { return std::abs(cross2(d.duvdx, d.duvdy)); }

TEST(DifferentialsInScene, DiffuseBounceWideningIsConservativeAndNeverZero) {
  int checked = 0;
  double min_ratio = 1e30, min_axis_ratio = 1e30;
  for (int res : {32, 4}) {
    const auto scene = load_with(bounce_scene(res), 64);
    const PerspectiveCamera& cam = scene->camera();
    for (int j = res * 18 / 32; j < res; j += std::max(1, res / 8)) {
      for (int i = 0; i < res; i += std::max(1, res / 6)) {
        const RayDifferential rd = cam.generate_ray({float(i) + 0.5f, float(j) + 0.5f});
        SurfaceInteraction si;
        ASSERT_TRUE(scene->intersect(rd, &si));
        if (si.mesh_id != 0) continue;  // the floor
        ASSERT_GT(world_area(si.diff), 0.0);
        const ShadingBsdf bsdf = scene->material_of(si.mesh_id).at(si);
        ASSERT_FALSE(bsdf.is_delta());
        for (float u : {0.1f, 0.35f, 0.6f, 0.85f}) {
          for (float v : {0.05f, 0.3f, 0.55f, 0.8f}) {
            const auto bs = bsdf.sample(si.wo, 0.5f, {u, v});
            if (!bs || bs->is_delta) continue;
            const RayDifferential widened = spawn_ray(rd, si, bsdf.frame.n, bs->wi, false, false, 1.0f, 0.1f);
            ASSERT_TRUE(widened.has_differentials);
            const RayDifferential plain = widen_differentials(widened.ray, si.p, si.diff, 0.0f);
            SurfaceInteraction a, b;
            if (!scene->intersect(widened, &a) || a.mesh_id != 1) continue;  // only the wall
            ASSERT_TRUE(scene->intersect(plain, &b));
            ASSERT_EQ(b.mesh_id, 1u);
            ++checked;
            const double wa = world_area(a.diff), wb = world_area(b.diff);
            EXPECT_GT(wa, 0.0);
            EXPECT_GT(uv_area(a.diff), 0.0);
            min_ratio = std::min(min_ratio, wa / wb);
            EXPECT_GE(wa, wb * (1.0 - 1e-4)) << "pixel " << i << "," << j << " wi " << bs->wi.x << " "
                                              << bs->wi.y << " " << bs->wi.z;
            // Per axis too: widen_differentials tilts each offset ray away from the main
            // ray along its own offset, so neither axis of the footprint can shrink.
            min_axis_ratio = std::min({min_axis_ratio, double(glm::length(a.diff.dpdx) / glm::length(b.diff.dpdx)),
                                       double(glm::length(a.diff.dpdy) / glm::length(b.diff.dpdy))});
            EXPECT_GE(glm::length(a.diff.dpdx), glm::length(b.diff.dpdx) * (1.0f - 1e-4f));
            EXPECT_GE(glm::length(a.diff.dpdy), glm::length(b.diff.dpdy) * (1.0f - 1e-4f));
            // From a zero footprint (no incoming spread), widening alone gives ≈ spread·t per
            // pixel step at the wall (t = distance, tan(0.1) ≈ 0.1; the projection on the wall only
            // lengthens it).
            SurfaceInteraction zero_si = si;
            zero_si.diff = SurfaceDifferentials{};
            const RayDifferential from_zero = spawn_ray(rd, zero_si, bsdf.frame.n, bs->wi, false, false, 1.0f, 0.1f);
            SurfaceInteraction c;
            ASSERT_TRUE(scene->intersect(from_zero, &c));
            ASSERT_EQ(c.mesh_id, 1u);
            const double t = glm::length(c.p - si.p);
            EXPECT_GT(glm::length(c.diff.dpdx), 0.099 * t);
            EXPECT_GT(glm::length(c.diff.dpdy), 0.099 * t);
            EXPECT_GT(world_area(c.diff), 0.0);
          }
        }
      }
    }
  }
  EXPECT_GE(checked, 60);
  std::printf("[diffuse bounce] %d checks: min widened/plain ratio: area %.4f, axis %.4f\n", checked,
              min_ratio, min_axis_ratio);
}

}  // namespace
}  // namespace glint::test
