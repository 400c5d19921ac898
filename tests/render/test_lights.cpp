// tests/render/test_lights.cpp — χ² of every non-delta light's sample_li against light_pdf_li,
// E[Li/pdf] against ∫ L dω, sample/pdf/Le consistency, delta lights' values and falloff,
// construction errors, LightSampler.
#include <glint/core/error.h>
#include <glint/core/rng.h>
#include <glint/render/light_extents.h>
#include <glint/render/lights.h>
#include <glint/render/shapes.h>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/estimate.h"
#include "support/random.h"
#include "support/scratch.h"

namespace glint {
namespace {

using test::dir_from;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using test::next2;

// (cos θ, φ) coordinates of directions around `axis`; dω = d cos θ dφ, so solid-angle
// pdfs are pdfs in these coordinates.
struct SphereCoords {
  Frame frame;
  explicit SphereCoords(glm::vec3 axis) : frame(Frame::from_normal(glm::normalize(axis))) {}
  glm::dvec2 to_coords(glm::vec3 w) const {
    const glm::dvec3 l(frame.to_local(w));
    double phi = std::atan2(l.y, l.x);
    if (phi < 0) phi += 2.0 * kPi;
    return {l.z / glm::length(l), phi};
  }
  glm::vec3 to_dir(glm::dvec2 c) const { return glm::normalize(frame.to_world(dir_from(c.x, c.y))); }
};

// Brute-force closest hit of the ray p + t w with a mesh (Möller–Trumbore, double).
struct MeshHit {
  double t;
  glm::vec3 p, n;  // point and unit geometric normal (winding)
};
std::optional<MeshHit> intersect(const TriangleMesh& m, glm::vec3 p, glm::vec3 w) {
  std::optional<MeshHit> best;
  const glm::dvec3 o(p), d(w);
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::dvec3 p0(m.positions[m.indices[3 * t]]), p1(m.positions[m.indices[3 * t + 1]]),
        p2(m.positions[m.indices[3 * t + 2]]);
    const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, q = glm::cross(d, e2);
    const double det = glm::dot(e1, q);
    if (std::abs(det) < 1e-14) continue;
    const glm::dvec3 s = o - p0;
    const double b1 = glm::dot(s, q) / det;
    if (b1 < 0 || b1 > 1) continue;
    const glm::dvec3 r = glm::cross(s, e1);
    const double b2 = glm::dot(d, r) / det;
    if (b2 < 0 || b1 + b2 > 1) continue;
    const double tt = glm::dot(e2, r) / det;
    if (tt <= 1e-9 || (best && tt >= best->t)) continue;
    best = MeshHit{tt, glm::vec3(o + tt * d), glm::vec3(glm::normalize(glm::cross(e1, e2)))};
  }
  return best;
}

// χ² of light_sample_li's directions against light_pdf_li (p_light/n_light from `hit`,
// the surface a BSDF ray along wi would find; infinite lights ignore them).
test::Chi2Result chi2_light(const Light& light, glm::vec3 p, const SphereCoords& sc,
                            test::Chi2Domain dom, size_t n, uint64_t seed,
                            const std::function<std::optional<MeshHit>(glm::vec3)>& hit,
                            test::Chi2Options opt) {
  Rng rng(seed, 77);
  const LightSampleContext ctx{p};
  return test::chi2_test(
      [&](size_t) {
        const auto s = light_sample_li(light, ctx, next2(rng));
        if (!s || !(s->pdf > 0.0f)) return glm::dvec2(kNaN, kNaN);
        return sc.to_coords(s->wi);
      },
      n,
      [&](glm::dvec2 c) {
        const glm::vec3 w = sc.to_dir(c);
        glm::vec3 pl(0.0f), nl(0.0f, 0.0f, 1.0f);
        if (hit) {
          const auto h = hit(w);
          if (!h) return 0.0;
          pl = h->p;
          nl = h->n;
        }
        return double(light_pdf_li(light, ctx, w, pl, nl));
      },
      dom, opt);
}

using Estimate3 = test::Estimate<glm::dvec3>;
// E[Li/pdf] over n samples (failed samples count 0).
Estimate3 estimate_integral(const Light& light, glm::vec3 p, int n, uint64_t seed) {
  Rng rng(seed, 5);
  test::MeanEstimator<glm::dvec3> acc;
  for (int i = 0; i < n; ++i) {
    const auto s = light_sample_li(light, {p}, next2(rng));
    if (!s || !(s->pdf > 0.0f)) {
      acc.add(glm::dvec3(0.0));
      continue;
    }
    acc.add(glm::dvec3(s->Li) / double(s->pdf));
  }
  return acc.estimate();
}
void expect_estimate(const Estimate3& e, glm::dvec3 ref, double rel_tol, const char* what) {
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(e.mean[c], ref[c], 4.0 * e.stderr_[c] + rel_tol * std::abs(ref[c]))
        << what << " channel " << c << " ±" << e.stderr_[c];
}

// Solid angle of a triangle seen from the origin (Van Oosterom & Strackee 1983).
double triangle_solid_angle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  const double num = std::abs(glm::dot(a, glm::cross(b, c)));
  const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
  return 2.0 * std::atan2(num, den);
}

