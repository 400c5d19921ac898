// tests/snee/test_specular_triangle.cpp — one caster triangle between a receiver and a light
// (snee/specular_triangle.h): the smooth value against the closed forms of a flat mirror and
// a flat water surface (closed forms, paper §3.8), the rough estimate against quadrature of
// the exact lobe, the sampler's unbiasedness and χ², the configurations without a half
// vector, and the subdivision of §4.6.
#include <glint/core/rng.h>
#include <glint/ndf/slope.h>
#include <glint/render/fresnel.h>
#include <glint/snee/specular_triangle.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "support/caster_reference.h"
#include "support/chi2.h"
#include "support/estimate.h"
#include "support/flat_interface.h"
#include "support/rel_err.h"

namespace glint {
namespace {

constexpr float kWater = 1.33f;

// A triangle in the plane z = 0 (base frame: the world axes), with corner slopes.
CasterTriangle flat_triangle(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 s0 = {},
                             glm::vec2 s1 = {}, glm::vec2 s2 = {}) {
  CasterTriangle t;
  t.p[0] = p0;
  t.p[1] = p1;
  t.p[2] = p2;
  t.slope[0] = s0;
  t.slope[1] = s1;
  t.slope[2] = s2;
  return t;
}

// A small triangle (about 0.1 across) centred at c, its corner slopes spread over ±0.03.
CasterTriangle small_triangle(glm::vec3 c) {
  return flat_triangle(c + glm::vec3(-0.05f, -0.04f, 0.0f), c + glm::vec3(0.06f, -0.02f, 0.0f),
                       c + glm::vec3(-0.01f, 0.06f, 0.0f), {0.02f, -0.01f}, {-0.03f, 0.02f},
                       {0.01f, 0.03f});
}

LightEnd point_light(glm::vec3 p) {
  LightEnd l;
  l.p = p;
  return l;
}

CasterLobe conductor(const char* name, float alpha = 0.0f) {
  CasterLobe lobe;
  lobe.alpha = glm::vec2(alpha);
  lobe.eta_c = conductor_ior(name)->eta;
  lobe.k_c = conductor_ior(name)->k;
  return lobe;
}

CasterLobe dielectric(float eta, bool refract, float alpha = 0.0f) {
  CasterLobe lobe;
  lobe.alpha = glm::vec2(alpha);
  lobe.dielectric = true;
  lobe.eta = eta;
  lobe.refract = refract;
  return lobe;
}

double area_of(const CasterTriangle& t) {
  return 0.5 * glm::length(glm::cross(glm::dvec3(t.p[1]) - glm::dvec3(t.p[0]),
                                      glm::dvec3(t.p[2]) - glm::dvec3(t.p[0])));
}

// The smooth values of the pieces (no subdivision for N = 0) times the point light's term
// 1/|p* − p_l|² (I = 1): the irradiance on the plane normal to the arriving ray.
struct SmoothSum {
  glm::dvec3 E{0.0};
  int solutions = 0;
  size_t pieces = 0;
};
SmoothSum smooth_sum(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                     glm::vec3 p_l, float N) {
  SmoothSum r;
  for_each_subtriangle(tri, p_v, point_light(p_l), N, N > 0.0f ? 20 : 0, [&](const CasterTriangle& piece) {
    ++r.pieces;
    CasterPoint cp;
    if (!solve_caster_point(piece, lobe, p_v, point_light(p_l), &cp)) return;
    ++r.solutions;
    const glm::dvec3 to_l = glm::dvec3(p_l) - glm::dvec3(cp.p);
    r.E += glm::dvec3(cp.value) / glm::dot(to_l, to_l);
  });
  return r;
}

// The exact irradiance on the plane normal to the arriving ray (I = 1) through the plane
// z = 0: reflection by a conductor (image source) or refraction into or out of water.
glm::dvec3 flat_reference(const CasterLobe& lobe, glm::vec3 p_l, glm::vec3 p_v) {
  test::FlatInterfacePath path;
  if (!lobe.refract) {
    path = test::flat_mirror_path(glm::dvec3(p_l), glm::dvec3(p_v));
    return glm::dvec3(fresnel_conductor(float(path.cos_light), lobe.eta_c, lobe.k_c)) * path.E_perp;
  }
  const bool from_air = p_l.z > 0.0f;
  EXPECT_TRUE(test::flat_refraction_path(glm::dvec3(p_l), glm::dvec3(p_v), from_air ? 1.0 : lobe.eta,
                                         from_air ? lobe.eta : 1.0, &path));
  const double F = fresnel_dielectric(float(from_air ? path.cos_light : -path.cos_light), lobe.eta);
  return glm::dvec3((1.0 - F) * path.E_perp);
}

// Large enough to hold every specular point of the flat cases.
CasterTriangle large_flat_triangle() {
  return flat_triangle({-3.0f, -2.5f, 0.0f}, {3.5f, -2.0f, 0.0f}, {0.2f, 3.0f, 0.0f});
}

// The linearised Jacobian area(Δ)/area(Δ~) is a secant of the ray map over the piece: its
// relative error is first order in the piece's size over its distance, about 1/N.
constexpr double kFirstOrder = 1.5;  // rel. error < kFirstOrder / N

// ---- Smooth: the flat mirror -------------------------------------------------------------------

TEST(SpecularTriangle, MirrorOnAxisIsTheImageSource) {
  // Light at height a, receiver at height b on the same vertical: E = F(0) I / (a + b)².
  const CasterLobe gold = conductor("Au");
  const CasterTriangle tri = flat_triangle({-0.7f, -0.5f, 0.0f}, {0.9f, -0.3f, 0.0f}, {0.1f, 0.8f, 0.0f});
  const float a = 1.0f, b = 0.6f;
  const glm::dvec3 F(fresnel_conductor(1.0f, gold.eta_c, gold.k_c));
  const glm::dvec3 ref = F / sqr(double(a + b));
  double prev = 1e300;
  for (float N : {0.0f, 2.0f, 5.0f, 10.0f, 20.0f}) {
    const SmoothSum s = smooth_sum(tri, gold, {0.0f, 0.0f, b}, {0.0f, 0.0f, a}, N);
    ASSERT_EQ(s.solutions, 1) << "N = " << N;
    const double err = test::rel_err(s.E, ref);
    std::printf("[ mirror   ] on axis, N = %4.1f: %5zu pieces, rel. error %.2e\n", N, s.pieces, err);
    EXPECT_LT(err, N == 0.0f ? 0.15 : kFirstOrder / N) << "N = " << N;
    EXPECT_LT(err, prev) << "N = " << N;
    prev = err;
  }
  // A triangle small against the distances needs no subdivision.
  const CasterTriangle small = flat_triangle({-0.07f, -0.05f, 0.0f}, {0.09f, -0.03f, 0.0f}, {0.01f, 0.08f, 0.0f});
  const SmoothSum s = smooth_sum(small, gold, {0.0f, 0.0f, b}, {0.0f, 0.0f, a}, 0.0f);
  ASSERT_EQ(s.solutions, 1);
  std::printf("[ mirror   ] on axis, one triangle of 0.16: rel. error %.2e\n", test::rel_err(s.E, ref));
  EXPECT_LT(test::rel_err(s.E, ref), 2e-3);
}

TEST(SpecularTriangle, MirrorOffAxisIsTheImageSource) {
  // E_perp = F(θ) I / d², d = |p_v − p_l′|, θ the angle of incidence at the reflection point.
  const CasterLobe gold = conductor("Au");
  const struct {
    glm::vec3 p_l, p_v;
  } cases[] = {{{0.0f, 0.0f, 1.0f}, {0.5f, 0.2f, 0.6f}},
               {{-0.4f, 0.3f, 0.8f}, {1.2f, -0.5f, 0.3f}},
               {{0.2f, -0.1f, 0.3f}, {-1.5f, 1.0f, 0.5f}}};  // 68° incidence
  for (const auto& c : cases) {
    const glm::dvec3 ref = flat_reference(gold, c.p_l, c.p_v);
    for (float N : {5.0f, 10.0f, 20.0f, 40.0f}) {
      const SmoothSum s = smooth_sum(large_flat_triangle(), gold, c.p_v, c.p_l, N);
      ASSERT_EQ(s.solutions, 1);
      const double err = test::rel_err(s.E, ref);
      std::printf("[ mirror   ] p_v (%5.2f %5.2f %5.2f), N = %4.1f: rel. error %.2e\n", c.p_v.x, c.p_v.y,
                  c.p_v.z, N, err);
      EXPECT_LT(err, kFirstOrder / N);
    }
  }
}

TEST(SpecularTriangle, MirrorUnderTheSunKeepsTheBeam) {
  // A directional light of unit irradiance over a flat mirror: the reflected beam is
  // parallel, E_perp = F(θ) with θ the sun's angle, wherever the receiver is.
  const CasterLobe gold = conductor("Au");
  LightEnd sun;
  sun.at_infinity = true;
  sun.dir = glm::normalize(glm::vec3(0.4f, -0.3f, 1.0f));
  const glm::dvec3 ref(fresnel_conductor(sun.dir.z, gold.eta_c, gold.k_c));
  for (const glm::vec3 p_v : {glm::vec3(0.3f, 0.1f, 0.5f), glm::vec3(-1.0f, 0.8f, 0.2f)}) {
    int solutions = 0;
    glm::dvec3 E(0.0);
    for_each_subtriangle(large_flat_triangle(), p_v, sun, 20.0f, 20, [&](const CasterTriangle& piece) {
      CasterPoint cp;
      if (!solve_caster_point(piece, gold, p_v, sun, &cp)) return;
      ++solutions;
      E += glm::dvec3(cp.value);
    });
    ASSERT_EQ(solutions, 1);
    std::printf("[ mirror   ] sun, p_v (%5.2f %5.2f %5.2f), N = 20: rel. error %.2e\n", p_v.x, p_v.y, p_v.z,
                test::rel_err(E, ref));
    EXPECT_LT(test::rel_err(E, ref), kFirstOrder / 20.0);
  }
}

TEST(SpecularTriangle, MirrorWithoutReflectionPointInside) {
  const CasterLobe mirror = conductor("none");
  const CasterTriangle tri = flat_triangle({-0.7f, -0.5f, 0.0f}, {0.9f, -0.3f, 0.0f}, {0.1f, 0.8f, 0.0f});
  const glm::vec3 p_l(2.0f, 2.0f, 1.0f), p_v(1.5f, 1.0f, 0.7f);  // reflects near (1.8, 1.6)
  CasterPoint cp;
  glm::dvec2 d[3];
  EXPECT_TRUE(caster_slope_triangle(tri, mirror, p_v, point_light(p_l), d));
  EXPECT_FALSE(solve_caster_point(tri, mirror, p_v, point_light(p_l), &cp));
  EXPECT_EQ(estimate_caster_transport(tri, mirror, p_v, point_light(p_l)), 0.0);
  EXPECT_EQ(smooth_sum(tri, mirror, p_v, p_l, 10.0f).solutions, 0);
}

TEST(SpecularTriangle, SharedDiagonalIsCountedOnce) {
  // A square mirror cut along x = y; the light and the receiver above that diagonal, so the
  // reflection point is on it (exactly, by symmetry), or next to it when the receiver moves
  // by a few ulps to ~1e-2 across. The two triangles share the diagonal's corners and frame:
  // exactly one of them owns the solution (solve_smooth_triangle's edge rule).
  const CasterLobe mirror = conductor("none");
  const CasterTriangle A = flat_triangle({-1.0f, -1.0f, 0.0f}, {1.0f, -1.0f, 0.0f}, {1.0f, 1.0f, 0.0f});
  const CasterTriangle B = flat_triangle({-1.0f, -1.0f, 0.0f}, {1.0f, 1.0f, 0.0f}, {-1.0f, 1.0f, 0.0f});
  const glm::vec3 p_l(0.3f, 0.3f, 12.0f);
  std::vector<float> offsets{0.0f, 1e-6f, -1e-6f, 1e-4f, -1e-4f, 1e-2f, -1e-2f};
  float up = -0.25f, down = -0.25f;
  for (int k = 0; k < 5; ++k) {  // ulp steps
    up = std::nextafter(up, 1.0f);
    down = std::nextafter(down, -1.0f);
    offsets.push_back(up + 0.25f);
    offsets.push_back(down + 0.25f);
  }
  double worst = 0.0;
  for (float o : offsets) {
    const glm::vec3 p_v(-0.25f + o, -0.25f - o, 7.0f);
    const SmoothSum a = smooth_sum(A, mirror, p_v, p_l, 0.0f), b = smooth_sum(B, mirror, p_v, p_l, 0.0f);
    EXPECT_EQ(a.solutions + b.solutions, 1) << "offset " << o;
    const double err = test::rel_err(a.E + b.E, flat_reference(mirror, p_l, p_v));
    worst = std::max(worst, err);
    // One triangle of 2.8 at distance 7: a single piece with N ≈ 2.5.
    EXPECT_LT(err, 0.01) << "offset " << o;
  }
  std::printf("[ mirror   ] shared diagonal: %zu receivers, one solution each, rel. error ≤ %.2e\n",
              offsets.size(), worst);
}

// ---- Smooth: the pool --------------------------------------------------------------------------

TEST(SpecularTriangle, PoolOnAxis) {
  // Light at height a over water (η = 1.33), receiver at depth b below it:
  // E = I (1 − F(0)) / (a + b/η)².
  const CasterLobe water = dielectric(kWater, true);
  const float a = 1.0f, b = 0.6f;
  const double ref = (1.0 - fresnel_dielectric(1.0f, kWater)) / sqr(a + b / double(kWater));
  double prev = 1e300;
  for (float N : {2.0f, 5.0f, 10.0f, 20.0f}) {
    const SmoothSum s = smooth_sum(large_flat_triangle(), water, {0.0f, 0.0f, -b}, {0.0f, 0.0f, a}, N);
    ASSERT_EQ(s.solutions, 1) << "N = " << N;
    const double err = test::rel_err(s.E.x, ref);
    std::printf("[ pool     ] on axis, N = %4.1f: %5zu pieces, rel. error %.2e\n", N, s.pieces, err);
    EXPECT_LT(err, kFirstOrder / N) << "N = " << N;
    EXPECT_LT(err, prev) << "N = " << N;
    prev = err;
  }
  // The radiance factor 1/etap² of dielectric_terms is what makes this the irradiance: the
  // radiance entering the water grows by η² while its pencil's solid angle shrinks by 1/η².
  const CasterTriangle small = flat_triangle({-0.07f, -0.05f, 0.0f}, {0.09f, -0.03f, 0.0f}, {0.01f, 0.08f, 0.0f});
  const SmoothSum s = smooth_sum(small, water, {0.0f, 0.0f, -b}, {0.0f, 0.0f, a}, 0.0f);
  ASSERT_EQ(s.solutions, 1);
  std::printf("[ pool     ] on axis, one triangle of 0.16: rel. error %.2e (η² off would be %.2f)\n",
              test::rel_err(s.E.x, ref), double(kWater * kWater));
  EXPECT_LT(test::rel_err(s.E.x, ref), 0.1);  // first order: size / depth = 0.27
}

TEST(SpecularTriangle, PoolOffAxisAgainstTheRayMap) {
  // Reference: the Snell path by a 1D root find, the irradiance by the flux through the ray
  // map (tests/support/flat_interface.h). Light in air over a receiver under water, and a
  // light under water below a receiver in air.
  const CasterLobe water = dielectric(kWater, true);
  const struct {
    glm::vec3 p_l, p_v;
  } cases[] = {{{0.0f, 0.0f, 1.0f}, {0.4f, 0.1f, -0.6f}},
               {{0.1f, -0.2f, 0.8f}, {1.0f, -0.9f, -0.5f}},
               {{-0.5f, 0.3f, 0.4f}, {1.5f, 0.8f, -0.7f}},  // 73° incidence
               {{0.0f, 0.0f, -0.8f}, {0.3f, 0.2f, 1.0f}},
               {{0.2f, 0.1f, -0.5f}, {-0.6f, 0.7f, 0.9f}}};
  for (const auto& c : cases) {
    const double ref = flat_reference(water, c.p_l, c.p_v).x;
    for (float N : {5.0f, 10.0f, 20.0f, 40.0f}) {
      const SmoothSum s = smooth_sum(large_flat_triangle(), water, c.p_v, c.p_l, N);
      ASSERT_EQ(s.solutions, 1);
      const double err = test::rel_err(s.E.x, ref);
      std::printf("[ pool     ] light in %s, p_v (%5.2f %5.2f %5.2f), N = %4.1f: rel. error %.2e\n",
                  c.p_l.z > 0.0f ? "air  " : "water", c.p_v.x, c.p_v.y, c.p_v.z, N, err);
      EXPECT_LT(err, kFirstOrder / N);
    }
  }
}

TEST(SpecularTriangle, SmoothErrorShrinksAsOneOverN) {
  // The error of one receiver depends on where its specular point falls in its piece; its
  // RMS over many receivers shows the order: RMS × N about constant (≈ 0.06 for the mirror,
  // ≈ 0.8 for the pool, whose ray map bends more).
  const CasterLobe gold = conductor("Au"), water = dielectric(kWater, true);
  const struct {
    const char* name;
    const CasterLobe& lobe;
    glm::vec3 p_l;
    float z_v;
  } setups[] = {{"mirror", gold, {0.1f, -0.2f, 1.0f}, 0.6f},
                {"pool, light in air", water, {0.1f, -0.2f, 1.0f}, -0.6f},
                {"pool, light in water", water, {0.1f, -0.2f, -0.6f}, 1.0f}};
  for (const auto& st : setups) {
    double prev = 1e300;
    for (float N : {5.0f, 10.0f, 20.0f, 40.0f}) {
      Rng rng(17);
      double sum2 = 0.0;
      const int count = 24;
      for (int i = 0; i < count; ++i) {
        const glm::vec3 p_v(2.0f * rng.next_float() - 1.0f, 2.0f * rng.next_float() - 1.0f, st.z_v);
        const SmoothSum s = smooth_sum(large_flat_triangle(), st.lobe, p_v, st.p_l, N);
        ASSERT_EQ(s.solutions, 1);
        sum2 += sqr(test::rel_err(s.E, flat_reference(st.lobe, st.p_l, p_v)));
      }
      const double rms = std::sqrt(sum2 / count);
      std::printf("[ order    ] %-20s N = %4.1f: RMS rel. error %.2e, × N = %.3f\n", st.name, N, rms, rms * N);
      EXPECT_LT(rms, 0.8 * prev) << st.name << " N = " << N;
      EXPECT_LT(rms, 1.2 / N) << st.name << " N = " << N;
      prev = rms;
    }
  }
}

// ---- Configurations without a half vector ------------------------------------------------------

TEST(SpecularTriangle, ImpossibleConfigurationsHaveNoSlopeTriangle) {
  const CasterTriangle tri = small_triangle({0.0f, 0.0f, 0.0f});
  const glm::vec3 above(0.2f, 0.1f, 1.0f), above2(-0.3f, 0.2f, 2.0f), below(0.1f, -0.2f, -1.0f),
      below2(-0.2f, 0.1f, -1.5f);
  glm::dvec2 d[3];
  const CasterLobe mirror = conductor("Ag", 0.1f);
  EXPECT_TRUE(caster_slope_triangle(tri, mirror, above, point_light(above2), d));
  EXPECT_FALSE(caster_slope_triangle(tri, mirror, above, point_light(below), d));  // light behind
  EXPECT_FALSE(caster_slope_triangle(tri, mirror, below, point_light(above), d));  // receiver behind
  EXPECT_FALSE(caster_slope_triangle(tri, mirror, below, point_light(below2), d));
  CasterLobe refracting_conductor = mirror;
  refracting_conductor.refract = true;
  EXPECT_FALSE(caster_slope_triangle(tri, refracting_conductor, below, point_light(above), d));
  const CasterLobe refract = dielectric(1.5f, true, 0.1f), reflect = dielectric(1.5f, false, 0.1f);
  EXPECT_TRUE(caster_slope_triangle(tri, refract, below, point_light(above), d));
  EXPECT_TRUE(caster_slope_triangle(tri, refract, above, point_light(below), d));
  EXPECT_FALSE(caster_slope_triangle(tri, refract, above, point_light(above2), d));  // same side
  EXPECT_FALSE(caster_slope_triangle(tri, refract, below, point_light(below2), d));
  EXPECT_TRUE(caster_slope_triangle(tri, reflect, above, point_light(above2), d));
  EXPECT_TRUE(caster_slope_triangle(tri, reflect, below, point_light(below2), d));  // inside
  EXPECT_FALSE(caster_slope_triangle(tri, reflect, above, point_light(below), d));
  // Out of the water towards the zenith from a light 87° off the normal inside: beyond the
  // critical angle (49°), no microfacet refracts one into the other.
  EXPECT_FALSE(caster_slope_triangle(tri, dielectric(kWater, true, 0.1f), {0.0f, 0.0f, 1.0f},
                                     point_light({-10.0f, 0.0f, -0.5f}), d));
  // The rest of the interface follows.
  CasterPoint cp;
  LightEnd behind = point_light(below);
  EXPECT_EQ(estimate_caster_transport(tri, mirror, above, behind), 0.0);
  EXPECT_FALSE(sample_caster_point(tri, mirror, above, behind, {0.3f, 0.6f}, &cp));
  EXPECT_EQ(pdf_caster_point(tri, mirror, above, behind, tri.p[0]), 0.0);
  EXPECT_FALSE(solve_caster_point(tri, conductor("Ag"), above, behind, &cp));
  EXPECT_EQ(caster_transport_over_P(tri, mirror, tri.p[1], above, behind), 0.0);
}

// ---- Rough: the estimate -----------------------------------------------------------------------

struct RoughCase {
  const char* name;
  CasterLobe lobe;
  glm::vec3 p_l, p_v;
};

// Light and receiver about 2 away; the caster triangle where a flat interface would have
// its specular point, or off it in the lobe's tail.
std::vector<RoughCase> rough_cases(float alpha) {
  return {{"conductor", conductor("Au", alpha), {0.4f, 0.1f, 2.0f}, {-0.3f, 0.2f, 1.5f}},
          {"dielectric reflect", dielectric(1.5f, false, alpha), {0.4f, 0.1f, 2.0f}, {-0.3f, 0.2f, 1.5f}},
          {"dielectric refract", dielectric(kWater, true, alpha), {0.3f, 0.0f, 2.0f}, {-0.2f, 0.1f, -1.5f}},
          {"refract, light inside", dielectric(kWater, true, alpha), {0.1f, 0.2f, -1.0f}, {-0.4f, 0.1f, 1.8f}}};
}

glm::vec3 specular_point(const RoughCase& c) {
  test::FlatInterfacePath path;
  if (c.lobe.refract) {
    const bool from_air = c.p_l.z > 0.0f;
    test::flat_refraction_path(glm::dvec3(c.p_l), glm::dvec3(c.p_v), from_air ? 1.0 : c.lobe.eta,
                               from_air ? c.lobe.eta : 1.0, &path);
  } else {
    path = test::flat_mirror_path(glm::dvec3(c.p_l), glm::dvec3(c.p_v));
  }
  return glm::vec3(path.p_s);
}

TEST(SpecularTriangle, RoughEstimateOfSmallDistantTriangles) {
  // Triangles of 0.1 at distance ~2: the far-field estimate against quadrature of the exact
  // lobe (without G2, which the estimate leaves out; with G2 for information).
  for (float alpha : {0.05f, 0.3f}) {
    for (const RoughCase& c : rough_cases(alpha)) {
      for (float shift : {0.0f, 0.15f}) {  // on the highlight, in its tail
        const CasterTriangle tri = small_triangle(specular_point(c) + glm::vec3(shift, -0.5f * shift, 0.0f));
        const double est = estimate_caster_transport(tri, c.lobe, c.p_v, point_light(c.p_l));
        const double ref = test::caster_transport_quadrature(tri, c.lobe, c.p_v, point_light(c.p_l), 1e-6, false).value;
        const double ref_G = test::caster_transport_quadrature(tri, c.lobe, c.p_v, point_light(c.p_l), 1e-6, true).value;
        std::printf("[ estimate ] %-22s α = %.2f shift %.2f: X = %.4e, estimate/X = %.4f (with G2: %.4f)\n",
                    c.name, alpha, shift, ref, est / ref, est / ref_G);
        EXPECT_LT(test::rel_err(est, ref), 0.03) << c.name << " α = " << alpha << " shift " << shift;
      }
    }
  }
}

TEST(SpecularTriangle, RoughProxyFollowsTheEstimate) {
  // The proxy that chooses among rough candidates: on small distant triangles within a factor
  // 2 below and 3 above the closed-form estimate, on the highlight and in its tail; on a
  // large triangle whose slope triangle spans many α, within a factor 3 of it too.
  for (float alpha : {0.05f, 0.3f}) {
    for (const RoughCase& c : rough_cases(alpha)) {
      for (float shift : {0.0f, 0.15f}) {
        const CasterTriangle tri = small_triangle(specular_point(c) + glm::vec3(shift, -0.5f * shift, 0.0f));
        const double est = estimate_caster_transport(tri, c.lobe, c.p_v, point_light(c.p_l));
        const double proxy = rough_caster_proxy(tri, c.lobe, c.p_v, point_light(c.p_l));
        std::printf("[ proxy ] %-22s α = %.2f shift %.2f: proxy/estimate = %.3f\n", c.name, alpha, shift, proxy / est);
        EXPECT_GT(proxy, est / 2.0) << c.name << " α = " << alpha << " shift " << shift;
        EXPECT_LT(proxy, est * 3.0) << c.name << " α = " << alpha << " shift " << shift;
      }
    }
  }
  const CasterTriangle big = flat_triangle({-0.5f, -0.5f, 0.0f}, {0.6f, -0.4f, 0.0f}, {0.0f, 0.55f, 0.0f},
                                           {0.1f, -0.05f}, {-0.1f, 0.1f}, {0.05f, 0.1f});
  const glm::vec3 p_v(0.1f, 0.1f, 1.0f), p_l(-0.2f, 0.3f, 2.0f);
  const CasterLobe lobe = conductor("Cu", 0.02f);
  const double est = estimate_caster_transport(big, lobe, p_v, point_light(p_l));
  const double proxy = rough_caster_proxy(big, lobe, p_v, point_light(p_l));
  std::printf("[ proxy ] large triangle α = 0.02: proxy/estimate = %.3f\n", proxy / est);
  EXPECT_GT(proxy, est / 3.0);
  EXPECT_LT(proxy, est * 3.0);
}

TEST(SpecularTriangle, RoughEstimateConvergesUnderSubdivision) {
  // A triangle of ~2 with the receiver 0.3 above it: the summed estimates of the pieces
  // approach the quadrature as N grows.
  const CasterTriangle tri = flat_triangle({-1.0f, -1.0f, 0.0f}, {1.2f, -0.8f, 0.0f}, {0.0f, 1.1f, 0.0f},
                                           {0.1f, -0.05f}, {-0.1f, 0.1f}, {0.05f, 0.1f});
  const glm::vec3 p_v(0.1f, 0.1f, 0.3f), p_l(-0.2f, 0.3f, 1.0f);
  for (const CasterLobe& lobe : {conductor("Cu", 0.3f), conductor("Cu", 0.1f)}) {
    const double ref = test::caster_transport_quadrature(tri, lobe, p_v, point_light(p_l), 1e-6, false).value;
    double prev = 1e300;
    for (float N : {0.0f, 2.0f, 5.0f, 10.0f, 20.0f}) {
      double sum = 0.0;
      size_t pieces = 0;
      for_each_subtriangle(tri, p_v, point_light(p_l), N, N > 0.0f ? 20 : 0, [&](const CasterTriangle& piece) {
        sum += estimate_caster_transport(piece, lobe, p_v, point_light(p_l));
        ++pieces;
      });
      const double err = test::rel_err(sum, ref);
      std::printf("[ estimate ] near triangle α = %.2f, N = %4.1f: %5zu pieces, rel. error %.2e\n",
                  lobe.alpha.x, N, pieces, err);
      if (N >= 2.0f) {
        EXPECT_LT(err, prev) << "N = " << N;
      }
      prev = err;
    }
    EXPECT_LT(prev, 0.01);
  }
}

TEST(SpecularTriangle, ValuesDoNotDependOnThePlacement) {
  // The same configuration rotated and moved (the triangle's base frame with it) gives the
  // same slope triangle, estimate, density and smooth value.
  const Frame R = Frame::from_normal(glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f)));
  auto place = [&](glm::vec3 x) { return R.to_world(x) + glm::vec3(0.2f, -1.0f, 3.0f); };
  for (const RoughCase& c : rough_cases(0.1f)) {
    const CasterTriangle tri = small_triangle(specular_point(c) + glm::vec3(0.02f, 0.01f, 0.0f));
    CasterTriangle moved = tri;
    for (int j = 0; j < 3; ++j) moved.p[j] = place(tri.p[j]);
    moved.frame = R;
    const LightEnd light = point_light(c.p_l), moved_light = point_light(place(c.p_l));
    const glm::vec3 moved_v = place(c.p_v);
    glm::dvec2 d[3], md[3];
    ASSERT_TRUE(caster_slope_triangle(tri, c.lobe, c.p_v, light, d));
    ASSERT_TRUE(caster_slope_triangle(moved, c.lobe, moved_v, moved_light, md));
    for (int j = 0; j < 3; ++j) EXPECT_LT(glm::length(md[j] - d[j]), 1e-5) << c.name;
    EXPECT_LT(test::rel_err(estimate_caster_transport(moved, c.lobe, moved_v, moved_light),
                            estimate_caster_transport(tri, c.lobe, c.p_v, light)), 1e-4) << c.name;
    const glm::vec3 q = 0.2f * tri.p[0] + 0.5f * tri.p[1] + 0.3f * tri.p[2];
    EXPECT_LT(test::rel_err(pdf_caster_point(moved, c.lobe, moved_v, moved_light, place(q)),
                            pdf_caster_point(tri, c.lobe, c.p_v, light, q)), 1e-4) << c.name;
    CasterLobe smooth = c.lobe;
    smooth.alpha = glm::vec2(0.0f);
    CasterPoint a, b;
    ASSERT_TRUE(solve_caster_point(tri, smooth, c.p_v, light, &a)) << c.name;
    ASSERT_TRUE(solve_caster_point(moved, smooth, moved_v, moved_light, &b)) << c.name;
    EXPECT_LT(glm::length(b.p - place(a.p)), 1e-5f) << c.name;
    EXPECT_LT(test::rel_err(glm::dvec3(b.value), glm::dvec3(a.value)), 1e-4) << c.name;
  }
}