// ---- fixtures ----------------------------------------------------------------------------

const glm::vec3 kQuadP(0.3f, -0.2f, 0.0f);
glm::mat4 quad_to_world() {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(0.2f, 0.1f, 2.0f));
  m = glm::rotate(m, kPiF + 0.4f, glm::vec3(1.0f, 0.0f, 0.0f));
  return glm::scale(m, glm::vec3(0.8f, 0.5f, 1.0f));
}

const glm::vec3 kSphereCentre(0.5f, -0.3f, 3.0f);
constexpr float kSphereRadius = 1.0f;
// The analytic sphere light (cone sampling from outside) of the mesh make_sphere(kSphereCentre,
// kSphereRadius, ..., 16) as mesh 3, radiance 1.5.
AreaLight outer_sphere_light(const TriangleMesh& mesh) {
  AreaLight al = make_area_light(&mesh, 3, glm::vec3(1.5f));
  al.sphere = true;
  al.sphere_centre = kSphereCentre;
  al.sphere_radius = kSphereRadius;
  return al;
}

Image test_envmap_image() {
  Image img;
  img.width = 32;
  img.height = 16;
  img.channels = 4;  // alpha dropped by make_envmap_light
  img.pixels.assign(size_t(img.width * img.height * img.channels), 0.0f);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      glm::vec3 c(0.0f);
      if (y < 12) c = 0.05f * glm::vec3(1.0f, 0.8f, 0.6f);  // rows 12.. black
      const float r2 = float(sqr(x - 22) + sqr(y - 5));
      if (r2 < 16.0f)  // a compact bright spot
        c += 80.0f * std::exp(-r2 / (2.0f * 1.2f * 1.2f)) * glm::vec3(1.0f, 0.9f, 0.7f);
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = c[k];
      img.at(x, y, 3) = 1.0f;
    }
  img.at(0, 8, 0) = 30.0f;  // on the u seam
  return img;
}
glm::mat4 envmap_to_world() {
  return glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1.0f, 2.0f, 0.5f)));
}

// ---- χ²: non-delta lights ----------------------------------------------------------------

constexpr int kChi2Tests = 5;

TEST(LightsChi2, QuadAreaLight) {
  const TriangleMesh mesh = make_rectangle(quad_to_world());
  const Light light = make_area_light(&mesh, 0, glm::vec3(2.0f));
  glm::vec3 centre(0.0f);
  for (glm::vec3 v : mesh.positions) centre += v / float(mesh.positions.size());
  const SphereCoords sc(centre - kQuadP);
  double cmin = 1.0;
  for (glm::vec3 v : mesh.positions) cmin = std::min(cmin, sc.to_coords(glm::normalize(v - kQuadP)).x);
  test::Chi2Domain dom{{cmin - 0.005, 0.0}, {1.0, 2.0 * kPi}, 30, 30};
  test::Chi2Options opt;
  opt.test_count = kChi2Tests;
  opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
  opt.simpson_tolerance = 1e-5;
  opt.simpson_max_depth = 10;
  auto r = chi2_light(light, kQuadP, sc, dom, 200000, 1,
                      [&](glm::vec3 w) { return intersect(mesh, kQuadP, w); }, opt);
  EXPECT_TRUE(r.passed) << r.report;
  std::printf("chi2 p=%.4f pdf_integral=%.5f\n", r.p_value, r.pdf_integral);
  EXPECT_NEAR(r.pdf_integral, 1.0, 2e-3);
}

TEST(LightsChi2, SphereLightFromOutsideCone) {
  const TriangleMesh mesh = make_sphere(kSphereCentre, kSphereRadius, glm::mat4(1.0f), 16);
  const Light light = outer_sphere_light(mesh);
  const glm::vec3 p(0.0f);
  const SphereCoords sc(kSphereCentre - p);
  const double dc = glm::length(glm::dvec3(kSphereCentre));
  const double cos_max = std::sqrt(1.0 - sqr(kSphereRadius / dc));
  test::Chi2Domain dom{{cos_max - 0.002, 0.0}, {1.0, 2.0 * kPi}, 30, 30};
  test::Chi2Options opt;
  opt.test_count = kChi2Tests;
  opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
  opt.simpson_tolerance = 1e-6;
  auto r = chi2_light(light, p, sc, dom, 200000, 2, nullptr, opt);
  EXPECT_TRUE(r.passed) << r.report;
  std::printf("chi2 p=%.4f pdf_integral=%.5f\n", r.p_value, r.pdf_integral);
  EXPECT_NEAR(r.pdf_integral, 1.0, 2e-3);
}

TEST(LightsChi2, SphereLightFromInsideArea) {
  // Inward-emitting sphere (flipped normals) lit from an off-centre inside point.
  const TriangleMesh mesh = make_sphere(glm::vec3(0.0f), 1.0f, glm::mat4(1.0f), 6, true);
  AreaLight al = make_area_light(&mesh, 1, glm::vec3(0.7f));
  al.sphere = true;
  al.sphere_radius = 1.0f;
  al.sphere_outward = false;
  const Light light = al;
  const glm::vec3 p(0.3f, 0.2f, -0.1f);
  const SphereCoords sc(glm::vec3(0.0f, 0.0f, 1.0f));
  test::Chi2Domain dom{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 30, 30};
  test::Chi2Options opt;
  opt.test_count = kChi2Tests;
  opt.resolution = 12;  // the pdf jumps (mildly) across triangle edges
  auto r = chi2_light(light, p, sc, dom, 200000, 3,
                      [&](glm::vec3 w) { return intersect(mesh, p, w); }, opt);
  EXPECT_TRUE(r.passed) << r.report;
  std::printf("chi2 p=%.4f pdf_integral=%.5f\n", r.p_value, r.pdf_integral);
  EXPECT_NEAR(r.pdf_integral, 1.0, 5e-3);
}

TEST(LightsChi2, ConstantLight) {
  const Light light = ConstantLight{glm::vec3(0.5f)};
  const SphereCoords sc(glm::vec3(0.2f, 0.1f, 1.0f));
  test::Chi2Domain dom{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 30, 30};
  test::Chi2Options opt;
  opt.test_count = kChi2Tests;
  auto r = chi2_light(light, glm::vec3(1.0f), sc, dom, 150000, 4, nullptr, opt);
  EXPECT_TRUE(r.passed) << r.report;
}

TEST(LightsChi2, EnvmapLight) {
  const Light light = make_envmap_light(test_envmap_image(), envmap_to_world(), 2.0f, "test");
  const SphereCoords sc(glm::vec3(0.0f, 0.0f, 1.0f));
  test::Chi2Domain dom{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40};
  test::Chi2Options opt;
  opt.test_count = kChi2Tests;
  opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
  opt.simpson_tolerance = 1e-5;
  opt.simpson_max_depth = 10;
  auto r = chi2_light(light, glm::vec3(0.0f), sc, dom, 300000, 5, nullptr, opt);
  EXPECT_TRUE(r.passed) << r.report;
  std::printf("chi2 p=%.4f pdf_integral=%.5f\n", r.p_value, r.pdf_integral);
  EXPECT_NEAR(r.pdf_integral, 1.0, 2e-3);
}

// ---- E[Li / pdf] = ∫ L dω ----------------------------------------------------------------

TEST(LightsIntegral, QuadSolidAngle) {
  const TriangleMesh mesh = make_rectangle(quad_to_world());
  const glm::vec3 L(2.0f, 1.0f, 0.5f);
  const Light light = make_area_light(&mesh, 0, L);
  double omega = 0.0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    omega += triangle_solid_angle(glm::dvec3(mesh.positions[mesh.indices[3 * t]] - kQuadP),
                                  glm::dvec3(mesh.positions[mesh.indices[3 * t + 1]] - kQuadP),
                                  glm::dvec3(mesh.positions[mesh.indices[3 * t + 2]] - kQuadP));
  expect_estimate(estimate_integral(light, kQuadP, 200000, 11), omega * glm::dvec3(L), 1e-4,
                  "quad");
  // From behind the quad nothing is sampled.
  const glm::vec3 behind(0.2f, 1.5f, 3.5f);
  Rng rng(1, 2);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(light_sample_li(light, {behind}, next2(rng)));
}