// ---- Rough: sampling ---------------------------------------------------------------------------

// Barycentrics (b1, b2) of x in the 2D triangle (q0, q1, q2).
glm::dvec2 bary_2d(glm::dvec2 q0, glm::dvec2 q1, glm::dvec2 q2, glm::dvec2 x) {
  const glm::dvec2 e1 = q1 - q0, e2 = q2 - q0, w = x - q0;
  const double det = cross2(e1, e2);
  return {cross2(w, e2) / det, cross2(e1, w) / det};
}
bool inside(glm::dvec2 b) { return b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0; }

// The piece's barycentrics of a point given by its parent barycentrics.
glm::dvec2 piece_bary(const CasterTriangle& piece, glm::dvec2 parent) {
  return bary_2d(glm::dvec2(piece.bary[0]), glm::dvec2(piece.bary[1]), glm::dvec2(piece.bary[2]), parent);
}
// The barycentrics of a point of the plane z = 0 in a flat triangle.
glm::dvec2 flat_bary(const CasterTriangle& t, glm::vec3 x) {
  auto xy = [](glm::vec3 p) { return glm::dvec2(p.x, p.y); };
  return bary_2d(xy(t.p[0]), xy(t.p[1]), xy(t.p[2]), xy(x));
}

glm::vec3 point_at(const CasterTriangle& t, glm::dvec2 b) {
  const glm::dvec3 p0(t.p[0]);
  return glm::vec3(p0 + b.x * (glm::dvec3(t.p[1]) - p0) + b.y * (glm::dvec3(t.p[2]) - p0));
}