TEST(LightsIntegral, SphereCone) {
  const TriangleMesh mesh = make_sphere(kSphereCentre, kSphereRadius, glm::mat4(1.0f), 16);
  const Light light = outer_sphere_light(mesh);
  const glm::vec3 p(0.0f);
  const double dc = glm::length(glm::dvec3(kSphereCentre));
  const double one_minus_cos = 1.0 - std::sqrt(1.0 - sqr(kSphereRadius / dc));
  const Estimate3 e = estimate_integral(light, p, 20000, 12);
  expect_estimate(e, 2.0 * kPi * one_minus_cos * glm::dvec3(1.5), 1e-4, "sphere cone");
  // Samples: on the analytic sphere, first-hit visibility, consistent pdf; the tessellated
  // sphere (inside the analytic one) is hit by almost every sampled direction.
  Rng rng(4, 4);
  int hits = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const auto s = light_sample_li(light, {p}, next2(rng));
    ASSERT_TRUE(s);
    EXPECT_EQ(s->first_hit_mesh, 3u);
    EXPECT_FALSE(s->is_delta);
    EXPECT_NEAR(glm::length(s->wi), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(p + s->wi * s->dist - kSphereCentre), kSphereRadius, 1e-4f);
    const auto h = intersect(mesh, p, s->wi);
    if (h) {
      ++hits;
      EXPECT_GE(h->t, s->dist - 1e-4);
      EXPECT_GT(glm::dot(h->n, -s->wi), 0.0f);  // outer (front) side
      EXPECT_EQ(light_pdf_li(light, {p}, s->wi, h->p, h->n), s->pdf);
    }
  }
  EXPECT_GT(hits, 0.95 * n);
  // An inward-emitting sphere is dark from outside.
  AreaLight inward = std::get<AreaLight>(light);
  inward.sphere_outward = false;
  EXPECT_FALSE(light_sample_li(Light(inward), {p}, {0.3f, 0.3f}));
  EXPECT_EQ(light_pdf_li(Light(inward), {p}, glm::normalize(kSphereCentre), {}, {}), 0.0f);
}

TEST(LightsIntegral, SphereInsideArea) {
  const TriangleMesh mesh = make_sphere(glm::vec3(0.0f), 1.0f, glm::mat4(1.0f), 6, true);
  AreaLight al = make_area_light(&mesh, 1, glm::vec3(0.7f, 0.2f, 0.1f));
  al.sphere = true;
  al.sphere_radius = 1.0f;
  al.sphere_outward = false;
  const Light light = al;
  const glm::vec3 p(0.3f, 0.2f, -0.1f);
  // A closed surface seen from inside covers every direction once: 4π L.
  expect_estimate(estimate_integral(light, p, 100000, 13), 4.0 * kPi * glm::dvec3(al.radiance),
                  1e-4, "sphere inside");
  Rng rng(6, 6);
  for (int i = 0; i < 2000; ++i) {
    const auto s = light_sample_li(light, {p}, next2(rng));
    ASSERT_TRUE(s);
    EXPECT_EQ(s->first_hit_mesh, Hit::kInvalidId);
    const auto h = intersect(mesh, p, s->wi);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, s->dist, 1e-4);
    EXPECT_NEAR(light_pdf_li(light, {p}, s->wi, h->p, h->n), s->pdf, 1e-4f * s->pdf);
    EXPECT_EQ(area_light_L(al, h->n, -s->wi), al.radiance);
  }
  // Outward normals seen from inside: back faces only.
  const TriangleMesh out_mesh = make_sphere(glm::vec3(0.0f), 1.0f, glm::mat4(1.0f), 6);
  AreaLight out = make_area_light(&out_mesh, 1, glm::vec3(1.0f));
  out.sphere = true;
  out.sphere_radius = 1.0f;
  for (int i = 0; i < 200; ++i) EXPECT_FALSE(light_sample_li(Light(out), {p}, next2(rng)));
}

TEST(LightsIntegral, ConstantAndEnvmap) {
  const glm::vec3 L(0.5f, 1.0f, 2.0f);
  const Estimate3 ec = estimate_integral(ConstantLight{L}, glm::vec3(3.0f), 10000, 14);
  expect_estimate(ec, 4.0 * kPi * glm::dvec3(L), 1e-6, "constant");
  EXPECT_EQ(light_Le(ConstantLight{L}, glm::vec3(0, 1, 0)), L);

  const Light env = make_envmap_light(test_envmap_image(), envmap_to_world(), 2.0f, "test");
  // Reference ∫ Le dω by the midpoint rule in light-space (u, v): dω = 2π² sin θ du dv.
  const glm::mat3 R(envmap_to_world());
  const int nu = 1024, nv = 512;
  glm::dvec3 ref(0.0);
  for (int j = 0; j < nv; ++j) {
    const double theta = kPi * (j + 0.5) / nv;
    for (int i = 0; i < nu; ++i) {
      const double phi = 2.0 * kPi * (i + 0.5) / nu;
      const glm::vec3 d(glm::dvec3(std::sin(phi) * std::sin(theta), std::cos(theta),
                                   -std::cos(phi) * std::sin(theta)));
      ref += glm::dvec3(light_Le(env, R * d)) * std::sin(theta);
    }
  }
  ref *= 2.0 * kPi * kPi / (double(nu) * nv);
  const Estimate3 ee = estimate_integral(env, glm::vec3(0.0f), 400000, 15);
  expect_estimate(ee, ref, 2e-3, "envmap");
  // Σ pixel × pixel solid angle (what light_power uses) is close to the bilinear integral.
  const Image img = std::get<EnvmapLight>(env).image;
  double pix = 0.0;
  for (int y = 0; y < img.height; ++y) {
    const double sa = 2.0 * kPi / img.width *
                      (std::cos(kPi * y / img.height) - std::cos(kPi * (y + 1) / img.height));
    for (int x = 0; x < img.width; ++x)
      pix += sa * luminance({img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)});
  }
  const double lum_ref = 0.212671 * ref.x + 0.715160 * ref.y + 0.072169 * ref.z;
  EXPECT_NEAR(pix, lum_ref, 0.05 * lum_ref);
  EXPECT_NEAR(light_power(env, {glm::vec3(0.0f), 2.0f}), 4.0 * kPi * pix, 1e-4 * 4.0 * kPi * pix);
}