// The slope of the parent triangle at its barycentrics.
glm::vec2 slope_at(const CasterTriangle& parent, glm::vec2 b) {
  return (1.0f - b.x - b.y) * parent.slope[0] + b.x * parent.slope[1] + b.y * parent.slope[2];
}

// The piece of the near triangle of RoughEstimateConvergesUnderSubdivision under the
// receiver (N = 5): small, with its own slopes and parent barycentrics.
struct PieceCase {
  CasterTriangle parent, piece;
  glm::vec3 p_l, p_v;
};
PieceCase subdivided_piece() {
  PieceCase c;
  c.parent = flat_triangle({-1.0f, -1.0f, 0.0f}, {1.2f, -0.8f, 0.0f}, {0.0f, 1.1f, 0.0f}, {0.1f, -0.05f},
                           {-0.1f, 0.1f}, {0.05f, 0.1f});
  c.p_v = {0.1f, 0.1f, 0.3f};
  c.p_l = {-0.2f, 0.3f, 1.0f};
  bool found = false;
  for_each_subtriangle(c.parent, c.p_v, point_light(c.p_l), 5.0f, 20, [&](const CasterTriangle& piece) {
    // The piece holding the receiver's foot point.
    if (!found && inside(flat_bary(piece, {c.p_v.x, c.p_v.y, 0.0f}))) {
      c.piece = piece;
      found = true;
    }
  });
  EXPECT_TRUE(found);
  EXPECT_LT(c.piece.size(), 0.1f * c.parent.size());
  return c;
}

TEST(SpecularTriangle, SamplingIsUnbiased) {
  // E[τ(p_s) / pdf_area] = X for every lobe: the sampler covers Δ with its exact density.
  struct Case {
    std::string name;
    CasterTriangle parent, tri;
    CasterLobe lobe;
    glm::vec3 p_l, p_v;
  };
  std::vector<Case> cases;
  for (float alpha : {0.05f, 0.3f}) {
    for (const RoughCase& c : rough_cases(alpha)) {
      const CasterTriangle tri = small_triangle(specular_point(c) + glm::vec3(0.03f, 0.0f, 0.0f));
      cases.push_back({c.name, tri, tri, c.lobe, c.p_l, c.p_v});
    }
    const PieceCase pc = subdivided_piece();
    cases.push_back({"conductor, piece", pc.parent, pc.piece, conductor("Cu", alpha), pc.p_l, pc.p_v});
    cases.push_back({"dielectric, piece", pc.parent, pc.piece, dielectric(1.5f, false, alpha), pc.p_l, pc.p_v});
  }
  // A large near triangle, sampled whole.
  const PieceCase pc = subdivided_piece();
  cases.push_back({"conductor, near triangle", pc.parent, pc.parent, conductor("Cu", 0.3f), pc.p_l, pc.p_v});
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    const LightEnd light = point_light(c.p_l);
    const test::IntegrationResult X = test::caster_transport_quadrature(c.tri, c.lobe, c.p_v, light, 1e-7);
    Rng rng(1000 + ci);
    test::MeanEstimator<> acc;
    for (int i = 0; i < 40000; ++i) {
      CasterPoint cp;
      double w = 0.0;
      if (sample_caster_point(c.tri, c.lobe, c.p_v, light, glm::vec2(rng.next_float(), rng.next_float()), &cp))
        w = test::caster_tau_at(c.tri.frame, c.lobe, cp.p, slope_at(c.parent, cp.bary), c.p_v, light) / cp.pdf_area;
      acc.add(w);
    }
    const test::Estimate<> e = acc.estimate();
    std::printf("[ unbiased ] %-26s α = %.2f: mean/X = %.5f ± %.5f\n", c.name.c_str(), c.lobe.alpha.x,
                e.mean / X.value, e.stderr_ / X.value);
    EXPECT_NEAR(e.mean, X.value, 4.0 * e.stderr_ + 1e-5 * X.value + X.error) << c.name << " α = " << c.lobe.alpha.x;
  }
}