// ---- envmap details ----------------------------------------------------------------------

TEST(LightsEnvmap, ConventionAndConsistency) {
  const Image src = test_envmap_image();
  const glm::mat4 M = envmap_to_world();
  const Light env = make_envmap_light(src, M, 2.0f, "test");
  const auto& el = std::get<EnvmapLight>(env);
  EXPECT_EQ(el.image.channels, 3);
  EXPECT_TRUE(light_is_infinite(env));
  const glm::mat3 R(M);
  // Pixel centres: Le = pixel × scale (bilinear weights 1 there), Mitsuba's direction map.
  for (auto [x, y] : {std::pair{22, 5}, std::pair{3, 2}, std::pair{0, 8}, std::pair{31, 15}}) {
    const double u = (x + 0.5) / src.width, v = (y + 0.5) / src.height;
    const double phi = 2.0 * kPi * u, theta = kPi * v;
    const glm::vec3 d(glm::dvec3(std::sin(phi) * std::sin(theta), std::cos(theta),
                                 -std::cos(phi) * std::sin(theta)));
    const glm::vec3 le = light_Le(env, R * d);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(le[c], 2.0f * src.at(x, y, c), 1e-3f * (1.0f + 2.0f * src.at(x, y, c)))
          << x << "," << y;
  }
  // Wrap in u: halfway between the last column and the first, at row 8.
  {
    const double phi = 0.0, theta = kPi * 8.5 / src.height;
    const glm::vec3 d(glm::dvec3(std::sin(phi) * std::sin(theta), std::cos(theta),
                                 -std::cos(phi) * std::sin(theta)));
    EXPECT_NEAR(light_Le(env, R * d).x, 0.5f * 2.0f * (src.at(0, 8, 0) + src.at(31, 8, 0)), 1e-3f);
  }
  // Samples: Li = Le(wi) and pdf = pdf_li(wi) exactly; black regions stay sampleable.
  Rng rng(8, 9);
  for (int i = 0; i < 5000; ++i) {
    const auto s = light_sample_li(env, {glm::vec3(1.0f)}, next2(rng));
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->is_delta);
    EXPECT_TRUE(std::isinf(s->dist));
    EXPECT_NEAR(glm::length(s->wi), 1.0f, 1e-5f);
    EXPECT_EQ(s->Li, light_Le(env, s->wi));
    EXPECT_EQ(s->pdf, light_pdf_li(env, {glm::vec3(1.0f)}, s->wi, {}, {}));
  }
  const glm::vec3 black_dir = R * glm::vec3(0.3f, -0.95f, 0.1f) / glm::length(glm::vec3(0.3f, -0.95f, 0.1f));
  EXPECT_EQ(light_Le(env, black_dir), glm::vec3(0.0f));
  EXPECT_GT(light_pdf_li(env, {}, black_dir, {}, {}), 0.0f);
  // Uniform scale in to_world is accepted and removed.
  const Light scaled = make_envmap_light(src, glm::scale(M, glm::vec3(3.0f)), 2.0f, "s");
  EXPECT_NEAR(light_Le(scaled, black_dir).x, light_Le(env, black_dir).x, 1e-6f);
  EXPECT_NEAR(light_pdf_li(scaled, {}, glm::normalize(R * glm::vec3(1, 0, 0)), {}, {}),
              light_pdf_li(env, {}, glm::normalize(R * glm::vec3(1, 0, 0)), {}, {}), 1e-3f);
}

// ---- delta lights ------------------------------------------------------------------------