TEST(SpecularTriangle, SamplingMatchesItsPdf) {
  // χ² of the sampled positions against pdf_caster_point, in the square parametrisation of
  // the triangle ξ ↦ b = (r (1 − ξ1), r ξ1), r = √ξ0 (Jacobian area(Δ)); the pdf integrates
  // to 1 over Δ; the sampler's pdf_area is pdf_caster_point at the sample.
  struct Case {
    const char* name;
    CasterTriangle tri;
    CasterLobe lobe;
    glm::vec3 p_l, p_v;
  };
  std::vector<Case> cases;
  for (const RoughCase& c : rough_cases(0.05f)) {
    if (c.lobe.dielectric && !c.lobe.refract) continue;
    cases.push_back({c.name, small_triangle(specular_point(c)), c.lobe, c.p_l, c.p_v});
  }
  const RoughCase rc = rough_cases(0.3f)[2];
  cases.push_back({"dielectric refract 0.3", small_triangle(specular_point(rc)), rc.lobe, rc.p_l, rc.p_v});
  const PieceCase pc = subdivided_piece();
  cases.push_back({"conductor 0.05, piece", pc.piece, conductor("Cu", 0.05f), pc.p_l, pc.p_v});
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    const LightEnd light = point_light(c.p_l);
    const double area = area_of(c.tri);
    auto pdf_square = [&](glm::dvec2 xi) {
      const double r = std::sqrt(xi.x);
      return pdf_caster_point(c.tri, c.lobe, c.p_v, light, point_at(c.tri, {r * (1.0 - xi.y), r * xi.y})) * area;
    };
    Rng rng(500 + ci);
    std::vector<glm::dvec2> xs;
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
      CasterPoint cp;
      ASSERT_TRUE(sample_caster_point(c.tri, c.lobe, c.p_v, light, glm::vec2(rng.next_float(), rng.next_float()), &cp));
      const glm::dvec2 b = piece_bary(c.tri, glm::dvec2(cp.bary));
      const double r = b.x + b.y;
      xs.push_back({r * r, r > 0.0 ? b.y / r : 0.0});
      if (i < 2000)
        worst = std::max(worst, test::rel_err(pdf_caster_point(c.tri, c.lobe, c.p_v, light, cp.p), cp.pdf_area));
    }
    test::Chi2Options opt;
    opt.test_count = int(cases.size());
    opt.integrator = test::Chi2Integrator::AdaptiveSimpson;
    opt.simpson_tolerance = 1e-6;
    opt.simpson_max_depth = 10;
    const test::Chi2Result r = test::chi2_test(xs, pdf_square, test::Chi2Domain{glm::dvec2(0.0), glm::dvec2(1.0), 20, 20}, opt);
    std::printf("[ chi2     ] %-24s p = %.4f (dof %d), ∫ pdf = %.6f, pdf at samples within %.1e\n", c.name,
                r.p_value, r.dof, r.pdf_integral, worst);
    EXPECT_TRUE(r.passed) << c.name << "\n" << r.report;
    EXPECT_NEAR(r.pdf_integral, 1.0, 1e-4) << c.name;
    EXPECT_LT(worst, 1e-3) << c.name;
    // Outside Δ: 0.
    const glm::vec3 outside = c.tri.p[0] + 0.1f * (c.tri.p[0] - c.tri.p[1]);
    EXPECT_EQ(pdf_caster_point(c.tri, c.lobe, c.p_v, light, outside), 0.0) << c.name;
  }
}