TEST(LightsDelta, PointLight) {
  const Light light = PointLight{glm::vec3(1.0f, 2.0f, 2.0f), glm::vec3(1.0f, 2.0f, 3.0f)};
  const auto s = light_sample_li(light, {glm::vec3(1.0f, 2.0f, -1.0f)}, {0.3f, 0.7f});
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->is_delta);
  EXPECT_EQ(s->pdf, 1.0f);
  EXPECT_NEAR(s->dist, 3.0f, 1e-6f);
  EXPECT_NEAR(glm::distance(s->wi, glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(s->Li[c], float(c + 1) / 9.0f, 1e-6f);
  EXPECT_EQ(light_pdf_li(light, {}, s->wi, {}, {}), 0.0f);
  EXPECT_EQ(light_Le(light, s->wi), glm::vec3(0.0f));
  EXPECT_FALSE(light_is_infinite(light));
  EXPECT_NEAR(light_power(light, {}), 4.0 * kPi * luminance({1, 2, 3}), 1e-4);
  // At the light's position: nothing.
  EXPECT_FALSE(light_sample_li(light, {glm::vec3(1.0f, 2.0f, 2.0f)}, {0.5f, 0.5f}));
}

TEST(LightsDelta, SpotFalloff) {
  SpotLight spot;
  spot.position = glm::vec3(0.0f, 0.0f, 1.0f);
  spot.frame = Frame::from_normal(glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f)));
  spot.intensity = glm::vec3(4.0f, 2.0f, 1.0f);
  spot.cutoff_angle = float(30.0 * kPi / 180.0);
  spot.beam_width = float(20.0 * kPi / 180.0);
  // Mitsuba 3's linear falloff in θ.
  auto deg = [](double d) { return float(std::cos(d * kPi / 180.0)); };
  EXPECT_EQ(spot.falloff(1.0f), 1.0f);
  EXPECT_EQ(spot.falloff(deg(19.0)), 1.0f);
  EXPECT_NEAR(spot.falloff(deg(25.0)), 0.5f, 1e-4f);
  EXPECT_NEAR(spot.falloff(deg(22.0)), 0.8f, 1e-4f);
  EXPECT_NEAR(spot.falloff(deg(29.0)), 0.1f, 1e-4f);
  EXPECT_EQ(spot.falloff(deg(31.0)), 0.0f);
  EXPECT_EQ(spot.falloff(-1.0f), 0.0f);
  const Light light = spot;
  const float d = 3.0f;
  // Points at angle θ from the axis, distance d, rotating about the axis by ψ.
  const Frame& f = spot.frame;
  auto at_angle = [&](double theta_deg, double psi) {
    const double t = theta_deg * kPi / 180.0;
    const glm::vec3 local(glm::dvec3(std::sin(t) * std::cos(psi), std::sin(t) * std::sin(psi), std::cos(t)));
    return spot.position + d * f.to_world(local);
  };
  for (double psi : {0.0, 1.0, 4.0}) {
    const auto inside = light_sample_li(light, {at_angle(10.0, psi)}, {0.1f, 0.2f});
    ASSERT_TRUE(inside);
    EXPECT_TRUE(inside->is_delta);
    EXPECT_EQ(inside->pdf, 1.0f);
    EXPECT_NEAR(inside->dist, d, 1e-5f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(inside->Li[c], spot.intensity[c] / (d * d), 1e-5f);
    const auto ramp = light_sample_li(light, {at_angle(25.0, psi)}, {0.1f, 0.2f});
    ASSERT_TRUE(ramp);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(ramp->Li[c], 0.5f * spot.intensity[c] / (d * d), 1e-4f);
    EXPECT_FALSE(light_sample_li(light, {at_angle(35.0, psi)}, {0.1f, 0.2f}));
    EXPECT_FALSE(light_sample_li(light, {at_angle(150.0, psi)}, {0.1f, 0.2f}));
  }
  EXPECT_EQ(light_pdf_li(light, {}, glm::vec3(0, 0, 1), {}, {}), 0.0f);
  EXPECT_NEAR(light_power(light, {}),
              2.0 * kPi * (1.0 - std::cos(25.0 * kPi / 180.0)) * luminance(spot.intensity), 1e-4);
  // beam_width = cutoff_angle: a hard edge, no division by zero.
  SpotLight hard = spot;
  hard.beam_width = hard.cutoff_angle;
  EXPECT_EQ(hard.falloff(deg(29.9)), 1.0f);
  EXPECT_EQ(hard.falloff(deg(30.1)), 0.0f);
}

TEST(LightsDelta, DirectionalLight) {
  const Light light = DirectionalLight{glm::normalize(glm::vec3(1.0f, 0.0f, -1.0f)), glm::vec3(3.0f)};
  const auto s = light_sample_li(light, {glm::vec3(5.0f)}, {0.5f, 0.5f});
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->is_delta);
  EXPECT_EQ(s->pdf, 1.0f);
  EXPECT_TRUE(std::isinf(s->dist));
  EXPECT_NEAR(glm::distance(s->wi, glm::normalize(glm::vec3(-1.0f, 0.0f, 1.0f))), 0.0f, 1e-6f);
  EXPECT_EQ(s->Li, glm::vec3(3.0f));
  EXPECT_EQ(light_pdf_li(light, {}, s->wi, {}, {}), 0.0f);
  EXPECT_FALSE(light_is_infinite(light));
  EXPECT_NEAR(light_power(light, {glm::vec3(0.0f), 2.0f}), kPi * 4.0 * 3.0, 1e-3);
}

// ---- area light details ------------------------------------------------------------------