// ---- Subdivision -------------------------------------------------------------------------------

std::vector<CasterTriangle> pieces_of(const CasterTriangle& tri, glm::vec3 p_v, const LightEnd& light,
                                      float N, int max_depth) {
  std::vector<CasterTriangle> out;
  for_each_subtriangle(tri, p_v, light, N, max_depth, [&](const CasterTriangle& p) { out.push_back(p); });
  return out;
}

int depth_of(const CasterTriangle& piece, const CasterTriangle& tri) {
  return int(std::lround(std::log2(double(tri.size()) / double(piece.size()))));
}

TEST(SpecularTriangle, SubdivisionLeavesFarTrianglesWhole) {
  const CasterTriangle tri = small_triangle({0.0f, 0.0f, 0.0f});
  LightEnd sun;
  sun.at_infinity = true;
  sun.dir = glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f));
  for (const LightEnd& light : {point_light({0.5f, 0.0f, 5.0f}), sun}) {
    const auto pieces = pieces_of(tri, {-1.0f, 0.5f, 4.0f}, light, 20.0f, 20);
    ASSERT_EQ(pieces.size(), 1u);
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(pieces[0].p[j], tri.p[j]);
      EXPECT_EQ(pieces[0].slope[j], tri.slope[j]);
      EXPECT_EQ(pieces[0].bary[j], tri.bary[j]);
    }
  }
  // Near the light only: split; the same light at infinity: whole.
  EXPECT_GT(pieces_of(tri, {-1.0f, 0.5f, 4.0f}, point_light({0.0f, 0.0f, 0.2f}), 20.0f, 20).size(), 1u);
  EXPECT_EQ(pieces_of(tri, {-1.0f, 0.5f, 4.0f}, sun, 20.0f, 20).size(), 1u);
}

TEST(SpecularTriangle, SubdivisionTilesTheTriangle) {
  const CasterTriangle tri = flat_triangle({0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.3f, 0.9f, 0.0f},
                                           {0.1f, -0.2f}, {-0.3f, 0.05f}, {0.2f, 0.25f});
  const glm::vec3 p_v(0.2f, 0.3f, 0.005f);
  const LightEnd light = point_light({0.7f, 0.1f, 0.4f});
  for (int max_depth : {3, 8}) {
    const auto pieces = pieces_of(tri, p_v, light, 5.0f, max_depth);
    double area = 0.0, bary_area = 0.0;
    int deepest = 0;
    for (const CasterTriangle& p : pieces) {
      area += area_of(p);
      bary_area += 0.5 * std::abs(cross2(glm::dvec2(p.bary[1] - p.bary[0]), glm::dvec2(p.bary[2] - p.bary[0])));
      const int depth = depth_of(p, tri);
      deepest = std::max(deepest, depth);
      EXPECT_LE(depth, max_depth);
      if (depth < max_depth) {
        EXPECT_FALSE(caster_piece_is_near(p, p_v, light, 5.0f));
      }
      for (int j = 0; j < 3; ++j) {  // corners, slopes: the parent's at the corner barycentrics
        const glm::vec2 b = p.bary[j];
        EXPECT_LT(glm::length(p.p[j] - point_at(tri, glm::dvec2(b))), 1e-6f);
        EXPECT_LT(glm::length(p.slope[j] - slope_at(tri, b)), 1e-6f);
      }
    }
    std::printf("[ subdiv   ] max depth %d: %zu pieces, deepest %d\n", max_depth, pieces.size(), deepest);
    EXPECT_EQ(deepest, max_depth);
    EXPECT_NEAR(area, area_of(tri), 1e-6 * area_of(tri));
    EXPECT_EQ(bary_area, 0.5);  // dyadic barycentrics: exact
    // Every point of the triangle lies in exactly one piece.
    Rng rng(9);
    for (int i = 0; i < 5000; ++i) {
      glm::dvec2 b(rng.next_double(), rng.next_double());
      if (b.x + b.y > 1.0) b = glm::dvec2(1.0) - b;
      int holders = 0;
      for (const CasterTriangle& p : pieces) holders += inside(piece_bary(p, b));
      EXPECT_EQ(holders, 1) << "at b = " << b.x << ", " << b.y;
    }
  }
}

TEST(SpecularTriangle, SubdivisionStopsAtTheDepthLimit) {
  // The receiver on the triangle (distance 0): pieces around it split down to the limit,
  // which is at most 20 whatever is asked.
  const CasterTriangle tri = flat_triangle({0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.3f, 0.9f, 0.0f});
  const glm::vec3 p_v(0.4f, 0.3f, 0.0f);
  const LightEnd light = point_light({0.7f, 0.1f, 5.0f});
  const auto pieces = pieces_of(tri, p_v, light, 2.0f, 25);
  int deepest = 0;
  double area = 0.0;
  for (const CasterTriangle& p : pieces) {
    deepest = std::max(deepest, depth_of(p, tri));
    area += area_of(p);
  }
  std::printf("[ subdiv   ] receiver on the triangle: %zu pieces, deepest %d\n", pieces.size(), deepest);
  EXPECT_EQ(deepest, kMaxSubdivisionDepth);
  EXPECT_NEAR(area, area_of(tri), 1e-5 * area_of(tri));
  EXPECT_EQ(pieces.size(), pieces_of(tri, p_v, light, 2.0f, 20).size());
  EXPECT_EQ(pieces_of(tri, p_v, light, 2.0f, 0).size(), 1u);
}

}  // namespace
}  // namespace glint

// ---- The light Jacobian |dA_l/dω_v| (MIS of smooth casters) -------------------------------------