TEST(LightsArea, SamplePdfAndEmission) {
  const TriangleMesh mesh = make_rectangle(quad_to_world());
  const AreaLight al = make_area_light(&mesh, 0, glm::vec3(2.0f));
  EXPECT_NEAR(al.total_area, 4.0f * 0.8f * 0.5f, 1e-5f);
  EXPECT_NEAR(light_power(Light(al), {}), kPi * 2.0 * al.total_area, 1e-4);
  const Light light = al;
  Rng rng(2, 3);
  for (int i = 0; i < 2000; ++i) {
    const auto s = light_sample_li(light, {kQuadP}, next2(rng));
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->is_delta);
    EXPECT_EQ(s->first_hit_mesh, Hit::kInvalidId);
    const auto h = intersect(mesh, kQuadP, s->wi);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, s->dist, 1e-4);
    const float pdf = light_pdf_li(light, {kQuadP}, s->wi, h->p, h->n);
    EXPECT_NEAR(pdf, s->pdf, 1e-4f * s->pdf);
    EXPECT_EQ(area_light_L(al, h->n, -s->wi), glm::vec3(2.0f));
    EXPECT_EQ(area_light_L(al, h->n, s->wi), glm::vec3(0.0f));
    // The back side has zero density.
    EXPECT_EQ(light_pdf_li(light, {kQuadP}, s->wi, h->p, -h->n), 0.0f);
  }
}

// ---- errors ------------------------------------------------------------------------------

using test::error_of;

TEST(LightsErrors, MakeEnvmapLight) {
  const glm::mat4 I(1.0f);
  Image two = test_envmap_image();
  two.channels = 2;
  two.pixels.resize(size_t(two.width * two.height * 2));
  EXPECT_NE(error_of([&] { make_envmap_light(two, I, 1.0f, "sky.exr"); }).find("sky.exr"),
            std::string::npos);
  Image nan = test_envmap_image();
  nan.at(3, 4, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error_of([&] { make_envmap_light(nan, I, 1.0f, "nan.exr"); }).find("nan.exr"),
            std::string::npos);
  Image inf = test_envmap_image();
  inf.at(3, 4, 0) = std::numeric_limits<float>::infinity();
  EXPECT_NE(error_of([&] { make_envmap_light(inf, I, 1.0f, "inf.exr"); }).find("inf.exr"),
            std::string::npos);
  Image neg = test_envmap_image();
  neg.at(5, 5, 2) = -0.1f;
  EXPECT_NE(error_of([&] { make_envmap_light(neg, I, 1.0f, "neg.exr"); }).find("neg.exr"),
            std::string::npos);
  Image zero = test_envmap_image();
  for (int y = 0; y < zero.height; ++y)
    for (int x = 0; x < zero.width; ++x)
      for (int c = 0; c < 3; ++c) zero.at(x, y, c) = 0.0f;  // alpha 1 does not count
  EXPECT_NE(error_of([&] { make_envmap_light(zero, I, 1.0f, "black.exr"); }).find("black.exr"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_envmap_light(Image{}, I, 1.0f, "empty"); }).find("empty"),
            std::string::npos);
  const Image ok = test_envmap_image();
  EXPECT_NE(error_of([&] { make_envmap_light(ok, I, 0.0f, "s0"); }).find("s0"), std::string::npos);
  EXPECT_NE(error_of([&] {
              make_envmap_light(ok, glm::scale(I, glm::vec3(1.0f, 2.0f, 1.0f)), 1.0f, "shear");
            }).find("shear"),
            std::string::npos);
  EXPECT_NO_THROW(make_envmap_light(ok, I, 1.0f, "ok"));
}

TEST(LightsErrors, MakeAreaLight) {
  EXPECT_THROW(make_area_light(nullptr, 0, glm::vec3(1.0f)), Error);
  TriangleMesh degenerate;
  degenerate.name = "line.obj";
  degenerate.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  degenerate.indices = {0, 1, 2, 2, 1, 0};
  EXPECT_NE(error_of([&] { make_area_light(&degenerate, 0, glm::vec3(1.0f)); }).find("line.obj"),
            std::string::npos);
  TriangleMesh empty;
  empty.name = "empty.ply";
  EXPECT_THROW(make_area_light(&empty, 0, glm::vec3(1.0f)), Error);
  TriangleMesh bad_index = make_rectangle();
  bad_index.indices[4] = 17;
  EXPECT_THROW(make_area_light(&bad_index, 0, glm::vec3(1.0f)), Error);
  const TriangleMesh quad = make_rectangle();
  EXPECT_THROW(make_area_light(&quad, 0, glm::vec3(-1.0f, 1.0f, 1.0f)), Error);
  // A zero-area triangle among good ones is fine and never sampled.
  TriangleMesh mixed = make_rectangle();
  mixed.positions.push_back({5, 5, 5});
  mixed.indices.insert(mixed.indices.end(), {4, 4, 4});
  const AreaLight al = make_area_light(&mixed, 0, glm::vec3(1.0f));
  EXPECT_NEAR(al.total_area, 4.0f, 1e-5f);
  EXPECT_EQ(al.triangle_areas.pmf(2), 0.0f);
}