namespace glint {
namespace {

// Étendue: η_v² dA_v⊥ dω_v = η_l² dA_l⊥ dω_l along the path, so through a flat interface
// |dA_l/dω_v| = (η_v/η_l)² / (cos_l · E_perp), E_perp = |dω_l/dA_v⊥| the exact irradiance
// per unit intensity of tests/support/flat_interface.h; for the mirror R²/cos_l.
TEST(SpecularTriangle, LightJacobianThroughFlatInterfaces) {
  const glm::vec3 n_l = glm::normalize(glm::vec3(0.3f, -0.2f, -1.0f));  // the light's tangent plane
  const struct {
    glm::vec3 p_l, p_v;
    bool refract;
  } cases[] = {{{0.0f, 0.0f, 1.0f}, {0.4f, 0.1f, 0.6f}, false},
               {{-0.5f, 0.3f, 0.4f}, {1.5f, 0.8f, 0.7f}, false},
               {{0.0f, 0.0f, 1.0f}, {0.4f, 0.1f, -0.6f}, true},
               {{-0.5f, 0.3f, 0.4f}, {1.5f, 0.8f, -0.7f}, true},
               {{0.2f, 0.1f, -0.5f}, {-0.6f, 0.7f, 0.9f}, true}};
  for (const auto& c : cases) {
    test::FlatInterfacePath path;
    double eta_ratio2 = 1.0;  // (η_v / η_l)²
    CasterLobe lobe = conductor("Ag");
    if (!c.refract) {
      path = test::flat_mirror_path(glm::dvec3(c.p_l), glm::dvec3(c.p_v));
    } else {
      lobe = dielectric(kWater, true);
      const bool from_air = c.p_l.z > 0.0f;
      ASSERT_TRUE(test::flat_refraction_path(glm::dvec3(c.p_l), glm::dvec3(c.p_v), from_air ? 1.0 : kWater,
                                             from_air ? kWater : 1.0, &path));
      eta_ratio2 = from_air ? sqr(double(kWater)) : 1.0 / sqr(double(kWater));
    }
    const glm::dvec3 to_l = glm::normalize(glm::dvec3(c.p_l) - path.p_s);
    const glm::vec3 n = c.p_l.z > 0.0f ? n_l : -n_l;  // facing the caster
    const double cos_l = std::abs(glm::dot(to_l, glm::dvec3(n)));
    const double J = caster_light_jacobian(large_flat_triangle(), lobe, c.p_v, glm::vec3(path.p_s),
                                           point_light(c.p_l), n);
    const double ref = eta_ratio2 / (cos_l * path.E_perp);
    std::printf("[ jacobian ] %s p_v (%5.2f %5.2f %5.2f): %.6e, reference %.6e\n", c.refract ? "refraction" : "mirror    ",
                c.p_v.x, c.p_v.y, c.p_v.z, J, ref);
    EXPECT_LT(test::rel_err(J, ref), 1e-5);
  }
  // A light at infinity: a flat mirror keeps the solid angle.
  LightEnd sun;
  sun.at_infinity = true;
  sun.dir = glm::normalize(glm::vec3(0.3f, 0.1f, 1.0f));
  const double J = caster_light_jacobian(large_flat_triangle(), conductor("Ag"), {0.4f, 0.1f, 0.6f},
                                         {0.1f, 0.0f, 0.0f}, sun, glm::vec3(0.0f));
  EXPECT_LT(test::rel_err(J, 1.0), 1e-6);
}

// On a curved triangle the Jacobian and the smooth value describe one path from its two ends:
// caustic NEE's value X (per unit light term I/d_l²) and the path tracer's throughput W of
// the Dirac lobe are related by X cos_l / d_l² · |dA_l/dω_v| = W (the conductor's Fresnel,
// the dielectric's F, or (1 − F)(η_v/η_l)² through refraction). The triangle is small, so
// the linearised X is exact to its first-order far-field error, size/distance ≈ 1e-4.
TEST(SpecularTriangle, LightJacobianAgreesWithTheSmoothValue) {
  CasterTriangle tri = flat_triangle({-0.5e-4f, -0.4e-4f, 0.0f}, {0.6e-4f, -0.2e-4f, 0.0f}, {-0.1e-4f, 0.6e-4f, 0.0f},
                                     {0.02f, -0.01f}, {-0.03f, 0.02f}, {0.01f, 0.03f});
  const glm::vec2 b(0.3f, 0.35f);  // where the path meets the triangle
  const glm::vec3 p_s = (1.0f - b.x - b.y) * tri.p[0] + b.x * tri.p[1] + b.y * tri.p[2];
  const glm::vec2 slope = (1.0f - b.x - b.y) * tri.slope[0] + b.x * tri.slope[1] + b.y * tri.slope[2];
  const glm::dvec3 m = slope_to_normal(glm::dvec2(slope));
  const glm::vec3 p_l(-0.4f, 0.3f, 1.2f);
  const glm::dvec3 l = glm::normalize(glm::dvec3(p_l) - glm::dvec3(p_s));
  const glm::vec3 n_l = glm::normalize(glm::vec3(0.2f, -0.1f, -1.0f));
  const double cos_l = std::abs(glm::dot(l, glm::dvec3(n_l))), d_l2 = glm::dot(glm::dvec3(p_l - p_s), glm::dvec3(p_l - p_s));
  struct Case {
    const char* name;
    CasterLobe lobe;
    glm::dvec3 v;  // unit, p_s towards p_v
    glm::dvec3 W;
  };
  std::vector<Case> cases;
  const double cos_m = glm::dot(l, m);
  const glm::dvec3 r = 2.0 * cos_m * m - l;
  const CasterLobe ag = conductor("Ag");
  cases.push_back({"conductor", ag, r, glm::dvec3(fresnel_conductor(float(cos_m), ag.eta_c, ag.k_c))});
  const double F = fresnel_dielectric(float(cos_m), kWater);
  cases.push_back({"dielectric reflection", dielectric(kWater, false), r, glm::dvec3(F)});
  // Refraction into the water below: Snell at m.
  const double mu = 1.0 / double(kWater), sin2_t = mu * mu * (1.0 - cos_m * cos_m);
  const glm::dvec3 t = -mu * l + (mu * cos_m - std::sqrt(1.0 - sin2_t)) * m;
  cases.push_back({"refraction", dielectric(kWater, true), t, glm::dvec3((1.0 - F) * sqr(double(kWater)))});
  for (Case& c : cases) {
    // The Dirac lobe's foreshortening of the facet m against the base plane (SlopeTranslated*).
    c.W *= std::abs(glm::dot(c.v, m)) / (std::abs(c.v.z) * m.z);
    const glm::vec3 p_v = p_s + glm::vec3(1.3 * c.v);
    CasterPoint cp;
    ASSERT_TRUE(solve_caster_point(tri, c.lobe, p_v, point_light(p_l), &cp)) << c.name;
    EXPECT_LT(glm::length(cp.p - p_s), 1e-6f) << c.name;
    const double J = caster_light_jacobian(tri, c.lobe, p_v, cp.p, point_light(p_l), n_l);
    const glm::dvec3 lhs = glm::dvec3(cp.value) * (cos_l / d_l2 * J);
    std::printf("[ jacobian ] curved %-22s X cos_l/d² J = %.5f (W = %.5f)\n", c.name, lhs.y, c.W.y);
    for (int k = 0; k < 3; ++k) EXPECT_LT(test::rel_err(lhs[k], c.W[k]), 1e-3) << c.name << " channel " << k;
  }
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// smooth_piece_may_solve only drops pieces none of whose sub-pieces has a solution: over
// random curved triangles with p_v and the light near enough to subdivide them, the culled
// subdivision finds every solution the full one finds, with the same values, in fewer pieces.
TEST(SpecularTriangle, SmoothCullKeepsEverySolution) {
  Rng rng(11);
  auto u = [&](float a, float b) { return a + (b - a) * rng.next_float(); };
  int solutions = 0;
  size_t pieces_full = 0, pieces_culled = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const float k = u(0.02f, 0.3f);  // slope spread: curvature
    const CasterTriangle tri = flat_triangle({u(-1.0f, -0.3f), u(-1.0f, -0.3f), 0.0f}, {u(0.3f, 1.0f), u(-0.8f, 0.0f), 0.0f},
                                             {u(-0.3f, 0.3f), u(0.4f, 1.0f), 0.0f}, {u(-k, k), u(-k, k)},
                                             {u(-k, k), u(-k, k)}, {u(-k, k), u(-k, k)});
    const bool refract = trial % 3 == 2;
    const CasterLobe lobe = trial % 3 == 0 ? conductor("Ag") : dielectric(kWater, refract);
    const glm::vec3 p_l(u(-1.5f, 1.5f), u(-1.5f, 1.5f), u(0.2f, 2.0f));
    const glm::vec3 p_v(u(-1.5f, 1.5f), u(-1.5f, 1.5f), refract ? -u(0.05f, 1.5f) : u(0.05f, 1.5f));
    for (const LightEnd& light : {point_light(p_l), LightEnd{{}, glm::normalize(p_l), true}}) {
      glm::dvec3 full(0.0), culled(0.0);
      int n_full = 0, n_culled = 0;
      auto sum_into = [&](glm::dvec3* sum, int* n, size_t* pieces) {
        return [&, sum, n, pieces](const CasterTriangle& piece) {
          ++*pieces;
          CasterPoint cp;
          if (!solve_caster_point(piece, lobe, p_v, light, &cp)) return;
          ++*n;
          *sum += glm::dvec3(cp.value);
        };
      };
      for_each_subtriangle(tri, p_v, light, 10.0f, 20, sum_into(&full, &n_full, &pieces_full));
      for_each_subtriangle(tri, p_v, light, 10.0f, 20, sum_into(&culled, &n_culled, &pieces_culled),
                           [&](const CasterTriangle& piece) { return smooth_piece_may_solve(piece, lobe, p_v, light); });
      ASSERT_EQ(n_culled, n_full) << "trial " << trial;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(culled[c], full[c]) << "trial " << trial;
      solutions += n_full;
    }
  }
  std::printf("[ cull     ] %d solutions kept; %zu pieces culled to %zu\n", solutions, pieces_full, pieces_culled);
  EXPECT_GT(solutions, 200);
  EXPECT_LT(pieces_culled, pieces_full / 2);
}

}  // namespace
}  // namespace glint