// ---- LightSampler ------------------------------------------------------------------------

TEST(LightsSampler, PmfProportionalToPower) {
  const TriangleMesh quad = make_rectangle();  // area 4
  const SceneSphere scene{glm::vec3(0.0f), 2.0f};
  const std::vector<Light> lights = {
      PointLight{glm::vec3(0.0f), glm::vec3(1.0f)},                 // 4π
      make_area_light(&quad, 0, glm::vec3(1.0f)),                   // π · 4
      DirectionalLight{glm::vec3(0, 0, -1), glm::vec3(0.5f)},       // π r² · 0.5 = 2π
      ConstantLight{glm::vec3(0.0f)},                               // 0
      ConstantLight{glm::vec3(0.25f)},                              // π r² · 4π · 0.25 = 4π²
  };
  const std::vector<double> power = {4.0 * kPi, 4.0 * kPi, 2.0 * kPi, 0.0, 4.0 * kPi * kPi};
  double total = 0.0;
  for (size_t i = 0; i < lights.size(); ++i) {
    EXPECT_NEAR(light_power(lights[i], scene), power[i], 1e-4 * (1.0 + power[i])) << i;
    total += power[i];
  }
  const LightSampler sampler(lights, scene);
  ASSERT_FALSE(sampler.empty());
  double sum = 0.0;
  for (size_t i = 0; i < lights.size(); ++i) {
    EXPECT_NEAR(sampler.pmf(i), power[i] / total, 1e-6) << i;
    sum += sampler.pmf(i);
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  Rng rng(9, 9);
  std::vector<int> counts(lights.size(), 0);
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    float pmf = 0.0f;
    const size_t k = sampler.sample(rng.next_float(), &pmf);
    ASSERT_LT(k, lights.size());
    EXPECT_EQ(pmf, sampler.pmf(k));
    ++counts[k];
  }
  EXPECT_EQ(counts[3], 0);
  for (size_t i = 0; i < lights.size(); ++i) {
    const double p = power[i] / total;
    EXPECT_NEAR(counts[i], n * p, 5.0 * std::sqrt(n * p * (1 - p)) + 1) << i;
  }
  // No power anywhere: uniform; no lights: empty.
  const LightSampler dark({ConstantLight{glm::vec3(0.0f)}, ConstantLight{glm::vec3(0.0f)}}, scene);
  EXPECT_NEAR(dark.pmf(0), 0.5f, 1e-6f);
  EXPECT_NEAR(dark.pmf(1), 0.5f, 1e-6f);
  const LightSampler none({}, scene);
  EXPECT_TRUE(none.empty());
}

// ---- Light extents (light_extents.h) -------------------------------------------------------
// A sphere light's solid angle is its cone's, 2π(1 − cos θ) with sin θ = r/d; a rectangle is
// bounded by the sphere around its box; delta lights count as such, environment maps and
// constant environments do not.
TEST(LightExtents, SolidAnglesAndKinds) {
  const TriangleMesh sphere_mesh = make_sphere(kSphereCentre, kSphereRadius, glm::mat4(1.0f), 16);
  const AreaLight sphere = outer_sphere_light(sphere_mesh);
  const TriangleMesh quad = make_rectangle(quad_to_world());
  std::vector<Light> lights{Light(sphere), Light(ConstantLight{})};
  const LightExtents e = LightExtents::of(lights);
  EXPECT_FALSE(e.has_delta);
  ASSERT_EQ(e.finite.size(), 1u);
  const glm::vec3 p(0.0f);
  const double d = glm::length(kSphereCentre - p), s = kSphereRadius / d;
  EXPECT_NEAR(e.min_solid_angle(p), 2.0 * kPi * (1.0 - std::sqrt(1.0 - s * s)), 1e-6);
  EXPECT_DOUBLE_EQ(e.min_solid_angle(kSphereCentre), 4.0 * kPi);
  lights.push_back(Light(make_area_light(&quad, 0, glm::vec3(2.0f))));
  const LightExtents with_quad = LightExtents::of(lights);
  ASSERT_EQ(with_quad.finite.size(), 2u);
  EXPECT_LE(with_quad.min_solid_angle(p), e.min_solid_angle(p));
  lights.push_back(Light(EnvmapLight{}));
  EXPECT_FALSE(LightExtents::of(lights).has_delta) << "an environment map is not a delta light";
  lights.push_back(Light(PointLight{}));
  EXPECT_TRUE(LightExtents::of(lights).has_delta);
  EXPECT_EQ(LightExtents::of({Light(ConstantLight{})}).min_solid_angle(p), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace glint
